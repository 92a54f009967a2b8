// The rings of faces a quadric fit gathers: extending a gathered neighbourhood gives what a
// gather over as many rings gives, and the ring bounds stay those of the rings gathered first.

#include "acsmesh/face_neighbourhood.hpp"

#include <gtest/gtest.h>

#include "surface_meshes.hpp"

namespace acsmesh {
namespace {

TEST(FaceNeighbourhood, ExtendingMatchesGatheringMoreRings) {
  const PreparedMesh prepared = prepare_mesh(testing::icosphere(1.0, 3));
  NeighbourhoodGatherer gatherer(prepared);
  NeighbourhoodOptions two;
  two.layers = 2;
  NeighbourhoodOptions four = two;
  four.layers = 4;
  for (int f : {0, 17, 640}) {
    FaceNeighbourhood direct, extended, narrow;
    gatherer.gather(OpenMesh::FaceHandle(f), four, direct);
    gatherer.gather(OpenMesh::FaceHandle(f), two, narrow);
    gatherer.gather(OpenMesh::FaceHandle(f), two, extended);
    gatherer.extend(4, two, extended);
    EXPECT_EQ(extended.layers_used, 4);
    EXPECT_EQ(extended.faces, direct.faces);
    EXPECT_EQ(extended.ring_start, direct.ring_start);
    EXPECT_EQ(extended.points, direct.points);
    EXPECT_DOUBLE_EQ(extended.average_radius, direct.average_radius);
    EXPECT_GT(extended.average_radius, narrow.average_radius);
    // The first rings are where they were.
    for (std::size_t k = 0; k < narrow.ring_start.size(); ++k) {
      EXPECT_EQ(extended.ring_start[k], narrow.ring_start[k]);
    }
    // Asking for no more rings than it has leaves it alone.
    gatherer.extend(3, two, extended);
    EXPECT_EQ(extended.faces, direct.faces);
  }
}

}  // namespace
}  // namespace acsmesh
