// The pipeline's progress reports and cancellation: stages in order, and a stop answered in the
// quality stage ends the run within the distance sampling (the service's cancelled Remesh).
// Its report, made after the prepared mesh is freed, is the one measured against that mesh.

#include "acsmesh/remesh_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/polygon_triangulation.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "prep_test_support.hpp"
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

// The pipeline hands its source thinning to the source generation: on an icosphere far finer
// than its sizes at --hausdorff 1e-3 most faces are stood for; 0 gives a fit for every face.
TEST(RemeshPipeline, SourceThinningReachesTheSources) {
  const PreparedMesh prepared = prepare_mesh(testing::icosphere(1.0, 6));
  PipelineParameters p;
  p.hausdorff = 1e-3;
  const SourceStatistics thinned = build_octree_control_space(prepared, p).sources;
  EXPECT_GT(thinned.thinned, prepared.mesh.n_faces() / 2);
  EXPECT_EQ(thinned.fits + thinned.thinned, prepared.mesh.n_faces());
  p.source_thinning = 0.0;
  const SourceStatistics every = build_octree_control_space(prepared, p).sources;
  EXPECT_EQ(every.thinned, 0u);
  EXPECT_EQ(every.fits, prepared.mesh.n_faces());
  for (double bad : {-0.5, 1.5, std::nan("")}) {
    p.source_thinning = bad;
    EXPECT_THROW(build_octree_control_space(prepared, p), InputError) << bad;
  }
}

// The pipeline frees the prepared mesh before remeshing and measures against its reference's
// triangles: the report must be the one measured against the input triangulated again, and the
// feature and input counts those of the prepared mesh.
TEST(RemeshPipeline, TheReportIsTheOneAgainstTheTriangulatedInput) {
  const PolygonSoup soup = read_mesh_file(testing::data_path("fandisk.off"));
  PipelineParameters p;
  p.hausdorff = 2e-3;
  p.quality.hausdorff_samples = 50000;
  const PipelineOutput out = run_remesh_pipeline(soup, p);
  // The source stage's statistics come with the output (bench_remesh_pipeline prints them).
  EXPECT_EQ(out.sources.faces, out.input.faces);
  EXPECT_EQ(out.sources.fits + out.sources.thinned, out.input.faces);
  EXPECT_GT(out.sources.face_sources, 0u);
  EXPECT_LE(out.sources.face_sources, out.sources.accepted_fits);

  PrepOptions po;
  po.sharp_angle_degrees = p.sharp_angle_degrees;
  const PreparedMesh prepared = prepare_mesh(soup, po);
  EXPECT_EQ(out.input.vertices, prepared.mesh.n_vertices());
  EXPECT_EQ(out.input.faces, prepared.mesh.n_faces());
  EXPECT_EQ(out.input.diagonal, prepared.diagonal);

  const TriangulatedMesh input = triangulate_polygons(prepared);
  const QualityReport again =
      measure_quality(out.outcome.result.mesh, input.mesh, out.control_space.get(), p.quality);
  const QualityReport& q = out.outcome.quality;
  EXPECT_GT(q.hausdorff_backward, 0.0);
  EXPECT_EQ(q.hausdorff_forward, again.hausdorff_forward);
  EXPECT_EQ(q.hausdorff_backward, again.hausdorff_backward);
  EXPECT_EQ(q.mean_distance_backward, again.mean_distance_backward);
  EXPECT_EQ(q.samples_backward, again.samples_backward);
  EXPECT_EQ(q.inverted_triangles, again.inverted_triangles);
  EXPECT_EQ(q.hausdorff_requested, p.hausdorff);
  EXPECT_TRUE(q.hausdorff_within_requested()) << q.hausdorff;

  std::size_t sharp = 0, corners = 0;
  for (auto e : prepared.mesh.edges()) sharp += prepared.is_feature_edge(e);
  for (auto v : prepared.mesh.vertices()) corners += prepared.is_corner(v);
  EXPECT_GT(corners, 0u);
  EXPECT_EQ(q.sharp_edges_input, sharp);
  EXPECT_EQ(q.corners_input, corners);
  EXPECT_EQ(q.corners_kept, corners);  // fandisk keeps every corner (an aim of the remesh)
}

}  // namespace
}  // namespace acsmesh
