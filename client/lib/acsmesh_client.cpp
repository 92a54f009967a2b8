#include "acsmesh_client.hpp"

#include <grpcpp/grpcpp.h>
#include <zlib.h>

#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "acsmesh/v1/remesher.grpc.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace acsmesh::client {

namespace {

const char* code_name(grpc::StatusCode c) {
  static const char* names[] = {"OK",
                                "CANCELLED",
                                "UNKNOWN",
                                "INVALID_ARGUMENT",
                                "DEADLINE_EXCEEDED",
                                "NOT_FOUND",
                                "ALREADY_EXISTS",
                                "PERMISSION_DENIED",
                                "RESOURCE_EXHAUSTED",
                                "FAILED_PRECONDITION",
                                "ABORTED",
                                "OUT_OF_RANGE",
                                "UNIMPLEMENTED",
                                "INTERNAL",
                                "UNAVAILABLE",
                                "DATA_LOSS",
                                "UNAUTHENTICATED"};
  const int i = static_cast<int>(c);
  return i >= 0 && i <= 16 ? names[i] : "UNKNOWN";
}

void check(const grpc::Status& s) {
  if (!s.ok()) throw RpcError(s.error_code(), code_name(s.error_code()), s.error_message());
}

std::string read_pem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RpcError(grpc::StatusCode::INVALID_ARGUMENT, "CLIENT", "cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  uLong c = 0;
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t n = bytes.size();
  while (n > 0) {
    const uInt step = n > (1u << 30) ? (1u << 30) : static_cast<uInt>(n);
    c = ::crc32(c, p, step);
    p += step;
    n -= step;
  }
  return static_cast<std::uint32_t>(c);
}

struct Client::Impl {
  ClientOptions options;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Remesher::Stub> stub;
  std::unique_ptr<grpc::health::v1::Health::Stub> health;
  std::mt19937 jitter{std::random_device{}()};

  void prepare(grpc::ClientContext& ctx, const std::string& session) const {
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::duration_cast<std::chrono::system_clock::duration>(
                         std::chrono::duration<double>(options.deadline_seconds)));
    if (!options.token.empty()) ctx.AddMetadata("authorization", "Bearer " + options.token);
    if (!session.empty()) ctx.AddMetadata("x-session-id", session);
  }

  // Runs call(ctx) up to max_attempts times while it fails with UNAVAILABLE.
  template <class F>
  void retried(const std::string& session, F&& call) {
    double backoff = options.initial_backoff_seconds;
    for (int attempt = 1;; ++attempt) {
      grpc::ClientContext ctx;
      prepare(ctx, session);
      grpc::Status s = call(ctx);
      if (s.ok()) return;
      if (s.error_code() == grpc::StatusCode::NOT_FOUND) {
        check(again_if_not_found(session, s, call));
        return;
      }
      if (s.error_code() != grpc::StatusCode::UNAVAILABLE || attempt >= options.max_attempts) {
        check(s);
      }
      std::uniform_real_distribution<double> d(0.5, 1.5);
      std::this_thread::sleep_for(std::chrono::duration<double>(backoff * d(jitter)));
      backoff *= 2;
    }
  }

  template <class F>
  void once(const std::string& session, F&& call) {
    grpc::ClientContext ctx;
    prepare(ctx, session);
    check(again_if_not_found(session, call(ctx), call));
  }

  // One more try of a session call that got NOT_FOUND: behind a hash-routing proxy, after a
  // failover the session's new replica loads it from the shared state directory. NOT_FOUND
  // means the call did nothing, so repeating it is safe even for non-idempotent calls.
  template <class F>
  grpc::Status again_if_not_found(const std::string& session, grpc::Status s, F& call) {
    if (s.error_code() != grpc::StatusCode::NOT_FOUND || session.empty() ||
        !options.retry_not_found) {
      return s;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(options.initial_backoff_seconds));
    grpc::ClientContext ctx;
    prepare(ctx, session);
    return call(ctx);
  }

  // A fresh session id (32 lowercase hex digits, as the server makes them) for CreateSession's
  // x-session-id, so that a proxy hashing on it routes the create like the session's later calls.
  std::string new_session_id() {
    static constexpr char kHex[] = "0123456789abcdef";
    std::random_device rd;
    std::uniform_int_distribution<int> digit(0, 15);
    std::mt19937_64 gen((std::uint64_t{rd()} << 32) ^ rd() ^ jitter());
    std::string id(32, '0');
    for (char& c : id) c = kHex[digit(gen)];
    return id;
  }

  // Reads a DataChunk stream and checks offsets, size and CRC-32.
  std::string collect(grpc::ClientReader<v1::DataChunk>& reader) {
    std::string out;
    v1::DataChunk chunk;
    std::uint64_t total = 0;
    std::uint32_t crc = 0;
    bool first = true;
    while (reader.Read(&chunk)) {
      if (chunk.offset() != out.size()) {
        throw RpcError(grpc::StatusCode::DATA_LOSS, "DATA_LOSS", "chunk offset out of order");
      }
      if (first) {
        total = chunk.total_size();
        crc = chunk.crc32();
        out.reserve(std::min<std::uint64_t>(total, std::uint64_t{1} << 28));  // not on trust
        first = false;
      }
      out += chunk.data();
      if (out.size() > total) {
        throw RpcError(grpc::StatusCode::DATA_LOSS, "DATA_LOSS", "more bytes than declared");
      }
    }
    check(reader.Finish());
    if (out.size() != total || client::crc32(out) != crc) {
      throw RpcError(grpc::StatusCode::DATA_LOSS, "DATA_LOSS",
                     "download size or CRC-32 differs from what the server declared");
    }
    return out;
  }

  // A retried download: start(ctx) opens the DataChunk stream; its bytes are checked by collect.
  template <class Start>
  std::string download(const std::string& session, Start&& start) {
    std::string out;
    retried(session, [&](grpc::ClientContext& c) {
      auto reader = start(c);
      try {
        out = collect(*reader);
      } catch (const RpcError& e) {
        return grpc::Status(static_cast<grpc::StatusCode>(e.code()), e.what());
      }
      return grpc::Status::OK;
    });
    return out;
  }
};

Client::Client(const ClientOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (options.tls_ca.empty()) {
    creds = grpc::InsecureChannelCredentials();
  } else {
    grpc::SslCredentialsOptions o;
    o.pem_root_certs = read_pem(options.tls_ca);
    if (!options.tls_cert.empty()) {
      o.pem_cert_chain = read_pem(options.tls_cert);
      o.pem_private_key = read_pem(options.tls_key);
    }
    creds = grpc::SslCredentials(o);
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 30000);
  impl_->channel = grpc::CreateCustomChannel(options.target, creds, args);
  impl_->stub = v1::Remesher::NewStub(impl_->channel);
  impl_->health = grpc::health::v1::Health::NewStub(impl_->channel);
}

Client::~Client() = default;

v1::Session Client::create_session(const v1::SessionParameters& parameters) {
  v1::CreateSessionRequest req;
  *req.mutable_parameters() = parameters;
  v1::Session out;
  impl_->once(impl_->new_session_id(),
              [&](grpc::ClientContext& c) { return impl_->stub->CreateSession(&c, req, &out); });
  return out;
}

v1::Session Client::get_session(const std::string& id) {
  v1::GetSessionRequest req;
  req.set_session_id(id);
  v1::Session out;
  impl_->retried(id,
                 [&](grpc::ClientContext& c) { return impl_->stub->GetSession(&c, req, &out); });
  return out;
}

v1::CloseSessionResponse Client::close_session(const std::string& id) {
  v1::CloseSessionRequest req;
  req.set_session_id(id);
  v1::CloseSessionResponse out;
  impl_->once(id, [&](grpc::ClientContext& c) { return impl_->stub->CloseSession(&c, req, &out); });
  return out;
}

v1::ListSessionsResponse Client::list_sessions() {
  v1::ListSessionsRequest req;
  v1::ListSessionsResponse out;
  impl_->retried("",
                 [&](grpc::ClientContext& c) { return impl_->stub->ListSessions(&c, req, &out); });
  return out;
}

v1::UploadMeshResponse Client::upload_mesh(const std::string& id, std::string_view bytes,
                                           const UploadOptions& options) {
  v1::UploadMeshResponse out;
  impl_->once(id, [&](grpc::ClientContext& c) {
    auto writer = impl_->stub->UploadMesh(&c, &out);
    v1::UploadMeshRequest msg;
    v1::UploadHeader* h = msg.mutable_header();
    h->set_session_id(id);
    h->set_format(options.format);
    h->set_total_size(options.declared_size.value_or(bytes.size()));
    h->set_crc32(options.declared_crc32.value_or(crc32(bytes)));
    h->set_file_name(options.file_name);
    const std::size_t step = options.chunk_bytes > 0 ? options.chunk_bytes : bytes.size();
    std::size_t offset = 0;
    do {
      const std::size_t n = std::min(step, bytes.size() - offset);
      msg.set_data(bytes.data() + offset, n);
      if (!writer->Write(msg)) break;  // the server ended the call: Finish says why
      msg.clear_header();
      offset += n;
    } while (offset < bytes.size());
    writer->WritesDone();
    return writer->Finish();
  });
  return out;
}

v1::SetParametersResponse Client::set_parameters(const std::string& id,
                                                 const v1::SessionParameters& parameters,
                                                 const std::vector<std::string>& paths) {
  v1::SetParametersRequest req;
  req.set_session_id(id);
  *req.mutable_parameters() = parameters;
  for (const auto& p : paths) req.mutable_update_mask()->add_paths(p);
  v1::SetParametersResponse out;
  // Idempotent: setting the same values twice leaves the same state.
  impl_->retried(id,
                 [&](grpc::ClientContext& c) { return impl_->stub->SetParameters(&c, req, &out); });
  return out;
}

v1::BuildControlSpaceResponse Client::build_control_space(const std::string& id,
                                                          v1::BuildMethod method,
                                                          v1::ReuseMode reuse) {
  v1::BuildControlSpaceRequest req;
  req.set_session_id(id);
  req.set_method(method);
  req.set_reuse(reuse);
  v1::BuildControlSpaceResponse out;
  impl_->once(
      id, [&](grpc::ClientContext& c) { return impl_->stub->BuildControlSpace(&c, req, &out); });
  return out;
}

v1::AddMetricSourcesResponse Client::add_metric_sources(const std::string& id,
                                                        const v1::MetricSources& sources,
                                                        bool skip_smoothing) {
  v1::AddMetricSourcesRequest req;
  req.set_session_id(id);
  *req.mutable_sources() = sources;
  req.set_skip_smoothing(skip_smoothing);
  v1::AddMetricSourcesResponse out;
  impl_->once(id,
              [&](grpc::ClientContext& c) { return impl_->stub->AddMetricSources(&c, req, &out); });
  return out;
}

v1::QueryMetricResponse Client::query_metric(const std::string& id, std::span<const double> points,
                                             bool include_frames, std::size_t batch_points) {
  v1::QueryMetricResponse all;
  const std::size_t n = points.size() / 3;
  const std::size_t step = std::max<std::size_t>(1, batch_points);
  std::size_t begin = 0;
  do {  // an empty or ragged query still goes out once so the server names the problem
    const std::size_t end = points.size() % 3 != 0 ? n : std::min(n, begin + step);
    v1::QueryMetricRequest req;
    req.set_session_id(id);
    req.set_include_frames(include_frames);
    const std::size_t hi = points.size() % 3 != 0 ? points.size() : 3 * end;
    req.mutable_points()->Add(points.begin() + static_cast<std::ptrdiff_t>(3 * begin),
                              points.begin() + static_cast<std::ptrdiff_t>(hi));
    v1::QueryMetricResponse out;
    impl_->retried(id,
                   [&](grpc::ClientContext& c) { return impl_->stub->QueryMetric(&c, req, &out); });
    all.mutable_tensors()->MergeFrom(out.tensors());
    all.mutable_sizes()->MergeFrom(out.sizes());
    all.mutable_directions()->MergeFrom(out.directions());
    all.set_control_space_version(out.control_space_version());
    begin = end;
  } while (begin < n);
  return all;
}

std::string Client::download_mesh(const std::string& id, v1::MeshKind which, v1::MeshFormat format,
                                  int draco_position_bits) {
  v1::DownloadMeshRequest req;
  req.set_session_id(id);
  req.set_which(which);
  req.set_format(format);
  req.set_draco_position_bits(draco_position_bits);
  return impl_->download(
      id, [&](grpc::ClientContext& c) { return impl_->stub->DownloadMesh(&c, req); });
}

std::string Client::export_control_space(const std::string& id, v1::ControlSpaceFormat format) {
  v1::ExportControlSpaceRequest req;
  req.set_session_id(id);
  req.set_format(format);
  return impl_->download(
      id, [&](grpc::ClientContext& c) { return impl_->stub->ExportControlSpace(&c, req); });
}

void Client::remesh(const std::string& id, const v1::RemeshOptions& options,
                    const std::function<void(const v1::RemeshEvent&)>& on_event) {
  v1::RemeshRequest req;
  req.set_session_id(id);
  *req.mutable_options() = options;
  impl_->once(id, [&](grpc::ClientContext& c) {
    auto reader = impl_->stub->Remesh(&c, req);
    v1::RemeshEvent e;
    while (reader->Read(&e)) on_event(e);
    return reader->Finish();
  });
}

int Client::health(const std::string& service) {
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse out;
  impl_->retried("", [&](grpc::ClientContext& c) { return impl_->health->Check(&c, req, &out); });
  return out.status();
}

}  // namespace acsmesh::client
