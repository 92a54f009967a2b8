#pragma once
// Sources and checks shared by the control-space tests: analytic sphere sources with a smooth
// anisotropic metric (the paper's "F" sources in miniature) and gradation measurement.

#include "acsmesh/control_space.hpp"
#include "acsmesh/metric_gradation.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

namespace acsmesh::testing {

inline Eigen::AlignedBox3d unit_box() {
  return Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
}

// The size bounds the control-space tests build with: h in [1e-4, 0.2] over the unit box.
inline ControlSpaceParameters test_parameters() {
  ControlSpaceParameters p;
  p.h_max = 0.2;
  p.h_min = 1e-4;
  return p;
}

inline Eigen::Vector3d random_point(std::mt19937_64& rng, const Eigen::AlignedBox3d& b) {
  std::uniform_real_distribution<> u(0.0, 1.0);
  return b.min() + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(b.sizes());
}

// Metric on the sphere |x - c| = r at unit normal n: size h_t(z) along the surface and 2·h_t
// along the normal; h_t varies smoothly with height (from h to 2h).
inline Metric sphere_metric(const Eigen::Vector3d& n, double h) {
  const double ht = h * (1.5 + 0.5 * n.z());
  Eigen::Matrix3d r;
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t1 = n.cross(a).normalized();
  r.col(0) = t1;
  r.col(1) = n.cross(t1);
  r.col(2) = n;
  return Metric::from_sizes(ht, ht, 2.0 * ht, r);
}

// count sources on the sphere of centre c and radius r, random positions (fixed seed).
inline std::vector<MetricSource> sphere_sources(int count, unsigned seed, double h,
                                                const Eigen::Vector3d& c = Eigen::Vector3d::Constant(0.5),
                                                double r = 0.35) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<> g;
  std::vector<MetricSource> s;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    s.push_back({c + r * n, sphere_metric(n, h), SourceOrigin::kAnalytic});
  }
  return s;
}

// Largest gradation between consecutive samples along the segment a-b (steps samples).
inline double segment_gradation(const ControlSpace& cs, const Eigen::Vector3d& a,
                                const Eigen::Vector3d& b, int steps) {
  double worst = 1.0;
  Eigen::Vector3d xp = a;
  Metric mp = cs.metric_at(a);
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Vector3d x = a + (b - a) * (double(i) / steps);
    const Metric m = cs.metric_at(x);
    worst = std::max(worst, gradation(xp, mp, x, m));
    xp = x;
    mp = m;
  }
  return worst;
}

inline double rel_diff(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).norm() / std::max(a.norm(), b.norm());
}

}  // namespace acsmesh::testing
