#include "acsmesh/input_error.hpp"

namespace acsmesh {

const char* to_string(InputError::Kind kind) {
  switch (kind) {
    case InputError::Kind::kMalformed:
      return "malformed";
    case InputError::Kind::kIndexOutOfRange:
      return "index_out_of_range";
    case InputError::Kind::kNonFinite:
      return "non_finite";
    case InputError::Kind::kTruncated:
      return "truncated";
    case InputError::Kind::kDegenerate:
      return "degenerate";
    case InputError::Kind::kUnknownFormat:
      return "unknown_format";
    case InputError::Kind::kTooLarge:
      return "too_large";
    case InputError::Kind::kInvalidParameter:
      return "invalid_parameter";
    case InputError::Kind::kIo:
      return "io";
  }
  return "unknown";
}

}  // namespace acsmesh
