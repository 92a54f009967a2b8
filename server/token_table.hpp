#pragma once
// TokenTable: the bearer tokens the server accepts, read from a file, each with the name of
// its owner. Lookups compare against every token in constant time so that timing reveals
// neither which token nor how much of one matched.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace acsmesh::server {

class TokenTable {
 public:
  // Reads "TOKEN [OWNER]" lines ('#' starts a comment); the owner defaults to "token-N".
  // Throws InputError naming the file and line for unreadable files, short or duplicate tokens.
  static TokenTable load(const std::filesystem::path& path);

  bool empty() const { return entries_.empty(); }
  std::size_t size() const { return entries_.size(); }
  // Owner of a presented token, or nullopt.
  std::optional<std::string> owner_of(std::string_view token) const;
  // Owner of the token whose SHA-256 (hex) is digest, or nullopt (checkpointed owners).
  std::optional<std::string> owner_of_digest(std::string_view digest) const;

 private:
  struct Entry {
    std::string token;
    std::string owner;
    std::string digest;  // sha256_hex(token)
  };
  std::vector<Entry> entries_;
};

// Equality of two strings in time that depends only on their lengths' maximum.
bool constant_time_equal(std::string_view a, std::string_view b);

}  // namespace acsmesh::server
