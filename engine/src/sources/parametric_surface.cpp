#include "acsmesh/parametric_surface.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace acsmesh {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

class Sphere final : public ParametricSurface {
 public:
  explicit Sphere(double r) : r_(r) {}
  SurfaceDerivatives derivatives(double u, double v) const override {
    const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
    SurfaceDerivatives d;
    d.s = r_ * Eigen::Vector3d(cv * cu, cv * su, sv);
    d.su = r_ * Eigen::Vector3d(-cv * su, cv * cu, 0);
    d.sv = r_ * Eigen::Vector3d(-sv * cu, -sv * su, cv);
    d.suu = r_ * Eigen::Vector3d(-cv * cu, -cv * su, 0);
    d.suv = r_ * Eigen::Vector3d(sv * su, -sv * cu, 0);
    d.svv = r_ * Eigen::Vector3d(-cv * cu, -cv * su, -sv);
    return d;
  }
  double u_min() const override { return 0; }
  double u_max() const override { return kTwoPi; }
  double v_min() const override { return -M_PI / 2; }
  double v_max() const override { return M_PI / 2; }
  bool u_periodic() const override { return true; }
  bool v_periodic() const override { return false; }

 private:
  double r_;
};

class Cylinder final : public ParametricSurface {
 public:
  Cylinder(double r, double z0, double z1) : r_(r), z0_(z0), z1_(z1) {}
  SurfaceDerivatives derivatives(double u, double v) const override {
    const double cu = std::cos(u), su = std::sin(u);
    SurfaceDerivatives d;
    d.s = Eigen::Vector3d(r_ * cu, r_ * su, v);
    d.su = Eigen::Vector3d(-r_ * su, r_ * cu, 0);
    d.sv = Eigen::Vector3d(0, 0, 1);
    d.suu = Eigen::Vector3d(-r_ * cu, -r_ * su, 0);
    d.suv = Eigen::Vector3d::Zero();
    d.svv = Eigen::Vector3d::Zero();
    return d;
  }
  double u_min() const override { return 0; }
  double u_max() const override { return kTwoPi; }
  double v_min() const override { return z0_; }
  double v_max() const override { return z1_; }
  bool u_periodic() const override { return true; }
  bool v_periodic() const override { return false; }

 private:
  double r_, z0_, z1_;
};

class EllipticTorus final : public ParametricSurface {
 public:
  EllipticTorus(double a, double b, double c, double d, double e)
      : a_(a), b_(b), c_(c), d_(d), e_(e) {}
  SurfaceDerivatives derivatives(double u, double v) const override {
    const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
    const double rx = a_ + b_ * cv, ry = c_ + d_ * cv;
    SurfaceDerivatives r;
    r.s = Eigen::Vector3d(rx * cu, ry * su, e_ * sv);
    r.su = Eigen::Vector3d(-rx * su, ry * cu, 0);
    r.sv = Eigen::Vector3d(-b_ * sv * cu, -d_ * sv * su, e_ * cv);
    r.suu = Eigen::Vector3d(-rx * cu, -ry * su, 0);
    r.suv = Eigen::Vector3d(b_ * sv * su, -d_ * sv * cu, 0);
    r.svv = Eigen::Vector3d(-b_ * cv * cu, -d_ * cv * su, -e_ * sv);
    return r;
  }
  double u_min() const override { return 0; }
  double u_max() const override { return kTwoPi; }
  double v_min() const override { return 0; }
  double v_max() const override { return kTwoPi; }
  bool u_periodic() const override { return true; }
  bool v_periodic() const override { return true; }

 private:
  double a_, b_, c_, d_, e_;
};

double wrap_or_clamp(double t, double lo, double hi, bool periodic) {
  if (periodic) {
    const double period = hi - lo;
    t = std::fmod(t - lo, period);
    if (t < 0) t += period;
    return lo + t;
  }
  return std::min(hi, std::max(lo, t));
}

}  // namespace

PrincipalCurvatures ParametricSurface::curvatures(double u, double v) const {
  const SurfaceDerivatives d = derivatives(u, v);
  Eigen::Vector3d n = d.su.cross(d.sv);
  n.normalize();
  // First (I) and second (II) fundamental forms; the shape operator is I⁻¹ II.
  Eigen::Matrix2d first, second;
  first << d.su.dot(d.su), d.su.dot(d.sv), d.su.dot(d.sv), d.sv.dot(d.sv);
  second << d.suu.dot(n), d.suv.dot(n), d.suv.dot(n), d.svv.dot(n);
  // Solve the symmetric generalized problem II x = k I x for exact, real eigenpairs.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> solver(second, first);
  Eigen::Vector2d k = solver.eigenvalues();
  Eigen::Matrix2d x = solver.eigenvectors();
  int major = std::abs(k(0)) >= std::abs(k(1)) ? 0 : 1;
  int minor = 1 - major;
  PrincipalCurvatures pc;
  pc.k1 = k(major);
  pc.k2 = k(minor);
  pc.normal = n;
  pc.d1 = (x(0, major) * d.su + x(1, major) * d.sv).normalized();
  // d2 completes the right-handed frame (exactly orthogonal even at umbilics).
  pc.d2 = n.cross(pc.d1).normalized();
  return pc;
}

SurfaceParameter ParametricSurface::closest_parameter(const Eigen::Vector3d& p) const {
  // The coarse grid must be fine enough that the best sample lies in the basin of the true
  // minimum; 96 × 48 samples resolves every surface used here.
  constexpr int kSamplesU = 96, kSamplesV = 48;
  SurfaceParameter best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kSamplesU; ++i) {
    double u = u_min() + (u_max() - u_min()) * (i + (u_periodic() ? 0.0 : 0.5)) / kSamplesU;
    for (int j = 0; j <= kSamplesV; ++j) {
      double v = v_min() + (v_max() - v_min()) * j / kSamplesV;
      double d2 = (point(u, v) - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = {u, v};
      }
    }
  }
  // Newton on f(u, v) = ½|S − p|² with the full Hessian; fall back to a gradient step when the
  // Hessian is not positive definite, and never accept a step that increases the distance.
  for (int iter = 0; iter < 50; ++iter) {
    const SurfaceDerivatives d = derivatives(best.u, best.v);
    const Eigen::Vector3d r = d.s - p;
    Eigen::Vector2d g(r.dot(d.su), r.dot(d.sv));
    Eigen::Matrix2d h;
    h << d.su.dot(d.su) + r.dot(d.suu), d.su.dot(d.sv) + r.dot(d.suv),
        d.su.dot(d.sv) + r.dot(d.suv), d.sv.dot(d.sv) + r.dot(d.svv);
    Eigen::Vector2d step;
    if (h.determinant() > 0 && h(0, 0) > 0) {
      step = -h.inverse() * g;
    } else {
      step = -g / std::max(1e-300, h.diagonal().cwiseAbs().maxCoeff());
    }
    double current = r.squaredNorm();
    double scale = 1.0;
    bool improved = false;
    for (int k = 0; k < 30; ++k, scale *= 0.5) {
      SurfaceParameter trial{wrap_or_clamp(best.u + scale * step(0), u_min(), u_max(), u_periodic()),
                             wrap_or_clamp(best.v + scale * step(1), v_min(), v_max(), v_periodic())};
      if ((point(trial.u, trial.v) - p).squaredNorm() <= current) {
        best = trial;
        improved = true;
        break;
      }
    }
    if (!improved || scale * step.norm() < 1e-15) break;
  }
  return best;
}

std::unique_ptr<ParametricSurface> make_sphere(double radius) {
  return std::make_unique<Sphere>(radius);
}
std::unique_ptr<ParametricSurface> make_cylinder(double radius, double z0, double z1) {
  return std::make_unique<Cylinder>(radius, z0, z1);
}
std::unique_ptr<ParametricSurface> make_elliptic_torus(double a, double b, double c, double d,
                                                       double e) {
  return std::make_unique<EllipticTorus>(a, b, c, d, e);
}
std::unique_ptr<ParametricSurface> make_t1_surface() {
  return make_elliptic_torus(0.05, 0.02, 0.07, 0.01, 0.03);
}

}  // namespace acsmesh
