#pragma once
// Shared by the tests that compare a remesh operator judged ahead in parallel batches with the
// same operator judged in turn: the operator run once on the jittered wavy plate, its count
// and the mesh it leaves, compared bit for bit.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <array>
#include <cstddef>
#include <vector>

#include "remesh/remesh_state.hpp"
#include "remesh_test_support.hpp"

namespace acsmesh::testing {

// A mesh's points and faces (vertex indices), to compare two runs bit for bit.
struct MeshSnapshot {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> faces;
};

inline MeshSnapshot snapshot(const TriMesh& m) {
  MeshSnapshot r;
  for (auto v : m.vertices()) {
    if (!m.status(v).deleted()) r.points.push_back(to_eigen(m.point(v)));
  }
  for (auto f : m.faces()) {
    if (m.status(f).deleted()) continue;
    std::array<int, 3> ids{};
    int k = 0;
    for (auto v : m.fv_range(f)) ids[k++] = v.idx();
    r.faces.push_back(ids);
  }
  return r;
}

inline void expect_same_mesh(const MeshSnapshot& a, const MeshSnapshot& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i], b.points[i]) << "vertex " << i;
  }
  EXPECT_EQ(a.faces, b.faces);
}

struct OperatorRun {
  std::size_t count = 0;  // what the operator returned (collapses, flips)
  MeshSnapshot mesh;      // the mesh it left, compacted
};

// The 90×90 wavy plate against a size of 0.08 (~24 000 edges, far above the batch thresholds),
// with `threads` TBB workers and the given Hausdorff tolerance; op(RemeshState&) runs the
// operator and returns its count.
template <typename Operator>
OperatorRun run_on_wavy_plate(int threads, double hausdorff, Operator&& op) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  RemeshPipeline p = uniform_pipeline(jittered_wavy_plate(90), 0.08);
  RemeshParameters params;
  params.hausdorff_tolerance = hausdorff;
  remesh_ops::RemeshState s(p.triangles.mesh, *p.reference, *p.cs, params);
  remesh_ops::initialise_from_start(s, p.triangles);
  OperatorRun r;
  r.count = op(s);
  s.compact();
  r.mesh = snapshot(s.mesh);
  return r;
}

inline void expect_same_run(const OperatorRun& a, const OperatorRun& b) {
  EXPECT_EQ(a.count, b.count);
  expect_same_mesh(a.mesh, b.mesh);
}

}  // namespace acsmesh::testing
