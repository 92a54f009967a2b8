#pragma once
// Structured log line per call: method, session, owner, bytes in/out, duration and status, as
// key=value text or one JSON object (--log-format).

#include <grpcpp/support/status.h>

#include <chrono>
#include <cstddef>
#include <string>

namespace acsmesh::server {

// Sets up the process logger (spdlog to stderr); level: trace|debug|info|warn|error.
void init_logging(const std::string& level, const std::string& format);
// One informational event outside calls (start, drain, expiry), with a JSON-safe message.
void log_event(const std::string& event, const std::string& message, bool warning = false);

struct CallRecord {
  const char* method = "";
  std::string session;
  std::string owner;
  std::size_t bytes_in = 0;
  std::size_t bytes_out = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  // Writes the call's line with its final status.
  void finish(const grpc::Status& status) const;
};

}  // namespace acsmesh::server
