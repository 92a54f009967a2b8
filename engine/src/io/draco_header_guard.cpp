#include "io/draco_header_guard.hpp"

#include <cstring>
#include <string>
#include <vector>

#include "acsmesh/draco_codec.hpp"
#include "acsmesh/input_error.hpp"

namespace acsmesh::io {
namespace {

using Kind = InputError::Kind;

// Layout constants of the Draco bitstream 2.2 (google/draco point_cloud_decoder.cc,
// mesh_edgebreaker_decoder_impl.cc, mesh_sequential_decoder.cc, metadata_decoder.cc).
constexpr std::size_t kHeaderSize = 11;  // "DRACO", major, minor, type, method, flags (u16 LE)
constexpr std::uint8_t kTriangularMesh = 1;
constexpr std::uint16_t kMetadataFlag = 0x8000;
constexpr std::uint8_t kMaxTraversalType = 2;  // standard 0, predictive 1, valence 2
// libdraco allows 1000 nested levels; our own files use one, third-party ones a few.
constexpr int kMaxMetadataDepth = 64;

// Bounds-checked little-endian reader that reports byte offsets in its errors.
class Reader {
 public:
  Reader(std::string_view bytes, std::string_view source) : bytes_(bytes), source_(source) {}

  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

  [[noreturn]] void fail(Kind kind, std::size_t at, const std::string& detail) const {
    throw InputError(kind, std::string(source_), "byte " + std::to_string(at), detail);
  }

  std::uint8_t u8(const char* what) {
    if (remaining() < 1) fail(Kind::kTruncated, pos_, std::string("data ends inside ") + what);
    return static_cast<std::uint8_t>(bytes_[pos_++]);
  }

  // LEB128 as written by Draco's EncodeVarint; at most 5 bytes for 32 bits. libdraco silently
  // drops excess high bits, we refuse them (no valid encoder writes them).
  std::uint32_t varint(const char* what) {
    const std::size_t start = pos_;
    std::uint64_t value = 0;
    for (int i = 0; i < 5; ++i) {
      const std::uint8_t b = u8(what);
      value |= static_cast<std::uint64_t>(b & 0x7f) << (7 * i);
      if ((b & 0x80) == 0) {
        if (value > 0xffffffffull)
          fail(Kind::kMalformed, start, std::string(what) + " exceeds 32 bits");
        return static_cast<std::uint32_t>(value);
      }
    }
    fail(Kind::kMalformed, start, std::string(what) + " is a varint longer than 5 bytes");
  }

  void skip(std::size_t n, const char* what) {
    if (remaining() < n) {
      fail(Kind::kTruncated, pos_,
           std::string(what) + " declares " + std::to_string(n) + " bytes but only " +
               std::to_string(remaining()) + " remain");
    }
    pos_ += n;
  }

 private:
  std::string_view bytes_;
  std::string_view source_;
  std::size_t pos_ = 0;
};

// One metadata block: entries, then the count of sub-blocks (which follow depth first).
std::uint32_t skip_metadata_entries(Reader& r) {
  const std::size_t at = r.offset();
  const std::uint32_t entries = r.varint("metadata entry count");
  // Each entry takes at least 3 bytes (name length, value size, one value byte).
  if (entries > r.remaining() / 3) {
    r.fail(Kind::kMalformed, at,
           "metadata declares " + std::to_string(entries) + " entries, more than fit in the rest");
  }
  for (std::uint32_t i = 0; i < entries; ++i) {
    const std::uint8_t name_len = r.u8("metadata entry name length");
    r.skip(name_len, "metadata entry name");
    const std::size_t size_at = r.offset();
    const std::uint32_t size = r.varint("metadata value size");
    if (size == 0) r.fail(Kind::kMalformed, size_at, "metadata value of size 0");
    r.skip(size, "metadata value");  // libdraco allocates this size before reading
  }
  const std::size_t sub_at = r.offset();
  const std::uint32_t subs = r.varint("sub-metadata count");
  if (subs > r.remaining() / 3) {  // name length + two counts at least
    r.fail(Kind::kMalformed, sub_at,
           "metadata declares " + std::to_string(subs) + " sub-blocks, more than fit in the rest");
  }
  return subs;
}

// A metadata tree without its own name (attribute or geometry level), sub-blocks depth first.
void skip_metadata_tree(Reader& r) {
  std::vector<std::uint32_t> pending;  // sub-blocks still to read, per open level
  const std::uint32_t top = skip_metadata_entries(r);
  if (top > 0) pending.push_back(top);
  while (true) {
    while (!pending.empty() && pending.back() == 0) pending.pop_back();
    if (pending.empty()) break;
    --pending.back();
    // The block read now sits pending.size() levels below the tree's root.
    if (static_cast<int>(pending.size()) > kMaxMetadataDepth) {
      r.fail(Kind::kMalformed, r.offset(),
             "metadata nested deeper than " + std::to_string(kMaxMetadataDepth) + " levels");
    }
    const std::uint8_t name_len = r.u8("sub-metadata name length");
    r.skip(name_len, "sub-metadata name");
    const std::uint32_t subs = skip_metadata_entries(r);
    if (subs > 0) pending.push_back(subs);
  }
}

void skip_geometry_metadata(Reader& r) {
  const std::size_t at = r.offset();
  const std::uint32_t attributes = r.varint("attribute metadata count");
  if (attributes > r.remaining() / 3) {  // unique id + two counts at least
    r.fail(Kind::kMalformed, at,
           "metadata declares " + std::to_string(attributes) +
               " attribute blocks, more than fit in the rest");
  }
  for (std::uint32_t i = 0; i < attributes; ++i) {
    r.varint("attribute unique id");
    skip_metadata_tree(r);
  }
  skip_metadata_tree(r);
}

void check_count(const Reader& r, std::size_t at, std::uint64_t declared, std::size_t limit,
                 const char* what) {
  if (declared > limit) {
    r.fail(Kind::kTooLarge, at,
           std::string("header declares ") + std::to_string(declared) + " " + what +
               ", above the limit of " + std::to_string(limit));
  }
}

}  // namespace

DracoHeaderInfo inspect_draco_header(std::string_view bytes, std::string_view source,
                                     const ReadLimits& limits) {
  Reader r(bytes, source);
  if (bytes.size() < 5 || std::memcmp(bytes.data(), "DRACO", 5) != 0) {
    r.fail(Kind::kUnknownFormat, 0, "not a Draco file (no \"DRACO\" magic)");
  }
  if (bytes.size() < kHeaderSize) {
    r.fail(Kind::kTruncated, bytes.size(),
           "Draco header needs " + std::to_string(kHeaderSize) + " bytes, the data has " +
               std::to_string(bytes.size()));
  }
  r.skip(5, "magic");
  const std::uint8_t major = r.u8("version");
  const std::uint8_t minor = r.u8("version");
  if (major != 2 || minor != 2) {
    const std::string version = std::to_string(major) + "." + std::to_string(minor);
    const bool legacy = major < 2 || (major == 2 && minor < 2);
    r.fail(Kind::kUnknownFormat, 5,
           legacy ? "legacy Draco bitstream " + version +
                        " refused (only 2.2 is accepted: libdraco's legacy decoder can allocate "
                        "unbounded memory on crafted input); re-encode with Draco 1.4 or newer"
                  : "unknown Draco bitstream " + version + " (only 2.2 is accepted)");
  }
  const std::uint8_t type = r.u8("encoder type");
  if (type != kTriangularMesh) {
    r.fail(Kind::kUnknownFormat, 7,
           type == 0 ? std::string("Draco point cloud, not a triangle mesh")
                     : "unknown Draco geometry type " + std::to_string(type));
  }
  const std::uint8_t method = r.u8("encoding method");
  if (method > 1)
    r.fail(Kind::kUnknownFormat, 8, "unknown Draco mesh encoding method " + std::to_string(method));
  const std::uint16_t flags =
      static_cast<std::uint16_t>(r.u8("flags") | (static_cast<std::uint16_t>(r.u8("flags")) << 8));

  DracoHeaderInfo info;
  info.method = static_cast<DracoMethod>(method);
  info.has_metadata = (flags & kMetadataFlag) != 0;
  if (info.has_metadata) skip_geometry_metadata(r);
  info.connectivity_offset = r.offset();

  if (info.method == DracoMethod::kEdgebreaker) {
    const std::size_t trav_at = r.offset();
    const std::uint8_t traversal = r.u8("edgebreaker traversal type");
    if (traversal > kMaxTraversalType) {
      r.fail(Kind::kUnknownFormat, trav_at,
             "unknown edgebreaker traversal type " + std::to_string(traversal));
    }
    const std::size_t v_at = r.offset();
    const std::uint32_t vertices = r.varint("vertex count");
    const std::size_t f_at = r.offset();
    const std::uint32_t faces = r.varint("face count");
    r.u8("attribute data count");
    const std::size_t s_at = r.offset();
    const std::uint32_t symbols = r.varint("symbol count");
    const std::size_t sp_at = r.offset();
    const std::uint32_t splits = r.varint("split symbol count");
    if (symbols > faces) {
      r.fail(
          Kind::kMalformed, s_at,
          std::to_string(symbols) + " edgebreaker symbols for " + std::to_string(faces) + " faces");
    }
    if (splits > symbols) {
      r.fail(Kind::kMalformed, sp_at,
             std::to_string(splits) + " split symbols but only " + std::to_string(symbols) +
                 " symbols");
    }
    check_count(r, f_at, faces, limits.max_faces, "faces");
    // libdraco sizes its vertex arrays by vertices + split symbols; sum in 64 bits.
    info.declared_vertices = std::uint64_t{vertices} + splits;
    info.declared_faces = faces;
    check_count(r, v_at, info.declared_vertices, limits.max_vertices,
                "vertices (with split symbols)");
  } else {
    const std::size_t f_at = r.offset();
    const std::uint32_t faces = r.varint("face count");
    const std::size_t p_at = r.offset();
    const std::uint32_t points = r.varint("point count");
    check_count(r, f_at, faces, limits.max_faces, "faces");
    // Each face takes at least 3 index bytes unless entropy coded; libdraco checks that
    // itself, but the point count (which sizes every attribute) it leaves unchecked.
    check_count(r, p_at, points, limits.max_vertices, "points");
    info.declared_vertices = points;
    info.declared_faces = faces;
  }
  return info;
}

}  // namespace acsmesh::io

namespace acsmesh {

void check_draco_header(std::string_view bytes, std::string_view source, const ReadLimits& limits) {
  io::inspect_draco_header(bytes, source, limits);
}

}  // namespace acsmesh
