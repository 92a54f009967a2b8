// `acsmesh control-space FILE [--method int|ave] [--reuse 0|01|012] [--save F.acs] [--vtk F.vtu]`:
// reads and prepares a mesh, computes its metric sources and builds the adaptive control space,
// printing what each stage produced.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "acsmesh/control_space_io.hpp"
#include "acsmesh/input_error.hpp"
#include "acsmesh/intersection_order.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/source_generation.hpp"
#include "commands.hpp"

namespace acsmesh::cli {

namespace {

struct ControlSpaceArgs {
  std::string file;
  std::string method = "int";
  std::string reuse = "0";
  std::string save;
  std::string vtk;
  double curvature_ratio = 0.15;
  double max_anisotropy = 2.0;
  double gradation = 2.0;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_control_space(const ControlSpaceArgs& args) {
  auto t0 = std::chrono::steady_clock::now();
  PreparedMesh prepared = prepare_mesh(read_mesh_file(args.file));
  std::printf("mesh: %zu vertices, %zu faces, D = %g (%.3f s)\n", prepared.mesh.n_vertices(),
              prepared.mesh.n_faces(), prepared.diagonal, seconds_since(t0));

  SourceGenerationOptions so = SourceGenerationOptions::for_diagonal(prepared.diagonal);
  so.sizing.gamma_c = args.curvature_ratio;
  so.sizing.gamma_a = args.max_anisotropy;
  const auto reuse = reuse_mode_from_string(args.reuse);
  if (!reuse) {
    throw InputError(InputError::Kind::kInvalidParameter, "acsmesh control-space", "--reuse",
                     "must be 0, 01 or 012, got '" + args.reuse + "'");
  }
  so.reuse = *reuse;
  GeneratedSources g = generate_mesh_sources(prepared, so);
  std::printf(
      "sources: %zu face + %zu contour from %zu fits (%zu accepted, %zu faces thinned) (%.3f s)\n",
      g.stats.face_sources, g.stats.contour_sources, g.stats.fits, g.stats.accepted_fits,
      g.stats.thinned, g.stats.seconds);

  const Eigen::AlignedBox3d bbox = bounding_box(prepared.mesh);
  ControlSpaceParameters cp;
  cp.h_min = so.sizing.h_min;
  cp.h_max = so.sizing.h_max;
  cp.beta = args.gradation;
  OctreeControlSpace cs(bbox, cp);
  t0 = std::chrono::steady_clock::now();
  const bool intersection = args.method != "ave";
  // In the order the remesh pipeline intersects them in, for the same field.
  if (intersection && prepared.report.spatially_reordered) scramble_for_intersection(g.sources);
  cs.build(g.sources, intersection ? BuildMethod::kIntersection : BuildMethod::kAverage);
  const ControlSpaceStats st = cs.stats();
  std::printf("control space (%s): %zu leaves, %zu nodes, depth %d, %.1f MB (%.3f s)\n",
              args.method.c_str(), st.leaves, st.nodes, st.max_depth,
              static_cast<double>(st.bytes) / 1e6, seconds_since(t0));
  if (!args.save.empty()) {
    save_control_space(cs, args.save);
    std::printf("saved %s\n", args.save.c_str());
  }
  if (!args.vtk.empty()) {
    write_control_space_vtu(cs, args.vtk);
    std::printf("wrote %s\n", args.vtk.c_str());
  }
  return 0;
}

}  // namespace

void register_control_space_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ControlSpaceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "control-space", "Build the adaptive control space of a mesh from its curvature");
  cmd->add_option("file", args->file, "Mesh file (OBJ, OFF, PLY, STL or Draco .drc)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--method", args->method, "int (intersection) or ave (averaging)")
      ->default_val("int")
      ->check(CLI::IsMember({"int", "ave"}));
  cmd->add_option("--reuse", args->reuse, "Fit reuse: 0, 01 or 012")->default_val("0");
  cmd->add_option("--curvature-ratio", args->curvature_ratio, "γc: edge length per radius")
      ->default_val(0.15)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-anisotropy", args->max_anisotropy, "γa: largest size ratio")
      ->default_val(2.0)
      ->check(CLI::Range(1.0, 1e6));
  cmd->add_option("--gradation", args->gradation, "β: size ratio per unit metric length")
      ->default_val(2.0)
      ->check(CLI::Range(1.0001, 1e3));
  cmd->add_option("--save", args->save, "Write the binary control space (.acs)");
  cmd->add_option("--vtk", args->vtk, "Write the leaves and node metrics as VTK (.vtu)");
  cmd->callback([args, &exit_code] { exit_code = run_control_space(*args); });
}

}  // namespace acsmesh::cli
