// The uniform-grid control space, and the octree checked against it on a smooth field.

#include "acsmesh/uniform_grid_control_space.hpp"

#include "acsmesh/input_error.hpp"
#include "acsmesh/metric_nonconformity.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acs_test_support.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

namespace acsmesh {
namespace {

using testing::sphere_sources;
using testing::unit_box;

TEST(AcsUniformGrid, ConstantFieldAndClampedQueries) {
  UniformGridControlSpace g(unit_box(), testing::test_parameters(), 9);
  EXPECT_EQ(g.stats().nodes, 729u);
  EXPECT_LE(testing::rel_diff(g.metric_at(Eigen::Vector3d(7, -3, 0.5)).length_form(),
                              0.2 * Eigen::Matrix3d::Identity()),
            1e-15);
  const MetricSource s{Eigen::Vector3d(0.5, 0.5, 0.5), Metric::isotropic(0.01)};
  g.update(std::span(&s, 1));
  EXPECT_NEAR(g.metric_at(s.position).sizes()(2), 0.01, 1e-12);  // on a grid node
  EXPECT_THROW(UniformGridControlSpace(unit_box(), testing::test_parameters(), 1), InputError);
}

TEST(AcsUniformGrid, OctreeAgreesWithTheGridOnASmoothField) {
  // A smooth isotropic field, coarse enough for a 65³ grid to resolve: sources on a sphere
  // with h from 0.03 to 0.06. Compared on the sphere, where the sources set the field.
  std::vector<MetricSource> s = sphere_sources(3000, 61, 0.03);
  for (auto& x : s) x.metric = Metric::isotropic(x.metric.sizes()(0));
  for (BuildMethod method : {BuildMethod::kIntersection, BuildMethod::kAverage}) {
    OctreeControlSpace oct(unit_box(), testing::test_parameters());
    oct.build(s, method);
    UniformGridControlSpace grid(unit_box(), testing::test_parameters(), 65);
    grid.build(s, method);
    std::mt19937_64 rng(67);
    std::normal_distribution<> n;
    double worst = 0.0, sum = 0.0;
    const int count = 2000;
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d p =
          Eigen::Vector3d::Constant(0.5) + 0.35 * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const double d = nonconformity_length_form(oct.metric_at(p), grid.metric_at(p));
      worst = std::max(worst, d);
      sum += d;
    }
    std::cout << "method " << int(method) << " octree vs grid: max delta " << worst
              << ", mean " << sum / count << "\n";
    // Stated agreement: INT (the octree refines near the sphere, the grid cannot) max δ_T 0.3,
    // mean 0.03; AVE (both IDW-average the same sources) max 0.01, mean 0.001.
    const bool intersect = method == BuildMethod::kIntersection;
    EXPECT_LE(worst, intersect ? 0.3 : 0.01) << int(method);
    EXPECT_LE(sum / count, intersect ? 0.03 : 0.001) << int(method);
  }
}

}  // namespace
}  // namespace acsmesh
