#include "soup_image.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace acsmesh::server {

namespace {

static_assert(std::endian::native == std::endian::little, "soup images are little-endian");

constexpr char kMagic[8] = {'A', 'C', 'S', 'S', 'O', 'U', 'P', '1'};

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

std::string soup_image(const PolygonSoup& soup) {
  std::string out;
  out.reserve(32 + soup.points.size() * 24 + (soup.face_start.size() + soup.corners.size()) * 4);
  out.append(kMagic, sizeof kMagic);
  put<std::uint64_t>(out, soup.points.size());
  put<std::uint64_t>(out, soup.num_faces());
  put<std::uint64_t>(out, soup.corners.size());
  for (const Eigen::Vector3d& p : soup.points) {
    for (int a = 0; a < 3; ++a) put<double>(out, p[a]);
  }
  out.append(reinterpret_cast<const char*>(soup.face_start.data()), soup.face_start.size() * 4);
  out.append(reinterpret_cast<const char*>(soup.corners.data()), soup.corners.size() * 4);
  return out;
}

PolygonSoup parse_soup_image(std::string_view bytes) {
  if (bytes.size() < 32 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw std::runtime_error("not a soup image (magic)");
  }
  std::uint64_t n[3];
  std::memcpy(n, bytes.data() + 8, sizeof n);
  const std::uint64_t points = n[0], faces = n[1], corners = n[2];
  // Each count is bounded by the byte size before anything is allocated.
  const std::uint64_t room = bytes.size() - 32;
  if (points > room / 24 || faces + 1 > room / 4 || corners > room / 4 ||
      points * 24 + (faces + 1 + corners) * 4 != room) {
    throw std::runtime_error("soup image sizes do not match its length");
  }
  PolygonSoup soup;
  soup.points.resize(points);
  const char* p = bytes.data() + 32;
  for (std::uint64_t i = 0; i < points; ++i) {
    std::memcpy(soup.points[i].data(), p, 24);
    p += 24;
    if (!soup.points[i].allFinite()) throw std::runtime_error("soup image point is not finite");
  }
  soup.face_start.resize(faces + 1);
  std::memcpy(soup.face_start.data(), p, (faces + 1) * 4);
  p += (faces + 1) * 4;
  soup.corners.resize(corners);
  std::memcpy(soup.corners.data(), p, corners * 4);
  if (soup.face_start.front() != 0 || soup.face_start.back() != corners) {
    throw std::runtime_error("soup image face starts do not span the corners");
  }
  for (std::uint64_t f = 0; f < faces; ++f) {
    if (soup.face_start[f + 1] < soup.face_start[f] + 3) {
      throw std::runtime_error("soup image face with fewer than 3 corners");
    }
  }
  for (std::uint32_t c : soup.corners) {
    if (c >= points) throw std::runtime_error("soup image corner index out of range");
  }
  return soup;
}

}  // namespace acsmesh::server
