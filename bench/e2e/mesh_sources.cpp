// End-to-end timing of metric-source generation on a real mesh: faces per second on 1 and on
// N threads for mode "0", the share of accepted fits, and the fits saved by reuse ("01").
// Usage: bench_mesh_sources [--threads N] FILE
#include <chrono>
#include <cstdio>
#include <string>

#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/source_generation.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Times metric-source generation"};
  std::string file;
  int threads = 2;
  app.add_option("file", file, "Mesh file")->required();
  app.add_option("--threads", threads, "Threads for the parallel run")->default_val(2);
  CLI11_PARSE(app, argc, argv);

  acsmesh::PreparedMesh prepared = acsmesh::prepare_mesh(acsmesh::read_mesh_file(file));
  const double faces = static_cast<double>(prepared.mesh.n_faces());
  std::printf("%s: %.0f faces\n", file.c_str(), faces);
  for (int t : {1, threads}) {
    acsmesh::SourceGenerationOptions o =
        acsmesh::SourceGenerationOptions::for_diagonal(prepared.diagonal);
    o.threads = t;
    acsmesh::GeneratedSources g = acsmesh::generate_mesh_sources(prepared, o);
    std::printf(
        "mode 0, %d thread(s): %.3f s, %.0f faces/s, %.0f faces/s/core, accepted %.2f %%, "
        "%zu face + %zu contour sources\n",
        t, g.stats.seconds, faces / g.stats.seconds, faces / g.stats.seconds / t,
        100.0 * static_cast<double>(g.stats.accepted_fits) / static_cast<double>(g.stats.fits),
        g.stats.face_sources, g.stats.contour_sources);
  }
  for (auto mode : {acsmesh::ReuseMode::kFirstRing, acsmesh::ReuseMode::kTwoRings}) {
    acsmesh::SourceGenerationOptions o =
        acsmesh::SourceGenerationOptions::for_diagonal(prepared.diagonal);
    o.reuse = mode;
    acsmesh::GeneratedSources g = acsmesh::generate_mesh_sources(prepared, o);
    std::printf(
        "mode %s (1 thread, with checks): %.3f s, %zu fits for %zu face sources "
        "(%.2fx fewer), %zu refused\n",
        acsmesh::to_string(mode), g.stats.seconds, g.stats.fits, g.stats.face_sources,
        static_cast<double>(g.stats.face_sources) / static_cast<double>(g.stats.fits),
        g.stats.reuse_refused);
  }
  return 0;
}
