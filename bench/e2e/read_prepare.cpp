// End-to-end timing of reading and preprocessing real meshes, with the plain byte-read time of
// the same file measured in the same run as the baseline for the reader, and peak memory.
// Usage: bench_read_prepare [--threads N] [--repeat K] FILE...
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/prepared_mesh.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Times read and preprocessing of meshes"};
  int threads = 1;
  int repeat = 3;
  std::vector<std::string> files;
  app.add_option("--threads", threads, "Worker threads (1 = one core)")->default_val(1);
  app.add_option("--repeat", repeat, "Runs per file; the best is reported")->default_val(3);
  app.add_option("files", files, "Mesh files")->required();
  CLI11_PARSE(app, argc, argv);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(std::max(1, threads)));

  std::printf("%-22s %9s %9s %9s %7s %9s %12s %9s\n", "file", "faces", "bytes_s", "read_s",
              "ratio", "prep_s", "prep_s/Mface", "peak_MiB");
  for (const std::string& file : files) {
    double best_plain = 1e30, best_read = 1e30, best_prep = 1e30;
    std::size_t faces = 0;
    for (int r = 0; r < repeat; ++r) {
      auto t0 = Clock::now();
      std::string bytes = read_bytes(file);
      best_plain = std::min(best_plain, seconds_since(t0));
      t0 = Clock::now();
      acsmesh::PolygonSoup soup = acsmesh::read_mesh_file(file);
      best_read = std::min(best_read, seconds_since(t0));
      faces = soup.num_faces();
      t0 = Clock::now();
      acsmesh::PreparedMesh prepared = acsmesh::prepare_mesh(std::move(soup));
      best_prep = std::min(best_prep, seconds_since(t0));
    }
    std::string name = file.substr(file.find_last_of('/') + 1);
    std::printf("%-22s %9zu %9.3f %9.3f %7.2f %9.3f %12.3f %9.0f\n", name.c_str(), faces,
                best_plain, best_read, best_read / best_plain, best_prep,
                best_prep / (static_cast<double>(faces) / 1e6), peak_rss_mib());
  }
  return 0;
}
