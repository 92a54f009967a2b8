// TEMPORARY link stubs for formats implemented on other branches (Draco).
// The lead deletes this file when merging those branches.
#include "acsmesh/draco_codec.hpp"
#include "acsmesh/input_error.hpp"


namespace acsmesh {

PolygonSoup decode_draco(std::string_view, std::string_view source, const ReadLimits&) {
  throw InputError(InputError::Kind::kUnknownFormat, std::string(source), "",
                   "Draco not built yet");
}
std::string encode_draco(const PolygonSoup&, const WriteOptions&) {
  throw InputError(InputError::Kind::kUnknownFormat, "", "", "Draco not built yet");
}

}  // namespace acsmesh
