// libFuzzer target: the server's request handling, in-process (no network). One input is a
// sequence of calls on a fresh RemesherService (SessionStore, no tokens, small limits):
//   repeated { op: u8, length: u16 little-endian, payload: length bytes }
// op picks the RPC (kOps below); the payload is that RPC's serialized request, parsed with
// ParseFromArray (unparseable payloads are sent as empty requests). Unary RPCs call the
// handlers directly with a grpc::ServerContext; streaming RPCs go through an in-process channel
// of a grpc::Server with no listening port. An empty session_id is replaced by the session the
// last CreateSession made, so that deeper states (mesh, control space, result) are reachable.
// kUploadMesh's payload is one format byte and the mesh bytes: the harness adds the header with
// the right size and CRC-32 (which the fuzzer could not guess); kUploadStream sends fuzzed
// UploadMeshRequest messages (each u16-length-prefixed) as they are, header included.
#include <grpcpp/grpcpp.h>
#include <zlib.h>

#include <OpenMesh/Core/System/omstream.hh>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "acsmesh/v1/remesher.grpc.pb.h"
#include "call_log.hpp"
#include "remesher_service.hpp"
#include "server_config.hpp"
#include "service_fuzz_ops.hpp"
#include "session_store.hpp"

namespace {

namespace v1 = acsmesh::v1;
using acsmesh::server::RemesherService;
using acsmesh::server::ServerConfig;
using acsmesh::server::SessionLimits;
using acsmesh::server::SessionStore;

using Op = acsmesh::fuzz::ServiceOp;
using namespace acsmesh::fuzz;  // the op names

constexpr int kMaxCallsPerInput = 12;
// Each Remesh may run to its 1 s deadline (and a little past it, to the engine's next progress
// point); two per input keep an input well inside libFuzzer's 10 s timeout.
constexpr int kMaxRemeshesPerInput = 2;

ServerConfig fuzz_config() {
  ServerConfig c;
  c.max_sessions = 4;
  c.max_upload_bytes = 64 * 1024;
  c.max_mesh_faces = 2000;
  c.memory_budget = std::size_t{64} << 20;
  c.max_query_points = 64;
  c.max_sources_per_call = 64;
  c.engine_threads = 1;
  // The default 2x100k samples of the quality report take ~3 s per Remesh under ASan, whatever
  // the mesh; 2000 keep a Remesh of the seeds' meshes well inside its deadline.
  c.quality_samples = 2000;
  return c;
}

// Process-wide: the logger can be set up once, and the in-process server is costly to start.
struct Harness {
  ServerConfig config = fuzz_config();
  SessionStore store{SessionLimits{config.max_sessions, config.memory_budget,
                                   std::chrono::seconds(config.session_ttl_seconds)}};
  RemesherService service{config, store, std::nullopt};
  std::unique_ptr<grpc::Server> server;
  std::unique_ptr<v1::Remesher::Stub> stub;

  Harness() {
    grpc::ServerBuilder builder;  // no listening port: in-process channel only
    builder.RegisterService(&service);
    server = builder.BuildAndStart();
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(-1);
    stub = v1::Remesher::NewStub(server->InProcessChannel(args));
  }

  // Closes what an input left, so inputs do not depend on each other.
  void reset() {
    for (const auto& s : store.list("")) store.close(s->id, "");
  }
};

Harness* g_harness = nullptr;

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  bool next(std::uint8_t& op, std::string_view& payload) {
    if (n < 3) return false;
    op = p[0];
    std::size_t len = p[1] | (std::size_t{p[2]} << 8);
    p += 3;
    n -= 3;
    if (len > n) len = n;
    payload = std::string_view(reinterpret_cast<const char*>(p), len);
    p += len;
    n -= len;
    return true;
  }
};

template <class M>
M parse(std::string_view payload) {
  M m;
  if (!m.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) m.Clear();
  return m;
}

template <class M>
void default_session(M& m, const std::string& current) {
  if (m.session_id().empty()) m.set_session_id(current);
}

std::unique_ptr<grpc::ClientContext> client_context(int deadline_ms) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(deadline_ms));
  return ctx;
}

template <class Stream, class Event>
void drain(Stream& stream, Event& event) {
  while (stream->Read(&event)) {
  }
  (void)stream->Finish();
}

void upload(Harness& h, std::string_view payload, const std::string& session) {
  auto ctx = client_context(2000);
  v1::UploadMeshResponse resp;
  auto writer = h.stub->UploadMesh(ctx.get(), &resp);
  v1::UploadMeshRequest first;
  v1::UploadHeader* header = first.mutable_header();
  header->set_session_id(session);
  std::string_view bytes = payload;
  if (!bytes.empty()) {
    header->set_format(static_cast<v1::MeshFormat>(bytes[0] % 6));  // 0..5: every format
    bytes.remove_prefix(1);
  }
  header->set_total_size(bytes.size());
  header->set_crc32(static_cast<std::uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size()))));
  // Three chunks at most, so that reassembly across messages is exercised.
  const std::size_t piece = bytes.size() / 3 + 1;
  first.set_data(std::string(bytes.substr(0, piece)));
  bool ok = writer->Write(first);
  for (std::size_t at = piece; ok && at < bytes.size(); at += piece) {
    v1::UploadMeshRequest m;
    m.set_data(std::string(bytes.substr(at, piece)));
    ok = writer->Write(m);
  }
  writer->WritesDone();
  (void)writer->Finish();
}

void upload_stream(Harness& h, std::string_view payload, const std::string& session) {
  auto ctx = client_context(2000);
  v1::UploadMeshResponse resp;
  auto writer = h.stub->UploadMesh(ctx.get(), &resp);
  Reader r{reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size()};
  std::uint8_t tag;
  std::string_view msg;
  bool first = true;
  while (r.next(tag, msg)) {
    auto m = parse<v1::UploadMeshRequest>(msg);
    if (first && m.has_header() && m.header().session_id().empty()) {
      m.mutable_header()->set_session_id(session);
    }
    first = false;
    if (!writer->Write(m)) break;
  }
  writer->WritesDone();
  (void)writer->Finish();
}

void call(Harness& h, std::uint8_t op, std::string_view payload, std::string& current,
          int& remeshes_left) {
  RemesherService& s = h.service;
  grpc::ServerContext ctx;
  switch (static_cast<Op>(op % kOps)) {
    case kCreateSession: {
      const auto req = parse<v1::CreateSessionRequest>(payload);
      v1::Session resp;
      if (s.CreateSession(&ctx, &req, &resp).ok()) current = resp.id();
      break;
    }
    case kGetSession: {
      auto req = parse<v1::GetSessionRequest>(payload);
      default_session(req, current);
      v1::Session resp;
      (void)s.GetSession(&ctx, &req, &resp);
      break;
    }
    case kCloseSession: {
      auto req = parse<v1::CloseSessionRequest>(payload);
      default_session(req, current);
      v1::CloseSessionResponse resp;
      (void)s.CloseSession(&ctx, &req, &resp);
      break;
    }
    case kListSessions: {
      const auto req = parse<v1::ListSessionsRequest>(payload);
      v1::ListSessionsResponse resp;
      (void)s.ListSessions(&ctx, &req, &resp);
      break;
    }
    case kUploadMesh:
      upload(h, payload, current);
      break;
    case kUploadStream:
      upload_stream(h, payload, current);
      break;
    case kSetParameters: {
      auto req = parse<v1::SetParametersRequest>(payload);
      default_session(req, current);
      v1::SetParametersResponse resp;
      (void)s.SetParameters(&ctx, &req, &resp);
      break;
    }
    case kBuildControlSpace: {
      auto req = parse<v1::BuildControlSpaceRequest>(payload);
      default_session(req, current);
      v1::BuildControlSpaceResponse resp;
      (void)s.BuildControlSpace(&ctx, &req, &resp);
      break;
    }
    case kAddMetricSources: {
      auto req = parse<v1::AddMetricSourcesRequest>(payload);
      default_session(req, current);
      v1::AddMetricSourcesResponse resp;
      (void)s.AddMetricSources(&ctx, &req, &resp);
      break;
    }
    case kQueryMetric: {
      auto req = parse<v1::QueryMetricRequest>(payload);
      default_session(req, current);
      v1::QueryMetricResponse resp;
      (void)s.QueryMetric(&ctx, &req, &resp);
      break;
    }
    case kRemesh: {
      if (remeshes_left-- <= 0) break;
      auto req = parse<v1::RemeshRequest>(payload);
      default_session(req, current);
      // The deadline bounds a run with extreme sizes the way a real client's would.
      auto cctx = client_context(1000);
      auto stream = h.stub->Remesh(cctx.get(), req);
      v1::RemeshEvent e;
      drain(stream, e);
      break;
    }
    case kDownloadMesh: {
      auto req = parse<v1::DownloadMeshRequest>(payload);
      default_session(req, current);
      auto cctx = client_context(2000);
      auto stream = h.stub->DownloadMesh(cctx.get(), req);
      v1::DataChunk c;
      drain(stream, c);
      break;
    }
    case kExportControlSpace: {
      auto req = parse<v1::ExportControlSpaceRequest>(payload);
      default_session(req, current);
      auto cctx = client_context(2000);
      auto stream = h.stub->ExportControlSpace(cctx.get(), req);
      v1::DataChunk c;
      drain(stream, c);
      break;
    }
    case kOps:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  omerr().disable();
  omlog().disable();
  // JSON call lines: they are built (and must not throw) even when nothing is printed.
  acsmesh::server::init_logging("off", "json");
  g_harness = new Harness();  // never destroyed: the server outlives every input
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 128 * 1024) return -1;
  Harness& h = *g_harness;
  Reader r{data, size};
  std::string current;
  std::uint8_t op;
  std::string_view payload;
  int remeshes_left = kMaxRemeshesPerInput;
  for (int i = 0; i < kMaxCallsPerInput && r.next(op, payload); ++i) {
    call(h, op, payload, current, remeshes_left);
  }
  h.reset();
  return 0;
}
