#include "remesher_service.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <new>
#include <span>
#include <string_view>

#include "acsmesh/control_space_io.hpp"
#include "acsmesh/input_error.hpp"
#include "acsmesh/mesh_io.hpp"
#include "acsmesh/remesh_pipeline.hpp"
#include "acsmesh/source_generation.hpp"
#include "client_text.hpp"
#include "service_error.hpp"
#include "wire_crc32.hpp"
#include "session_checkpoint.hpp"

namespace acsmesh::server {

namespace {

using grpc::StatusCode;

// Draco's encoder allocates about 4 · 2^bits bytes to quantize positions, whatever the mesh
// (measured: 24 bits +64 MiB, 27 bits +500 MiB, 30 bits +4 GiB). 20 bits (10^-6 of the box,
// +4 MiB) is the most a call may ask; 0 stays lossless float32.
constexpr int kMaxDracoPositionBits = 20;

[[noreturn]] void fail(StatusCode code, const std::string& message) {
  throw ServiceError(code, message);
}

void set_timestamp(google::protobuf::Timestamp* ts, Clock::time_point t) {
  const std::int64_t ms = to_ms(t);
  ts->set_seconds(ms / 1000);
  ts->set_nanos(static_cast<std::int32_t>((ms % 1000) * 1'000'000));
}

std::optional<MeshFormat> engine_format(v1::MeshFormat f) {
  switch (f) {
    case v1::MESH_FORMAT_DRACO: return MeshFormat::kDraco;
    case v1::MESH_FORMAT_OBJ: return MeshFormat::kObj;
    case v1::MESH_FORMAT_PLY: return MeshFormat::kPly;
    case v1::MESH_FORMAT_OFF: return MeshFormat::kOff;
    case v1::MESH_FORMAT_STL: return MeshFormat::kStl;
    default: return std::nullopt;
  }
}

v1::MeshFormat wire_format(MeshFormat f) {
  switch (f) {
    case MeshFormat::kDraco: return v1::MESH_FORMAT_DRACO;
    case MeshFormat::kObj: return v1::MESH_FORMAT_OBJ;
    case MeshFormat::kPly: return v1::MESH_FORMAT_PLY;
    case MeshFormat::kOff: return v1::MESH_FORMAT_OFF;
    case MeshFormat::kStl: return v1::MESH_FORMAT_STL;
  }
  return v1::MESH_FORMAT_UNSPECIFIED;
}

void check_not_cancelled(const grpc::ServerContext* ctx, const char* stage) {
  if (ctx->IsCancelled()) {
    fail(StatusCode::CANCELLED, fmt::format("call cancelled or past its deadline ({})", stage));
  }
}

// Range checks of explicitly set parameters (zeros mean defaults); the engine validates the
// effective values again once the mesh diagonal is known.
void validate_parameters(const v1::SessionParameters& p) {
  auto bad = [](const char* field, double v, const char* rule) {
    fail(StatusCode::INVALID_ARGUMENT,
         fmt::format("parameters.{} = {} is invalid: {} (0 = default)", field, v, rule));
  };
  const std::pair<const char*, double> all[] = {{"h_min", p.h_min()},
                                                {"h_max", p.h_max()},
                                                {"curvature_ratio", p.curvature_ratio()},
                                                {"max_anisotropy", p.max_anisotropy()},
                                                {"gradation", p.gradation()},
                                                {"chord_tolerance", p.chord_tolerance()},
                                                {"h_min_relative", p.h_min_relative()},
                                                {"h_max_relative", p.h_max_relative()},
                                                {"chord_tolerance_relative",
                                                 p.chord_tolerance_relative()}};
  for (const auto& [field, v] : all) {
    if (!std::isfinite(v) || v < 0) bad(field, v, "must be finite and >= 0");
  }
  if (p.h_min() > 0 && p.h_max() > 0 && p.h_min() > p.h_max()) {
    fail(StatusCode::INVALID_ARGUMENT,
         fmt::format("parameters.h_min = {} exceeds parameters.h_max = {}", p.h_min(), p.h_max()));
  }
  if (p.max_anisotropy() != 0 && p.max_anisotropy() < 1) bad("max_anisotropy", p.max_anisotropy(), "must be >= 1");
  if (p.gradation() != 0 && p.gradation() <= 1) bad("gradation", p.gradation(), "must be > 1");
  if (!v1::BuildMethod_IsValid(p.method())) bad("method", p.method(), "unknown enum value");
  if (!v1::ReuseMode_IsValid(p.reuse())) bad("reuse", p.reuse(), "unknown enum value");
}

struct EngineOptions {
  SourceGenerationOptions sources;
  ControlSpaceParameters control_space;
};

EngineOptions engine_options(const v1::SessionParameters& p, double diagonal, int threads) {
  EngineOptions o{SourceGenerationOptions::for_diagonal(diagonal), {}};
  CurvatureSizing& s = o.sources.sizing;
  if (p.h_min() > 0) {
    s.h_min = p.h_min();
  } else if (p.h_min_relative() > 0) {
    s.h_min = p.h_min_relative() * diagonal;
  }
  if (p.h_max() > 0) {
    s.h_max = p.h_max();
  } else if (p.h_max_relative() > 0) {
    s.h_max = p.h_max_relative() * diagonal;
  }
  if (p.max_anisotropy() > 0) s.gamma_a = p.max_anisotropy();
  s.chord_tolerance = p.chord_tolerance() > 0 ? p.chord_tolerance()
                                              : p.chord_tolerance_relative() * diagonal;
  // As the CLI: with a tolerance and no γc, the tolerance drives the sizes.
  if (p.curvature_ratio() > 0) {
    s.gamma_c = p.curvature_ratio();
  } else if (s.chord_tolerance > 0) {
    s.gamma_c = kHausdorffModeCurvatureRatio;
  }
  o.sources.threads = threads;
  o.control_space.h_min = s.h_min;
  o.control_space.h_max = s.h_max;
  if (p.gradation() > 0) o.control_space.beta = p.gradation();
  validate(o.sources);  // InputError naming the parameter
  o.control_space.validate();
  return o;
}

ReuseMode engine_reuse(v1::ReuseMode r) {
  switch (r) {
    case v1::REUSE_MODE_FIRST_RING: return ReuseMode::kFirstRing;
    case v1::REUSE_MODE_TWO_RINGS: return ReuseMode::kTwoRings;
    default: return ReuseMode::kFaceOnly;
  }
}

void fill_session(const Session& s, const SessionStore& store, v1::Session* out) {
  const SessionState& st = s.state;
  out->set_id(s.id);
  set_timestamp(out->mutable_created(), s.created);
  set_timestamp(out->mutable_expires(), store.expiry_of(s));
  *out->mutable_parameters() = st.parameters;
  out->set_has_mesh(st.mesh != nullptr);
  out->set_has_control_space(st.control_space != nullptr);
  out->set_control_space_stale(st.control_space_stale);
  out->set_has_result(st.result.has_value());
  out->set_mesh_version(st.mesh_version);
  out->set_control_space_version(st.control_space_version);
  out->set_result_version(st.result_version);
  out->set_memory_bytes(s.memory_bytes.load());
  out->set_mesh_vertices(st.mesh ? st.mesh->mesh.n_vertices() : 0);
  out->set_mesh_faces(st.mesh ? st.mesh->mesh.n_faces() : 0);
}

void fill_summary(const MeshSummary& m, v1::MeshSummary* out) {
  out->set_vertices(m.vertices);
  out->set_faces(m.faces);
  for (const auto& [degree, count] : m.faces_by_degree) (*out->mutable_faces_by_degree())[degree] = count;
  out->set_edges(m.edges);
  out->set_components(m.components);
  out->set_boundary_loops(m.boundary_loops);
  out->set_boundary_edges(m.boundary_edges);
  out->set_sharp_edges(m.sharp_edges);
  out->set_non_manifold_edges(m.non_manifold_edges);
  out->set_corners(m.corners);
  for (long g : m.closed_component_genus) out->add_closed_component_genus(g);
  for (int a = 0; a < 3; ++a) {
    out->add_bbox_min(m.bbox_min[a]);
    out->add_bbox_max(m.bbox_max[a]);
  }
  out->set_diagonal(m.diagonal);
  out->set_json(to_json(m, -1));
}

std::size_t session_memory(const SessionState& st) { return memory_estimate(st); }

// Streams bytes as DataChunks of at most kMaxChunkBytes (the first carries size and CRC-32),
// each handed to write, which returns false once the client has gone away.
template <class WriteChunk>
void stream_chunks(grpc::ServerContext* ctx, std::string_view bytes, v1::MeshFormat format,
                   CallRecord& rec, WriteChunk&& write) {
  const std::uint32_t crc = crc32_update(0, bytes);
  std::size_t offset = 0;
  do {
    check_not_cancelled(ctx, "sending");
    const std::size_t n = std::min(kMaxChunkBytes, bytes.size() - offset);
    v1::DataChunk chunk;
    chunk.set_offset(offset);
    chunk.set_data(bytes.data() + offset, n);
    if (offset == 0) {
      chunk.set_total_size(bytes.size());
      chunk.set_crc32(crc);
      chunk.set_format(format);
    }
    if (!write(std::move(chunk))) {
      fail(StatusCode::CANCELLED, "the client went away during the download");
    }
    offset += n;
    rec.bytes_out += n;
  } while (offset < bytes.size());
}

void send_chunks(grpc::ServerContext* ctx, grpc::ServerWriter<v1::DataChunk>* writer,
                 std::string_view bytes, v1::MeshFormat format, CallRecord& rec) {
  stream_chunks(ctx, bytes, format, rec,
                [&](v1::DataChunk&& chunk) { return writer->Write(chunk); });
}

// The result of Remesh: the same chunks, each wrapped as a RemeshEvent.
void send_remesh_chunks(grpc::ServerContext* ctx, grpc::ServerWriter<v1::RemeshEvent>* writer,
                        std::string_view bytes, v1::MeshFormat format, CallRecord& rec) {
  stream_chunks(ctx, bytes, format, rec, [&](v1::DataChunk&& chunk) {
    v1::RemeshEvent e;
    *e.mutable_mesh_chunk() = std::move(chunk);
    return writer->Write(e);
  });
}

// FAILED_PRECONDITION unless the session has a control space; with current, also unless it is
// up to date with the parameters.
void require_control_space(const SessionState& st, bool current) {
  if (!st.control_space) {
    fail(StatusCode::FAILED_PRECONDITION,
         "the session has no control space: call BuildControlSpace first");
  }
  if (current && st.control_space_stale) {
    fail(StatusCode::FAILED_PRECONDITION,
         "the control space is stale after SetParameters: call BuildControlSpace again");
  }
}

// The pipeline parameters of a session, with the same effective sizes as engine_options so
// that Remesh works in the metric BuildControlSpace used.
PipelineParameters pipeline_parameters(const v1::SessionParameters& sp, double diagonal,
                                       int threads) {
  const EngineOptions o = engine_options(sp, diagonal, threads);
  PipelineParameters p;
  p.h_min = o.sources.sizing.h_min / diagonal;
  p.h_max = o.sources.sizing.h_max / diagonal;
  p.curvature_ratio = o.sources.sizing.gamma_c;
  p.max_anisotropy = o.sources.sizing.gamma_a;
  p.gradation = o.control_space.beta;
  p.hausdorff = o.sources.sizing.chord_tolerance / diagonal;
  p.threads = threads;
  return p;
}

Eigen::Matrix3d upper_to_matrix(const double* t) {
  Eigen::Matrix3d m;
  m << t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5];
  return m;
}

std::vector<MetricSource> unpack_sources(const v1::MetricSources& in, std::size_t cap) {
  const auto& pts = in.points();
  if (pts.empty()) fail(StatusCode::INVALID_ARGUMENT, "sources.points is empty: no source to add");
  if (pts.size() % 3 != 0) {
    fail(StatusCode::INVALID_ARGUMENT,
         fmt::format("sources.points has {} numbers; it needs 3 per source", pts.size()));
  }
  const std::size_t n = static_cast<std::size_t>(pts.size()) / 3;
  if (n > cap) {
    fail(StatusCode::RESOURCE_EXHAUSTED,
         fmt::format("{} sources in one call exceed the server's cap of {} "
                     "(--max-sources-per-call); split them into several calls",
                     n, cap));
  }
  const bool tensors = !in.tensors().empty();
  const bool frames = !in.sizes().empty() || !in.directions().empty();
  if (tensors == frames) {
    fail(StatusCode::INVALID_ARGUMENT,
         "give either sources.tensors or sources.sizes with sources.directions, not both or none");
  }
  auto expect = [n](const char* field, int size, std::size_t per) {
    if (static_cast<std::size_t>(size) != per * n) {
      fail(StatusCode::INVALID_ARGUMENT,
           fmt::format("sources.{} has {} numbers; {} sources need {} ({} each)", field, size, n,
                       per * n, per));
    }
  };
  if (tensors) {
    expect("tensors", in.tensors().size(), 6);
  } else {
    expect("sizes", in.sizes().size(), 3);
    expect("directions", in.directions().size(), 9);
  }
  std::vector<MetricSource> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    MetricSource& s = out[i];
    s.origin = SourceOrigin::kUser;
    s.position = Eigen::Vector3d(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]);
    if (!s.position.allFinite()) {
      fail(StatusCode::INVALID_ARGUMENT, fmt::format("source {}: point is NaN or infinite", i));
    }
    if (tensors) {
      const Eigen::Matrix3d t = upper_to_matrix(in.tensors().data() + 6 * i);
      if (const std::string why = spd_problem(t); !why.empty()) {
        fail(StatusCode::INVALID_ARGUMENT,
             fmt::format("source {}: sources.tensors is not a valid length form: {}", i, why));
      }
      s.metric = Metric::from_length_form(t);
    } else {
      const Eigen::Vector3d h(in.sizes(3 * i), in.sizes(3 * i + 1), in.sizes(3 * i + 2));
      Eigen::Matrix3d r;
      for (int c = 0; c < 3; ++c) {
        for (int a = 0; a < 3; ++a) r(a, c) = in.directions(static_cast<int>(9 * i) + 3 * c + a);
      }
      if (!h.allFinite() || h.minCoeff() <= 0) {
        fail(StatusCode::INVALID_ARGUMENT,
             fmt::format("source {}: sources.sizes must be finite and > 0", i));
      }
      if (!r.allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) {
        fail(StatusCode::INVALID_ARGUMENT,
             fmt::format("source {}: sources.directions are not orthonormal (tolerance 1e-6)", i));
      }
      s.metric = Metric::from_sizes(h, r);
    }
  }
  return out;
}

// CreateSession's x-session-id metadata: the id the client proposes, so that a proxy hashing
// on x-session-id sends the create and every later call of the session to the same replica.
// Empty when absent; INVALID_ARGUMENT unless 32 lowercase hex digits (the server's own form).
std::string proposed_session_id(const grpc::ServerContext* ctx) {
  const auto& md = ctx->client_metadata();
  auto it = md.find("x-session-id");
  if (it == md.end()) return {};
  const std::string id(it->second.data(), it->second.size());
  const bool hex = id.size() == 32 && id.find_first_not_of("0123456789abcdef") == std::string::npos;
  if (!hex) {
    fail(
        StatusCode::INVALID_ARGUMENT,
        "x-session-id metadata on CreateSession must be 32 lowercase hex digits (the proposed id)");
  }
  return id;
}

// The caller's session, locked for the rest of the call.
struct LockedSession {
  std::shared_ptr<Session> session;
  std::unique_lock<std::mutex> lock;
  CheckpointLease lease;  // with --state-dir: released before the session's mutex
  SessionCheckpoints* checkpoints = nullptr;
  SessionState& state() { return session->state; }
  // With --state-dir, makes the call's change durable before it returns OK.
  void commit() {
    if (checkpoints) checkpoints->save(*session);
  }
};

}  // namespace

RemesherService::RemesherService(const ServerConfig& config, SessionStore& store,
                                 std::optional<TokenTable> tokens,
                                 SessionCheckpoints* checkpoints)
    : config_(config), store_(store), tokens_(std::move(tokens)), checkpoints_(checkpoints) {}

std::string RemesherService::authenticate(const grpc::ServerContext* ctx) const {
  if (!tokens_) return "";  // authentication off: one anonymous owner
  const auto& md = ctx->client_metadata();
  auto it = md.find("authorization");
  if (it == md.end()) {
    fail(StatusCode::UNAUTHENTICATED, "missing 'authorization: Bearer <token>' metadata");
  }
  const std::string_view value(it->second.data(), it->second.size());
  constexpr std::string_view kPrefix = "Bearer ";
  if (value.substr(0, kPrefix.size()) != kPrefix) {
    fail(StatusCode::UNAUTHENTICATED, "the authorization metadata must be 'Bearer <token>'");
  }
  auto owner = tokens_->owner_of(value.substr(kPrefix.size()));
  if (!owner) fail(StatusCode::UNAUTHENTICATED, "the bearer token is not known to this server");
  return *owner;
}

template <class F>
grpc::Status RemesherService::run(const char* method, grpc::ServerContext* ctx, CallRecord& rec,
                                  F&& body) {
  rec.method = method;
  grpc::Status status;
  try {
    if (draining_) fail(StatusCode::UNAVAILABLE, "the server is shutting down; retry elsewhere");
    rec.owner = authenticate(ctx);
    // Proxies route on x-session-id: a mismatch with the request would split a session.
    const auto& md = ctx->client_metadata();
    if (auto it = md.find("x-session-id"); it != md.end() && !rec.session.empty() &&
                                           std::string_view(it->second.data(), it->second.size()) != rec.session) {
      fail(StatusCode::INVALID_ARGUMENT, "x-session-id metadata differs from the request's session_id");
    }
    auto find = [&]() {
      if (rec.session.empty()) fail(StatusCode::INVALID_ARGUMENT, "session_id is empty");
      LockedSession ls;
      ls.session = store_.find(rec.session, rec.owner);
      if (!ls.session && checkpoints_) ls.session = checkpoints_->load(store_, rec.session, rec.owner);
      if (ls.session) {
        ls.lock = std::unique_lock(ls.session->mutex);
        if (ls.session->closed) ls.session.reset();
      }
      if (!ls.session) {
        fail(StatusCode::NOT_FOUND,
             fmt::format("session '{}' not found (unknown, expired, closed or another token's); "
                         "create a new session and upload the mesh again",
                         client_text(rec.session)));
      }
      if (checkpoints_) {
        ls.lease = checkpoints_->begin_call(store_, *ls.session, ctx);
        ls.checkpoints = checkpoints_;
      }
      ls.session->last_used_ms = to_ms(Clock::now());
      return ls;
    };
    status = body(find);
  } catch (const ServiceError& e) {
    status = e.status();
  } catch (const InputError& e) {
    status = status_of(e);
  } catch (const std::bad_alloc&) {
    status = grpc::Status(StatusCode::RESOURCE_EXHAUSTED, "out of memory while serving the call");
  } catch (const std::exception& e) {
    status = grpc::Status(StatusCode::INTERNAL, std::string("internal error: ") + e.what());
  }
  rec.finish(status);
  return status;
}

grpc::Status RemesherService::CreateSession(grpc::ServerContext* ctx,
                                            const v1::CreateSessionRequest* req,
                                            v1::Session* resp) {
  CallRecord rec;
  return run("CreateSession", ctx, rec, [&](auto&&) {
    validate_parameters(req->parameters());
    auto s = store_.create(rec.owner, req->parameters(), proposed_session_id(ctx));
    rec.session = s->id;
    std::lock_guard lock(s->mutex);
    if (checkpoints_) {
      try {
        checkpoints_->create(*s, ctx);
      } catch (...) {
        store_.discard(*s);
        throw;
      }
    }
    fill_session(*s, store_, resp);
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::GetSession(grpc::ServerContext* ctx,
                                         const v1::GetSessionRequest* req, v1::Session* resp) {
  CallRecord rec;
  rec.session = req->session_id();
  return run("GetSession", ctx, rec, [&](auto&& find) {
    LockedSession ls = find();
    fill_session(*ls.session, store_, resp);
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::CloseSession(grpc::ServerContext* ctx,
                                           const v1::CloseSessionRequest* req,
                                           v1::CloseSessionResponse* resp) {
  CallRecord rec;
  rec.session = req->session_id();
  return run("CloseSession", ctx, rec, [&](auto&&) {
    auto freed = store_.close(req->session_id(), rec.owner);
    if (checkpoints_ && checkpoints_->remove(req->session_id(), rec.owner, freed.has_value())) {
      freed = freed.value_or(0);
    }
    if (!freed) {
      fail(StatusCode::NOT_FOUND,
           fmt::format("session '{}' not found (unknown, expired, closed or another token's)",
                       client_text(req->session_id())));
    }
    resp->set_freed_bytes(*freed);
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::ListSessions(grpc::ServerContext* ctx,
                                           const v1::ListSessionsRequest*,
                                           v1::ListSessionsResponse* resp) {
  CallRecord rec;
  return run("ListSessions", ctx, rec, [&](auto&&) {
    for (const auto& s : store_.list(rec.owner)) {
      std::lock_guard lock(s->mutex);
      if (!s->closed) fill_session(*s, store_, resp->add_sessions());
    }
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::UploadMesh(grpc::ServerContext* ctx,
                                         grpc::ServerReader<v1::UploadMeshRequest>* reader,
                                         v1::UploadMeshResponse* resp) {
  CallRecord rec;
  return run("UploadMesh", ctx, rec, [&](auto&& find) {
    v1::UploadMeshRequest msg;
    if (!reader->Read(&msg)) {
      fail(StatusCode::INVALID_ARGUMENT, "empty upload stream: the first message needs a header");
    }
    if (!msg.has_header()) {
      fail(StatusCode::FAILED_PRECONDITION,
           "the first UploadMesh message must carry the header (session_id, format, total_size, "
           "crc32)");
    }
    const v1::UploadHeader header = msg.header();
    rec.session = header.session_id();
    // The name reaches the readers' messages: bounded and printable (client_text.hpp).
    const std::string source =
        header.file_name().empty() ? "upload" : client_text(header.file_name(), 128);
    // run() checked x-session-id before the header was read; a proxy hashing on it would
    // route this stream away from the session's server, so check it here too.
    const auto& md = ctx->client_metadata();
    if (auto it = md.find("x-session-id");
        it != md.end() &&
        std::string_view(it->second.data(), it->second.size()) != header.session_id()) {
      fail(StatusCode::INVALID_ARGUMENT,
           "x-session-id metadata differs from the request's session_id (header.session_id)");
    }
    if (header.total_size() == 0) fail(StatusCode::INVALID_ARGUMENT, "header.total_size is 0");
    if (header.total_size() > config_.max_upload_bytes) {
      fail(StatusCode::RESOURCE_EXHAUSTED,
           fmt::format("header.total_size = {} bytes exceeds the server's upload cap of {} bytes "
                       "(--max-upload-bytes)",
                       header.total_size(), config_.max_upload_bytes));
    }
    if (!v1::MeshFormat_IsValid(header.format())) {
      fail(StatusCode::INVALID_ARGUMENT, fmt::format("header.format = {} is unknown", static_cast<int>(header.format())));
    }
    LockedSession ls = find();
    Session& s = *ls.session;
    // The upload buffer counts against the budget while it is held.
    const std::size_t before = s.memory_bytes.load();
    store_.charge(s, before + header.total_size());
    std::string bytes;
    bytes.reserve(header.total_size());
    std::uint32_t crc = 0;
    std::size_t index = 0;
    try {
      do {
        if (index > 0 && msg.has_header()) {
          fail(StatusCode::INVALID_ARGUMENT,
               fmt::format("message {} repeats the header; only the first may carry it", index));
        }
        if (msg.data().size() > kMaxChunkBytes) {
          fail(StatusCode::INVALID_ARGUMENT,
               fmt::format("message {} carries {} bytes; at most {} (1 MiB) per message", index,
                           msg.data().size(), kMaxChunkBytes));
        }
        if (bytes.size() + msg.data().size() > header.total_size()) {
          fail(StatusCode::INVALID_ARGUMENT,
               fmt::format("the upload exceeds header.total_size = {} bytes at message {}",
                           header.total_size(), index));
        }
        bytes += msg.data();
        crc = crc32_update(crc, msg.data());
        rec.bytes_in += msg.data().size();
        ++index;
        check_not_cancelled(ctx, "receiving");
      } while (reader->Read(&msg));
      // A client that cancels or goes away also ends the stream: say so, not "truncated".
      check_not_cancelled(ctx, "receiving");
      if (bytes.size() < header.total_size()) {
        fail(StatusCode::INVALID_ARGUMENT,
             fmt::format("truncated upload: the stream ended after {} of the {} declared bytes",
                         bytes.size(), header.total_size()));
      }
      if (crc != header.crc32()) {
        fail(StatusCode::DATA_LOSS,
             fmt::format("CRC-32 of the {} received bytes is {:08x}, header.crc32 says {:08x}; "
                         "upload again",
                         bytes.size(), crc, header.crc32()));
      }
      std::optional<MeshFormat> format = engine_format(header.format());
      if (!format) format = format_from_content(bytes);
      if (!format) {
        fail(StatusCode::INVALID_ARGUMENT,
             source + ": header.format is unspecified and the bytes are no known mesh format");
      }
      ReadLimits limits;
      limits.max_faces = config_.max_mesh_faces;
      limits.max_vertices = config_.max_mesh_faces;
      limits.max_bytes = config_.max_upload_bytes;
      PolygonSoup soup = read_mesh_bytes(bytes, *format, source, limits);
      if (checkpoints_) checkpoints_->stage_mesh(s, bytes, *format);
      std::string().swap(bytes);
      check_not_cancelled(ctx, "decoding");
      // Built in place (new T(f()) elides the move, which for an OpenMesh mesh is a copy).
      std::unique_ptr<const PreparedMesh> prepared(new PreparedMesh(prepare_mesh(std::move(soup))));
      MeshSummary summary = summarize(*prepared);
      SessionState next;
      next.parameters = ls.state().parameters;
      next.mesh = std::move(prepared);
      next.summary = summary;
      next.mesh_version = ls.state().mesh_version + 1;
      next.control_space_version = ls.state().control_space_version;
      next.result_version = ls.state().result_version;
      store_.charge(s, session_memory(next));
      ls.state() = std::move(next);
      ls.commit();
      fill_summary(summary, resp->mutable_summary());
      resp->set_mesh_version(ls.state().mesh_version);
      resp->set_received_bytes(rec.bytes_in);
      resp->set_format(wire_format(*format));
      return grpc::Status::OK;
    } catch (...) {
      store_.charge(s, session_memory(ls.state()));  // release the upload buffer
      throw;
    }
  });
}

grpc::Status RemesherService::SetParameters(grpc::ServerContext* ctx,
                                            const v1::SetParametersRequest* req,
                                            v1::SetParametersResponse* resp) {
  CallRecord rec;
  rec.session = req->session_id();
  return run("SetParameters", ctx, rec, [&](auto&& find) {
    if (req->update_mask().paths().empty()) {
      fail(StatusCode::INVALID_ARGUMENT, "update_mask is empty: name the parameters to change");
    }
    LockedSession ls = find();
    SessionState& st = ls.state();
    v1::SessionParameters next = st.parameters;
    const v1::SessionParameters& in = req->parameters();
    for (const std::string& path : req->update_mask().paths()) {
      if (path == "h_min") next.set_h_min(in.h_min());
      else if (path == "h_max") next.set_h_max(in.h_max());
      else if (path == "curvature_ratio") next.set_curvature_ratio(in.curvature_ratio());
      else if (path == "max_anisotropy") next.set_max_anisotropy(in.max_anisotropy());
      else if (path == "gradation") next.set_gradation(in.gradation());
      else if (path == "chord_tolerance") next.set_chord_tolerance(in.chord_tolerance());
      else if (path == "h_min_relative") next.set_h_min_relative(in.h_min_relative());
      else if (path == "h_max_relative") next.set_h_max_relative(in.h_max_relative());
      else if (path == "chord_tolerance_relative")
        next.set_chord_tolerance_relative(in.chord_tolerance_relative());
      else if (path == "method") next.set_method(in.method());
      else if (path == "reuse") next.set_reuse(in.reuse());
      else {
        fail(StatusCode::INVALID_ARGUMENT,
             fmt::format("update_mask path '{}' is not a SessionParameters field",
                         client_text(path)));
      }
    }
    validate_parameters(next);
    if (st.mesh) engine_options(next, st.mesh->diagonal, config_.engine_threads);
    const bool changed = next.SerializeAsString() != st.parameters.SerializeAsString();
    st.parameters = next;
    if (changed && st.control_space) st.control_space_stale = true;
    if (st.control_space_stale) resp->add_stale("control_space");
    if (changed && st.result) resp->add_stale("result");
    ls.commit();
    fill_session(*ls.session, store_, resp->mutable_session());
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::BuildControlSpace(grpc::ServerContext* ctx,
                                                const v1::BuildControlSpaceRequest* req,
                                                v1::BuildControlSpaceResponse* resp) {
  CallRecord rec;
  rec.session = req->session_id();
  return run("BuildControlSpace", ctx, rec, [&](auto&& find) {
    if (!v1::BuildMethod_IsValid(req->method()) || !v1::ReuseMode_IsValid(req->reuse())) {
      fail(StatusCode::INVALID_ARGUMENT, "method or reuse is an unknown enum value");
    }
    LockedSession ls = find();
    SessionState& st = ls.state();
    if (!st.mesh) fail(StatusCode::FAILED_PRECONDITION, "the session has no mesh: call UploadMesh first");
    v1::BuildMethod method = req->method() != v1::BUILD_METHOD_UNSPECIFIED ? req->method() : st.parameters.method();
    if (method == v1::BUILD_METHOD_UNSPECIFIED) method = v1::BUILD_METHOD_INTERSECTION;
    v1::ReuseMode reuse = req->reuse() != v1::REUSE_MODE_UNSPECIFIED ? req->reuse() : st.parameters.reuse();
    if (reuse == v1::REUSE_MODE_UNSPECIFIED) reuse = v1::REUSE_MODE_FACE_ONLY;
    PipelineParameters p =
        pipeline_parameters(st.parameters, st.mesh->diagonal, config_.engine_threads);
    p.method = method == v1::BUILD_METHOD_AVERAGE ? BuildMethod::kAverage
                                                  : BuildMethod::kIntersection;
    p.reuse = engine_reuse(reuse);
    BuiltControlSpace built = build_octree_control_space(*st.mesh, p);
    check_not_cancelled(ctx, "after the control space");
    std::unique_ptr<OctreeControlSpace> cs = std::move(built.space);
    const ControlSpaceStats cst = cs->stats();
    std::swap(st.control_space, cs);
    try {
      store_.charge(*ls.session, session_memory(st));
    } catch (...) {
      std::swap(st.control_space, cs);  // keep the previous state
      throw;
    }
    st.control_space_stale = false;
    ++st.control_space_version;
    ls.commit();
    v1::ControlSpaceStatistics* out = resp->mutable_statistics();
    out->set_face_sources(built.sources.face_sources);
    out->set_contour_sources(built.sources.contour_sources);
    out->set_fits(built.sources.fits);
    out->set_accepted_fits(built.sources.accepted_fits);
    out->set_leaves(cst.leaves);
    out->set_cells(cst.cells);
    out->set_nodes(cst.nodes);
    out->set_max_depth(cst.max_depth);
    out->set_bytes(cst.bytes);
    out->set_sources_seconds(built.sources.seconds);
    out->set_build_seconds(built.build_seconds);
    resp->set_control_space_version(st.control_space_version);
    resp->set_method(method);
    resp->set_reuse(reuse);
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::AddMetricSources(grpc::ServerContext* ctx,
                                               const v1::AddMetricSourcesRequest* req,
                                               v1::AddMetricSourcesResponse* resp) {
  CallRecord rec;
  rec.session = req->session_id();
  rec.bytes_in = req->ByteSizeLong();
  return run("AddMetricSources", ctx, rec, [&](auto&& find) {
    const std::vector<MetricSource> sources =
        unpack_sources(req->sources(), config_.max_sources_per_call);
    LockedSession ls = find();
    SessionState& st = ls.state();
    require_control_space(st, /*current=*/true);
    validate_sources(sources, st.control_space->box());
    // Refinement allocates before the budget can be charged: cap the cells at what the free
    // budget holds at the field's current bytes per cell (the charge below stays the exact check).
    const ControlSpaceStats before = st.control_space->stats();
    const std::size_t per_cell =
        std::max<std::size_t>(1, before.bytes / std::max<std::size_t>(1, before.cells));
    const std::size_t free_bytes = store_.limits().memory_budget -
                                   std::min(store_.limits().memory_budget, store_.memory_in_use());
    st.control_space->set_cell_limit(before.cells + free_bytes / per_cell);
    ControlSpaceUpdateReport r;
    try {
      r = st.control_space->update(sources, !req->skip_smoothing());
      st.control_space->set_cell_limit(0);
      ++st.control_space_version;
      store_.charge(*ls.session, session_memory(st));
    } catch (const InputError& e) {
      if (e.kind() != InputError::Kind::kTooLarge) throw;
      st.control_space.reset();  // partly refined: drop it (see below)
      store_.charge(*ls.session, session_memory(st));
      fail(StatusCode::RESOURCE_EXHAUSTED,
           "the sources would grow the control space past the memory budget (--memory-budget); "
           "the control space was dropped: call BuildControlSpace again and add fewer or coarser "
           "sources");
    } catch (const ServiceError&) {
      // The update cannot be undone cheaply; keeping it would leave memory the budget does not
      // count (and a "failed" call that changed the field). Drop the field instead.
      const std::size_t bytes = st.control_space->stats().bytes;
      st.control_space.reset();
      store_.charge(*ls.session, session_memory(st));
      fail(StatusCode::RESOURCE_EXHAUSTED,
           fmt::format("the sources grew the control space to {} bytes, past the memory budget "
                       "(--memory-budget); the control space was dropped: call "
                       "BuildControlSpace again and add fewer or coarser sources",
                       bytes));
    }
    ls.commit();  // outside the try: a failed checkpoint write is not a budget overflow
    resp->set_sources_added(r.sources);
    resp->set_nodes_changed(r.nodes_changed);
    resp->set_nodes_touched(r.nodes_touched);
    resp->set_leaves_split(r.leaves_split);
    resp->set_control_space_version(st.control_space_version);
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::QueryMetric(grpc::ServerContext* ctx,
                                          const v1::QueryMetricRequest* req,
                                          v1::QueryMetricResponse* resp) {
  CallRecord rec;
  rec.session = req->session_id();
  rec.bytes_in = req->ByteSizeLong();
  return run("QueryMetric", ctx, rec, [&](auto&& find) {
    const auto& pts = req->points();
    if (pts.empty() || pts.size() % 3 != 0) {
      fail(StatusCode::INVALID_ARGUMENT,
           fmt::format("points has {} numbers; it needs 3 per point and at least one point", pts.size()));
    }
    const std::size_t n = static_cast<std::size_t>(pts.size()) / 3;
    if (n > config_.max_query_points) {
      fail(StatusCode::RESOURCE_EXHAUSTED,
           fmt::format("{} points in one query exceed the server's cap of {} "
                       "(--max-query-points); send them in batches",
                       n, config_.max_query_points));
    }
    if (!v1::InterpolationMode_IsValid(req->interpolation())) {
      fail(StatusCode::INVALID_ARGUMENT, "interpolation is an unknown enum value");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!(std::isfinite(pts[3 * i]) && std::isfinite(pts[3 * i + 1]) && std::isfinite(pts[3 * i + 2]))) {
        fail(StatusCode::INVALID_ARGUMENT, fmt::format("point {} is NaN or infinite", i));
      }
    }
    LockedSession ls = find();
    SessionState& st = ls.state();
    require_control_space(st, /*current=*/false);
    const InterpolationMode mode = req->interpolation() == v1::INTERPOLATION_MODE_LOG_EUCLIDEAN
                                       ? InterpolationMode::kLogEuclidean
                                       : InterpolationMode::kLinear;
    // In chunks through buffers reused from chunk to chunk: one buffer of n metrics came fresh
    // from the kernel and faulting its pages cost a third of the call.
    constexpr std::size_t kChunk = std::size_t{1} << 16;
    std::vector<Eigen::Vector3d> p;
    std::vector<Metric> m;
    auto* t = resp->mutable_tensors();
    t->Reserve(static_cast<int>(6 * n));
    if (req->include_frames()) {
      resp->mutable_sizes()->Reserve(static_cast<int>(3 * n));
      resp->mutable_directions()->Reserve(static_cast<int>(9 * n));
    }
    for (std::size_t first = 0; first < n; first += kChunk) {
      const std::size_t count = std::min(kChunk, n - first);
      p.resize(count);
      m.resize(count);
      for (std::size_t i = 0; i < count; ++i) {
        const std::size_t k = 3 * (first + i);
        p[i] = Eigen::Vector3d(pts[k], pts[k + 1], pts[k + 2]);
      }
      st.control_space->metric_at(p, m, mode);
      for (const Metric& mi : m) {
        const Eigen::Matrix3d& lf = mi.length_form();
        for (double v : {lf(0, 0), lf(0, 1), lf(0, 2), lf(1, 1), lf(1, 2), lf(2, 2)}) t->AddAlreadyReserved(v);
      }
      if (req->include_frames()) {
        for (const Metric& mi : m) {
          const MetricFrame f = mi.frame();
          for (int a = 0; a < 3; ++a) resp->add_sizes(f.sizes[a]);
          for (int c = 0; c < 3; ++c) {
            for (int a = 0; a < 3; ++a) resp->add_directions(f.directions(a, c));
          }
        }
      }
    }
    resp->set_control_space_version(st.control_space_version);
    rec.bytes_out = resp->ByteSizeLong();
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::Remesh(grpc::ServerContext* ctx, const v1::RemeshRequest* req,
                                     grpc::ServerWriter<v1::RemeshEvent>* writer) {
  CallRecord rec;
  rec.session = req->session_id();
  return run("Remesh", ctx, rec, [&](auto&& find) {
    const v1::RemeshOptions& options = req->options();
    if (!v1::MeshFormat_IsValid(options.result_format())) {
      fail(StatusCode::INVALID_ARGUMENT, "options.result_format is an unknown enum value");
    }
    if (options.draco_position_bits() < 0 ||
        options.draco_position_bits() > kMaxDracoPositionBits) {
      fail(StatusCode::INVALID_ARGUMENT,
           fmt::format("options.draco_position_bits = {} must be in 0..{}",
                       options.draco_position_bits(), kMaxDracoPositionBits));
    }
    if (options.max_iterations() < 0 || options.max_iterations() > 1000) {
      fail(StatusCode::INVALID_ARGUMENT,
           fmt::format("options.max_iterations = {} must be in 0..1000 (0 = default)",
                       options.max_iterations()));
    }
    LockedSession ls = find();
    SessionState& st = ls.state();
    if (!st.mesh) fail(StatusCode::FAILED_PRECONDITION, "the session has no mesh: call UploadMesh first");
    require_control_space(st, /*current=*/true);
    const auto t0 = std::chrono::steady_clock::now();
    PipelineParameters p = pipeline_parameters(st.parameters, st.mesh->diagonal,
                                               config_.engine_threads);
    if (options.max_iterations() > 0) p.remesh.max_passes = options.max_iterations();
    p.quality.hausdorff_samples = config_.quality_samples;
    // The result obeys the mesh cap too (≈ 2 faces per vertex): sizes far below the mesh's
    // scale would otherwise grow it until memory runs out.
    p.remesh.max_vertices = std::max<std::size_t>(config_.max_mesh_faces / 2, 4);
    const auto interval = std::chrono::milliseconds(
        options.progress_interval_ms() > 0 ? options.progress_interval_ms() : 200);
    auto last_event = std::chrono::steady_clock::now() - interval;
    std::string last_stage;
    // Progress events at most once per interval (and at every new stage); a cancelled call or
    // a passed deadline stops the engine at its next progress point.
    auto progress = [&](PipelineStage stage, double fraction) {
      if (ctx->IsCancelled()) return false;
      const auto now = std::chrono::steady_clock::now();
      if (to_string(stage) != last_stage || now - last_event >= interval) {
        last_stage = to_string(stage);
        last_event = now;
        v1::RemeshEvent e;
        e.mutable_progress()->set_stage(last_stage);
        e.mutable_progress()->set_fraction(fraction);
        if (!writer->Write(e)) return false;
      }
      return true;
    };
    RemeshOutcome outcome;
    try {
      outcome = remesh_with_control_space(*st.mesh, *st.control_space, p, progress);
    } catch (const RemeshCancelled&) {
      fail(StatusCode::CANCELLED, "Remesh cancelled by the client or past its deadline; the "
                                  "session keeps its previous result");
    }
    PolygonSoup result = to_soup(outcome.result.mesh);
    const MeshFormat format = engine_format(options.result_format()).value_or(MeshFormat::kDraco);
    WriteOptions wo;
    wo.draco_position_bits = options.draco_position_bits();
    const std::string bytes = write_mesh_bytes(result, format, wo);
    std::optional<PolygonSoup> previous = std::move(st.result);
    st.result = std::move(result);
    try {
      store_.charge(*ls.session, session_memory(st));
    } catch (...) {
      st.result = std::move(previous);  // over budget: keep the previous result
      throw;
    }
    ++st.result_version;
    ls.commit();
    send_remesh_chunks(ctx, writer, bytes, wire_format(format), rec);
    v1::RemeshEvent last;
    v1::QualityReport* q = last.mutable_report();
    q->set_vertices(outcome.result.mesh.n_vertices());
    q->set_faces(outcome.result.mesh.n_faces());
    q->set_mean_metric_edge_length(outcome.quality.metric_length_mean);
    q->set_edges_in_unit_range(outcome.quality.metric_length_share_in_range);
    q->set_min_angle_degrees(outcome.quality.min_angle_degrees);
    q->set_seconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    q->set_result_version(st.result_version);
    q->set_json(to_json(outcome.quality));
    if (!writer->Write(last)) fail(StatusCode::CANCELLED, "the client went away before the report");
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::DownloadMesh(grpc::ServerContext* ctx,
                                           const v1::DownloadMeshRequest* req,
                                           grpc::ServerWriter<v1::DataChunk>* writer) {
  CallRecord rec;
  rec.session = req->session_id();
  return run("DownloadMesh", ctx, rec, [&](auto&& find) {
    if (!v1::MeshKind_IsValid(req->which()) || !v1::MeshFormat_IsValid(req->format())) {
      fail(StatusCode::INVALID_ARGUMENT, "which or format is an unknown enum value");
    }
    if (req->draco_position_bits() < 0 || req->draco_position_bits() > kMaxDracoPositionBits) {
      fail(StatusCode::INVALID_ARGUMENT,
           fmt::format("draco_position_bits = {} must be in 0..{}", req->draco_position_bits(),
                       kMaxDracoPositionBits));
    }
    LockedSession ls = find();
    SessionState& st = ls.state();
    const bool result = req->which() == v1::MESH_KIND_RESULT;
    if (result && !st.result) fail(StatusCode::FAILED_PRECONDITION, "the session has no result: call Remesh first");
    if (!result && !st.mesh) fail(StatusCode::FAILED_PRECONDITION, "the session has no mesh: call UploadMesh first");
    const MeshFormat format = engine_format(req->format()).value_or(MeshFormat::kDraco);
    WriteOptions wo;
    wo.draco_position_bits = req->draco_position_bits();
    const std::string bytes =
        write_mesh_bytes(result ? *st.result : to_soup(st.mesh->mesh), format, wo);
    send_chunks(ctx, writer, bytes, wire_format(format), rec);
    return grpc::Status::OK;
  });
}

grpc::Status RemesherService::ExportControlSpace(grpc::ServerContext* ctx,
                                                 const v1::ExportControlSpaceRequest* req,
                                                 grpc::ServerWriter<v1::DataChunk>* writer) {
  CallRecord rec;
  rec.session = req->session_id();
  return run("ExportControlSpace", ctx, rec, [&](auto&& find) {
    if (!v1::ControlSpaceFormat_IsValid(req->format())) {
      fail(StatusCode::INVALID_ARGUMENT, "format is an unknown enum value");
    }
    LockedSession ls = find();
    SessionState& st = ls.state();
    require_control_space(st, /*current=*/false);
    if (req->format() == v1::CONTROL_SPACE_FORMAT_VTK) {
      send_chunks(ctx, writer, control_space_vtu(*st.control_space), v1::MESH_FORMAT_UNSPECIFIED, rec);
    } else {
      const std::vector<std::uint8_t> b = serialize_control_space(*st.control_space);
      send_chunks(ctx, writer, std::string_view(reinterpret_cast<const char*>(b.data()), b.size()),
                  v1::MESH_FORMAT_UNSPECIFIED, rec);
    }
    return grpc::Status::OK;
  });
}

}  // namespace acsmesh::server
