#include "session_checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <google/protobuf/util/json_util.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <ctime>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <span>
#include <system_error>
#include <thread>

#include "acsmesh/control_space_io.hpp"
#include "acsmesh/prepared_mesh.hpp"
#include "call_log.hpp"
#include "durable_file.hpp"
#include "service_error.hpp"
#include "sha256.hpp"
#include "soup_image.hpp"
#include "wire_crc32.hpp"

namespace acsmesh::server {

namespace fs = std::filesystem;
using grpc::StatusCode;
using nlohmann::json;

namespace {

constexpr const char* kManifestFormat = "acsmesh-session-checkpoint";
constexpr int kManifestVersion = 1;
constexpr const char* kManifest = "manifest.json";
constexpr const char* kLock = "lock";
constexpr std::size_t kMaxManifestBytes = std::size_t{1} << 20;
constexpr auto kLockWait = std::chrono::seconds(60);

// One part file as the manifest names it.
struct PartRef {
  std::string file;
  std::string format;  // mesh: the upload's format name; else "acs" or "soup"
  std::uint64_t bytes = 0;
  std::uint32_t crc32 = 0;
  bool operator==(const PartRef&) const = default;
};

// What the directory holds of a session, as the manifest says.
struct Manifest {
  std::uint64_t generation = 0;
  std::string session_id;
  std::string owner_digest;  // sha256_hex of the creating bearer token; "" without auth
  std::int64_t created_ms = 0;
  std::string parameters;  // SessionParameters wire bytes
  bool control_space_stale = false;
  std::uint64_t mesh_version = 0;
  std::uint64_t control_space_version = 0;
  std::uint64_t result_version = 0;
  std::optional<PartRef> mesh;
  std::optional<PartRef> control_space;
  std::optional<PartRef> result;
};

// Identity of a file version: a rename gives a new inode, a rewrite a new mtime or size.
struct FileIdentity {
  dev_t dev = 0;
  ino_t ino = 0;
  std::int64_t mtime_ns = 0;
  off_t size = -1;
  bool operator==(const FileIdentity&) const = default;
};

std::optional<FileIdentity> identity_of(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return std::nullopt;
  return FileIdentity{st.st_dev, st.st_ino,
                      std::int64_t{st.st_mtim.tv_sec} * 1'000'000'000 + st.st_mtim.tv_nsec,
                      st.st_size};
}

std::string to_hex(std::string_view bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * bytes.size());
  for (unsigned char c : bytes) {
    out += kHex[c >> 4];
    out += kHex[c & 15];
  }
  return out;
}

std::string from_hex(const std::string& hex) {
  auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw std::runtime_error("parameters_pb is not lower-case hex");
  };
  if (hex.size() % 2 != 0) throw std::runtime_error("parameters_pb has an odd length");
  std::string out(hex.size() / 2, '\0');
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<char>(nibble(hex[2 * i]) * 16 + nibble(hex[2 * i + 1]));
  }
  return out;
}

bool is_session_id(std::string_view name) {
  if (name.size() != 32) return false;
  for (char c : name) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

json part_json(const std::optional<PartRef>& p) {
  if (!p) return nullptr;
  return {{"file", p->file}, {"format", p->format}, {"bytes", p->bytes}, {"crc32", p->crc32}};
}

std::optional<PartRef> part_from(const json& j, const char* name) {
  const json& p = j.at(name);
  if (p.is_null()) return std::nullopt;
  PartRef r{p.at("file").get<std::string>(), p.at("format").get<std::string>(),
            p.at("bytes").get<std::uint64_t>(), p.at("crc32").get<std::uint32_t>()};
  // A part is a plain name inside the session's directory, never a path.
  if (r.file.empty() || r.file.find('/') != std::string::npos || r.file[0] == '.') {
    throw std::runtime_error(fmt::format("part '{}' names no file of the directory", name));
  }
  return r;
}

// The manifest's text: JSON whose "crc32" covers the dump of every other member.
std::string manifest_text(const Manifest& m) {
  json j;
  j["format"] = kManifestFormat;
  j["version"] = kManifestVersion;
  j["generation"] = m.generation;
  j["session_id"] = m.session_id;
  j["owner_token_sha256"] = m.owner_digest;
  j["created_ms"] = m.created_ms;
  j["parameters_pb"] = to_hex(m.parameters);
  v1::SessionParameters p;
  std::string readable;
  if (p.ParseFromString(m.parameters) &&
      google::protobuf::util::MessageToJsonString(p, &readable).ok()) {
    j["parameters"] = json::parse(readable);  // for people; parameters_pb is what is read
  }
  j["control_space_stale"] = m.control_space_stale;
  j["mesh_version"] = m.mesh_version;
  j["control_space_version"] = m.control_space_version;
  j["result_version"] = m.result_version;
  j["parts"] = {{"mesh", part_json(m.mesh)},
                {"control_space", part_json(m.control_space)},
                {"result", part_json(m.result)}};
  j["crc32"] = crc32_update(0, j.dump());
  return j.dump(1) + "\n";
}

// Parses and verifies a manifest (format, version, checksum, fields); std::runtime_error.
Manifest parse_manifest(const std::string& text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::runtime_error("manifest is not JSON");
  if (j.value("format", "") != kManifestFormat) {
    throw std::runtime_error("manifest is not an acsmesh session checkpoint");
  }
  if (j.value("version", 0) != kManifestVersion) {
    throw std::runtime_error(
        fmt::format("manifest version {} is not {} (written by another release)",
                    j.value("version", 0), kManifestVersion));
  }
  if (!j.contains("crc32") || !j["crc32"].is_number_unsigned()) {
    throw std::runtime_error("manifest has no crc32");
  }
  const auto crc = j["crc32"].get<std::uint32_t>();
  j.erase("crc32");
  if (crc32_update(0, j.dump()) != crc) throw std::runtime_error("manifest checksum mismatch");
  try {
    Manifest m;
    m.generation = j.at("generation").get<std::uint64_t>();
    m.session_id = j.at("session_id").get<std::string>();
    m.owner_digest = j.at("owner_token_sha256").get<std::string>();
    m.created_ms = j.at("created_ms").get<std::int64_t>();
    m.parameters = from_hex(j.at("parameters_pb").get<std::string>());
    m.control_space_stale = j.at("control_space_stale").get<bool>();
    m.mesh_version = j.at("mesh_version").get<std::uint64_t>();
    m.control_space_version = j.at("control_space_version").get<std::uint64_t>();
    m.result_version = j.at("result_version").get<std::uint64_t>();
    const json& parts = j.at("parts");
    m.mesh = part_from(parts, "mesh");
    m.control_space = part_from(parts, "control_space");
    m.result = part_from(parts, "result");
    return m;
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("manifest field: ") + e.what());
  }
}

std::optional<MeshFormat> mesh_format_named(const std::string& name) {
  for (MeshFormat f : {MeshFormat::kObj, MeshFormat::kOff, MeshFormat::kPly, MeshFormat::kStl,
                       MeshFormat::kDraco}) {
    if (name == to_string(f)) return f;
  }
  return std::nullopt;
}

// The bearer token the caller presented ("" without one).
std::string presented_token(const grpc::ServerContext* ctx) {
  const auto& md = ctx->client_metadata();
  auto it = md.find("authorization");
  if (it == md.end()) return "";
  const std::string_view v(it->second.data(), it->second.size());
  constexpr std::string_view kPrefix = "Bearer ";
  return v.substr(0, kPrefix.size()) == kPrefix ? std::string(v.substr(kPrefix.size())) : "";
}

// Opens and flocks dir/lock, polling while another process holds it (until the wait passes or
// the call is cancelled). -1 when the lock file is gone or was replaced (session removed).
int lock_session(const fs::path& dir, const grpc::ServerContext* ctx, bool wait) {
  const fs::path lock = dir / kLock;
  const auto deadline = std::chrono::steady_clock::now() + kLockWait;
  for (;;) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) {
      if (errno == ENOENT || errno == ENOTDIR) return -1;
      throw std::system_error(errno, std::generic_category(), "cannot open " + lock.string());
    }
    int rc;
    do {
      rc = ::flock(fd, LOCK_EX | LOCK_NB);
    } while (rc != 0 && errno == EINTR);
    if (rc != 0) {
      const int e = errno;
      ::close(fd);
      if (e != EWOULDBLOCK) {
        throw std::system_error(e, std::generic_category(), "cannot flock " + lock.string());
      }
      if (!wait) return -2;
      if ((ctx != nullptr && ctx->IsCancelled()) || std::chrono::steady_clock::now() > deadline) {
        throw ServiceError(StatusCode::UNAVAILABLE,
                           fmt::format("session '{}' is busy in a call on another replica; retry",
                                       dir.filename().string()));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;  // open again: the file may have been removed meanwhile
    }
    // The lock is only the session's if the file is still the one in the directory.
    struct stat held {
    }, now{};
    if (::fstat(fd, &held) != 0 || ::stat(lock.c_str(), &now) != 0 || held.st_ino != now.st_ino ||
        held.st_dev != now.st_dev) {
      ::close(fd);
      return -1;
    }
    return fd;
  }
}

// Milliseconds since the epoch of the lock file's mtime: the session's last use.
std::optional<std::int64_t> last_used_ms(const fs::path& dir) {
  struct stat st {};
  if (::stat((dir / kLock).c_str(), &st) != 0) return std::nullopt;
  return std::int64_t{st.st_mtim.tv_sec} * 1000 + st.st_mtim.tv_nsec / 1'000'000;
}

std::string random_suffix() {
  static std::mutex m;
  static std::mt19937_64 gen(std::random_device{}());
  std::lock_guard lock(m);
  return fmt::format("{:016x}", gen());
}

}  // namespace

// Bookkeeping of a checkpointed session, guarded by the session's mutex.
struct CheckpointRecord {
  Manifest durable;                      // what the directory holds
  std::optional<FileIdentity> manifest;  // of the manifest last written or read
  std::optional<PartRef> staged_mesh;    // upload bytes written for mesh_version staged_for
  std::uint64_t staged_for = 0;
};

CheckpointLease::CheckpointLease(CheckpointLease&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)) {}

CheckpointLease& CheckpointLease::operator=(CheckpointLease&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

CheckpointLease::~CheckpointLease() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

namespace {

// Writes bytes as part `name` of dir: temporary, fsync, rename (the directory is synced later).
PartRef write_part(const fs::path& dir, const std::string& name, std::string_view bytes,
                   const std::string& format, bool cut_short) {
  const fs::path tmp = dir / (".tmp-" + name);
  if (cut_short) {
    write_synced_prefix(tmp, bytes, bytes.size() / 2);
    log_event("checkpoint-crash", "fault injection: part-half " + tmp.string(), true);
    ::kill(::getpid(), SIGKILL);
  }
  write_synced(tmp, bytes);
  rename_file(tmp, dir / name);
  return PartRef{name, format, bytes.size(), crc32_update(0, bytes)};
}

// The bytes of a part, checked against the manifest's size and CRC-32.
std::string read_part(const fs::path& dir, const PartRef& p, std::size_t max_bytes) {
  std::string b = read_whole_file(dir / p.file, max_bytes);
  if (b.size() != p.bytes || crc32_update(0, b) != p.crc32) {
    throw std::runtime_error(
        fmt::format("part {} does not match the manifest (size or CRC-32)", p.file));
  }
  return b;
}

// Same durable state apart from the generation.
bool same_state(Manifest a, const Manifest& b) {
  a.generation = b.generation;
  return manifest_text(a) == manifest_text(b);
}

}  // namespace

SessionCheckpoints::SessionCheckpoints(const ServerConfig& config, std::optional<TokenTable> tokens)
    : root_(config.state_dir),
      tokens_(std::move(tokens)),
      ttl_(config.session_ttl_seconds),
      max_part_bytes_(std::max(config.max_upload_bytes, config.memory_budget)) {
  mesh_limits_.max_faces = config.max_mesh_faces;
  mesh_limits_.max_vertices = config.max_mesh_faces;
  mesh_limits_.max_bytes = config.max_upload_bytes;
  if (const char* c = std::getenv("ACSMESH_CHECKPOINT_CRASH_AT")) crash_at_ = c;
  std::error_code ec;
  fs::create_directories(root_, ec);
  if (ec || !fs::is_directory(root_)) {
    throw std::runtime_error(fmt::format("--state-dir {}: cannot create the directory: {}",
                                         root_.string(), ec.message()));
  }
  // Fail at start, not at the first call, when the directory is not writable.
  const fs::path probe = root_ / (".tmp-probe-" + random_suffix());
  write_synced(probe, "");
  fs::remove(probe);
}

void SessionCheckpoints::maybe_crash(std::string_view point) const {
  if (crash_at_ == point) {
    log_event("checkpoint-crash", "fault injection: " + std::string(point), true);
    ::kill(::getpid(), SIGKILL);  // as kill -9 at this very point
  }
}

std::optional<std::string> SessionCheckpoints::owner_of_digest(const std::string& digest) const {
  if (!tokens_) return digest.empty() ? std::optional<std::string>("") : std::nullopt;
  if (digest.empty()) return std::nullopt;
  return tokens_->owner_of_digest(digest);
}

void SessionCheckpoints::create(Session& s, const grpc::ServerContext* ctx) {
  Manifest m;
  m.generation = 1;
  m.session_id = s.id;
  m.owner_digest = tokens_ ? sha256_hex(presented_token(ctx)) : "";
  m.created_ms = to_ms(s.created);
  m.parameters = s.state.parameters.SerializeAsString();
  // Built aside and renamed into place: the session's directory appears whole or not at all.
  const fs::path tmp = root_ / (".tmp-" + s.id);
  const fs::path dir = root_ / s.id;
  // A proposed id may name a session that lives only in the shared directory (another
  // replica's, or another token's): never build over it.
  std::error_code exists_ec;
  if (fs::exists(dir, exists_ec) || fs::exists(tmp, exists_ec)) {
    throw ServiceError(StatusCode::ALREADY_EXISTS,
                       fmt::format("session id {} is already in use: propose another one "
                                   "(x-session-id) or send none",
                                   s.id));
  }
  try {
    fs::create_directory(tmp);
    write_synced(tmp / kLock, "");
    write_synced(tmp / kManifest, manifest_text(m));
    sync_directory(tmp);
    rename_file(tmp, dir);
    sync_directory(root_);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw ServiceError(
        StatusCode::INTERNAL,
        fmt::format("cannot checkpoint the new session to {}: {}", root_.string(), e.what()));
  }
  auto r = std::make_shared<CheckpointRecord>();
  r->durable = m;
  r->manifest = identity_of(dir / kManifest);
  s.checkpoint = std::move(r);
}

void SessionCheckpoints::stage_mesh(Session& s, std::string_view bytes, MeshFormat format) {
  if (!s.checkpoint) return;
  CheckpointRecord& r = *s.checkpoint;
  const std::uint64_t gen = r.durable.generation + 1;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    r.staged_mesh = write_part(root_ / s.id, fmt::format("mesh-{}.{}", gen, to_string(format)),
                               bytes, to_string(format), crash_at_ == "part-half");
    r.staged_for = s.state.mesh_version + 1;
    spdlog::debug(
        "checkpoint session {}: mesh part {} bytes in {:.1f} ms", s.id, bytes.size(),
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  } catch (const std::system_error& e) {
    throw ServiceError(
        StatusCode::INTERNAL,
        fmt::format("cannot checkpoint the upload of session '{}': {}", s.id, e.what()));
  }
}

void SessionCheckpoints::save(Session& s) {
  if (!s.checkpoint) return;
  CheckpointRecord& r = *s.checkpoint;
  const SessionState& st = s.state;
  const fs::path dir = root_ / s.id;
  const auto t0 = std::chrono::steady_clock::now();
  Manifest next = r.durable;
  next.generation = r.durable.generation + 1;
  next.parameters = st.parameters.SerializeAsString();
  next.control_space_stale = st.control_space_stale;
  next.mesh_version = st.mesh_version;
  next.control_space_version = st.control_space_version;
  next.result_version = st.result_version;
  try {
    const bool cut = crash_at_ == "part-half";
    if (!st.mesh) {
      next.mesh.reset();
    } else if (!r.durable.mesh || r.durable.mesh_version != st.mesh_version) {
      if (!r.staged_mesh || r.staged_for != st.mesh_version) {
        throw std::runtime_error("the mesh changed without its upload bytes staged");
      }
      next.mesh = r.staged_mesh;
    }
    if (!st.control_space) {
      next.control_space.reset();
    } else if (!r.durable.control_space ||
               r.durable.control_space_version != st.control_space_version) {
      const std::vector<std::uint8_t> b = serialize_control_space(*st.control_space);
      next.control_space = write_part(
          dir, fmt::format("control-space-{}.acs", next.generation),
          std::string_view(reinterpret_cast<const char*>(b.data()), b.size()), "acs", cut);
    }
    if (!st.result) {
      next.result.reset();
    } else if (!r.durable.result || r.durable.result_version != st.result_version) {
      next.result = write_part(dir, fmt::format("result-{}.soup", next.generation),
                               soup_image(*st.result), "soup", cut);
    }
    if (same_state(next, r.durable)) return;  // nothing to write (e.g. SetParameters no-op)
    sync_directory(dir);
    maybe_crash("parts-renamed");
    write_synced(dir / ".tmp-manifest.json", manifest_text(next));
    maybe_crash("manifest-written");
    rename_file(dir / ".tmp-manifest.json", dir / kManifest);
    sync_directory(dir);
    maybe_crash("manifest-renamed");
  } catch (const std::exception& e) {
    throw ServiceError(StatusCode::INTERNAL,
                       fmt::format("cannot checkpoint session '{}' to {}: {}; the change is in "
                                   "memory only",
                                   s.id, dir.string(), e.what()));
  }
  std::uint64_t written = 0;  // bytes of the parts this save wrote (a mesh is staged earlier)
  for (const auto& p : {next.control_space, next.result}) {
    if (p && p->file.find(fmt::format("-{}.", next.generation)) != std::string::npos) {
      written += p->bytes;
    }
  }
  spdlog::debug(
      "checkpoint session {} generation {}: {} part bytes in {:.1f} ms (mesh staged "
      "before)",
      s.id, next.generation, written,
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  r.durable = next;
  r.manifest = identity_of(dir / kManifest);
  if (r.staged_mesh && next.mesh == r.staged_mesh) r.staged_mesh.reset();
  // The previous parts are garbage once the new manifest is durable.
  std::set<std::string> keep = {kManifest, kLock};
  for (const auto& p : {next.mesh, next.control_space, next.result, r.staged_mesh}) {
    if (p) keep.insert(p->file);
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (keep.count(e.path().filename().string()) == 0) fs::remove(e.path(), ec);
  }
}

namespace {

// A session's state as the manifest describes it; parts equal to the ones in `have` (same file
// and checksum) are moved over instead of read again.
SessionState state_from(const fs::path& dir, const Manifest& m, const Manifest* have_manifest,
                        SessionState* have, const ReadLimits& mesh_limits,
                        std::size_t max_part_bytes) {
  SessionState st;
  if (!st.parameters.ParseFromString(m.parameters)) {
    throw std::runtime_error("manifest parameters do not parse as SessionParameters");
  }
  st.control_space_stale = m.control_space_stale;
  st.mesh_version = m.mesh_version;
  st.control_space_version = m.control_space_version;
  st.result_version = m.result_version;
  const bool reuse = have_manifest != nullptr && have != nullptr;
  if (m.mesh) {
    if (reuse && have_manifest->mesh == m.mesh && have->mesh) {
      st.mesh = std::move(have->mesh);
      st.summary = have->summary;
    } else {
      const auto format = mesh_format_named(m.mesh->format);
      if (!format) throw std::runtime_error("mesh part format '" + m.mesh->format + "' unknown");
      const std::string bytes = read_part(dir, *m.mesh, mesh_limits.max_bytes);
      // The upload's own bytes prepared again: the same mesh the session had (prepare_mesh is
      // deterministic), so Remesh gives the same result after a restore.
      st.mesh.reset(new PreparedMesh(prepare_mesh(
          read_mesh_bytes(bytes, *format, (dir / m.mesh->file).string(), mesh_limits))));
      st.summary = summarize(*st.mesh);
    }
  }
  if (m.control_space) {
    if (reuse && have_manifest->control_space == m.control_space && have->control_space) {
      st.control_space = std::move(have->control_space);
    } else {
      const std::string b = read_part(dir, *m.control_space, max_part_bytes);
      st.control_space = std::make_unique<OctreeControlSpace>(deserialize_control_space(
          std::span(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()),
          (dir / m.control_space->file).string()));
    }
  }
  if (m.result) {
    if (reuse && have_manifest->result == m.result && have->result) {
      st.result = std::move(have->result);
    } else {
      st.result = parse_soup_image(read_part(dir, *m.result, max_part_bytes));
    }
  }
  return st;
}

}  // namespace

std::shared_ptr<Session> SessionCheckpoints::load_locked(SessionStore& store, const std::string& id,
                                                         const std::optional<std::string>& owner,
                                                         RestoreReport* report) {
  const fs::path dir = root_ / id;
  const int fd = lock_session(dir, nullptr, true);
  if (fd < 0) return nullptr;
  CheckpointLease lease(fd);
  const std::optional<FileIdentity> ident = identity_of(dir / kManifest);
  if (!ident) throw std::runtime_error("no manifest.json (not a complete session directory)");
  const Manifest m = parse_manifest(read_whole_file(dir / kManifest, kMaxManifestBytes));
  if (m.session_id != id) throw std::runtime_error("manifest names session " + m.session_id);
  const std::int64_t used = last_used_ms(dir).value_or(0);
  if (Clock::now() >= Clock::time_point(std::chrono::milliseconds(used)) + ttl_) {
    if (report == nullptr) return nullptr;  // the sweep removes it
    remove_locked(id);
    ++report->expired;
    return nullptr;
  }
  const std::optional<std::string> holder = owner_of_digest(m.owner_digest);
  if (!holder) {
    if (report != nullptr) {
      throw std::runtime_error("its owner's token is not in the tokens file (or auth changed)");
    }
    return nullptr;
  }
  if (owner && *owner != *holder) return nullptr;
  auto s = std::make_shared<Session>();
  s->id = id;
  s->owner = *holder;
  s->created = Clock::time_point(std::chrono::milliseconds(m.created_ms));
  s->last_used_ms = report != nullptr ? used : to_ms(Clock::now());
  s->state = state_from(dir, m, nullptr, nullptr, mesh_limits_, max_part_bytes_);
  auto r = std::make_shared<CheckpointRecord>();
  r->durable = m;
  r->manifest = ident;
  s->checkpoint = std::move(r);
  store.charge(*s, memory_estimate(s->state));
  std::shared_ptr<Session> held;
  try {
    held = store.adopt(s);
  } catch (...) {
    store.charge(*s, 0);
    throw;
  }
  if (held != s) store.charge(*s, 0);  // another call loaded it first
  return held;
}

RestoreReport SessionCheckpoints::restore_all(SessionStore& store) {
  std::lock_guard lock(load_mutex_);
  RestoreReport report;
  std::error_code ec;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(root_, ec)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& p : entries) {
    const std::string name = p.filename().string();
    try {
      if (name.rfind(".closed-", 0) == 0) {  // a close or expiry interrupted by a crash
        fs::remove_all(p);
        continue;
      }
      if (name.rfind(".tmp-", 0) == 0) {  // a creation interrupted by a crash, if not recent
        struct stat st {};
        if (::stat(p.c_str(), &st) == 0 && std::time(nullptr) - st.st_mtim.tv_sec > 60) {
          fs::remove_all(p);
        }
        continue;
      }
      if (!is_session_id(name) || !fs::is_directory(p)) {
        throw std::runtime_error("not a session directory (foreign file)");
      }
      const auto t0 = std::chrono::steady_clock::now();
      auto s = load_locked(store, name, std::nullopt, &report);
      if (s) {
        ++report.restored;
        log_event("restored", fmt::format("session {} ({} ms)", name,
                                          std::chrono::duration_cast<std::chrono::milliseconds>(
                                              std::chrono::steady_clock::now() - t0)
                                              .count()));
      }
    } catch (const ServiceError& e) {
      ++report.left_on_disk;
      log_event("restore-deferred", fmt::format("{}: {}", p.string(), e.status().error_message()),
                true);
    } catch (const std::exception& e) {
      ++report.skipped;
      log_event("restore-skipped", fmt::format("{}: {}", p.string(), e.what()), true);
    }
  }
  return report;
}

std::shared_ptr<Session> SessionCheckpoints::load(SessionStore& store, const std::string& id,
                                                  const std::string& owner) {
  if (!is_session_id(id)) return nullptr;  // never a path outside the directory
  std::lock_guard lock(load_mutex_);
  try {
    auto s = load_locked(store, id, owner, nullptr);
    if (s) log_event("loaded", fmt::format("session {} from {}", id, root_.string()));
    return s;
  } catch (const ServiceError&) {
    throw;
  } catch (const std::exception& e) {
    log_event("load-failed", fmt::format("{}: {}", (root_ / id).string(), e.what()), true);
    return nullptr;
  }
}

CheckpointLease SessionCheckpoints::begin_call(SessionStore& store, Session& s,
                                               const grpc::ServerContext* ctx) {
  if (!s.checkpoint) return {};
  CheckpointRecord& r = *s.checkpoint;
  const fs::path dir = root_ / s.id;
  int fd = -1;
  try {
    fd = lock_session(dir, ctx, true);
  } catch (const std::system_error& e) {
    throw ServiceError(StatusCode::INTERNAL, std::string("state directory: ") + e.what());
  }
  if (fd < 0) {
    store.discard(s);
    throw ServiceError(StatusCode::NOT_FOUND,
                       fmt::format("session '{}' not found (closed or expired on another "
                                   "replica); create a new session and upload the mesh again",
                                   s.id));
  }
  CheckpointLease lease(fd);
  ::futimens(fd, nullptr);  // the lock file's mtime is the session's last use for every replica
  const std::optional<FileIdentity> ident = identity_of(dir / kManifest);
  if (ident && ident == r.manifest) return lease;
  // Any failure drops this replica's copy: the directory holds the session's truth.
  try {
    if (!ident) throw std::runtime_error("manifest.json is missing");
    const Manifest m = parse_manifest(read_whole_file(dir / kManifest, kMaxManifestBytes));
    if (m.generation != r.durable.generation) {
      // Another replica changed the session: take its state, keeping the parts that are equal.
      SessionState st = state_from(dir, m, &r.durable, &s.state, mesh_limits_, max_part_bytes_);
      std::swap(s.state, st);
      store.charge(s, memory_estimate(s.state));
      r.durable = m;
      r.staged_mesh.reset();
      log_event("reloaded", fmt::format("session {} generation {}", s.id, m.generation));
    }
    r.manifest = ident;
  } catch (const ServiceError&) {
    store.discard(s);
    throw;
  } catch (const std::exception& e) {
    store.discard(s);
    throw ServiceError(StatusCode::DATA_LOSS,
                       fmt::format("the checkpoint of session '{}' in {} is unreadable: {}", s.id,
                                   dir.string(), e.what()));
  }
  return lease;
}

void SessionCheckpoints::remove_locked(const std::string& id) {
  // Renamed away first, so a crash while deleting leaves no half session under its id.
  const fs::path closed = root_ / (".closed-" + id + "-" + random_suffix());
  rename_file(root_ / id, closed);
  sync_directory(root_);
  std::error_code ec;
  fs::remove_all(closed, ec);
}

bool SessionCheckpoints::remove(const std::string& id, const std::string& owner,
                                bool owner_checked) {
  if (!is_session_id(id)) return false;
  const fs::path dir = root_ / id;
  try {
    const int fd = lock_session(dir, nullptr, true);
    if (fd < 0) return false;
    CheckpointLease lease(fd);
    if (!owner_checked) {
      const Manifest m = parse_manifest(read_whole_file(dir / kManifest, kMaxManifestBytes));
      if (owner_of_digest(m.owner_digest) != owner) return false;
    }
    remove_locked(id);
    return true;
  } catch (const ServiceError&) {
    throw;
  } catch (const std::exception& e) {
    log_event("remove-failed", fmt::format("{}: {}", dir.string(), e.what()), true);
    return false;
  }
}

std::size_t SessionCheckpoints::sweep(Clock::time_point now) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root_, ec)) {
    const std::string name = e.path().filename().string();
    if (!is_session_id(name)) continue;
    auto expired = [&] {
      const auto used = last_used_ms(e.path());
      return used && now >= Clock::time_point(std::chrono::milliseconds(*used)) + ttl_;
    };
    if (!expired()) continue;
    try {
      const int fd = lock_session(e.path(), nullptr, false);
      if (fd < 0) continue;  // gone, or in a call right now
      CheckpointLease lease(fd);
      if (!expired()) continue;  // used while we took the lock
      remove_locked(name);
      ++removed;
    } catch (const std::exception& ex) {
      log_event("sweep-failed", fmt::format("{}: {}", e.path().string(), ex.what()), true);
    }
  }
  return removed;
}

}  // namespace acsmesh::server
