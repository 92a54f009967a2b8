#pragma once
// When the remeshing loop stops before its pass limit, from each pass's splits + collapses.

#include <cstddef>

namespace acsmesh::remesh_ops {

class LoopConvergence {
 public:
  // Converged when (almost) no edge is out of bounds. 0.2 %: a pass below it changes about as
  // much as the final refinement and cleanup do, and costs a whole-mesh sweep of every
  // operator (docs/remeshing.md).
  static constexpr double kConvergedShare = 2e-3;
  // Or stalled: below kStallShare of the edges, a pass that removes less than kStallDrop of the
  // previous pass's count is oscillating (the same few edges split and collapse again where the
  // metric varies fast), and more passes only repeat the whole-mesh sweeps around them.
  static constexpr double kStallShare = 5e-3;
  static constexpr double kStallDrop = 0.1;

  // Records one pass; true when the loop should stop after it.
  bool done_after(std::size_t splits_and_collapses, std::size_t edges) {
    const double changes = static_cast<double>(splits_and_collapses);
    const double n = static_cast<double>(edges);
    const bool stalled = has_previous_ && changes > (1.0 - kStallDrop) * previous_;
    has_previous_ = true;
    previous_ = changes;
    return changes <= kConvergedShare * n || (stalled && changes <= kStallShare * n);
  }

 private:
  bool has_previous_ = false;
  double previous_ = 0;
};

}  // namespace acsmesh::remesh_ops
