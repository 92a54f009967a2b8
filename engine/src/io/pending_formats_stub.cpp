// TEMPORARY link stubs for formats implemented on other branches (PLY, STL, Draco).
// The lead deletes this file when merging those branches.
#include "acsmesh/draco_codec.hpp"
#include "acsmesh/input_error.hpp"
#include "io/ply_format.hpp"
#include "io/stl_format.hpp"

namespace acsmesh::io {

PolygonSoup read_ply(std::string_view, std::string_view source, const ReadLimits&) {
  throw InputError(InputError::Kind::kUnknownFormat, std::string(source), "", "PLY not built yet");
}
std::string write_ply(const PolygonSoup&, bool) {
  throw InputError(InputError::Kind::kUnknownFormat, "", "", "PLY not built yet");
}
PolygonSoup read_stl(std::string_view, std::string_view source, const ReadLimits&) {
  throw InputError(InputError::Kind::kUnknownFormat, std::string(source), "", "STL not built yet");
}
std::string write_stl(const PolygonSoup&, bool) {
  throw InputError(InputError::Kind::kUnknownFormat, "", "", "STL not built yet");
}

}  // namespace acsmesh::io

namespace acsmesh {

PolygonSoup decode_draco(std::string_view, std::string_view source, const ReadLimits&) {
  throw InputError(InputError::Kind::kUnknownFormat, std::string(source), "",
                   "Draco not built yet");
}
std::string encode_draco(const PolygonSoup&, const WriteOptions&) {
  throw InputError(InputError::Kind::kUnknownFormat, "", "", "Draco not built yet");
}

}  // namespace acsmesh
