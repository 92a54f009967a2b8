#pragma once
// CRC-32 (IEEE, as zlib) of byte runs of any length: the protocol's chunk checksum and the
// checkpoint manifest's part checksums.

#include <cstdint>
#include <string_view>

namespace acsmesh::server {

// crc continued over bytes (start with 0).
std::uint32_t crc32_update(std::uint32_t crc, std::string_view bytes);

}  // namespace acsmesh::server
