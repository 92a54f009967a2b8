// Accuracy of the estimated metric sources on T1 against the exact ("F") metric at the same
// points, for each layer count, with and without face centroids, and for each reuse mode with
// and without the reuse checks: the figures behind docs/sources.md.
// Usage: bench_t1_source_accuracy
#include <algorithm>
#include <cstdio>
#include <vector>

#include "acsmesh/analytic_sources.hpp"
#include "acsmesh/metric_nonconformity.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/source_generation.hpp"
#include "acsmesh/t1_mesh_generator.hpp"

namespace {

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void report(const acsmesh::PreparedMesh& prepared, const acsmesh::ParametricSurface& surface,
            acsmesh::SourceGenerationOptions o) {
  o.contour_sources = false;
  o.thinning = 0.0;  // the accuracy of the paper's sources, one a face in mode "0"
  const acsmesh::GeneratedSources g = acsmesh::generate_mesh_sources(prepared, o);
  std::vector<Eigen::Vector3d> at;
  for (const auto& s : g.sources) at.push_back(s.position);
  const auto exact = acsmesh::analytic_sources(surface, at, o.sizing);
  std::vector<double> delta;
  std::size_t over = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    delta.push_back(acsmesh::nonconformity_length_form(g.sources[i].metric, exact[i].metric));
    over += delta.back() >= 0.5;
  }
  std::printf("layers %d centroids %d mode %-3s checks %d: fits %6zu sources %6zu  delta_T "
              "median %.4f p95 %.4f p99 %.4f max %.3f  >= 0.5: %zu\n",
              o.neighbourhood.layers, o.neighbourhood.add_face_centroids ? 1 : 0,
              acsmesh::to_string(o.reuse), o.reuse_checks ? 1 : 0, g.stats.fits,
              g.sources.size(), quantile(delta, 0.5), quantile(delta, 0.95),
              quantile(delta, 0.99), quantile(delta, 1.0), over);
}

}  // namespace

int main() {
  const acsmesh::PreparedMesh prepared = acsmesh::prepare_mesh(acsmesh::generate_t1_mesh());
  const auto surface = acsmesh::make_t1_surface();
  const auto base = acsmesh::SourceGenerationOptions::for_diagonal(prepared.diagonal);
  for (int layers : {1, 2, 3}) {
    for (bool centroids : {false, true}) {
      auto o = base;
      o.neighbourhood.layers = layers;
      o.neighbourhood.add_face_centroids = centroids;
      report(prepared, *surface, o);
    }
  }
  for (auto mode : {acsmesh::ReuseMode::kFirstRing, acsmesh::ReuseMode::kTwoRings}) {
    for (bool checks : {true, false}) {
      auto o = base;
      o.reuse = mode;
      o.reuse_checks = checks;
      report(prepared, *surface, o);
    }
  }
  return 0;
}
