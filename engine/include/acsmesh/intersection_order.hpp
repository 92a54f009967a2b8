#pragma once
// The order in which mesh sources are intersected into a control space (INT).
//
// INT intersects each source with the field the earlier ones left, and intersection by
// simultaneous reduction is not associative: each step keeps an ellipsoid inside both, and
// what it gives up depends on the order. Sources in a spatially coherent order (a mesh in
// Z-order most of all) give every node a long run of nearly equal, slightly turned metrics,
// each costing a little size; in a scrambled order the field stays larger and is still inside
// every source. bunny_loop2 at --hausdorff 1e-3 needed 31 460 triangles in Z-order and 28 428
// scrambled by windows of 65 536, at the same Hausdorff distance. The pipeline scrambles the
// sources of a mesh that preparation renumbered in Z-order (PrepReport::spatially_reordered):
// its file order had no locality, so the scramble stands in for the order it came in
// (docs/decisions/0007-spatial-order.md).
//
// The scramble is a fixed permutation of each consecutive window of kIntersectionWindow
// sources (the last, shorter window its own), so it depends on the sequence alone: the same
// for any thread count, and the same whether the sources come at once or piece by piece.

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "acsmesh/metric_source.hpp"

namespace acsmesh {

inline constexpr std::size_t kIntersectionWindow = 65536;

// Permutes each window of `sources` in place.
void scramble_for_intersection(std::span<MetricSource> sources);

// The same for sources that come piece by piece: whole windows go to `insert` scrambled as
// they fill, and finish() hands over the rest. Holds at most one window.
class ScrambledSourceStream {
 public:
  using Insert = std::function<void(std::span<const MetricSource>)>;
  explicit ScrambledSourceStream(Insert insert);
  void add(std::span<const MetricSource> piece);
  void finish();

 private:
  void flush();  // scrambles and inserts the window, then empties it
  Insert insert_;
  std::vector<MetricSource> window_;
};

}  // namespace acsmesh
