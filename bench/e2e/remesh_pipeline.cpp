// End-to-end timing of the whole remeshing pipeline on real meshes: seconds per stage, peak
// memory, output triangles per second and the measured quality (exact two-sided Hausdorff),
// one process per run so that peak memory is the run's own. With --hausdorff 1e-3 its rows
// compare with the mmgs rows of ../shared/research/peer-baselines.md (also printed).
// Usage: bench_remesh_pipeline [--hausdorff TOL] [--curvature-ratio GC] [--threads N]
//                              [--samples N] FILE
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "acsmesh/malloc_arenas.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/remesh_pipeline.hpp"
#include "acsmesh/transparent_huge_pages.hpp"

namespace {

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// The mmgs rows of peer-baselines.md (mmgs -hausd 1e-3·D, one core): time, MB, triangles, H/D.
struct PeerRow {
  double seconds, megabytes, triangles, hausdorff_percent;
};
const std::map<std::string, PeerRow> kMmgs = {
    {"fandisk.off", {0.57, 106, 4922, 0.106}},
    {"bunny.off", {1.78, 112, 44950, 0.272}},
    {"camelhead.off", {0.75, 117, 19654, 0.192}},
    {"bunny_loop2.ply", {9.56, 252, 30002, 0.192}},
};

// A line of /proc/self/status in MB ("VmHWM:" the peak resident memory so far, "VmRSS:" the
// resident memory now). The peak read when a stage starts is the peak of the stages before, so
// the growth between two readings belongs to one stage; what is resident then is what the
// stages before left alive.
double status_mb(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size())) / 1024.0;  // in kB
  }
  return 0.0;
}
double high_water_mb() {
  return status_mb("VmHWM:");
}
// Starts VmHWM again from the resident memory now (Linux: "5" to /proc/self/clear_refs), so
// that the next reading is the peak within one stage. False where that is not allowed.
bool reset_high_water() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  clear.flush();
  return static_cast<bool>(clear);
}

}  // namespace

int main(int argc, char** argv) {
  // As the CLI runs the pipeline (acsmesh/transparent_huge_pages.hpp, malloc_arenas.hpp).
  acsmesh::restart_with_transparent_huge_pages(argv);
  acsmesh::use_one_malloc_arena();
  CLI::App app{"Times the whole remeshing pipeline on one mesh"};
  std::string file;
  acsmesh::PipelineParameters p;
  app.add_option("file", file, "Mesh file")->required();
  app.add_option("--hausdorff", p.hausdorff, "Tolerance relative to D (0 = off)");
  app.add_option("--curvature-ratio", p.curvature_ratio,
                 "γc (0 = the pipeline's default: 0.15, or 1 with --hausdorff)");
  app.add_option("--layers", p.layers, "Rings of faces in each quadric fit (default 2)");
  app.add_option("--threads", p.threads, "Worker threads (0 = all)");
  app.add_option("--source-thinning", p.source_thinning,
                 "Share of a fit's size within which it stands for later faces (0 = off)");
  app.add_option("--samples", p.quality.hausdorff_samples, "Hausdorff samples per side");
  app.add_option("--collapse-regions", p.remesh.collapse_region_vertices,
                 "Vertices a region of the parallel collapses holds (0 = off)");
  CLI11_PARSE(app, argc, argv);

  const auto t0 = std::chrono::steady_clock::now();
  // Peak memory within each stage (the high-water mark is reset when one starts and read when
  // the next does), and what was resident when it started.
  struct StageMemory {
    acsmesh::PipelineStage stage;
    double peak_mb, resident_mb;
  };
  std::vector<StageMemory> peaks;
  double reading_peak_mb = 0.0;
  bool per_stage = true;
  const auto progress = [&](acsmesh::PipelineStage stage, double) {
    if (peaks.empty() || peaks.back().stage != stage) {
      const double peak = high_water_mb();
      if (peaks.empty()) {
        reading_peak_mb = peak;
      } else {
        peaks.back().peak_mb = peak;
      }
      peaks.push_back({stage, 0.0, status_mb("VmRSS:")});
      per_stage = reset_high_water() && per_stage;
    }
    return true;
  };
  acsmesh::PipelineOutput out =
      acsmesh::run_remesh_pipeline(acsmesh::read_mesh_file(file), p, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& q = out.outcome.quality;
  const std::size_t triangles = out.outcome.result.mesh.n_faces();
  double pipeline = 0.0, quality = 0.0;
  std::printf("%s (%zu input faces%s), hausdorff tolerance %g·D, curvature ratio %g, layers %d\n",
              file.c_str(), out.input.faces,
              out.input.spatially_reordered ? ", renumbered in Z-order" : "", p.hausdorff,
              p.effective_curvature_ratio(), p.layers);
  for (const auto& [stage, seconds] : out.outcome.quality.stage_seconds) {
    std::printf("  %-14s %8.3f s\n", stage.c_str(), seconds);
    (stage == "quality" ? quality : pipeline) += seconds;
  }
  if (!peaks.empty()) peaks.back().peak_mb = high_water_mb();
  double run_peak_mb = std::max(reading_peak_mb, peak_rss_mb());
  std::printf(per_stage ? "  peak memory within each stage: reading %.0f MB,"
                        : "  peak memory so far at the end of each stage: reading %.0f MB,",
              reading_peak_mb);
  for (const auto& m : peaks) {
    std::printf(" %s %.0f MB,", acsmesh::to_string(m.stage), m.peak_mb);
    run_peak_mb = std::max(run_peak_mb, m.peak_mb);
  }
  std::printf("\n");
  std::printf("  resident at the start of each stage:");
  for (const auto& m : peaks) {
    std::printf(" %s %.0f MB,", acsmesh::to_string(m.stage), m.resident_mb);
  }
  std::printf(" end %.0f MB\n", status_mb("VmRSS:"));
  std::printf("  pipeline (without quality) %.3f s, wall incl. reading %.3f s, peak %.0f MB\n",
              pipeline, wall - quality, run_peak_mb);
  std::printf(
      "  output %zu triangles, %.0f triangles/s; Hausdorff %.3f %% of D (%zu + %zu samples)\n",
      triangles, triangles / pipeline, 100.0 * q.hausdorff, q.samples_forward, q.samples_backward);
  const auto& ss = out.sources;
  std::printf("  sources: %zu faces, %zu fits (%zu wide), %zu thinned, %zu face + %zu contour\n",
              ss.faces, ss.fits, ss.wide_fits, ss.thinned, ss.face_sources, ss.contour_sources);
  // Quality and operator figures, so that a speed change can be checked for the same result.
  const auto& rs = out.outcome.result.stats;
  std::printf(
      "  alpha min %.4f mean %.4f, min angle %.2f deg; passes %zu, splits %zu, collapses %zu, "
      "flips %zu, moves %zu; split %.3f s, collapse %.3f s, flip %.3f s, smooth %.3f s\n",
      q.alpha_min, q.alpha_mean, q.min_angle_degrees, rs.passes, rs.splits, rs.collapses, rs.flips,
      rs.smoothing_moves, rs.seconds_split, rs.seconds_collapse, rs.seconds_flip,
      rs.seconds_smooth);
  const std::string name = file.substr(file.find_last_of('/') + 1);
  if (auto it = kMmgs.find(name); it != kMmgs.end()) {
    const PeerRow& m = it->second;
    std::printf(
        "  vs mmgs -hausd 1e-3: triangles %.0f (ours/mmgs %.2f), Hausdorff %.3f %% (ours %.3f %%), "
        "time %.2f s (ours/mmgs %.2f), memory %.0f MB (ours/mmgs %.2f)\n",
        m.triangles, triangles / m.triangles, m.hausdorff_percent, 100.0 * q.hausdorff, m.seconds,
        (wall - quality) / m.seconds, m.megabytes, run_peak_mb / m.megabytes);
  }
  return 0;
}
