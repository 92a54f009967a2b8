#pragma once
// Chains of feature (boundary or sharp) edges around an edge, for local curve approximation
// (paper §4.1.4): gathered on both sides up to a limit, never past corners.

#include <vector>

#include "acsmesh/prepared_mesh.hpp"

namespace acsmesh {

// Vertices of the chain in order along the curve: the edge itself plus up to
// edges_each_side feature edges beyond each end, stopping at corners and where the feature
// line branches or closes on itself.
std::vector<OpenMesh::VertexHandle> feature_chain(const PreparedMesh& prepared,
                                                  OpenMesh::EdgeHandle edge, int edges_each_side);

}  // namespace acsmesh
