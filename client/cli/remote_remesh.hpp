#pragma once
// `acsmesh remesh --server HOST:PORT`: the remesh command's job done through the service
// (upload, BuildControlSpace, Remesh streaming progress and the Draco result). Declared without
// gRPC types so that the in-process command need not see them.

#include <string>

#include "acsmesh/remesh_pipeline.hpp"

namespace acsmesh::cli {

struct RemoteRemeshJob {
  std::string input, output, report;
  std::string server, token_file;
  std::string tls_ca, tls_cert, tls_key;  // TLS when tls_ca is set; mTLS with cert and key
  double deadline_seconds = 600.0;
  std::string method = "int", reuse = "0";
  bool quiet = false;
  PipelineParameters parameters;  // sizing, gradation, Hausdorff, passes: sent to the session
};

// Runs the job through the service; returns the process exit code (RPC errors are thrown as
// std::runtime_error with the status name and the server's message).
int run_remote_remesh(const RemoteRemeshJob& job);

}  // namespace acsmesh::cli
