// `acsmesh remesh IN -o OUT [parameters] [--report FILE.json]`: the whole pipeline in-process
// (prepare, sources, control space, reference geometry, triangulation, remeshing, quality),
// writing the result in the format of OUT's extension and a quality summary.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "acsmesh/input_error.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/remesh_pipeline.hpp"
#include "commands.hpp"
#include "progress_bar.hpp"
#include "tolerance_warning.hpp"
#ifdef ACSMESH_WITH_SERVICE
#include "remote_remesh.hpp"
#endif

namespace acsmesh::cli {

namespace {

struct RemeshArgs {
  std::string input;
  std::string output;
  std::string report;
  std::string method = "int";
  std::string reuse = "0";
  bool quiet = false;
  PipelineParameters p;
  std::string server;      // empty: in-process
  std::string token_file;  // service mode only
  std::string tls_ca, tls_cert, tls_key;
  double deadline = 600.0;
};

int run_remesh(RemeshArgs& args) {
  const auto reuse = reuse_mode_from_string(args.reuse);
  if (!reuse) {
    throw InputError(InputError::Kind::kInvalidParameter, "acsmesh remesh", "--reuse",
                     "must be 0, 01 or 012, got '" + args.reuse + "'");
  }
  args.p.reuse = *reuse;
  args.p.method = args.method == "ave" ? BuildMethod::kAverage : BuildMethod::kIntersection;
  args.p.validate();
#ifdef ACSMESH_WITH_SERVICE
  if (!args.server.empty()) {
    RemoteRemeshJob job;
    job.input = args.input;
    job.output = args.output;
    job.report = args.report;
    job.server = args.server;
    job.token_file = args.token_file;
    job.tls_ca = args.tls_ca;
    job.tls_cert = args.tls_cert;
    job.tls_key = args.tls_key;
    job.deadline_seconds = args.deadline;
    job.method = args.method;
    job.reuse = args.reuse;
    job.quiet = args.quiet;
    job.parameters = args.p;
    return run_remote_remesh(job);
  }
#endif
  ProgressBar bar(!args.quiet);
  PipelineOutput out = run_remesh_pipeline(read_mesh_file(args.input), args.p,
                                           [&](PipelineStage stage, double fraction) {
                                             bar.update(to_string(stage), fraction);
                                             return true;
                                           });
  bar.finish();
  write_mesh_file(args.output, to_soup(out.outcome.result.mesh));
  const TriMesh& mesh = out.outcome.result.mesh;
  std::printf("remeshed %s: %zu vertices, %zu faces -> %zu vertices, %zu triangles -> %s\n",
              args.input.c_str(), out.input.vertices, out.input.faces, mesh.n_vertices(),
              mesh.n_faces(), args.output.c_str());
  if (!args.quiet) {
    if (args.p.measure_quality) std::fputs(to_text(out.outcome.quality).c_str(), stdout);
  }
  const QualityReport& q = out.outcome.quality;
  if (args.p.measure_quality && q.hausdorff_requested > 0 && !q.hausdorff_within_requested()) {
    warn_tolerance_not_kept(q.hausdorff, q.hausdorff_requested);
  }
  if (!args.report.empty()) {
    std::ofstream file(args.report);
    file << to_json(out.outcome.quality) << '\n';
    if (!file) throw std::runtime_error(args.report + ": cannot write the report");
  }
  return 0;
}

}  // namespace

void register_remesh_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RemeshArgs>();
  PipelineParameters& p = args->p;
  CLI::App* cmd = app.add_subcommand(
      "remesh", "Remesh a polygonal mesh into triangles adapted to its curvature");
  cmd->add_option("input", args->input, "Mesh file (OBJ, OFF, PLY, STL or Draco .drc)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "Result file; the format follows the extension")
      ->required();
  cmd->add_option("--report", args->report, "Write the quality report as JSON");
  cmd->add_option("--h-min", p.h_min, "Smallest edge length, relative to the diagonal D")
      ->default_val(p.h_min)
      ->check(CLI::Range(1e-9, 10.0));
  cmd->add_option("--h-max", p.h_max, "Largest edge length, relative to D")
      ->default_val(p.h_max)
      ->check(CLI::Range(1e-9, 10.0));
  cmd->add_option("--curvature-ratio", p.curvature_ratio,
                  "γc: edge length per curvature radius (default 0.15, or 1 with --hausdorff)")
      ->check(CLI::Range(1e-4, 100.0));
  cmd->add_option("--max-anisotropy", p.max_anisotropy, "γa: largest size ratio in one metric")
      ->default_val(p.max_anisotropy)
      ->check(CLI::Range(1.0, 1e4));
  cmd->add_option("--gradation", p.gradation, "β: size ratio per unit metric length")
      ->default_val(p.gradation)
      ->check(CLI::Range(1.0001, 1e3));
  cmd->add_option("--layers", p.layers, "Rings of faces in each quadric fit")
      ->default_val(p.layers)
      ->check(CLI::Range(1, 8));
  cmd->add_option("--sharp-angle", p.sharp_angle_degrees,
                  "Dihedral angle (degrees) above which an edge is sharp")
      ->default_val(p.sharp_angle_degrees)
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--method", args->method, "Control space build: int or ave")
      ->default_val("int")
      ->check(CLI::IsMember({"int", "ave"}));
  cmd->add_option("--reuse", args->reuse, "Quadric fit reuse: 0, 01 or 012")->default_val("0");
  cmd->add_option("--hausdorff", p.hausdorff,
                  "Distance tolerance relative to D (0 = off): bounds sizes by the chord error "
                  "and guards every operation")
      ->default_val(p.hausdorff)
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--passes", p.remesh.max_passes, "Most remeshing passes")
      ->default_val(p.remesh.max_passes)
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--samples", p.quality.hausdorff_samples,
                  "Hausdorff samples per side of the quality report")
      ->default_val(p.quality.hausdorff_samples)
      ->check(CLI::Range(0, 100'000'000));
  cmd->add_option("--threads", p.threads, "Worker threads (0 = all cores); output is the same")
      ->default_val(p.threads)
      ->check(CLI::Range(0, 1024));
  cmd->add_flag(
      "--no-quality", [args](std::int64_t) { args->p.measure_quality = false; },
      "Skip the quality report");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or stage times");
#ifdef ACSMESH_WITH_SERVICE
  cmd->add_option("--server", args->server,
                  "Remesh through the acsmesh service at host:port instead of in-process");
  cmd->add_option("--token-file", args->token_file, "File holding the service's bearer token")
      ->envname("ACSMESH_TOKEN_FILE");
  cmd->add_option("--tls-ca", args->tls_ca, "CA of the server certificate (PEM): use TLS")
      ->check(CLI::ExistingFile);
  cmd->add_option("--tls-cert", args->tls_cert, "Client certificate (PEM) for mTLS")
      ->check(CLI::ExistingFile);
  cmd->add_option("--tls-key", args->tls_key, "Client key (PEM) for mTLS")
      ->check(CLI::ExistingFile);
  cmd->add_option("--deadline", args->deadline, "Seconds per service call")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1e6));
#endif
  cmd->callback([args, &exit_code] { exit_code = run_remesh(*args); });
}

}  // namespace acsmesh::cli
