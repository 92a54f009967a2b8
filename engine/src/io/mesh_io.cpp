#include "acsmesh/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "acsmesh/draco_codec.hpp"
#include "acsmesh/input_error.hpp"
#include "io/mapped_file.hpp"
#include "io/obj_format.hpp"
#include "io/off_format.hpp"
#include "io/ply_format.hpp"
#include "io/soup_builder.hpp"
#include "io/stl_format.hpp"

namespace acsmesh {
namespace {

using Kind = InputError::Kind;

// Sniffing reads at most this much: enough to pass a long comment block before the first
// keyword, bounded so that recognising a huge file stays cheap.
constexpr std::size_t kSniffBytes = 64 * 1024;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

// Minimal line/token walker for sniffing (no numbers, no errors).
struct Sniffer {
  std::string_view text;
  std::size_t pos = 0;

  void skip_space() {
    while (pos < text.size() && is_space(text[pos])) ++pos;
  }
  void skip_line() {
    while (pos < text.size() && text[pos] != '\n') ++pos;
  }
  std::string_view token() {
    skip_space();
    std::size_t start = pos;
    while (pos < text.size() && !is_space(text[pos])) ++pos;
    return text.substr(start, pos - start);
  }
  // First token that does not start a '#' comment; sets saw_comment when comments came first.
  std::string_view first_keyword(bool& saw_comment) {
    for (;;) {
      std::string_view tok = token();
      if (tok.empty() || tok.front() != '#') return tok;
      saw_comment = true;
      skip_line();
    }
  }
};

bool is_binary_stl(std::string_view bytes) {
  if (bytes.size() < 84) return false;
  std::uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(bytes[80 + i]);
  return 84 + 50 * std::uint64_t{n} == bytes.size();
}

bool is_obj_keyword(std::string_view tok) {
  static constexpr std::string_view kKeys[] = {"v",  "f",      "o",      "g", "vn", "vt",
                                               "vp", "mtllib", "usemtl", "s", "l"};
  return std::find(std::begin(kKeys), std::end(kKeys), tok) != std::end(kKeys);
}

[[noreturn]] void io_error(const std::filesystem::path& path, const std::string& what, int err) {
  std::string detail = what;
  if (err != 0) detail += ": " + std::string(std::strerror(err));
  throw InputError(Kind::kIo, path.string(), "", detail);
}

}  // namespace

const char* to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kOff:
      return "off";
    case MeshFormat::kPly:
      return "ply";
    case MeshFormat::kStl:
      return "stl";
    case MeshFormat::kDraco:
      return "drc";
  }
  return "unknown";
}

std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".stl") return MeshFormat::kStl;
  if (ext == ".drc" || ext == ".draco") return MeshFormat::kDraco;
  return std::nullopt;
}

std::optional<MeshFormat> format_from_content(std::string_view bytes) {
  if (bytes.substr(0, 5) == "DRACO") return MeshFormat::kDraco;
  if (bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n") return MeshFormat::kPly;
  // Binary STL headers are free text and often begin with "solid": the size rule decides first.
  if (is_binary_stl(bytes)) return MeshFormat::kStl;

  Sniffer s{io::without_utf8_bom(bytes.substr(0, kSniffBytes))};
  bool saw_comment = false;
  std::string_view key = s.first_keyword(saw_comment);
  if (key.empty()) return saw_comment ? std::optional(MeshFormat::kObj) : std::nullopt;
  if (io::is_off_header_word(key)) return MeshFormat::kOff;
  if (key == "solid") {
    s.skip_line();  // the solid's name
    std::string_view next = s.token();
    if (next == "facet" || next == "endsolid") return MeshFormat::kStl;
    return std::nullopt;
  }
  if (is_obj_keyword(key)) return MeshFormat::kObj;
  return saw_comment ? std::optional(MeshFormat::kObj) : std::nullopt;
}

PolygonSoup read_mesh_bytes(std::string_view bytes, MeshFormat format, std::string_view source,
                            const ReadLimits& limits) {
  if (bytes.size() > limits.max_bytes) {
    throw InputError(Kind::kTooLarge, std::string(source), "",
                     std::to_string(bytes.size()) + " bytes exceed the limit of " +
                         std::to_string(limits.max_bytes));
  }
  switch (format) {
    case MeshFormat::kObj:
      return io::read_obj(bytes, source, limits);
    case MeshFormat::kOff:
      return io::read_off(bytes, source, limits);
    case MeshFormat::kPly:
      return io::read_ply(bytes, source, limits);
    case MeshFormat::kStl:
      return io::read_stl(bytes, source, limits);
    case MeshFormat::kDraco:
      return decode_draco(bytes, source, limits);
  }
  throw InputError(Kind::kUnknownFormat, std::string(source), "", "unknown mesh format");
}

PolygonSoup read_mesh_file(const std::filesystem::path& path, const ReadLimits& limits) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) io_error(path, "is a directory, not a file", 0);
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) io_error(path, "cannot read the file size: " + ec.message(), 0);
  if (size > limits.max_bytes) {
    throw InputError(Kind::kTooLarge, path.string(), "",
                     "file of " + std::to_string(size) + " bytes exceeds the limit of " +
                         std::to_string(limits.max_bytes));
  }
  if (size == 0) throw InputError(Kind::kTruncated, path.string(), "", "the file is empty");
  io::MappedFile mapped;
  if (int err = mapped.open(path.c_str(), static_cast<std::size_t>(size)); err != 0) {
    io_error(path, "cannot open the file", err);
  }
  const std::string_view bytes = mapped.bytes();

  std::optional<MeshFormat> format = format_from_content(bytes);
  if (!format) format = format_from_extension(path);
  if (!format) {
    throw InputError(Kind::kUnknownFormat, path.string(), "",
                     "neither the content nor the extension '" + path.extension().string() +
                         "' is a known mesh format (obj, off, ply, stl, drc)");
  }
  return read_mesh_bytes(bytes, *format, path.string(), limits);
}

std::string write_mesh_bytes(const PolygonSoup& soup, MeshFormat format,
                             const WriteOptions& options) {
  switch (format) {
    case MeshFormat::kObj:
      return io::write_obj(soup);
    case MeshFormat::kOff:
      return io::write_off(soup);
    case MeshFormat::kPly:
      return io::write_ply(soup, options.binary);
    case MeshFormat::kStl:
      return io::write_stl(soup, options.binary);
    case MeshFormat::kDraco:
      return encode_draco(soup, options);
  }
  throw InputError(Kind::kUnknownFormat, "", "", "unknown mesh format");
}

void write_mesh_file(const std::filesystem::path& path, const PolygonSoup& soup,
                     const WriteOptions& options) {
  std::optional<MeshFormat> format = format_from_extension(path);
  if (!format) {
    throw InputError(Kind::kUnknownFormat, path.string(), "",
                     "extension '" + path.extension().string() +
                         "' names no mesh format we write (obj, off, ply, stl, drc)");
  }
  const std::string bytes = write_mesh_bytes(soup, *format, options);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) io_error(path, "cannot open the file for writing", errno);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) io_error(path, "writing failed", errno);
}

}  // namespace acsmesh
