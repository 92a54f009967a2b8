// `acsmesh info FILE [--json]`: reads a mesh, prepares it, and prints what it contains and
// what preprocessing had to fix.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/mesh_summary.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "commands.hpp"

namespace acsmesh::cli {

namespace {

struct InfoArgs {
  std::string file;
  bool json = false;
  double sharp_angle = 60.0;
  double merge_tolerance = 1e-9;
};

int run_info(const InfoArgs& args) {
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  PolygonSoup soup = read_mesh_file(args.file);
  auto t1 = Clock::now();
  PrepOptions prep;
  prep.sharp_angle_degrees = args.sharp_angle;
  prep.merge_tolerance = args.merge_tolerance;
  PreparedMesh prepared = prepare_mesh(std::move(soup), prep);
  MeshSummary summary = summarize(prepared);
  double read_seconds = std::chrono::duration<double>(t1 - t0).count();

  if (args.json) {
    nlohmann::json j = nlohmann::json::parse(to_json(summary));
    j["file"] = args.file;
    j["read_seconds"] = read_seconds;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "file: " << args.file << "\n" << to_text(summary);
    std::printf("read: %.3f s, preprocessing: %.3f s\n", read_seconds, summary.prep.seconds);
  }
  return 0;
}

}  // namespace

void register_info_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Print vertices, faces by degree, components, boundary, sharp edges, corners, genus, "
              "bounding box and what preprocessing fixed");
  cmd->add_option("file", args->file, "Mesh file (OBJ, OFF, PLY, STL or Draco .drc)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", args->json, "Print JSON (keys documented in docs/mesh-info.md)");
  cmd->add_option("--sharp-angle", args->sharp_angle,
                  "Dihedral angle in degrees above which an edge is sharp")
      ->default_val(60.0)
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--merge-tolerance", args->merge_tolerance,
                  "Merge points closer than this fraction of the bounding-box diagonal")
      ->default_val(1e-9)
      ->check(CLI::Range(0.0, 0.1));
  cmd->callback([args, &exit_code] { exit_code = run_info(*args); });
}

}  // namespace acsmesh::cli
