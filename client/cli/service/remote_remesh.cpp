#include "remote_remesh.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "acsmesh/input_error.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh_client.hpp"
#include "progress_bar.hpp"
#include "tolerance_warning.hpp"

namespace acsmesh::cli {

namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(InputError::Kind::kIo, path, "", "cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Parameters the service does not take per session must stay at their defaults.
void check_service_parameters(const PipelineParameters& p) {
  const PipelineParameters d;
  auto refuse = [](const char* flag) {
    throw InputError(InputError::Kind::kInvalidParameter, "acsmesh remesh --server", flag,
                     "is fixed by the server in service mode; leave it at its default");
  };
  if (p.layers != d.layers) refuse("--layers");
  if (p.sharp_angle_degrees != d.sharp_angle_degrees) refuse("--sharp-angle");
  if (p.quality.hausdorff_samples != d.quality.hausdorff_samples) refuse("--samples");
}

int run_job(const RemoteRemeshJob& job) {
  const PipelineParameters& p = job.parameters;
  check_service_parameters(p);
  client::ClientOptions co;
  co.target = job.server;
  co.deadline_seconds = job.deadline_seconds;
  co.tls_ca = job.tls_ca;
  co.tls_cert = job.tls_cert;
  co.tls_key = job.tls_key;
  if (!job.token_file.empty()) {
    std::ifstream in(job.token_file);
    if (!in || !(in >> co.token)) {
      throw InputError(InputError::Kind::kIo, job.token_file, "",
                       "cannot read a token from the file");
    }
  }
  client::Client c(co);
  v1::SessionParameters sp;
  sp.set_h_min_relative(p.h_min);
  sp.set_h_max_relative(p.h_max);
  sp.set_curvature_ratio(p.curvature_ratio);
  sp.set_max_anisotropy(p.max_anisotropy);
  sp.set_gradation(p.gradation);
  sp.set_chord_tolerance_relative(p.hausdorff);
  const v1::Session session = c.create_session(sp);
  ProgressBar bar(!job.quiet);
  bar.update("upload", 0.0);
  client::UploadOptions uo;
  uo.file_name = job.input;
  const v1::UploadMeshResponse up = c.upload_mesh(session.id(), file_bytes(job.input), uo);
  bar.update("control_space", 0.0);
  c.build_control_space(
      session.id(), job.method == "ave" ? v1::BUILD_METHOD_AVERAGE : v1::BUILD_METHOD_INTERSECTION,
      job.reuse == "012"  ? v1::REUSE_MODE_TWO_RINGS
      : job.reuse == "01" ? v1::REUSE_MODE_FIRST_RING
                          : v1::REUSE_MODE_FACE_ONLY);
  v1::RemeshOptions ro;
  ro.set_result_format(v1::MESH_FORMAT_DRACO);
  ro.set_max_iterations(p.remesh.max_passes);
  std::string mesh_bytes;
  v1::QualityReport report;
  c.remesh(session.id(), ro, [&](const v1::RemeshEvent& e) {
    if (e.has_progress()) bar.update(e.progress().stage(), e.progress().fraction());
    if (e.has_mesh_chunk()) {
      if (e.mesh_chunk().offset() != mesh_bytes.size()) {
        throw std::runtime_error("the result stream skipped or repeated bytes");
      }
      mesh_bytes += e.mesh_chunk().data();
    }
    if (e.has_report()) report = e.report();
  });
  bar.finish();
  c.close_session(session.id());
  const PolygonSoup result = read_mesh_bytes(mesh_bytes, MeshFormat::kDraco, "Remesh result");
  write_mesh_file(job.output, result);
  std::printf(
      "remeshed %s via %s: %llu vertices, %llu faces -> %zu vertices, %zu triangles -> %s\n",
      job.input.c_str(), job.server.c_str(),
      static_cast<unsigned long long>(up.summary().vertices()),
      static_cast<unsigned long long>(up.summary().faces()), result.num_points(),
      result.num_faces(), job.output.c_str());
  if (!job.quiet) {
    std::printf(
        "  %.1f %% of edges in [1/sqrt2, sqrt2], min angle %.2f deg, %.3f s on the server\n",
        100.0 * report.edges_in_unit_range(), report.min_angle_degrees(), report.seconds());
  }
  // The server's full report says whether the result kept the tolerance asked for.
  const nlohmann::json full = nlohmann::json::parse(report.json(), nullptr, false);
  if (full.is_object() && full.contains("hausdorff")) {
    const nlohmann::json& h = full["hausdorff"];
    const auto number = [&](const char* key) {
      return h.contains(key) && h[key].is_number() ? h[key].get<double>() : 0.0;
    };
    const bool not_kept = h.contains("within_requested") && h["within_requested"].is_boolean() &&
                          !h["within_requested"].get<bool>();
    if (not_kept) warn_tolerance_not_kept(number("max"), number("requested"));
  }
  if (!job.report.empty()) {
    std::ofstream file(job.report);
    file << report.json() << '\n';
    if (!file) throw std::runtime_error(job.report + ": cannot write the report");
  }
  return 0;
}

}  // namespace

int run_remote_remesh(const RemoteRemeshJob& job) {
  try {
    return run_job(job);
  } catch (const client::RpcError& e) {
    std::fprintf(stderr, "acsmesh: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace acsmesh::cli
