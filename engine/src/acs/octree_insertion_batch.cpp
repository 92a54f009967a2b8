// INT insertion of a batch of sources. Insertion itself is sequential — each source splits and
// intersects against the field the earlier ones left, and intersection is not associative in
// floating point — but what a source derives from itself alone (clamped metric, its T⁻¹ by an
// eigendecomposition each, lattice point) is not: chunks of sources are prepared in parallel
// while the order of insertion stays the given one, so results do not depend on threads.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <vector>

#include "octree_algorithms.hpp"

namespace acsmesh::acs {

namespace {
// Sources prepared ahead of insertion: small enough that the buffer (~170 bytes each) stays in
// cache, large enough to amortise a parallel_for.
constexpr std::size_t kChunk = 4096;
constexpr std::size_t kGrain = 256;
}  // namespace

std::size_t insert_sources_int(OctreeData& d, std::span<const MetricSource> sources,
                               std::vector<std::int32_t>& touched) {
  std::vector<PreparedSource> prepared(std::min(kChunk, sources.size()));
  std::size_t splits = 0;
  for (std::size_t begin = 0; begin < sources.size(); begin += kChunk) {
    const std::size_t end = std::min(begin + kChunk, sources.size());
    const OctreeData& read_only = d;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, kGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i < r.end(); ++i) {
                          prepared[i - begin] = prepare_source_int(read_only, sources[i]);
                        }
                      });
    for (std::size_t i = begin; i < end; ++i) {
      splits += insert_source_int(d, prepared[i - begin], touched).splits;
    }
  }
  return splits;
}

}  // namespace acsmesh::acs
