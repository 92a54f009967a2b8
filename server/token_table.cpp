#include "token_table.hpp"

#include <fstream>
#include <sstream>

#include "acsmesh/input_error.hpp"
#include "sha256.hpp"

namespace acsmesh::server {

bool constant_time_equal(std::string_view a, std::string_view b) {
  const std::size_t n = a.size() > b.size() ? a.size() : b.size();
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned>(x ^ y);
  }
  return diff == 0;
}

TokenTable TokenTable::load(const std::filesystem::path& path) {
  std::ifstream in(path);
  const std::string source = path.string();
  if (!in) throw InputError(InputError::Kind::kIo, source, "", "cannot open the tokens file");
  TokenTable table;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    Entry e;
    if (!(fields >> e.token)) continue;
    if (!(fields >> e.owner)) e.owner = "token-" + std::to_string(table.entries_.size() + 1);
    const std::string where = "line " + std::to_string(line_no);
    if (e.token.size() < 16) {
      throw InputError(InputError::Kind::kInvalidParameter, source, where,
                       "token shorter than 16 characters");
    }
    for (const Entry& other : table.entries_) {
      if (other.token == e.token) {
        throw InputError(InputError::Kind::kInvalidParameter, source, where, "duplicate token");
      }
    }
    e.digest = sha256_hex(e.token);
    table.entries_.push_back(std::move(e));
  }
  if (table.entries_.empty()) {
    throw InputError(InputError::Kind::kInvalidParameter, source, "", "no token in the file");
  }
  return table;
}

std::optional<std::string> TokenTable::owner_of(std::string_view token) const {
  // No early exit: every entry is compared whatever matched.
  const Entry* found = nullptr;
  for (const Entry& e : entries_) {
    if (constant_time_equal(e.token, token)) found = &e;
  }
  if (found == nullptr) return std::nullopt;
  return found->owner;
}

std::optional<std::string> TokenTable::owner_of_digest(std::string_view digest) const {
  for (const Entry& e : entries_) {
    if (e.digest == digest) return e.owner;  // a digest is no secret: plain compare
  }
  return std::nullopt;
}

}  // namespace acsmesh::server
