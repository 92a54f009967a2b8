// Binary control-space format v1 (docs/control-space.md "serialization"): header, payload,
// FNV-1a-64 of the payload. The reader checks every count against the bytes left before it
// allocates, and rebuilds the octree from the split flags so that every index it holds is one
// it created itself.

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "acsmesh/control_space_io.hpp"
#include "acsmesh/input_error.hpp"
#include "octree_data.hpp"

namespace acsmesh {

static_assert(std::endian::native == std::endian::little,
              "the control-space format is little-endian; add byte swapping for this target");

namespace {

constexpr char kMagic[4] = {'A', 'C', 'S', 'M'};
constexpr std::size_t kHeaderBytes = 16;  // magic, version, payload size
constexpr std::size_t kTrailerBytes = 8;  // checksum
constexpr std::size_t kNodeBytes = 8 + 6 * 8;

class Writer {
 public:
  template <class T>
  void put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
  std::vector<std::uint8_t> out;
};

class Reader {
 public:
  Reader(std::span<const std::uint8_t> b, std::size_t base, const std::string& src)
      : bytes_(b), base_(base), source_(src) {}
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double get_finite(const char* what) {
    const std::size_t at = offset();
    const double v = get<double>(what);
    if (!std::isfinite(v)) fail(InputError::Kind::kNonFinite, at, std::string(what) + " is not finite");
    return v;
  }
  void need(std::size_t n, const char* what) const {
    if (bytes_.size() - pos_ < n) {
      fail(InputError::Kind::kTruncated, offset(),
           std::string("data ends inside ") + what + " (" + std::to_string(n) + " bytes needed, " +
               std::to_string(bytes_.size() - pos_) + " left)");
    }
  }
  std::size_t left() const { return bytes_.size() - pos_; }
  std::size_t offset() const { return base_ + pos_; }
  [[noreturn]] void fail(InputError::Kind k, std::size_t at, const std::string& why) const {
    throw InputError(k, source_, "byte " + std::to_string(at), why);
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t base_;
  std::size_t pos_ = 0;
  const std::string& source_;
};

}  // namespace

std::uint64_t control_space_checksum(std::span<const std::uint8_t> bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::uint8_t b : bytes) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::vector<std::uint8_t> serialize_control_space(const OctreeControlSpace& cs) {
  const acs::OctreeData& d = cs.data();
  Writer w;
  const ControlSpaceParameters& p = d.params;
  for (double v : {p.h_min, p.h_max, p.beta, p.split_delta, p.split_length, p.box_margin,
                   p.merge_distance}) {
    w.put(v);
  }
  w.put(static_cast<std::int32_t>(p.max_depth));
  w.put(static_cast<std::int32_t>(p.root_cells));
  w.put(static_cast<std::uint8_t>(p.gradation));
  for (int k = 0; k < 3; ++k) w.put(d.box.min()(k));
  for (int k = 0; k < 3; ++k) w.put(d.box.max()(k));
  for (int k = 0; k < 3; ++k) w.put(static_cast<std::uint32_t>(d.roots[k]));
  // Split flags in preorder, root cells in x-fastest order.
  std::vector<std::uint8_t> flags;
  flags.reserve(d.cells.size());
  const std::function<void(std::int32_t)> walk = [&](std::int32_t c) {
    const std::int32_t first = d.cells[c].first_child;
    flags.push_back(first >= 0 ? 1 : 0);
    if (first >= 0) {
      for (int o = 0; o < 8; ++o) walk(first + o);
    }
  };
  const int root_count = d.roots[0] * d.roots[1] * d.roots[2];
  for (int c = 0; c < root_count; ++c) walk(c);
  w.put(static_cast<std::uint64_t>(flags.size()));
  w.out.insert(w.out.end(), flags.begin(), flags.end());
  w.put(static_cast<std::uint64_t>(d.t.size()));
  for (std::size_t n = 0; n < d.t.size(); ++n) {
    w.put(d.key[n]);
    const Eigen::Matrix3d& t = d.t[n];
    for (double v : {t(0, 0), t(0, 1), t(0, 2), t(1, 1), t(1, 2), t(2, 2)}) w.put(v);
  }
  Writer file;
  for (char c : kMagic) file.put(c);
  file.put(kControlSpaceFormatVersion);
  file.put(static_cast<std::uint64_t>(w.out.size()));
  file.out.insert(file.out.end(), w.out.begin(), w.out.end());
  file.put(control_space_checksum(w.out));
  return std::move(file.out);
}

OctreeControlSpace deserialize_control_space(std::span<const std::uint8_t> bytes,
                                             const std::string& source,
                                             const ControlSpaceReadLimits& limits) {
  using K = InputError::Kind;
  Reader head(bytes, 0, source);
  if (bytes.size() > limits.max_bytes) {
    head.fail(K::kTooLarge, 0, std::to_string(bytes.size()) + " bytes exceed the limit of " +
                                   std::to_string(limits.max_bytes));
  }
  if (bytes.size() < 4 || std::memcmp(bytes.data(), kMagic, 4) != 0) {
    head.fail(K::kUnknownFormat, 0, "not a control-space file (magic \"ACSM\" missing)");
  }
  head.get<std::uint32_t>("magic");
  const std::uint32_t version = head.get<std::uint32_t>("format version");
  if (version != kControlSpaceFormatVersion) {
    head.fail(K::kUnknownFormat, 4, "format version " + std::to_string(version) +
                                        " is not supported (this build reads version " +
                                        std::to_string(kControlSpaceFormatVersion) + ")");
  }
  const std::uint64_t payload_size = head.get<std::uint64_t>("payload size");
  if (payload_size > bytes.size() - kHeaderBytes ||
      bytes.size() - kHeaderBytes - payload_size < kTrailerBytes) {
    head.fail(K::kTruncated, 8, "payload of " + std::to_string(payload_size) +
                                    " bytes and checksum do not fit in the " +
                                    std::to_string(bytes.size()) + " bytes given");
  }
  if (bytes.size() - kHeaderBytes - payload_size != kTrailerBytes) {
    head.fail(K::kMalformed, kHeaderBytes + payload_size + kTrailerBytes,
              "unexpected bytes after the checksum");
  }
  const auto payload = bytes.subspan(kHeaderBytes, payload_size);
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + kHeaderBytes + payload_size, 8);
  if (stored != control_space_checksum(payload)) {
    head.fail(K::kMalformed, kHeaderBytes + payload_size, "checksum mismatch: the data is corrupt");
  }

  Reader r(payload, kHeaderBytes, source);
  ControlSpaceParameters p;
  std::size_t at = r.offset();
  p.h_min = r.get_finite("h_min");
  p.h_max = r.get_finite("h_max");
  p.beta = r.get_finite("beta");
  p.split_delta = r.get_finite("split_delta");
  p.split_length = r.get_finite("split_length");
  p.box_margin = r.get_finite("box_margin");
  p.merge_distance = r.get_finite("merge_distance");
  p.max_depth = r.get<std::int32_t>("max_depth");
  p.root_cells = r.get<std::int32_t>("root_cells");
  const std::uint8_t grad = r.get<std::uint8_t>("gradation mode");
  if (grad > static_cast<std::uint8_t>(GradationMode::kEdges)) {
    r.fail(K::kMalformed, r.offset() - 1, "unknown gradation mode " + std::to_string(grad));
  }
  p.gradation = static_cast<GradationMode>(grad);
  try {
    p.validate();
  } catch (const InputError& e) {
    r.fail(K::kInvalidParameter, at, "parameter " + e.location() + " " + e.detail());
  }
  at = r.offset();
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) lo(k) = r.get_finite("box");
  for (int k = 0; k < 3; ++k) hi(k) = r.get_finite("box");
  if (!((hi - lo).minCoeff() > 0.0) || !(hi - lo).allFinite()) {
    r.fail(K::kMalformed, at, "box is empty or inverted");
  }
  at = r.offset();
  std::array<int, 3> roots;
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t n = r.get<std::uint32_t>("root grid");
    if (n < 1 || n > acs::kMaxRootsPerAxis) {
      r.fail(K::kMalformed, at, "root grid count " + std::to_string(n) + " not in [1, 32]");
    }
    roots[k] = static_cast<int>(n);
  }

  auto d = std::make_unique<acs::OctreeData>();
  d->init(Eigen::AlignedBox3d(lo, hi), p, &roots);
  for (int k = 0; k < 3; ++k) {
    if (!(d->unit(k) > 0.0) || !std::isfinite(d->unit(k))) {
      r.fail(K::kMalformed, at, "box too small for its lattice");
    }
  }

  at = r.offset();
  const auto cell_count = r.get<std::uint64_t>("cell count");
  if (cell_count > r.left() || cell_count > limits.max_cells) {
    r.fail(cell_count > limits.max_cells ? K::kTooLarge : K::kTruncated, at,
           "cell count " + std::to_string(cell_count) + " exceeds the bytes left or the limit");
  }
  // Each split adds 8 cells, so cell_count = roots + 8·splits; rebuild in preorder.
  std::size_t flags_read = 0;
  const std::size_t flags_base = r.offset();
  const std::function<void(std::int32_t)> rebuild = [&](std::int32_t c) {
    if (flags_read >= cell_count) {
      r.fail(K::kMalformed, flags_base + flags_read, "split flags end before the tree does");
    }
    const std::size_t flag_at = r.offset();
    const std::uint8_t f = r.get<std::uint8_t>("split flag");
    ++flags_read;
    if (f > 1) r.fail(K::kMalformed, flag_at, "split flag " + std::to_string(f) + " is not 0/1");
    if (f == 0) return;
    if (d->cells[c].level >= p.max_depth) {
      r.fail(K::kMalformed, flag_at, "cell split below the maximum depth");
    }
    if (d->cells.size() + 8 > cell_count) {
      r.fail(K::kMalformed, flag_at, "more cells than the declared count");
    }
    d->split_raw(c, Eigen::Matrix3d::Identity());
    const std::int32_t first = d->cells[c].first_child;
    for (int o = 0; o < 8; ++o) rebuild(first + o);
  };
  const int root_count = roots[0] * roots[1] * roots[2];
  for (int c = 0; c < root_count; ++c) rebuild(c);
  if (flags_read != cell_count) {
    r.fail(K::kMalformed, flags_base + flags_read,
           "tree has " + std::to_string(flags_read) + " cells, header declares " +
               std::to_string(cell_count));
  }
  if (!d->balanced()) r.fail(K::kMalformed, flags_base, "tree is not 2:1 balanced");

  at = r.offset();
  const auto node_count = r.get<std::uint64_t>("node count");
  if (node_count != d->t.size() || node_count > limits.max_nodes) {
    r.fail(K::kMalformed, at, "node count " + std::to_string(node_count) + ", the tree has " +
                                  std::to_string(d->t.size()) + " nodes");
  }
  r.need(node_count * kNodeBytes, "nodes");
  if (r.left() != node_count * kNodeBytes) {
    r.fail(K::kMalformed, r.offset() + node_count * kNodeBytes, "unexpected bytes after nodes");
  }
  // Nodes come in their saved order; reorder ours to match so indices round-trip too.
  std::vector<std::uint8_t> seen(node_count, 0);
  std::vector<std::uint64_t> keys(node_count);
  std::vector<Eigen::Matrix3d> values(node_count);
  for (std::size_t i = 0; i < node_count; ++i) {
    const std::size_t node_at = r.offset();
    const auto k = r.get<std::uint64_t>("node key");
    const std::int32_t n = d->index.find(k);
    if (n < 0) r.fail(K::kIndexOutOfRange, node_at, "node key is no tree node");
    if (seen[n]) r.fail(K::kMalformed, node_at, "node key appears twice");
    seen[n] = 1;
    double v[6];
    for (double& x : v) x = r.get_finite("node tensor");
    Eigen::Matrix3d t;
    t << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    const std::string why = spd_problem(t);
    if (!why.empty()) r.fail(K::kInvalidParameter, node_at + 8, "node tensor: " + why);
    keys[i] = k;
    values[i] = t;
  }
  // Renumber: saved node i becomes index i.
  std::vector<std::int32_t> remap(node_count);
  for (std::size_t i = 0; i < node_count; ++i) remap[d->index.find(keys[i])] = static_cast<std::int32_t>(i);
  for (acs::Cell& c : d->cells) {
    for (std::int32_t& n : c.corner) n = remap[n];
  }
  d->t.clear();
  d->key.clear();
  d->hmin.clear();
  d->hmax.clear();
  d->index.clear();
  for (std::size_t i = 0; i < node_count; ++i) d->add_node(keys[i], values[i]);
  for (std::size_t c = 0; c < d->cells.size(); ++c) {
    d->refresh_subdivision(static_cast<std::int32_t>(c));
  }
  return OctreeControlSpace(std::move(d));
}

void save_control_space(const OctreeControlSpace& cs, const std::filesystem::path& path) {
  const std::vector<std::uint8_t> b = serialize_control_space(cs);
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!f) throw InputError(InputError::Kind::kIo, path.string(), "", "cannot write file");
}

OctreeControlSpace load_control_space(const std::filesystem::path& path,
                                      const ControlSpaceReadLimits& limits) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(InputError::Kind::kIo, path.string(), "", "cannot open: " + ec.message());
  if (size > limits.max_bytes) {
    throw InputError(InputError::Kind::kTooLarge, path.string(), "byte 0",
                     std::to_string(size) + " bytes exceed the limit of " +
                         std::to_string(limits.max_bytes));
  }
  std::vector<std::uint8_t> b(size);
  std::ifstream f(path, std::ios::binary);
  f.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(size));
  if (!f) throw InputError(InputError::Kind::kIo, path.string(), "", "cannot read file");
  return deserialize_control_space(b, path.string(), limits);
}

}  // namespace acsmesh
