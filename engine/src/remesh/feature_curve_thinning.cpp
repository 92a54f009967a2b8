// Feature curve thinning: the collapse sweep stops once every curve edge is above the boundary
// collapse length, so a curve's edge count depends on how finely the input cut it. A cube side
// of metric length 2.9 ends with 4 edges of 0.72 from a 21-cell input and 3 of 0.96 from a
// 54-cell one, and the faces beside it follow (136 against 108 triangles). Here a curve with
// more edges than its metric length rounds to loses its shortest edges, those under unit length,
// until it has that many; smoothing then evens out its edges.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

namespace {

// Only edges shorter than a unit may go: the curve then has fewer, longer edges, none longer
// than the boundary split length (the collapse's own test).
constexpr double kThinningLength = 1.0;

struct CurveTally {
  std::size_t edges = 0;
  double length = 0;  // metric
};

// The fewest edges the curve should keep: its metric length rounded, at least one, and three
// for a closed curve (a loop of two edges would need two edges between the same vertices).
std::size_t wanted_edges(const CurveTally& t, bool closed) {
  const auto rounded = static_cast<std::size_t>(std::llround(t.length));
  return std::max<std::size_t>(rounded, closed ? 3 : 1);
}

}  // namespace

std::size_t thin_feature_curves(RemeshState& s) {
  const TriMesh& m = s.mesh;
  std::vector<CurveTally> tally(s.ref.curve_count());
  std::vector<std::pair<double, int>> candidates;  // (metric length, edge), shortest first
  for (auto e : m.edges()) {
    if (m.status(e).deleted()) continue;
    const std::uint32_t c = s.ed(e).curve;
    if (c == kNoCurve || c >= tally.size()) continue;
    const double l = s.edge_length(e);
    ++tally[c].edges;
    tally[c].length += l;
    if (l < kThinningLength) candidates.emplace_back(l, e.idx());
  }
  std::vector<std::size_t> excess(tally.size(), 0);
  bool any = false;
  for (std::uint32_t c = 0; c < tally.size(); ++c) {
    const std::size_t wanted = wanted_edges(tally[c], s.ref.curve_is_closed(c));
    if (tally[c].edges > wanted) {
      excess[c] = tally[c].edges - wanted;
      any = true;
    }
  }
  if (!any) return 0;
  std::sort(candidates.begin(), candidates.end());
  std::size_t collapses = 0;
  for (const auto& [length, index] : candidates) {
    const OpenMesh::EdgeHandle e(index);
    if (m.status(e).deleted()) continue;
    const std::uint32_t c = s.ed(e).curve;
    if (c == kNoCurve || excess[c] == 0) continue;
    const OpenMesh::HalfedgeHandle chosen = choose_collapse(s, e, kThinningLength);
    if (!chosen.is_valid()) continue;
    collapse_edge(s, chosen);
    --excess[c];
    ++collapses;
  }
  return collapses;
}

}  // namespace acsmesh::remesh_ops
