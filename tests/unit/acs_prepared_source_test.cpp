// INT's prepared sources: a source within [h_min, h_max] is prepared from one eigendecomposition
// instead of two (clamp, then invert); its metric and T⁻¹ must be the bits of the two-step path,
// and so must a clamped one's.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "acs/octree_algorithms.hpp"
#include "acs/octree_data.hpp"
#include "acs_test_support.hpp"
#include "acsmesh/metric_clamp.hpp"

namespace acsmesh::acs {
namespace {

TEST(AcsPreparedSource, OneFrameGivesTheTwoStepBits) {
  OctreeData d;
  const ControlSpaceParameters p = acsmesh::testing::test_parameters();  // sizes in [1e-4, 0.2]
  d.init(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.7, 0.5)), p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<> angle(-3.0, 3.0), log_size(std::log(2e-5), std::log(1.0));
  int inside = 0, clamped = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    MetricSource s;
    s.position = Eigen::Vector3d(0.3, 0.2, 0.1);
    s.metric = Metric::from_sizes(std::exp(log_size(rng)), std::exp(log_size(rng)),
                                  std::exp(log_size(rng)), r);
    const Metric two_step = clamp_sizes(s.metric, p.h_min, p.h_max);
    const PreparedSource prepared = prepare_source_int(d, s);
    ASSERT_TRUE(prepared.metric.length_form() == two_step.length_form()) << i;
    ASSERT_TRUE(prepared.tinv == two_step.inverse_length_form()) << i;
    const Eigen::Vector3d h = s.metric.sizes();
    (h(0) >= p.h_min && h(2) <= p.h_max ? inside : clamped) += 1;
  }
  EXPECT_GT(inside, 50);  // both paths taken
  EXPECT_GT(clamped, 50);
}

}  // namespace
}  // namespace acsmesh::acs
