#pragma once
// acsmesh::client::Client: the C++ client of the acsmesh.v1.Remesher service. It hides gRPC
// (only the protobuf messages of the contract appear here): it chunks uploads (≤ 1 MiB) with a
// CRC-32, checks downloads, sets a deadline and the x-session-id / authorization metadata on
// every call (CreateSession proposes the new session's id in it, for hash-routing proxies),
// retries idempotent calls on UNAVAILABLE with exponential backoff and session calls once on
// NOT_FOUND.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "acsmesh/v1/remesher.pb.h"

namespace acsmesh::client {

struct ClientOptions {
  std::string target = "127.0.0.1:50051";  // host:port
  std::string token;                        // bearer token; empty = none sent
  std::string tls_ca;                       // PEM file of the server's CA; empty = plaintext
  std::string tls_cert;                     // client certificate (PEM) for mTLS
  std::string tls_key;                      // client key (PEM) for mTLS
  double deadline_seconds = 120.0;          // per call (per attempt)
  int max_attempts = 4;                     // idempotent calls: tries on UNAVAILABLE
  double initial_backoff_seconds = 0.1;     // doubled per retry, with jitter
  // Session calls: one more try on NOT_FOUND (after a proxy failover the new replica loads the
  // session from the shared state directory; docs/deployment.md).
  bool retry_not_found = true;
};

// A call's failure: the gRPC status code (numeric and name) and the server's message.
class RpcError : public std::runtime_error {
 public:
  RpcError(int code, std::string code_name, const std::string& message)
      : std::runtime_error(code_name + ": " + message), code_(code), name_(std::move(code_name)) {}
  int code() const { return code_; }
  const std::string& code_name() const { return name_; }

 private:
  int code_;
  std::string name_;
};

struct UploadOptions {
  v1::MeshFormat format = v1::MESH_FORMAT_UNSPECIFIED;  // unspecified: server recognises it
  std::size_t chunk_bytes = std::size_t{64} << 10;
  std::string file_name;
  // Overrides for protocol tests: what the header declares instead of the true size / CRC.
  std::optional<std::uint64_t> declared_size;
  std::optional<std::uint32_t> declared_crc32;
};

// CRC-32 (IEEE, as zlib) of bytes: the protocol's checksum.
std::uint32_t crc32(std::string_view bytes);

class Client {
 public:
  explicit Client(const ClientOptions& options);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // Creates a session with the given parameters.
  v1::Session create_session(const v1::SessionParameters& parameters);
  // One session's state (retried).
  v1::Session get_session(const std::string& id);
  // Closes a session.
  v1::CloseSessionResponse close_session(const std::string& id);
  // The caller's sessions (retried).
  v1::ListSessionsResponse list_sessions();
  // Streams bytes as the session's mesh.
  v1::UploadMeshResponse upload_mesh(const std::string& id, std::string_view bytes,
                                     const UploadOptions& options = {});
  // Sets the parameters named by paths.
  v1::SetParametersResponse set_parameters(const std::string& id,
                                           const v1::SessionParameters& parameters,
                                           const std::vector<std::string>& paths);
  // Builds the control space.
  v1::BuildControlSpaceResponse build_control_space(const std::string& id, v1::BuildMethod method,
                                                    v1::ReuseMode reuse);
  // Intersects sources into the control space.
  v1::AddMetricSourcesResponse add_metric_sources(const std::string& id,
                                                  const v1::MetricSources& sources,
                                                  bool skip_smoothing = false);
  // Metric at points (3 doubles each), sent in batches of batch_points (retried per batch).
  v1::QueryMetricResponse query_metric(const std::string& id, std::span<const double> points,
                                       bool include_frames = false,
                                       std::size_t batch_points = 65536);
  // The session's input or result mesh bytes, size and CRC checked (retried).
  std::string download_mesh(const std::string& id, v1::MeshKind which, v1::MeshFormat format,
                            int draco_position_bits = 0);
  // The control space bytes (binary .acs or VTK), size and CRC checked (retried).
  std::string export_control_space(const std::string& id, v1::ControlSpaceFormat format);
  // Runs Remesh, handing every event to on_event.
  void remesh(const std::string& id, const v1::RemeshOptions& options,
              const std::function<void(const v1::RemeshEvent&)>& on_event);
  // grpc.health.v1 status of a service ("" = the server): 1 SERVING, 2 NOT_SERVING.
  int health(const std::string& service = "");

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace acsmesh::client
