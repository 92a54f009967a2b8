// Edge flip: an interior non-feature edge is flipped when the worst metric quality α of its
// two triangles rises, or when the valences of its four vertices get closer to the regular
// ones (6 inside, 4 on a boundary) without a real loss of α — the α rule alone cannot leave a
// symmetric local optimum such as a grid of right triangles, the valence rule does
// (Botsch–Kobbelt). The new triangles must stay valid against the reference. Sweeps go in edge
// index order, for determinism; an edge whose test said no is not tested again until one of
// its four vertices changes (change_stamps.hpp). On large meshes the tests of a batch of edges
// run ahead in parallel, against the mesh as the batch starts; in turn, a test whose four
// vertices changed since is run again, so the flips are those of testing every edge in turn.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "remesh/remesh_state.hpp"

namespace acsmesh::remesh_ops {

namespace {

constexpr double kMinGain = 1e-3;  // α must rise by this much: no flip-flopping on ties
constexpr int kMaxSweeps = 3;
constexpr double kValenceFlipKeep = 0.8;  // a valence flip keeps at least this share of α
constexpr double kGoodPair = 0.9;         // α above which the α rule alone cannot gain much

// Edges tested ahead together (see collapse_short_edges); below kParallelEdges every test is
// made in turn.
constexpr std::size_t kBatch = 8192;
constexpr std::size_t kParallelEdges = 8192;
constexpr std::size_t kGrain = 64;

// Distance of a valence from the regular one (corners are not counted).
int valence_excess(bool corner, bool boundary, int valence) {
  if (corner) return 0;
  return std::abs(valence - (boundary ? 4 : 6));
}

// A test's answer kept for its turn.
enum class Judged : std::uint8_t { kSkip, kNo, kYes };  // kSkip: not testable

}  // namespace

std::size_t flip_edges(RemeshState& s) {
  TriMesh& m = s.mesh;
  s.stamps.record_failures();
  // Valences and face α are looked up several times per edge and sweep: kept per vertex/face
  // here and updated by each flip (no vertex moves while flipping).
  std::vector<int> valence(m.n_vertices());
  std::vector<std::uint8_t> regular(m.n_vertices());  // bit 0: corner, bit 1: boundary
  // Counted over the edges in one linear sweep: circulating every vertex chased pointers
  // through the whole mesh twice a pass.
  for (auto e : m.edges()) {
    if (m.status(e).deleted()) continue;
    const auto h = m.halfedge_handle(e, 0);
    ++valence[m.from_vertex_handle(h).idx()];
    ++valence[m.to_vertex_handle(h).idx()];
  }
  for (auto v : m.vertices()) {
    if (m.status(v).deleted()) continue;
    regular[v.idx()] = (s.vd(v).corner ? 1 : 0) | (m.is_boundary(v) ? 2 : 0);
  }
  auto excess = [&](OpenMesh::VertexHandle v, int change) {
    const std::uint8_t r = regular[v.idx()];
    return valence_excess((r & 1) != 0, (r & 2) != 0, valence[v.idx()] + change);
  };
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> alpha(m.n_faces(), kUnknown);
  // While a batch is judged in parallel two tasks may compute one face's α: both store the same
  // value, through atomic_ref so that the race is defined (relaxed: plain moves on x86).
  auto face_alpha = [&](OpenMesh::FaceHandle f) {
    std::atomic_ref<double> slot(alpha[f.idx()]);
    double a = slot.load(std::memory_order_relaxed);
    if (std::isnan(a)) {
      a = s.face_alpha(f);
      slot.store(a, std::memory_order_relaxed);
    }
    return a;
  };
  // Whether flipping e raises α or evens out the valences (reads only e's four vertices and
  // the α of its two faces).
  auto flip_wanted = [&](OpenMesh::EdgeHandle e) {
    const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
    const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
    const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
    const auto d = m.to_vertex_handle(m.next_halfedge_handle(o));
    const int now = excess(a, 0) + excess(b, 0) + excess(c, 0) + excess(d, 0);
    const int then = excess(a, -1) + excess(b, -1) + excess(c, 1) + excess(d, 1);
    const double before = std::min(face_alpha(m.face_handle(h)), face_alpha(m.face_handle(o)));
    // Good pairs are left alone unless the valences improve (saves most evaluations).
    if (before > kGoodPair && then >= now) return false;
    const Eigen::Vector3d pa = s.pos(a), pb = s.pos(b), pc = s.pos(c), pd = s.pos(d);
    double q1, q2;
    if (!s.triangle_ok(pa, pd, pc, s.vd(a), s.vd(d), s.vd(c), q1) ||
        !s.triangle_ok(pd, pb, pc, s.vd(d), s.vd(b), s.vd(c), q2)) {
      return false;
    }
    const double after = std::min(q1, q2);
    const bool better =
        after >= before + kMinGain ||
        (then < now && after >= kValenceFlipKeep * before && after >= s.p.min_quality);
    if (!better) return false;
    if (after < s.p.min_quality && after <= before) return false;
    if (!m.is_flip_ok(e)) return false;
    return s.chord_near_input(pc, pd, s.vd(c).triangle);
  };
  auto testable = [&](OpenMesh::EdgeHandle e) {
    return !m.status(e).deleted() && !s.is_feature(e) && !m.is_boundary(e) &&
           !s.stamps.edge_settled(e);  // nothing the test reads changed since it said no
  };

  const std::size_t n_edges = m.n_edges();
  const bool ahead = s.judge_ahead && n_edges >= kParallelEdges;
  std::vector<Judged> judged(ahead ? kBatch : 0);
  std::size_t flips = 0;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    std::size_t this_sweep = 0;
    for (std::size_t begin = 0; begin < n_edges; begin += kBatch) {
      const std::size_t end = std::min(n_edges, begin + kBatch);
      const ChangeStamps::Moment moment = s.stamps.now();
      if (ahead) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, kGrain),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              const OpenMesh::EdgeHandle e(static_cast<int>(i));
                              judged[i - begin] = !testable(e)     ? Judged::kSkip
                                                  : flip_wanted(e) ? Judged::kYes
                                                                   : Judged::kNo;
                            }
                          });
      }
      // Until the batch's first flip, every answer judged ahead still holds.
      bool flipped_in_batch = false;
      for (std::size_t i = begin; i < end; ++i) {
        const OpenMesh::EdgeHandle e(static_cast<int>(i));
        bool wanted;
        if (ahead && (!flipped_in_batch ||
                      (!m.status(e).deleted() && s.stamps.edge_unchanged_since(e, moment)))) {
          if (judged[i - begin] == Judged::kSkip) continue;
          wanted = judged[i - begin] == Judged::kYes;
        } else {
          if (!testable(e)) continue;
          wanted = flip_wanted(e);
        }
        if (!wanted) {
          s.stamps.edge_failed(e);
          continue;
        }
        const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
        const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
        const auto c = m.to_vertex_handle(m.next_halfedge_handle(h));
        const auto d = m.to_vertex_handle(m.next_halfedge_handle(o));
        const auto fh = m.face_handle(h), fo = m.face_handle(o);
        s.stamps.tick();
        m.flip(e);
        for (auto v : {a, b, c, d}) s.stamps.changed(v);
        --valence[a.idx()];
        --valence[b.idx()];
        ++valence[c.idx()];
        ++valence[d.idx()];
        // The flip keeps the two face handles but gives them new corners.
        alpha[fh.idx()] = kUnknown;
        alpha[fo.idx()] = kUnknown;
        ++this_sweep;
        flipped_in_batch = true;
      }
    }
    flips += this_sweep;
    if (this_sweep == 0) break;
  }
  return flips;
}

}  // namespace acsmesh::remesh_ops
