#pragma once
// ServerConfig: everything acsmesh-server is configured with (flags, ACSMESH_* environment).

#include <cstddef>
#include <string>

namespace acsmesh::server {

struct ServerConfig {
  std::string listen = "127.0.0.1:50051";
  std::string port_file;  // written with the bound port once listening (for ":0")
  int worker_threads = 32;
  std::size_t max_sessions = 64;
  std::size_t max_upload_bytes = std::size_t{256} << 20;
  std::size_t max_mesh_faces = 5'000'000;
  std::size_t memory_budget = std::size_t{4} << 30;
  int session_ttl_seconds = 1800;
  std::size_t max_query_points = 131072;
  std::size_t max_sources_per_call = 131072;
  // gRPC's resource quota for what its transport holds (received, not yet handed over bytes);
  // 0 = 4 x the largest message, at least 64 MiB (docs/service.md, docs/reliability.md).
  std::size_t transport_memory = 0;
  int engine_threads = 0;  // 0 = every core (results do not depend on it)
  // Random points per direction of the quality report's sampled Hausdorff distance (plus every
  // vertex): its cost is fixed whatever the mesh, ~0.1 s per Remesh on one core.
  std::size_t quality_samples = 100000;
  std::string tokens_file;
  std::string tls_cert;
  std::string tls_key;
  std::string client_ca;
  std::string log_level = "info";
  std::string log_format = "text";
  double drain_delay_seconds = 1.0;
  double grace_seconds = 10.0;
  bool reflection = true;
  std::string state_dir;  // empty = sessions live in memory only (docs/checkpoints.md)
};

// Largest data field of one stream message (the protocol's chunk cap).
inline constexpr std::size_t kMaxChunkBytes = std::size_t{1} << 20;

}  // namespace acsmesh::server
