// `acsmesh render FILE -o OUT.png [--azimuth A] [--elevation E] [--size WxH] [--no-edges]`:
// draws a mesh (after preprocessing, with its sharp and boundary edges in red) to a PNG, the
// tool that makes the documentation's pictures.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "acsmesh/mesh_io.hpp"
#include "acsmesh/mesh_rasterizer.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "commands.hpp"
#include "png_file.hpp"

namespace acsmesh::cli {

namespace {

struct RenderArgs {
  std::string file;
  std::string output;
  RasterView view;
  bool no_edges = false;
  bool no_features = false;
};

int run_render(const RenderArgs& args) {
  PreparedMesh prepared = prepare_mesh(read_mesh_file(args.file));
  RasterView view = args.view;
  view.draw_edges = !args.no_edges;
  std::vector<std::uint8_t> features(prepared.edge_flags.size(), 0);
  if (!args.no_features) {
    for (auto e : prepared.mesh.edges()) features[e.idx()] = prepared.is_feature_edge(e) ? 1 : 0;
  }
  write_png_file(args.output, rasterize_mesh(prepared.mesh, features, view));
  std::printf("rendered %s (%zu faces) -> %s (%dx%d)\n", args.file.c_str(), prepared.mesh.n_faces(),
              args.output.c_str(), view.width, view.height);
  return 0;
}

}  // namespace

void register_render_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Draw a mesh to a PNG picture");
  cmd->add_option("file", args->file, "Mesh file (OBJ, OFF, PLY, STL or Draco .drc)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "PNG file to write")->required();
  cmd->add_option("--azimuth", args->view.azimuth_degrees, "View rotation about +z, degrees")
      ->default_val(35.0);
  cmd->add_option("--elevation", args->view.elevation_degrees, "View height angle, degrees")
      ->default_val(25.0)
      ->check(CLI::Range(-90.0, 90.0));
  cmd->add_option("--width", args->view.width, "Image width in pixels")
      ->default_val(800)
      ->check(CLI::Range(16, 8192));
  cmd->add_option("--height", args->view.height, "Image height in pixels")
      ->default_val(600)
      ->check(CLI::Range(16, 8192));
  cmd->add_flag("--no-edges", args->no_edges, "Draw faces only");
  cmd->add_flag("--no-features", args->no_features, "Do not highlight sharp and boundary edges");
  cmd->callback([args, &exit_code] { exit_code = run_render(*args); });
}

}  // namespace acsmesh::cli
