#include "session_store.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <random>

#include "service_error.hpp"

namespace acsmesh::server {

namespace {

std::string new_session_id() {
  static std::mutex m;
  static std::random_device rd;
  static std::mt19937_64 gen(((std::uint64_t{rd()} << 32) ^ rd()) ^
                             static_cast<std::uint64_t>(Clock::now().time_since_epoch().count()));
  std::lock_guard lock(m);
  return fmt::format("{:016x}{:016x}", gen() ^ (std::uint64_t{rd()} << 32), gen());
}

}  // namespace

std::int64_t to_ms(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
}

std::size_t memory_estimate(const PreparedMesh& m) {
  // OpenMesh: a vertex ~ point + normal slot + halfedge handle; a halfedge 3-4 handles; a face
  // a handle + normal. Generous constants keep the estimate above the real figure.
  return m.mesh.n_vertices() * 80 + m.mesh.n_halfedges() * 24 + m.mesh.n_edges() * 8 +
         m.mesh.n_faces() * 40 + m.vertex_origin.size() * 4;
}

std::size_t memory_estimate(const SessionState& st) {
  std::size_t bytes = st.mesh ? memory_estimate(*st.mesh) : 0;
  if (st.control_space) bytes += st.control_space->stats().bytes;
  if (st.result) bytes += st.result->points.size() * 24 + st.result->corners.size() * 8;
  return bytes;
}

std::shared_ptr<Session> SessionStore::adopt(std::shared_ptr<Session> s) {
  std::lock_guard lock(mutex_);
  if (auto it = sessions_.find(s->id); it != sessions_.end()) return it->second;
  if (sessions_.size() >= limits_.max_sessions) {
    throw ServiceError(grpc::StatusCode::RESOURCE_EXHAUSTED,
                       fmt::format("the server holds its maximum of {} sessions (--max-sessions); "
                                   "session '{}' stays in the state directory",
                                   limits_.max_sessions, s->id));
  }
  sessions_[s->id] = s;
  return s;
}

std::shared_ptr<Session> SessionStore::create(const std::string& owner,
                                              const v1::SessionParameters& p,
                                              const std::string& id) {
  auto s = std::make_shared<Session>();
  s->owner = owner;
  s->created = Clock::now();
  s->last_used_ms = to_ms(s->created);
  s->state.parameters = p;
  std::lock_guard lock(mutex_);
  if (sessions_.size() >= limits_.max_sessions) {
    throw ServiceError(grpc::StatusCode::RESOURCE_EXHAUSTED,
                       fmt::format("the server holds its maximum of {} sessions (--max-sessions); "
                                   "close one or retry later",
                                   limits_.max_sessions));
  }
  if (!id.empty()) {
    if (sessions_.count(id) != 0) {
      throw ServiceError(grpc::StatusCode::ALREADY_EXISTS,
                         fmt::format("session '{}' already exists; propose another id", id));
    }
    s->id = id;
  }
  while (s->id.empty() || sessions_.count(s->id) != 0) s->id = new_session_id();
  sessions_[s->id] = s;
  return s;
}

std::shared_ptr<Session> SessionStore::find(const std::string& id, const std::string& owner) {
  std::lock_guard lock(mutex_);
  auto it = sessions_.find(id);
  if (it == sessions_.end() || it->second->owner != owner) return nullptr;
  if (Clock::now() >= expiry_of(*it->second)) return nullptr;  // the reaper removes it soon
  it->second->last_used_ms = to_ms(Clock::now());
  return it->second;
}

std::optional<std::size_t> SessionStore::close(const std::string& id, const std::string& owner) {
  std::shared_ptr<Session> s;
  {
    std::lock_guard lock(mutex_);
    auto it = sessions_.find(id);
    if (it == sessions_.end() || it->second->owner != owner) return std::nullopt;
    s = it->second;
    sessions_.erase(it);
  }
  // Wait for a running call, then free what the session held.
  std::lock_guard session_lock(s->mutex);
  s->closed = true;
  return release(*s);
}

std::size_t SessionStore::release(Session& s) {
  std::lock_guard charge_lock(charge_mutex_);
  const std::size_t bytes = s.memory_bytes.exchange(0);
  in_use_ -= bytes;
  released_ += bytes;
  s.state = SessionState{};
  return bytes;
}

void SessionStore::discard(Session& s) {
  {
    std::lock_guard lock(mutex_);
    if (auto it = sessions_.find(s.id); it != sessions_.end() && it->second.get() == &s) {
      sessions_.erase(it);
    }
  }
  s.closed = true;
  release(s);
}

std::vector<std::shared_ptr<Session>> SessionStore::list(const std::string& owner) {
  std::vector<std::shared_ptr<Session>> out;
  std::lock_guard lock(mutex_);
  for (const auto& [id, s] : sessions_) {
    if (s->owner == owner) out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a->created != b->created ? a->created < b->created : a->id < b->id;
  });
  return out;
}

void SessionStore::charge(Session& s, std::size_t bytes) {
  std::lock_guard lock(charge_mutex_);
  const std::size_t old = s.memory_bytes.load();
  const std::size_t others = in_use_.load() - old;
  if (others + bytes > limits_.memory_budget) {
    throw ServiceError(
        grpc::StatusCode::RESOURCE_EXHAUSTED,
        fmt::format("session needs {} bytes but only {} of the server's {}-byte memory budget "
                    "(--memory-budget) are free; close sessions or use a smaller mesh",
                    bytes, limits_.memory_budget - others, limits_.memory_budget));
  }
  s.memory_bytes = bytes;
  in_use_ = others + bytes;
}

Clock::time_point SessionStore::expiry_of(const Session& s) const {
  return Clock::time_point(std::chrono::milliseconds(s.last_used_ms.load())) + limits_.idle_ttl;
}

std::size_t SessionStore::expire_idle(Clock::time_point now) {
  std::vector<std::shared_ptr<Session>> expired;
  {
    std::lock_guard lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      Session& s = *it->second;
      std::unique_lock session_lock(s.mutex, std::try_to_lock);
      if (session_lock.owns_lock() && now >= expiry_of(s)) {
        s.closed = true;
        expired.push_back(it->second);
        it = sessions_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (auto& s : expired) {
    std::lock_guard session_lock(s->mutex);
    release(*s);
  }
  return expired.size();
}

std::size_t SessionStore::session_count() {
  std::lock_guard lock(mutex_);
  return sessions_.size();
}

}  // namespace acsmesh::server
