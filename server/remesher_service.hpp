#pragma once
// RemesherService: the acsmesh.v1.Remesher handlers. Each authenticates the caller, finds and
// locks its session, runs engine stages and maps engine errors to statuses (docs/service.md).

#include <atomic>
#include <optional>

#include "acsmesh/v1/remesher.grpc.pb.h"
#include "call_log.hpp"
#include "server_config.hpp"
#include "session_store.hpp"
#include "token_table.hpp"

namespace acsmesh::server {

class SessionCheckpoints;

class RemesherService final : public v1::Remesher::Service {
 public:
  RemesherService(const ServerConfig& config, SessionStore& store,
                  std::optional<TokenTable> tokens, SessionCheckpoints* checkpoints = nullptr);

  // Once set, every new call gets UNAVAILABLE (the server is shutting down).
  void set_draining() { draining_ = true; }

  grpc::Status CreateSession(grpc::ServerContext* ctx, const v1::CreateSessionRequest* req,
                             v1::Session* resp) override;
  grpc::Status GetSession(grpc::ServerContext* ctx, const v1::GetSessionRequest* req,
                          v1::Session* resp) override;
  grpc::Status CloseSession(grpc::ServerContext* ctx, const v1::CloseSessionRequest* req,
                            v1::CloseSessionResponse* resp) override;
  grpc::Status ListSessions(grpc::ServerContext* ctx, const v1::ListSessionsRequest* req,
                            v1::ListSessionsResponse* resp) override;
  grpc::Status UploadMesh(grpc::ServerContext* ctx,
                          grpc::ServerReader<v1::UploadMeshRequest>* reader,
                          v1::UploadMeshResponse* resp) override;
  grpc::Status SetParameters(grpc::ServerContext* ctx, const v1::SetParametersRequest* req,
                             v1::SetParametersResponse* resp) override;
  grpc::Status BuildControlSpace(grpc::ServerContext* ctx,
                                 const v1::BuildControlSpaceRequest* req,
                                 v1::BuildControlSpaceResponse* resp) override;
  grpc::Status AddMetricSources(grpc::ServerContext* ctx, const v1::AddMetricSourcesRequest* req,
                                v1::AddMetricSourcesResponse* resp) override;
  grpc::Status QueryMetric(grpc::ServerContext* ctx, const v1::QueryMetricRequest* req,
                           v1::QueryMetricResponse* resp) override;
  grpc::Status Remesh(grpc::ServerContext* ctx, const v1::RemeshRequest* req,
                      grpc::ServerWriter<v1::RemeshEvent>* writer) override;
  grpc::Status DownloadMesh(grpc::ServerContext* ctx, const v1::DownloadMeshRequest* req,
                            grpc::ServerWriter<v1::DataChunk>* writer) override;
  grpc::Status ExportControlSpace(grpc::ServerContext* ctx,
                                  const v1::ExportControlSpaceRequest* req,
                                  grpc::ServerWriter<v1::DataChunk>* writer) override;

 private:
  template <class F>
  grpc::Status run(const char* method, grpc::ServerContext* ctx, CallRecord& rec, F&& body);
  std::string authenticate(const grpc::ServerContext* ctx) const;

  const ServerConfig& config_;
  SessionStore& store_;
  std::optional<TokenTable> tokens_;
  SessionCheckpoints* checkpoints_;  // null without --state-dir
  std::atomic<bool> draining_{false};
};

}  // namespace acsmesh::server
