// MeshSummary of prepared meshes and its JSON/text forms.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "acsmesh/mesh_summary.hpp"
#include "prep_test_support.hpp"

namespace acsmesh {
namespace {

const char* const kTopKeys[] = {"vertices",
                                "faces",
                                "edges",
                                "faces_by_degree",
                                "components",
                                "boundary_loops",
                                "boundary_edges",
                                "sharp_edges",
                                "non_manifold_edges",
                                "corners",
                                "closed_component_genus",
                                "bbox",
                                "diagonal",
                                "prep"};
const char* const kPrepKeys[] = {"repeated_corners_dropped",
                                 "vertices_merged",
                                 "unreferenced_vertices_removed",
                                 "degenerate_faces_removed",
                                 "duplicate_faces_removed",
                                 "faces_flipped",
                                 "non_manifold_edges",
                                 "non_manifold_vertices_split",
                                 "orientation_cuts",
                                 "sharp_candidates",
                                 "sharp_parallel_dropped",
                                 "sharp_isolated_dropped",
                                 "sharp_completed",
                                 "spatially_reordered",
                                 "seconds"};

TEST(PrepSummary, CubeFacts) {
  const MeshSummary s = summarize(prepare_mesh(testing::make_cube()));
  EXPECT_EQ(s.vertices, 8u);
  EXPECT_EQ(s.faces, 6u);
  EXPECT_EQ(s.edges, 12u);
  EXPECT_EQ(s.faces_by_degree.at(4), 6u);
  EXPECT_EQ(s.faces_by_degree.size(), 1u);
  EXPECT_EQ(s.components, 1u);
  EXPECT_EQ(s.boundary_loops, 0u);
  EXPECT_EQ(s.sharp_edges, 12u);
  EXPECT_EQ(s.corners, 8u);
  EXPECT_NEAR(s.diagonal, std::sqrt(3.0), 1e-12);
  EXPECT_EQ(s.bbox_min, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(s.bbox_max, (std::array<double, 3>{1, 1, 1}));
}

TEST(PrepSummary, JsonHasEveryDocumentedKey) {
  const MeshSummary s =
      summarize(prepare_mesh(testing::load_obj_for_test(testing::data_path("suzanne.obj"))));
  const nlohmann::json j = nlohmann::json::parse(to_json(s));
  for (const char* k : kTopKeys) EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : kPrepKeys) EXPECT_TRUE(j["prep"].contains(k)) << k;
  EXPECT_EQ(j.size(), std::size(kTopKeys));
  EXPECT_EQ(j["prep"].size(), std::size(kPrepKeys));
  EXPECT_EQ(j["components"].get<std::size_t>(), 3u);
  EXPECT_EQ(j["bbox"]["min"].size(), 3u);
  std::size_t by_degree = 0;
  for (const auto& [degree, count] : j["faces_by_degree"].items())
    by_degree += count.get<std::size_t>();
  EXPECT_EQ(by_degree, j["faces"].get<std::size_t>());
  EXPECT_EQ(nlohmann::json::parse(to_json(s, -1)), j);  // compact form, same content
}

TEST(PrepSummary, EveryJsonKeyIsDocumented) {
  std::ifstream in(std::string(ACSMESH_TEST_DATA_DIR) + "/../../docs/mesh-info.md");
  ASSERT_TRUE(in.good()) << "docs/mesh-info.md missing";
  std::stringstream doc;
  doc << in.rdbuf();
  for (const char* k : kTopKeys)
    EXPECT_NE(doc.str().find(std::string("`") + k + "`"), std::string::npos) << k;
  for (const char* k : kPrepKeys) {
    EXPECT_NE(doc.str().find(std::string("`prep.") + k + "`"), std::string::npos) << k;
  }
}

TEST(PrepSummary, TextNamesTheMainCounts) {
  const std::string t = to_text(summarize(prepare_mesh(testing::make_torus(8, 6))));
  EXPECT_NE(t.find("faces               48 (48 quads)"), std::string::npos) << t;
  EXPECT_NE(t.find("closed genus        1"), std::string::npos) << t;
  EXPECT_NE(t.find("boundary loops      0"), std::string::npos) << t;
}

}  // namespace
}  // namespace acsmesh
