#pragma once
// SHA-256 digests (OpenSSL): a session's owner is checkpointed as the digest of its bearer
// token, so the state directory never holds a token.

#include <string>
#include <string_view>

namespace acsmesh::server {

// Lower-case hex SHA-256 of bytes (64 characters).
std::string sha256_hex(std::string_view bytes);

}  // namespace acsmesh::server
