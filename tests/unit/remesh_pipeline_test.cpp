// The pipeline's progress reports and cancellation: stages in order, and a stop answered in the
// quality stage ends the run within the distance sampling (the service's cancelled Remesh).

#include "acsmesh/remesh_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

PipelineParameters coarse() {
  PipelineParameters p;
  p.h_min = 0.05;
  p.h_max = 0.3;
  p.quality.hausdorff_samples = 200000;  // several sampling blocks per direction
  return p;
}

TEST(RemeshPipeline, ReportsEveryStageInOrder) {
  std::vector<PipelineStage> stages;
  std::size_t quality_reports = 0;
  const PipelineOutput out =
      run_remesh_pipeline(testing::icosphere(1.0, 2), coarse(), [&](PipelineStage s, double f) {
        EXPECT_GE(f, 0.0);
        EXPECT_LE(f, 1.0);
        if (stages.empty() || stages.back() != s) stages.push_back(s);
        if (s == PipelineStage::kQuality) ++quality_reports;
        return true;
      });
  EXPECT_TRUE(std::is_sorted(stages.begin(), stages.end()));
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.back(), PipelineStage::kQuality);
  EXPECT_GT(quality_reports, 4u);  // the sampling reports as it goes, not only at its start
  EXPECT_GT(out.outcome.quality.samples_forward, 200000u);
}

TEST(RemeshPipeline, CancelInTheQualityStageStopsTheSampling) {
  std::size_t quality_reports = 0;
  EXPECT_THROW(run_remesh_pipeline(testing::icosphere(1.0, 2), coarse(),
                                   [&](PipelineStage s, double) {
                                     if (s != PipelineStage::kQuality) return true;
                                     return ++quality_reports < 3;
                                   }),
               RemeshCancelled);
  EXPECT_EQ(quality_reports, 3u);  // asked once at the stage start, then between blocks
}

}  // namespace
}  // namespace acsmesh
