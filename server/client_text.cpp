#include "client_text.hpp"

#include <fmt/format.h>

namespace acsmesh::server {

std::string client_text(std::string_view s, std::size_t max_chars) {
  std::string out;
  const std::size_t n = s.size() <= max_chars ? s.size() : max_chars;
  out.reserve(n + 24);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (n < s.size()) out += fmt::format("...({} bytes)", s.size());
  return out;
}

}  // namespace acsmesh::server
