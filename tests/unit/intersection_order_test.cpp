// The order mesh sources are intersected in (intersection_order.hpp): a fixed scramble of each
// window, the same whether the sources come at once or piece by piece, and a larger field than
// face order gives on a mesh in spatial order.

#include "acsmesh/intersection_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/source_generation.hpp"
#include "acsmesh/t1_mesh_generator.hpp"

namespace acsmesh {
namespace {

// Sources told apart by their position's x: the index they started at.
std::vector<MetricSource> numbered(std::size_t n) {
  std::vector<MetricSource> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i].position = Eigen::Vector3d(static_cast<double>(i), 0, 0);
  return s;
}

std::vector<std::size_t> order_of(const std::vector<MetricSource>& s) {
  std::vector<std::size_t> out;
  for (const MetricSource& m : s) out.push_back(static_cast<std::size_t>(m.position.x()));
  return out;
}

TEST(IntersectionOrder, ScramblesEachWindowByAFixedPermutation) {
  const std::size_t n = 2 * kIntersectionWindow + 1000;
  std::vector<MetricSource> s = numbered(n);
  scramble_for_intersection(s);
  const std::vector<std::size_t> once = order_of(s);
  for (std::size_t begin = 0; begin < n; begin += kIntersectionWindow) {
    const std::size_t end = std::min(n, begin + kIntersectionWindow);
    std::vector<std::size_t> window(once.begin() + begin, once.begin() + end);
    std::size_t in_place = 0;
    for (std::size_t i = begin; i < end; ++i) in_place += once[i] == i ? 1 : 0;
    EXPECT_LT(in_place, (end - begin) / 100);  // scrambled, not left in order
    std::sort(window.begin(), window.end());
    for (std::size_t i = begin; i < end; ++i) ASSERT_EQ(window[i - begin], i);  // its own window
  }
  // Full windows share one permutation.
  for (std::size_t i = 0; i < kIntersectionWindow; ++i) {
    ASSERT_EQ(once[kIntersectionWindow + i], once[i] + kIntersectionWindow);
  }
  std::vector<MetricSource> again = numbered(n);
  scramble_for_intersection(again);
  EXPECT_EQ(order_of(again), once);
}

TEST(IntersectionOrder, AStreamInPiecesGivesTheSameOrder) {
  const std::size_t n = 2 * kIntersectionWindow + 1000;
  std::vector<MetricSource> whole = numbered(n);
  scramble_for_intersection(whole);
  std::vector<MetricSource> streamed;
  std::vector<std::size_t> handed;
  ScrambledSourceStream stream([&](std::span<const MetricSource> s) {
    handed.push_back(s.size());
    streamed.insert(streamed.end(), s.begin(), s.end());
  });
  const std::vector<MetricSource> all = numbered(n);
  std::size_t begin = 0;
  for (std::size_t size :
       {std::size_t{1}, std::size_t{7}, std::size_t{1000}, kIntersectionWindow}) {
    stream.add(std::span<const MetricSource>(all).subspan(begin, size));
    begin += size;
  }
  stream.add(std::span<const MetricSource>(all).subspan(begin));
  EXPECT_EQ(streamed.size(), 2 * kIntersectionWindow);  // the rest waits for finish()
  stream.finish();
  EXPECT_EQ(order_of(streamed), order_of(whole));
  EXPECT_EQ(handed, (std::vector<std::size_t>{kIntersectionWindow, kIntersectionWindow, 1000}));
}

// The sources of a T1 mesh in face order, which preparation leaves spatial: intersected in that
// order the field is smaller than in the scrambled one (the mean log of its size product).
TEST(IntersectionOrder, ScrambledSourcesKeepALargerField) {
  const PreparedMesh prepared =
      prepare_mesh(generate_t1_mesh({.seed = 5, .target_vertices = 10000}));
  SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  o.sizing.gamma_c = 1.0;
  o.thinning = 0.0;
  const std::vector<MetricSource> in_face_order = generate_mesh_sources(prepared, o).sources;
  std::vector<MetricSource> scrambled = in_face_order;
  scramble_for_intersection(scrambled);
  ControlSpaceParameters cp;
  cp.h_min = o.sizing.h_min;
  cp.h_max = o.sizing.h_max;
  const auto mean_log_size = [&](const std::vector<MetricSource>& sources) {
    OctreeControlSpace cs(bounding_box(prepared.mesh), cp);
    cs.build(sources, BuildMethod::kIntersection);
    double sum = 0.0;
    for (const MetricSource& s : in_face_order) {
      sum += std::log(cs.metric_at(s.position).length_form().determinant()) / 3.0;
    }
    return sum / static_cast<double>(in_face_order.size());
  };
  const double face_order = mean_log_size(in_face_order);
  const double scrambled_order = mean_log_size(scrambled);
  std::printf("mean log size: face order %.4f, scrambled %.4f\n", face_order, scrambled_order);
  EXPECT_GT(scrambled_order, face_order + 0.03);
}

}  // namespace
}  // namespace acsmesh
