// `acsmesh generate t1|cube|cylinder -o FILE [options]`: writes the paper's test models (T1 of
// §5, the polygonal cube of §7 Figs. 6-7, the cylinder of Fig. 8).
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "acsmesh/cube_mesh_generator.hpp"
#include "acsmesh/cylinder_mesh_generator.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/t1_mesh_generator.hpp"
#include "commands.hpp"

namespace acsmesh::cli {

namespace {

struct GenerateArgs {
  std::string output;
  T1Options t1;
  CubeMeshOptions cube;
  CylinderMeshOptions cylinder;
};

int write_generated(const char* name, const PolygonSoup& soup, const std::string& output) {
  write_mesh_file(output, soup);
  std::printf("%s: %zu vertices, %zu faces -> %s\n", name, soup.num_points(), soup.num_faces(),
              output.c_str());
  return 0;
}

int run_generate_t1(const GenerateArgs& args) {
  T1Stats stats;
  PolygonSoup soup = generate_t1_mesh(args.t1, &stats);
  write_mesh_file(args.output, soup);
  std::printf("T1: %zu vertices, %zu faces (seed %llu) -> %s\n", soup.num_points(),
              soup.num_faces(), static_cast<unsigned long long>(args.t1.seed), args.output.c_str());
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

  CLI::App* cube = cmd->add_subcommand(
      "cube", "The paper's polygonal cube (§7): quads and hexagons, jittered inside each side");
  cube->add_option("-o,--output", args->output, "Output file; the format follows the extension")
      ->required();
  cube->add_option("--seed", args->cube.seed, "Random seed")->default_val(1);
  cube->add_option("--cells", args->cube.cells,
                   "Grid cells per cube edge (21: coarse input, 54: fine input)")
      ->default_val(21)
      ->check(CLI::Range(1, 2000));
  cube->callback([args, &exit_code] {
    exit_code = write_generated("cube", generate_cube_mesh(args->cube), args->output);
  });

  CLI::App* cylinder = cmd->add_subcommand(
      "cylinder", "The paper's closed polygonal cylinder (§7): radius 0.5, height 2");
  cylinder->add_option("-o,--output", args->output, "Output file; the format follows the extension")
      ->required();
  cylinder->add_option("--seed", args->cylinder.seed, "Random seed")->default_val(1);
  cylinder->add_option("--around", args->cylinder.around, "Points around the circumference")
      ->default_val(96)
      ->check(CLI::Range(3, 100000));
  cylinder->add_option("--along", args->cylinder.along, "Cells along the axis")
      ->default_val(48)
      ->check(CLI::Range(1, 100000));
  cylinder->add_option("--rings", args->cylinder.rings, "Concentric rings per cap")
      ->default_val(16)
      ->check(CLI::Range(1, 10000));
  cylinder->callback([args, &exit_code] {
    exit_code = write_generated("cylinder", generate_cylinder_mesh(args->cylinder), args->output);
  });
}

}  // namespace acsmesh::cli
