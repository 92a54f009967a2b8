// `acsmesh generate t1 -o FILE [--seed N] [--vertices N]`: writes the paper's T1 test mesh.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/t1_mesh_generator.hpp"
#include "commands.hpp"

namespace acsmesh::cli {

namespace {

struct GenerateArgs {
  std::string output;
  T1Options t1;
};

int run_generate_t1(const GenerateArgs& args) {
  T1Stats stats;
  PolygonSoup soup = generate_t1_mesh(args.t1, &stats);
  write_mesh_file(args.output, soup);
  std::printf("T1: %zu vertices, %zu faces (seed %llu) -> %s\n", soup.num_points(),
              soup.num_faces(), static_cast<unsigned long long>(args.t1.seed),
              args.output.c_str());
  return 0;
}

}  // namespace

void register_generate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand("generate", "Generate test meshes");
  cmd->require_subcommand(1);
  CLI::App* t1 = cmd->add_subcommand(
      "t1", "The paper's T1 model: an irregular polygonal elliptic torus (mixed 3- to 8-gons)");
  t1->add_option("-o,--output", args->output, "Output file; the format follows the extension")
      ->required();
  t1->add_option("--seed", args->t1.seed, "Random seed")->default_val(1);
  t1->add_option("--vertices", args->t1.target_vertices, "Approximate vertex count")
      ->default_val(23783)
      ->check(CLI::Range(64, 20'000'000));
  t1->callback([args, &exit_code] { exit_code = run_generate_t1(*args); });
}

}  // namespace acsmesh::cli
