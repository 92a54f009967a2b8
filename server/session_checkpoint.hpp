#pragma once
// SessionCheckpoints: every session's durable state in a state directory (--state-dir), one
// directory per session. Parts (the upload bytes, the control space, the result) are written
// to a temporary, fsynced and renamed; a versioned, checksummed manifest naming them is written
// the same way last, so a crash at any point leaves the previous state or the new one. Each
// call holds an flock on the session's lock file, so replicas sharing the directory never
// write one session at once, and a replica whose copy is behind reloads it. Rules, layout and
// failure handling: docs/checkpoints.md.

#include <grpcpp/server_context.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "acsmesh/mesh_io.hpp"
#include "server_config.hpp"
#include "session_store.hpp"
#include "token_table.hpp"

namespace acsmesh::server {

// A session's flock for the length of one call; unlocked and closed when destroyed.
class CheckpointLease {
 public:
  CheckpointLease() = default;
  explicit CheckpointLease(int fd) : fd_(fd) {}
  CheckpointLease(CheckpointLease&& other) noexcept;
  CheckpointLease& operator=(CheckpointLease&& other) noexcept;
  CheckpointLease(const CheckpointLease&) = delete;
  CheckpointLease& operator=(const CheckpointLease&) = delete;
  ~CheckpointLease();

 private:
  int fd_ = -1;
};

struct RestoreReport {
  std::size_t restored = 0;
  std::size_t expired = 0;       // removed from the directory
  std::size_t skipped = 0;       // corrupt, foreign or unowned entries (each logged)
  std::size_t left_on_disk = 0;  // valid but over --max-sessions or the memory budget
};

class SessionCheckpoints {
 public:
  // Creates the directory if needed; tokens resolve checkpointed owners (token digests).
  SessionCheckpoints(const ServerConfig& config, std::optional<TokenTable> tokens);

  const std::filesystem::path& directory() const { return root_; }

  // At start: removes expired sessions and leftovers of interrupted writes or closes, logs and
  // skips corrupt or foreign entries, and adopts every other session into store.
  RestoreReport restore_all(SessionStore& store);
  // A session this server does not hold, loaded from the directory if it is there, unexpired
  // and owner's; nullptr otherwise. ServiceError for budget or cap.
  std::shared_ptr<Session> load(SessionStore& store, const std::string& id,
                                const std::string& owner);
  // Called with s.mutex held at the start of every call on s: takes the session's lock (waiting
  // while another replica's call holds it), marks it used and reloads what another replica
  // changed. ServiceError NOT_FOUND when the directory is gone (closed or expired elsewhere).
  CheckpointLease begin_call(SessionStore& store, Session& s, const grpc::ServerContext* ctx);
  // Writes a new session's directory (manifest and lock) before CreateSession returns.
  void create(Session& s, const grpc::ServerContext* ctx);
  // Writes upload bytes as the mesh part of the session's next state (under the call's lease).
  void stage_mesh(Session& s, std::string_view bytes, MeshFormat format);
  // Makes s.state durable: the parts that changed, then the manifest. ServiceError INTERNAL
  // if the directory cannot be written (the change then lives only in memory).
  void save(Session& s);
  // Removes a session's directory; unless owner_checked, only when owner's. True if removed.
  bool remove(const std::string& id, const std::string& owner, bool owner_checked);
  // Removes directories of sessions idle past the TTL that no call holds; returns the count.
  std::size_t sweep(Clock::time_point now);

 private:
  std::optional<std::string> owner_of_digest(const std::string& digest) const;
  std::shared_ptr<Session> load_locked(SessionStore& store, const std::string& id,
                                       const std::optional<std::string>& owner,
                                       RestoreReport* report);
  void remove_locked(const std::string& id);
  void maybe_crash(std::string_view point) const;

  std::filesystem::path root_;
  std::optional<TokenTable> tokens_;
  std::chrono::seconds ttl_;
  ReadLimits mesh_limits_;
  std::size_t max_part_bytes_;
  std::string crash_at_;   // fault injection for tests (ACSMESH_CHECKPOINT_CRASH_AT)
  std::mutex load_mutex_;  // one load from the directory at a time
};

}  // namespace acsmesh::server
