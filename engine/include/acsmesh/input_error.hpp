#pragma once
// InputError: the one exception the engine throws for bad user data (files, bytes, parameters).
// Its message always names the source, the place (line, byte offset, element index) and the
// problem, so a user can act on it; the server maps kind() to a gRPC status.

#include <stdexcept>
#include <string>

namespace acsmesh {

class InputError : public std::runtime_error {
 public:
  enum class Kind {
    kMalformed,         // a token or structure that does not parse
    kIndexOutOfRange,   // a face refers to a vertex that does not exist
    kNonFinite,         // NaN or Inf where a finite number is required
    kTruncated,         // the data ends before what its header declares
    kDegenerate,        // e.g. a face with fewer than 3 distinct vertices
    kUnknownFormat,     // the bytes are no format we read
    kTooLarge,          // a declared or actual size beyond the configured limits
    kInvalidParameter,  // a parameter outside its valid range
    kIo,                // the file could not be opened, read or written
  };

  InputError(Kind kind, std::string source, std::string location, std::string detail)
      : std::runtime_error(compose(source, location, detail)),
        kind_(kind),
        source_(std::move(source)),
        location_(std::move(location)),
        detail_(std::move(detail)) {}

  Kind kind() const { return kind_; }
  const std::string& source() const { return source_; }
  const std::string& location() const { return location_; }
  const std::string& detail() const { return detail_; }

 private:
  static std::string compose(const std::string& source, const std::string& location,
                             const std::string& detail) {
    std::string s = source.empty() ? std::string("<input>") : source;
    if (!location.empty()) s += ":" + location;
    return s + ": " + detail;
  }

  Kind kind_;
  std::string source_;
  std::string location_;
  std::string detail_;
};

// Short stable name of a kind, used in JSON and logs ("malformed", "too_large", ...).
const char* to_string(InputError::Kind kind);

}  // namespace acsmesh
