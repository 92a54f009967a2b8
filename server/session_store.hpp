#pragma once
// SessionStore: the server's sessions in memory. A session owns its parameters, input mesh,
// control space and result; calls on one session serialize on its mutex while different
// sessions run in parallel. Memory is accounted per session against a server-wide budget, and
// sessions idle for longer than the TTL expire.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "acsmesh/mesh_summary.hpp"
#include "acsmesh/octree_control_space.hpp"
#include "acsmesh/polygon_soup.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "acsmesh/v1/remesher.pb.h"

namespace acsmesh::server {

using Clock = std::chrono::system_clock;

struct CheckpointRecord;  // what the state directory holds of a session (session_checkpoint.hpp)

// What a session holds; guarded by Session::mutex.
struct SessionState {
  v1::SessionParameters parameters;
  // On the heap: OpenMesh meshes cannot be moved (a move copies them), and on bunny_loop2 the
  // two copies an upload made in passing were 0.26 s CPU of its 1.3 s.
  std::unique_ptr<const PreparedMesh> mesh;
  MeshSummary summary;
  std::unique_ptr<OctreeControlSpace> control_space;
  bool control_space_stale = false;
  std::optional<PolygonSoup> result;
  std::uint64_t mesh_version = 0;
  std::uint64_t control_space_version = 0;
  std::uint64_t result_version = 0;
};

struct Session {
  std::string id;
  std::string owner;
  Clock::time_point created;
  std::mutex mutex;  // held for the whole of every call on the session
  SessionState state;
  std::atomic<std::int64_t> last_used_ms{0};  // ms since epoch
  std::atomic<std::size_t> memory_bytes{0};   // accounted against the budget
  bool closed = false;                        // under mutex: set when removed from the store
  std::shared_ptr<CheckpointRecord> checkpoint;  // under mutex; null without --state-dir
};

struct SessionLimits {
  std::size_t max_sessions = 64;
  std::size_t memory_budget = std::size_t{4} << 30;
  std::chrono::seconds idle_ttl{1800};
};

class SessionStore {
 public:
  explicit SessionStore(SessionLimits limits) : limits_(limits) {}

  // A new empty session of owner; ServiceError RESOURCE_EXHAUSTED at the session cap. A
  // non-empty id (the client's proposal, so hash-routing proxies send its calls here) is used
  // as is; ServiceError ALREADY_EXISTS if it is taken.
  std::shared_ptr<Session> create(const std::string& owner, const v1::SessionParameters& p,
                                  const std::string& id = {});
  // Inserts a session restored from a checkpoint (id, owner and created set); returns the one
  // already held under that id if there is one. ServiceError RESOURCE_EXHAUSTED at the cap.
  std::shared_ptr<Session> adopt(std::shared_ptr<Session> s);
  // The session if it exists, is not expired and belongs to owner; else nullptr.
  std::shared_ptr<Session> find(const std::string& id, const std::string& owner);
  // Removes a session of owner; returns the bytes it held, or nullopt if there is none.
  std::optional<std::size_t> close(const std::string& id, const std::string& owner);
  // Drops s (whose mutex the caller holds) when the store holds it: its checkpoint is gone or
  // unreadable. Frees what it held; later calls get NOT_FOUND or load it again.
  void discard(Session& s);
  // The owner's sessions, oldest first.
  std::vector<std::shared_ptr<Session>> list(const std::string& owner);

  // Sets the session's accounted memory to bytes if the budget allows; else ServiceError
  // RESOURCE_EXHAUSTED naming what was asked, what is left and the flag.
  void charge(Session& s, std::size_t bytes);
  // Removes sessions idle longer than the TTL (skipping any with a call running); returns the count.
  std::size_t expire_idle(Clock::time_point now);

  Clock::time_point expiry_of(const Session& s) const;
  std::size_t memory_in_use() const { return in_use_.load(); }
  std::size_t session_count();
  const SessionLimits& limits() const { return limits_; }
  // Bytes of closed, expired and discarded sessions since the last call (then reset to 0): the
  // server's cue to hand freed heap back to the operating system.
  std::size_t take_released_bytes() { return released_.exchange(0); }

 private:
  // Frees what a removed session held and uncharges it (the caller holds its mutex or owns it
  // alone); returns the bytes released.
  std::size_t release(Session& s);

  SessionLimits limits_;
  std::mutex mutex_;  // guards sessions_ (never held while waiting for a session mutex)
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  std::atomic<std::size_t> in_use_{0};
  std::atomic<std::size_t> released_{0};
  std::mutex charge_mutex_;
};

// Milliseconds since the epoch of a time point.
std::int64_t to_ms(Clock::time_point t);

// Approximate bytes a prepared mesh holds (OpenMesh connectivity, points, flags).
std::size_t memory_estimate(const PreparedMesh& m);
// Approximate bytes a session's state holds (mesh, control space, result).
std::size_t memory_estimate(const SessionState& st);

}  // namespace acsmesh::server
