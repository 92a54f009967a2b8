#pragma once
// ByteReader: bounds-checked little/big-endian reads over a byte buffer for binary mesh formats.
// Every failure throws InputError located at "byte N", so a user can find the bad spot with a
// hex dump. Loads go through memcpy (no alignment or aliasing UB); the free load_* functions
// are for hot loops that check a whole record's bounds once and then read without checks.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

#include "acsmesh/input_error.hpp"

namespace acsmesh::io {

// Reverses the bytes of an unsigned integer (std::byteswap is C++23).
template <class U>
constexpr U byte_swap(U v) {
  static_assert(std::is_unsigned_v<U>);
  if constexpr (sizeof(U) == 1) {
    return v;
  } else {
    U r = 0;
    for (std::size_t i = 0; i < sizeof(U); ++i) {
      r = static_cast<U>((r << 8) | (v & 0xFFu));
      v = static_cast<U>(v >> 8);
    }
    return r;
  }
}

// Unsigned integer of the same size as T, used to swap floats bit-wise.
template <std::size_t N>
struct UintOfSize;
template <>
struct UintOfSize<1> {
  using type = std::uint8_t;
};
template <>
struct UintOfSize<2> {
  using type = std::uint16_t;
};
template <>
struct UintOfSize<4> {
  using type = std::uint32_t;
};
template <>
struct UintOfSize<8> {
  using type = std::uint64_t;
};

// Loads a T stored at p in the given byte order; p needs no alignment.
template <class T, bool kBigEndian>
inline T load(const char* p) {
  constexpr bool kSwap = kBigEndian != (std::endian::native == std::endian::big);
  if constexpr (kSwap && sizeof(T) > 1) {
    using U = typename UintOfSize<sizeof(T)>::type;
    U u;
    std::memcpy(&u, p, sizeof(U));
    u = byte_swap(u);
    T v;
    std::memcpy(&v, &u, sizeof(T));
    return v;
  } else {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
  }
}

// Stores v at p in little-endian order (the order our binary writers use).
template <class T>
inline void store_le(char* p, T v) {
  if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
    using U = typename UintOfSize<sizeof(T)>::type;
    U u;
    std::memcpy(&u, &v, sizeof(U));
    u = byte_swap(u);
    std::memcpy(p, &u, sizeof(U));
  } else {
    std::memcpy(p, &v, sizeof(T));
  }
}

class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string_view source, std::size_t offset = 0)
      : bytes_(bytes), source_(source), pos_(offset > bytes.size() ? bytes.size() : offset) {}

  std::size_t offset() const { return pos_; }
  std::size_t size() const { return bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  const char* data() const { return bytes_.data(); }
  const char* here() const { return bytes_.data() + pos_; }

  // Throws kTruncated unless n more bytes exist; `what` says what was being read.
  void require(std::size_t n, std::string_view what) const {
    if (n > remaining()) {
      fail(InputError::Kind::kTruncated, "data ends while reading " + std::string(what) +
                                             ": needs " + std::to_string(n) + " bytes, only " +
                                             std::to_string(remaining()) + " remain (file size " +
                                             std::to_string(bytes_.size()) + ")");
    }
  }

  // Moves forward n bytes after checking they exist.
  void skip(std::size_t n, std::string_view what) {
    require(n, what);
    pos_ += n;
  }

  // Reads one T in the given byte order, checking bounds.
  template <class T, bool kBigEndian = false>
  T read(std::string_view what) {
    require(sizeof(T), what);
    T v = load<T, kBigEndian>(here());
    pos_ += sizeof(T);
    return v;
  }

  [[noreturn]] void fail(InputError::Kind kind, const std::string& detail) const {
    fail_at(pos_, kind, detail);
  }
  [[noreturn]] void fail_at(std::size_t offset, InputError::Kind kind,
                            const std::string& detail) const {
    throw InputError(kind, std::string(source_), "byte " + std::to_string(offset), detail);
  }

 private:
  std::string_view bytes_;
  std::string_view source_;
  std::size_t pos_;
};

}  // namespace acsmesh::io
