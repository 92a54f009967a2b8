// acsmesh_fuzz_seeds OUT_DIR MESH...: writes the seed corpora of the fuzz targets from real
// meshes, with the project's own writers (so seeds follow the formats exactly as we write them):
//   OUT/<format>/NAME*.<ext>       every mesh in every reader format and Draco variant
//   OUT/control_space/NAME*.acs    small control spaces built from the mesh's curvature
//   OUT/service/NAME*.bin          call sequences for service_requests_fuzzer (its input format)
// fuzz/make_corpus.sh runs it on small files of tests/data.
#include <OpenMesh/Core/System/omstream.hh>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "acsmesh/control_space_io.hpp"
#include "acsmesh/cube_mesh_generator.hpp"
#include "acsmesh/draco_codec.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/mesh_types.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/source_generation.hpp"
#include "acsmesh/v1/remesher.pb.h"
#include "service_fuzz_ops.hpp"

namespace fs = std::filesystem;
using namespace acsmesh;

namespace {

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

void mesh_seeds(const fs::path& out, const std::string& name, const PolygonSoup& soup) {
  WriteOptions bin, ascii;
  ascii.binary = false;
  write(out / "obj" / (name + ".obj"), write_mesh_bytes(soup, MeshFormat::kObj));
  write(out / "off" / (name + ".off"), write_mesh_bytes(soup, MeshFormat::kOff));
  write(out / "ply" / (name + "_bin.ply"), write_mesh_bytes(soup, MeshFormat::kPly, bin));
  write(out / "ply" / (name + "_ascii.ply"), write_mesh_bytes(soup, MeshFormat::kPly, ascii));
  write(out / "stl" / (name + "_bin.stl"), write_mesh_bytes(soup, MeshFormat::kStl, bin));
  write(out / "stl" / (name + "_ascii.stl"), write_mesh_bytes(soup, MeshFormat::kStl, ascii));
  WriteOptions q = bin, tri = bin, fast = bin;
  q.draco_position_bits = 11;
  tri.draco_preserve_polygons = false;
  fast.draco_speed = 10;
  fast.draco_position_bits = 14;
  write(out / "draco" / (name + "_lossless.drc"), encode_draco(soup, bin));
  write(out / "draco" / (name + "_q11.drc"), encode_draco(soup, q));
  write(out / "draco" / (name + "_triangles.drc"), encode_draco(soup, tri));
  write(out / "draco" / (name + "_speed10.drc"), encode_draco(soup, fast));
}

void control_space_seeds(const fs::path& out, const std::string& name, const PolygonSoup& soup) {
  const PreparedMesh prepared = prepare_mesh(soup);
  const Eigen::AlignedBox3d box = bounding_box(prepared.mesh);
  // Coarse spaces (few roots, shallow trees) keep the seeds at a few KB.
  for (const auto& [suffix, roots, depth] :
       {std::tuple{"_flat", 1, 0}, std::tuple{"_roots8", 8, 2}, std::tuple{"_deep", 2, 4}}) {
    ControlSpaceParameters p;
    p.h_min = 1e-3 * prepared.diagonal;
    p.h_max = 0.5 * prepared.diagonal;
    p.root_cells = roots;
    p.max_depth = depth;
    OctreeControlSpace cs(box, p);
    if (depth > 0) {
      SourceGenerationOptions o = SourceGenerationOptions::for_diagonal(prepared.diagonal);
      o.threads = 1;
      cs.build(generate_mesh_sources(prepared, o).sources, BuildMethod::kIntersection);
    }
    const std::vector<std::uint8_t> b = serialize_control_space(cs);
    write(out / "control_space" / (name + suffix + ".acs"),
          std::string(reinterpret_cast<const char*>(b.data()), b.size()));
  }
}

// Service input: repeated {op u8, length u16 LE, payload} (see service_requests_fuzzer.cpp).
using Op = acsmesh::fuzz::ServiceOp;
using namespace acsmesh::fuzz;  // the op names

void add_call(std::string& s, Op op, const std::string& payload) {
  if (payload.size() > 0xffff) return;
  s += static_cast<char>(op);
  s += static_cast<char>(payload.size() & 0xff);
  s += static_cast<char>(payload.size() >> 8);
  s += payload;
}

void service_seeds(const fs::path& out, const std::string& name, const PolygonSoup& soup) {
  const std::string drc = encode_draco(soup);
  if (drc.size() > 60000) return;
  v1::CreateSessionRequest create;
  create.mutable_parameters()->set_h_min_relative(0.02);  // coarse: a fast Remesh
  create.mutable_parameters()->set_h_max_relative(0.3);
  const std::string upload = std::string(1, static_cast<char>(v1::MESH_FORMAT_DRACO)) + drc;
  v1::QueryMetricRequest query;
  for (double v : {0.0, 0.0, 0.0, 0.1, 0.2, 0.3}) query.add_points(v);
  query.set_include_frames(true);
  v1::AddMetricSourcesRequest add;
  for (double v : {0.0, 0.0, 0.0}) add.mutable_sources()->add_points(v);
  for (double v : {0.01, 0.0, 0.0, 0.01, 0.0, 0.01}) add.mutable_sources()->add_tensors(v);
  v1::SetParametersRequest set;
  set.mutable_parameters()->set_gradation(1.5);
  set.mutable_update_mask()->add_paths("gradation");
  v1::DownloadMeshRequest download;
  download.set_which(v1::MESH_KIND_RESULT);
  download.set_format(v1::MESH_FORMAT_PLY);
  v1::ExportControlSpaceRequest export_cs;
  export_cs.set_format(v1::CONTROL_SPACE_FORMAT_BINARY);

  std::string session;  // create, upload, build, query, add, set, rebuild, export
  add_call(session, kCreateSession, create.SerializeAsString());
  add_call(session, kUploadMesh, upload);
  add_call(session, kGetSession, "");
  add_call(session, kBuildControlSpace, "");
  add_call(session, kQueryMetric, query.SerializeAsString());
  add_call(session, kAddMetricSources, add.SerializeAsString());
  add_call(session, kSetParameters, set.SerializeAsString());
  add_call(session, kBuildControlSpace, "");
  add_call(session, kExportControlSpace, export_cs.SerializeAsString());
  add_call(session, kListSessions, "");
  add_call(session, kCloseSession, "");
  write(out / "service" / (name + "_session.bin"), session);

  v1::RemeshRequest remesh;
  remesh.mutable_options()->set_max_iterations(2);
  remesh.mutable_options()->set_result_format(v1::MESH_FORMAT_OBJ);

  std::string full;  // remesh, then download the result, the input and the field
  add_call(full, kCreateSession, create.SerializeAsString());
  add_call(full, kUploadMesh, upload);
  add_call(full, kBuildControlSpace, "");
  add_call(full, kRemesh, remesh.SerializeAsString());
  add_call(full, kDownloadMesh, download.SerializeAsString());
  download.set_which(v1::MESH_KIND_INPUT);
  download.set_format(v1::MESH_FORMAT_STL);
  add_call(full, kDownloadMesh, download.SerializeAsString());
  export_cs.set_format(v1::CONTROL_SPACE_FORMAT_VTK);
  add_call(full, kExportControlSpace, export_cs.SerializeAsString());
  write(out / "service" / (name + "_download.bin"), full);

  std::string stream;  // a raw upload stream: header (no CRC) then data
  v1::UploadMeshRequest first;
  first.mutable_header()->set_format(v1::MESH_FORMAT_OFF);
  const std::string off = write_mesh_bytes(soup, MeshFormat::kOff);
  first.mutable_header()->set_total_size(off.size());
  first.set_data(off.substr(0, off.size() / 2));
  v1::UploadMeshRequest second;
  second.set_data(off.substr(off.size() / 2));
  std::string msgs;
  add_call(msgs, kCreateSession, first.SerializeAsString());  // u16-prefixed messages
  add_call(msgs, kCreateSession, second.SerializeAsString());
  add_call(stream, kCreateSession, "");
  add_call(stream, kUploadStream, msgs);
  write(out / "service" / (name + "_stream.bin"), stream);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR MESH...\n", argv[0]);
    return 2;
  }
  omerr().disable();
  const fs::path out = argv[1];
  std::vector<std::pair<std::string, PolygonSoup>> meshes;
  CubeMeshOptions small;
  small.cells = 2;
  meshes.emplace_back("cube2", generate_cube_mesh(small));
  for (int i = 2; i < argc; ++i) {
    meshes.emplace_back(fs::path(argv[i]).stem().string(), read_mesh_file(argv[i]));
  }
  for (const auto& [name, soup] : meshes) {
    mesh_seeds(out, name, soup);
    control_space_seeds(out, name, soup);
    service_seeds(out, name, soup);
  }
  std::printf("seeds for %zu meshes in %s\n", meshes.size(), out.c_str());
  return 0;
}
