// acsmesh-server: the gRPC remeshing service (docs/service.md). Flags fall back to ACSMESH_*
// environment variables; SIGTERM/SIGINT drain: health NOT_SERVING, a delay for load balancers,
// then Shutdown with a grace period after which running calls are cancelled.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <malloc.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <OpenMesh/Core/System/omstream.hh>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "acsmesh/input_error.hpp"
#include "acsmesh/malloc_arenas.hpp"
#include "acsmesh/transparent_huge_pages.hpp"
#include "call_log.hpp"
#include "remesher_service.hpp"
#include "session_checkpoint.hpp"

namespace {

using acsmesh::server::ServerConfig;

std::string read_file(const std::string& path, const char* flag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw acsmesh::InputError(acsmesh::InputError::Kind::kIo, path, "",
                              std::string("cannot read the file given to ") + flag);
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::shared_ptr<grpc::ServerCredentials> credentials(const ServerConfig& c) {
  if (c.tls_cert.empty() != c.tls_key.empty()) {
    throw CLI::ValidationError("--tls-cert/--tls-key", "give both or neither");
  }
  if (c.tls_cert.empty()) {
    if (!c.client_ca.empty()) throw CLI::ValidationError("--client-ca", "needs --tls-cert and --tls-key");
    return grpc::InsecureServerCredentials();
  }
  grpc::SslServerCredentialsOptions o(
      c.client_ca.empty() ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                          : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  if (!c.client_ca.empty()) o.pem_root_certs = read_file(c.client_ca, "--client-ca");
  o.pem_key_cert_pairs.push_back(
      {read_file(c.tls_key, "--tls-key"), read_file(c.tls_cert, "--tls-cert")});
  return grpc::SslServerCredentials(o);
}

int serve(const ServerConfig& config, bool one_malloc_arena) {
  using namespace acsmesh::server;
  init_logging(config.log_level, config.log_format);
  omerr().disable();  // rejected faces are counted by preprocessing, not printed

  std::optional<TokenTable> tokens;
  if (!config.tokens_file.empty()) tokens = TokenTable::load(config.tokens_file);
  SessionStore store(SessionLimits{config.max_sessions, config.memory_budget,
                                   std::chrono::seconds(config.session_ttl_seconds)});
  // With --state-dir every session is checkpointed and the ones found there come back.
  std::unique_ptr<SessionCheckpoints> checkpoints;
  if (!config.state_dir.empty()) {
    checkpoints = std::make_unique<SessionCheckpoints>(config, tokens);
    const auto t0 = std::chrono::steady_clock::now();
    const RestoreReport r = checkpoints->restore_all(store);
    log_event("restore", fmt::format("{}: {} sessions restored, {} expired removed, {} skipped, "
                                     "{} left on disk ({} ms)",
                                     config.state_dir, r.restored, r.expired, r.skipped,
                                     r.left_on_disk,
                                     std::chrono::duration_cast<std::chrono::milliseconds>(
                                         std::chrono::steady_clock::now() - t0)
                                         .count()));
  }
  RemesherService service(config, store, tokens, checkpoints.get());

  // Block the stop signals in every thread; this one waits for them with sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  grpc::EnableDefaultHealthCheckService(true);
  if (config.reflection) grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(config.listen, credentials(config), &port);
  builder.RegisterService(&service);
  // Room for the largest query or source batch; chunks are capped at 1 MiB by the handlers.
  const std::size_t max_message = std::min<std::size_t>(
      std::max<std::size_t>({std::size_t{4} << 20, config.max_query_points * 3 * 9 + (1 << 16),
                             config.max_sources_per_call * 15 * 9 + (1 << 16)}),
      std::size_t{1} << 30);
  builder.SetMaxReceiveMessageSize(static_cast<int>(max_message));
  // gRPC checks the receive limit only once the whole message is in: a 240 MB QueryMetric cost
  // 232 MiB before its refusal, a 2 GB one 2 GB. The memory quota is what bounds it: past the
  // quota the transport resets streams (RESOURCE_EXHAUSTED) instead of buffering on.
  const std::size_t transport_memory =
      config.transport_memory != 0 ? config.transport_memory
                                   : std::max<std::size_t>(std::size_t{64} << 20, 4 * max_message);
  if (transport_memory < max_message + (std::size_t{1} << 20)) {
    throw CLI::ValidationError(
        "--transport-memory",
        fmt::format("{} bytes cannot hold the largest message ({} bytes) plus 1 MiB",
                    transport_memory, max_message));
  }
  grpc::ResourceQuota quota("acsmesh-server");
  quota.SetMaxThreads(config.worker_threads);
  quota.Resize(transport_memory);
  builder.SetResourceQuota(quota);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, 60000);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 10000);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    log_event("error", "cannot listen on " + config.listen, true);
    return 1;
  }
  server->GetHealthCheckService()->SetServingStatus("acsmesh.v1.Remesher", true);
  log_event(
      "listening",
      fmt::format(
          "{} (port {}, {}, auth {}, transport memory {} MiB, malloc huge pages {}, malloc arenas "
          "{})",
          config.listen, port,
          config.tls_cert.empty() ? "plaintext" : (config.client_ca.empty() ? "TLS" : "mTLS"),
          tokens ? fmt::format("on, {} tokens", tokens->size()) : "off", transport_memory >> 20,
          acsmesh::malloc_asks_for_huge_pages() ? "on" : "off",
          one_malloc_arena ? "one" : "unchanged"));
  if (!config.port_file.empty()) {
    std::ofstream(config.port_file + ".tmp") << port << "\n";
    std::rename((config.port_file + ".tmp").c_str(), config.port_file.c_str());
  }

  // Idle sessions expire in the background.
  std::mutex reaper_mutex;
  std::condition_variable reaper_cv;
  bool stopping = false;
  std::thread reaper([&] {
    std::unique_lock lock(reaper_mutex);
    for (int tick = 1; !reaper_cv.wait_for(lock, std::chrono::seconds(1), [&] { return stopping; });
         ++tick) {
      if (std::size_t n = store.expire_idle(Clock::now()); n > 0) {
        log_event("expired", fmt::format("{} idle sessions", n));
      }
      // glibc keeps freed pages in its arenas; after sessions go, give them back so the
      // container's resident memory follows the sessions it holds (a memory limit counts RSS).
      if (store.take_released_bytes() > 0) {
#ifdef __GLIBC__
        malloc_trim(0);
#endif
      }
      // Idle sessions of every replica sharing the state directory, every 5 s.
      if (checkpoints && tick % 5 == 0) {
        if (std::size_t n = checkpoints->sweep(Clock::now()); n > 0) {
          log_event("expired", fmt::format("{} idle sessions removed from {}", n, config.state_dir));
        }
      }
    }
  });

  int sig = 0;
  sigwait(&stop_signals, &sig);
  log_event("draining", fmt::format("signal {}: health NOT_SERVING, grace {} s", sig, config.grace_seconds));
  server->GetHealthCheckService()->SetServingStatus(false);
  std::this_thread::sleep_for(std::chrono::duration<double>(config.drain_delay_seconds));
  service.set_draining();
  server->Shutdown(std::chrono::system_clock::now() +
                   std::chrono::duration_cast<std::chrono::system_clock::duration>(
                       std::chrono::duration<double>(config.grace_seconds)));
  server->Wait();
  {
    std::lock_guard lock(reaper_mutex);
    stopping = true;
  }
  reaper_cv.notify_all();
  reaper.join();
  log_event("stopped", fmt::format("{} sessions {}", store.session_count(),
                                   checkpoints ? "kept in " + config.state_dir : "dropped"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Huge pages for malloc's large blocks (acsmesh/transparent_huge_pages.hpp); returns only
  // when it did not restart the server.
  acsmesh::restart_with_transparent_huge_pages(argv);
  // Every thread allocates from the main arena, the only one glibc's huge pages reach
  // (decision 0009); before any thread starts.
  const bool one_malloc_arena = acsmesh::use_one_malloc_arena();
  ServerConfig c;
  CLI::App app{"acsmesh-server: the acsmesh gRPC remeshing service (docs/service.md)"};
  app.option_defaults()->always_capture_default()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.set_version_flag("--version", "acsmesh-server 0.1.0");
  app.add_option("--listen", c.listen, "Address to listen on (host:port; port 0 = any free)")
      ->envname("ACSMESH_LISTEN");
  app.add_option("--port-file", c.port_file, "Write the bound port to this file once listening")
      ->envname("ACSMESH_PORT_FILE");
  app.add_option("--worker-threads", c.worker_threads, "Most threads serving calls at once")
      ->envname("ACSMESH_WORKER_THREADS")
      ->check(CLI::Range(2, 1024));
  app.add_option("--max-sessions", c.max_sessions, "Most sessions held at once")
      ->envname("ACSMESH_MAX_SESSIONS")
      ->check(CLI::Range(1, 1'000'000));
  app.add_option("--max-upload-bytes", c.max_upload_bytes, "Largest mesh upload (bytes)")
      ->envname("ACSMESH_MAX_UPLOAD_BYTES")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 34));
  app.add_option("--max-mesh-faces", c.max_mesh_faces, "Most faces (and vertices) of a mesh")
      ->envname("ACSMESH_MAX_MESH_FACES")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 31));
  app.add_option("--memory-budget", c.memory_budget, "Memory all sessions together may hold (bytes)")
      ->envname("ACSMESH_MEMORY_BUDGET");
  app.add_option("--session-ttl", c.session_ttl_seconds, "Idle seconds before a session expires")
      ->envname("ACSMESH_SESSION_TTL")
      ->check(CLI::Range(1, 30 * 86400));
  app.add_option("--max-query-points", c.max_query_points, "Most points per QueryMetric call")
      ->envname("ACSMESH_MAX_QUERY_POINTS")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 24));
  app.add_option("--max-sources-per-call", c.max_sources_per_call,
                 "Most sources per AddMetricSources call")
      ->envname("ACSMESH_MAX_SOURCES_PER_CALL")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 24));
  app.add_option("--quality-samples", c.quality_samples,
                 "Random points per direction of each Remesh's sampled Hausdorff distance")
      ->envname("ACSMESH_QUALITY_SAMPLES")
      ->check(CLI::Range(std::size_t{0}, std::size_t{100'000'000}));
  app.add_option("--transport-memory", c.transport_memory,
                 "Memory gRPC may hold for received messages of all calls together (bytes); past "
                 "it calls are reset with RESOURCE_EXHAUSTED; 0 = 4 x the largest message, at "
                 "least 64 MiB")
      ->envname("ACSMESH_TRANSPORT_MEMORY")
      ->check(CLI::Range(std::size_t{0}, std::size_t{1} << 40));
  app.add_option("--engine-threads", c.engine_threads,
                 "Threads of one engine stage (0 = all cores; results do not depend on it)")
      ->envname("ACSMESH_ENGINE_THREADS")
      ->check(CLI::Range(0, 1024));
  app.add_option("--tokens-file", c.tokens_file,
                 "Bearer tokens, 'TOKEN [OWNER]' per line; empty = authentication off")
      ->envname("ACSMESH_TOKENS_FILE");
  app.add_option("--tls-cert", c.tls_cert, "Server certificate (PEM); empty = plaintext")
      ->envname("ACSMESH_TLS_CERT");
  app.add_option("--tls-key", c.tls_key, "Server private key (PEM)")->envname("ACSMESH_TLS_KEY");
  app.add_option("--client-ca", c.client_ca, "CA of client certificates (PEM): requires mTLS")
      ->envname("ACSMESH_CLIENT_CA");
  app.add_option("--log-level", c.log_level, "trace, debug, info, warn or error")
      ->envname("ACSMESH_LOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--log-format", c.log_format, "text or json (one object per line)")
      ->envname("ACSMESH_LOG_FORMAT")
      ->check(CLI::IsMember({"text", "json"}));
  app.add_option("--drain-delay", c.drain_delay_seconds,
                 "Seconds between NOT_SERVING and shutdown on SIGTERM")
      ->envname("ACSMESH_DRAIN_DELAY")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--grace-period", c.grace_seconds,
                 "Seconds running calls get to finish before they are cancelled")
      ->envname("ACSMESH_GRACE_PERIOD")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--state-dir", c.state_dir,
                 "Checkpoint every session to this directory and restore them on start; may be "
                 "shared by replicas (docs/checkpoints.md); empty = memory only")
      ->envname("ACSMESH_STATE_DIR");
  bool no_reflection = false;
  app.add_flag("--no-reflection", no_reflection, "Do not offer server reflection")
      ->envname("ACSMESH_NO_REFLECTION");
  CLI11_PARSE(app, argc, argv);
  c.reflection = !no_reflection;
  try {
    return serve(c, one_malloc_arena);
  } catch (const acsmesh::InputError& e) {
    std::fprintf(stderr, "acsmesh-server: error: %s\n", e.what());
    return 1;
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "acsmesh-server: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "acsmesh-server: error: %s\n", e.what());
    return 3;
  }
}
