#pragma once
// Min-first queue of (smallest size, node) entries for gradation smoothing. The seeds (all
// nodes in a full smoothing) are sorted once and read in order; only entries pushed while
// smoothing go through a binary heap, which therefore stays small. Pops come in the same
// (key, node) order as from one heap holding everything — equal entries are interchangeable —
// so smoothing results do not change; a full heap of every node spent ~1/8 of the smoothing
// in sifting.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

namespace acsmesh::acs {

class GradationQueue {
 public:
  using Entry = std::pair<double, std::int32_t>;

  explicit GradationQueue(std::vector<Entry> seeds) : seeds_(std::move(seeds)) {
    std::sort(seeds_.begin(), seeds_.end());
  }
  bool empty() const { return next_ == seeds_.size() && pushed_.empty(); }
  void push(double key, std::int32_t node) { pushed_.emplace(key, node); }
  // Removes and returns the smallest entry. Precondition: !empty().
  Entry pop() {
    if (pushed_.empty() || (next_ < seeds_.size() && seeds_[next_] < pushed_.top())) {
      return seeds_[next_++];
    }
    const Entry e = pushed_.top();
    pushed_.pop();
    return e;
  }

 private:
  std::vector<Entry> seeds_;
  std::size_t next_ = 0;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> pushed_;
};

}  // namespace acsmesh::acs
