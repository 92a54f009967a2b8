// Edge collapse on a large queue: the choices made ahead in parallel batches must give the mesh
// that choosing for every edge in turn gives. A wavy plate with jittered vertices, much finer
// than its control space, puts nearly every edge in the queue, in an order that mixes far-apart
// edges (choices that still hold) with neighbours (choices a collapse made stale). The
// read-only link condition those choices use must answer as OpenMesh's is_collapse_ok.

#include <gtest/gtest.h>

#include <cstdint>

#include "acsmesh/mesh_io.hpp"
#include "prep_test_support.hpp"
#include "remesh/collapse_link_condition.hpp"
#include "remesh/remesh_state.hpp"
#include "remesh_plate_run.hpp"
#include "remesh_test_support.hpp"
#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

testing::OperatorRun collapse_once(bool ahead, int threads, double hausdorff) {
  return testing::run_on_wavy_plate(threads, hausdorff, [ahead](remesh_ops::RemeshState& s) {
    s.judge_ahead = ahead;
    return remesh_ops::collapse_short_edges(s);
  });
}

TEST(RemeshCollapse, JudgingAheadGivesTheMeshOfJudgingInTurn) {
  // 16 200 triangles, ~24 000 edges of 1/90 against a size of 0.08: the queue is large.
  const testing::OperatorRun in_turn = collapse_once(false, 1, 0.0);
  ASSERT_GT(in_turn.count, 3000u);
  testing::expect_same_run(collapse_once(true, 2, 0.0), in_turn);
  testing::expect_same_run(collapse_once(true, 1, 0.0), in_turn);
}

TEST(RemeshCollapse, JudgingAheadKeepsTheHausdorffGuardsAnswers) {
  // A tolerance below the waves' sagitta at the collapsed sizes: the guard refuses some.
  const testing::OperatorRun unguarded = collapse_once(false, 1, 0.0);
  const testing::OperatorRun in_turn = collapse_once(false, 1, 1e-3);
  ASSERT_LT(in_turn.count, unguarded.count);
  testing::expect_same_run(collapse_once(true, 2, 1e-3), in_turn);
}

// Each triangle split into three at its centroid: every old edge's ends then share a third
// neighbour besides the two centroids, which the link condition refuses.
PolygonSoup centroid_split(const PolygonSoup& in) {
  PolygonSoup out;
  out.points = in.points;
  for (std::size_t f = 0; f + 1 < in.face_start.size(); ++f) {
    const std::uint32_t* c = in.corners.data() + in.face_start[f];
    const auto m = static_cast<std::uint32_t>(out.points.size());
    out.points.push_back((in.points[c[0]] + in.points[c[1]] + in.points[c[2]]) / 3.0);
    for (int k = 0; k < 3; ++k) {
      out.add_face(std::array<std::uint32_t, 3>{c[k], c[(k + 1) % 3], m});
    }
  }
  return out;
}

// Every halfedge of m: the read-only answer against OpenMesh's (which tags m's vertices).
struct LinkCounts {
  std::size_t allowed = 0, refused = 0;
};
LinkCounts expect_link_condition_as_openmesh(TriMesh& m, const char* what) {
  LinkCounts c;
  for (auto h : m.halfedges()) {
    if (m.status(m.edge_handle(h)).deleted()) continue;
    const bool ours = remesh_ops::collapse_keeps_manifold(m, h);
    EXPECT_EQ(ours, m.is_collapse_ok(h)) << what << ", halfedge " << h.idx();
    (ours ? c.allowed : c.refused) += 1;
  }
  return c;
}

TEST(RemeshCollapse, TheLinkConditionAnswersAsOpenMesh) {
  LinkCounts total;
  auto add = [&](const LinkCounts& c) {
    total.allowed += c.allowed;
    total.refused += c.refused;
  };
  // Closed meshes with features and open ones with boundary loops, as the remesh starts them.
  for (const char* name : {"fandisk.off", "camelhead.off"}) {
    TriangulatedMesh t =
        triangulate_polygons(prepare_mesh(read_mesh_file(testing::data_path(name))));
    add(expect_link_condition_as_openmesh(t.mesh, name));
  }
  // Small closed and open cases: a tetrahedron (no collapse keeps it a surface), an
  // icosahedron, a hemisphere's pole fan and rim, and a lone triangle (the boundary rules).
  PolygonSoup tetrahedron, triangle;
  tetrahedron.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const std::array<std::uint32_t, 3>& f :
       {std::array<std::uint32_t, 3>{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}) {
    tetrahedron.add_face(f);
  }
  triangle.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  triangle.add_face(std::array<std::uint32_t, 3>{0, 1, 2});
  const std::pair<const char*, PolygonSoup> small[] = {
      {"tetrahedron", tetrahedron},
      {"icosahedron", testing::icosphere(1.0, 0)},
      {"hemisphere", testing::hemisphere(1.0, 6, 2)},
      {"triangle", triangle},
      {"split icosphere", centroid_split(testing::icosphere(1.0, 2))},
      {"split plate", centroid_split(testing::flat_grid_plate(6, 0.1))}};
  for (const auto& [what, soup] : small) {
    TriangulatedMesh t = triangulate_polygons(prepare_mesh(soup));
    add(expect_link_condition_as_openmesh(t.mesh, what));
  }
  // Mid-sweep states: valences far from 6, long edges beside short ones, holes' rims.
  testing::RemeshPipeline p = testing::uniform_pipeline(testing::jittered_wavy_plate(40), 0.12);
  RemeshParameters params;
  remesh_ops::RemeshState s(p.triangles.mesh, *p.reference, *p.cs, params);
  remesh_ops::initialise_from_start(s, p.triangles);
  s.judge_ahead = false;
  remesh_ops::collapse_short_edges(s);
  add(expect_link_condition_as_openmesh(s.mesh, "collapsed plate"));
  EXPECT_GT(total.allowed, 10000u);
  EXPECT_GT(total.refused, 1000u);
}

}  // namespace
}  // namespace acsmesh
