#pragma once
// The calls of service_requests_fuzzer's input format ({op u8, length u16 LE, payload}), shared
// with make_seeds.cpp, which writes seed sequences in that format: one list, so the two cannot
// drift apart.

#include <cstdint>

namespace acsmesh::fuzz {

enum ServiceOp : std::uint8_t {
  kCreateSession,
  kGetSession,
  kCloseSession,
  kListSessions,
  kUploadMesh,
  kUploadStream,
  kSetParameters,
  kBuildControlSpace,
  kAddMetricSources,
  kQueryMetric,
  kRemesh,
  kDownloadMesh,
  kExportControlSpace,
  kOps
};

}  // namespace acsmesh::fuzz
