#pragma once
// The collapse sweep's queue: its short edges, shortest first, ties by index. On a fine start
// mesh nearly every edge is queued, at the remesh's memory peak, so an entry keeps its length
// as a float (8 bytes an entry; bunny_loop2: 13 MB, 20 MB with a double, 27 MB as
// std::pair<double, int>). Rounding to nearest keeps the order, a <= b giving float(a) <=
// float(b), except among equal floats: sort_by_length puts those runs in exact order.

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace acsmesh::remesh_ops {

struct QueuedEdge {
  float length;
  int edge;
  friend bool operator<(const QueuedEdge& a, const QueuedEdge& b) {
    return a.length < b.length || (a.length == b.length && a.edge < b.edge);
  }
};
static_assert(sizeof(QueuedEdge) == 8);

// Sorts the queue by exact length, then edge index. exact_length(edge) must give the length
// each entry was rounded from; it is asked only for entries whose floats tie.
template <typename ExactLength>
void sort_by_length(std::vector<QueuedEdge>& queue, ExactLength&& exact_length) {
  tbb::parallel_sort(queue.begin(), queue.end());
  std::vector<std::pair<double, int>> run;
  for (std::size_t i = 0; i < queue.size();) {
    std::size_t j = i + 1;
    while (j < queue.size() && queue[j].length == queue[i].length) ++j;
    if (j - i > 1) {
      run.clear();
      for (std::size_t k = i; k < j; ++k)
        run.emplace_back(exact_length(queue[k].edge), queue[k].edge);
      std::sort(run.begin(), run.end());
      for (std::size_t k = i; k < j; ++k) queue[k].edge = run[k - i].second;
    }
    i = j;
  }
}

}  // namespace acsmesh::remesh_ops
