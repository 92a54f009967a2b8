// Tests of the Draco codec: bunny decode, polygon-preserving round trips, interop with Debian's
// draco_encoder/draco_decoder, and hostile bytes (guard, truncation, flips, DT_BOOL position).

#include "acsmesh/draco_codec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "acsmesh/input_error.hpp"

namespace acsmesh {
namespace {

namespace fs = std::filesystem;
using Face = std::vector<std::uint32_t>;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("acsmesh_draco_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// --- soups built in the test -----------------------------------------------------------------

PolygonSoup unit_cube() {
  PolygonSoup s;
  for (int i = 0; i < 8; ++i) s.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const std::array<std::array<std::uint32_t, 4>, 6> quads{
      {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}};
  for (const auto& q : quads) s.add_face(q);
  return s;
}

// A 20-sided prism (two 20-gons, 20 quads) and a pentagonal pyramid (a pentagon, 5 triangles).
PolygonSoup mixed_soup() {
  PolygonSoup s;
  const int n = 20;
  for (int z = 0; z < 2; ++z) {
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      s.points.emplace_back(std::cos(a), std::sin(a), 0.7 * z);
    }
  }
  Face bottom, top;
  for (int i = 0; i < n; ++i) {
    bottom.push_back(static_cast<std::uint32_t>(n - 1 - i));
    top.push_back(static_cast<std::uint32_t>(n + i));
  }
  s.add_face(bottom);
  s.add_face(top);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    s.add_face(Face{i, j, j + n, i + n});
  }
  const std::uint32_t base = static_cast<std::uint32_t>(s.points.size());
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * M_PI * i / 5;
    s.points.emplace_back(3 + std::cos(a), std::sin(a), 0.1);
  }
  s.points.emplace_back(3, 0, 1.3);
  s.add_face(Face{base + 4, base + 3, base + 2, base + 1, base});
  for (std::uint32_t i = 0; i < 5; ++i) s.add_face(Face{base + i, base + (i + 1) % 5, base + 5});
  return s;
}

// 33 x 33 vertices, 2048 triangles, coordinates that are not floats (0.1 steps, a wave).
PolygonSoup triangle_grid() {
  PolygonSoup s;
  const int n = 33;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      s.points.emplace_back(0.1 * i, 0.1 * j + 0.013 * i,
                            0.05 * std::sin(0.7 * i) * std::cos(0.3 * j));
    }
  }
  for (std::uint32_t j = 0; j + 1 < n; ++j) {
    for (std::uint32_t i = 0; i + 1 < n; ++i) {
      const std::uint32_t v = j * n + i;
      if ((i + j) % 2 == 0) {
        s.add_face(Face{v, v + 1, v + n + 1});
        s.add_face(Face{v, v + n + 1, v + n});
      } else {
        s.add_face(Face{v, v + 1, v + n});
        s.add_face(Face{v + 1, v + n + 1, v + n});
      }
    }
  }
  return s;
}

// --- comparisons -------------------------------------------------------------------------------

// The face rotated so that its smallest id comes first (orientation kept).
Face canonical(Face f) {
  std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  return f;
}

std::multiset<Face> polygon_set(const PolygonSoup& s, const std::vector<std::uint32_t>& id_map) {
  std::multiset<Face> out;
  for (std::size_t f = 0; f < s.num_faces(); ++f) {
    Face face;
    for (std::uint32_t v : s.face(f)) face.push_back(id_map[v]);
    out.insert(canonical(face));
  }
  return out;
}

std::vector<std::uint32_t> identity(std::size_t n) {
  std::vector<std::uint32_t> id(n);
  for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
  return id;
}

std::map<std::size_t, std::size_t> degrees(const PolygonSoup& s) {
  std::map<std::size_t, std::size_t> d;
  for (std::size_t f = 0; f < s.num_faces(); ++f) ++d[s.degree(f)];
  return d;
}

// Maps each decoded vertex to the original point nearest to it; checks the distance bound and
// that the map is one-to-one.
std::vector<std::uint32_t> match_points(const PolygonSoup& decoded, const PolygonSoup& original,
                                        double max_coord_error) {
  std::vector<std::uint32_t> map(decoded.num_points());
  std::vector<int> hits(original.num_points(), 0);
  for (std::size_t i = 0; i < decoded.num_points(); ++i) {
    std::size_t best = 0;
    double best_d = INFINITY;
    for (std::size_t j = 0; j < original.num_points(); ++j) {
      const double d = (decoded.points[i] - original.points[j]).cwiseAbs().maxCoeff();
      if (d < best_d) best_d = d, best = j;
    }
    EXPECT_LE(best_d, max_coord_error) << "decoded vertex " << i;
    map[i] = static_cast<std::uint32_t>(best);
    ++hits[best];
  }
  EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
  return map;
}

// x rounded to float32. The volatile store forces the rounding: GCC 12.2 -O2 -std=c++20 was
// seen to drop a plain (double)(float)x inside a std::map key built in place.
double as_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

// The exact float32 image of every original point, keyed for lookup.
std::map<std::array<double, 3>, std::uint32_t> float_images(const PolygonSoup& s) {
  std::map<std::array<double, 3>, std::uint32_t> m;
  for (std::size_t i = 0; i < s.num_points(); ++i) {
    const auto& p = s.points[i];
    const std::array<double, 3> key{as_float(p.x()), as_float(p.y()), as_float(p.z())};
    m.emplace(key, static_cast<std::uint32_t>(i));
  }
  return m;
}

void expect_lossless_round_trip(const PolygonSoup& original, const WriteOptions& options) {
  const PolygonSoup decoded = decode_draco(encode_draco(original, options), "round trip");
  ASSERT_EQ(decoded.num_points(), original.num_points());
  ASSERT_EQ(decoded.num_faces(), original.num_faces());
  EXPECT_EQ(degrees(decoded), degrees(original));
  const auto images = float_images(original);
  ASSERT_EQ(images.size(), original.num_points());  // test soups have distinct float points
  std::vector<std::uint32_t> map(decoded.num_points());
  for (std::size_t i = 0; i < decoded.num_points(); ++i) {
    const auto& p = decoded.points[i];
    const auto it = images.find({p.x(), p.y(), p.z()});
    ASSERT_NE(it, images.end()) << "decoded point " << i << " is not float(x) of any input point";
    map[i] = it->second;
  }
  EXPECT_EQ(polygon_set(decoded, map), polygon_set(original, identity(original.num_points())));
}

// Each face is well formed: >= 3 distinct corners, all indices in range, coordinates finite.
void expect_valid_soup(const PolygonSoup& s) {
  ASSERT_GE(s.num_faces(), 1u);
  for (const auto& p : s.points) ASSERT_TRUE(p.allFinite());
  for (std::size_t f = 0; f < s.num_faces(); ++f) {
    std::set<std::uint32_t> distinct;
    for (std::uint32_t v : s.face(f)) {
      ASSERT_LT(v, s.num_points());
      distinct.insert(v);
    }
    ASSERT_EQ(distinct.size(), s.degree(f));
    ASSERT_GE(s.degree(f), 3u);
  }
}

// --- decode of Draco's own test file ------------------------------------------------------------

TEST(DracoCodec, DecodesBunnyWeldedAndEdgeManifold) {
  const std::string bytes = read_bytes(fs::path(ACSMESH_TEST_DATA_DIR) / "bunny_gltf.drc");
  ASSERT_FALSE(bytes.empty());
  const PolygonSoup s = decode_draco(bytes, "bunny_gltf.drc");
  EXPECT_EQ(s.num_points(), 34834u);
  EXPECT_EQ(s.num_faces(), 69451u);
  EXPECT_TRUE(s.all_triangles());
  expect_valid_soup(s);
  // Undirected edge -> number of faces; welded correctly, no edge has more than two faces and
  // the scan's holes leave boundary edges (one face).
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_faces;
  for (std::size_t f = 0; f < s.num_faces(); ++f) {
    const auto face = s.face(f);
    for (std::size_t c = 0; c < face.size(); ++c) {
      std::uint32_t a = face[c], b = face[(c + 1) % face.size()];
      if (b < a) std::swap(a, b);
      ++edge_faces[{a, b}];
    }
  }
  std::size_t boundary = 0, non_manifold = 0;
  for (const auto& [edge, count] : edge_faces) {
    boundary += count == 1;
    non_manifold += count > 2;
  }
  EXPECT_EQ(non_manifold, 0u);
  EXPECT_GT(boundary, 0u);
  // Welding matters: without it nearly every edge would be a boundary edge.
  EXPECT_LT(boundary, edge_faces.size() / 20);
}

// --- round trips --------------------------------------------------------------------------------

TEST(DracoCodec, LosslessRoundTripKeepsCubeQuadsAtEverySpeed) {
  // Speeds >= 6 make Draco's edgebreaker store one position per point (split at the
  // added-edges seams); the decoder must weld them back.
  for (int speed = 0; speed <= 10; ++speed) {
    WriteOptions o;
    o.draco_speed = speed;
    SCOPED_TRACE("speed " + std::to_string(speed));
    expect_lossless_round_trip(unit_cube(), o);
  }
}

TEST(DracoCodec, LosslessRoundTripKeepsMixedPolygons) {
  const PolygonSoup s = mixed_soup();
  ASSERT_EQ(degrees(s), (std::map<std::size_t, std::size_t>{{3, 5}, {4, 20}, {5, 1}, {20, 2}}));
  expect_lossless_round_trip(s, WriteOptions{});
  WriteOptions fast;
  fast.draco_speed = 10;
  expect_lossless_round_trip(s, fast);
  WriteOptions smallest;
  smallest.draco_speed = 0;
  expect_lossless_round_trip(s, smallest);
}

TEST(DracoCodec, LosslessRoundTripOfGridIsExactToFloat32) {
  const PolygonSoup s = triangle_grid();
  ASSERT_EQ(s.num_faces(), 2048u);
  expect_lossless_round_trip(s, WriteOptions{});
}

TEST(DracoCodec, WithoutPreservePolygonsEverythingComesBackAsFanTriangles) {
  WriteOptions o;
  o.draco_preserve_polygons = false;
  const PolygonSoup s = mixed_soup();
  const PolygonSoup d = decode_draco(encode_draco(s, o), "tri");
  EXPECT_TRUE(d.all_triangles());
  std::size_t expected = 0;
  for (std::size_t f = 0; f < s.num_faces(); ++f) expected += s.degree(f) - 2;
  EXPECT_EQ(d.num_faces(), expected);
  EXPECT_EQ(d.num_points(), s.num_points());
}

TEST(DracoCodec, QuantizedRoundTripStaysWithinGridStep) {
  for (const PolygonSoup& s : {triangle_grid(), mixed_soup(), unit_cube()}) {
    WriteOptions o;
    o.draco_position_bits = 11;
    const PolygonSoup d = decode_draco(encode_draco(s, o), "q11");
    ASSERT_EQ(d.num_points(), s.num_points());
    ASSERT_EQ(d.num_faces(), s.num_faces());
    EXPECT_EQ(degrees(d), degrees(s));
    Eigen::Vector3d lo = s.points[0], hi = s.points[0];
    for (const auto& p : s.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double tolerance = (hi - lo).maxCoeff() / std::pow(2.0, 11);
    const auto map = match_points(d, s, tolerance);
    EXPECT_EQ(polygon_set(d, map), polygon_set(s, identity(s.num_points())));
  }
}

TEST(DracoCodec, QuantizedIsSmallerThanLossless) {
  const PolygonSoup s = triangle_grid();
  WriteOptions q;
  q.draco_position_bits = 11;
  EXPECT_LT(encode_draco(s, q).size(), encode_draco(s, WriteOptions{}).size());
}

TEST(DracoCodec, RejectsInvalidWriteOptionsAndBadSoups) {
  WriteOptions o;
  o.draco_position_bits = 31;
  EXPECT_THROW(encode_draco(unit_cube(), o), InputError);
  o.draco_position_bits = 0;
  o.draco_speed = 11;
  EXPECT_THROW(encode_draco(unit_cube(), o), InputError);
  PolygonSoup bad = unit_cube();
  bad.corners[3] = 99;
  EXPECT_THROW(encode_draco(bad, WriteOptions{}), InputError);
  // Nothing to encode: either the encoder refuses or the decoder does, never a crash.
  EXPECT_THROW(decode_draco(encode_draco(PolygonSoup{}, WriteOptions{}), "empty"), InputError);
  PolygonSoup nan = unit_cube();
  nan.points[2].y() = NAN;
  EXPECT_THROW(encode_draco(nan, WriteOptions{}), InputError);
}

TEST(DracoCodec, WritesSchemaMarkerAndDracoPolygonConvention) {
  const std::string bytes = encode_draco(unit_cube(), WriteOptions{});
  EXPECT_NE(bytes.find("acsmesh_schema"), std::string::npos);
  EXPECT_NE(bytes.find("added_edges"), std::string::npos);
  ASSERT_GE(bytes.size(), 11u);
  EXPECT_EQ(bytes.substr(0, 5), "DRACO");
  EXPECT_EQ(bytes[5], 2);  // bitstream 2.2
  EXPECT_EQ(bytes[6], 2);
}

// --- interop with Debian's draco tools ----------------------------------------------------------

bool have_tool(const char* path) {
  return fs::exists(path);
}

std::string cube_obj() {
  return "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
}

TEST(DracoCodec, DecodesDracoEncoderOutputWithAndWithoutPolygons) {
  if (!have_tool("/usr/bin/draco_encoder")) GTEST_SKIP() << "/usr/bin/draco_encoder missing";
  const fs::path dir = temp_dir("enc");
  write_bytes(dir / "cube.obj", cube_obj());
  struct Case {
    const char* flags;
    std::size_t faces;
    std::size_t degree;
    char method;  // header byte 8: 0 sequential, 1 edgebreaker
  };
  for (const Case& c : {Case{"-preserve_polygons", 6, 4, 1}, Case{"", 12, 3, 1},
                        Case{"-preserve_polygons -cl 0", 6, 4, 0}}) {
    const fs::path out = dir / "cube.drc";
    fs::remove(out);
    const std::string cmd = "/usr/bin/draco_encoder -i '" + (dir / "cube.obj").string() + "' -o '" +
                            out.string() + "' -qp 0 " + c.flags + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string bytes = read_bytes(out);
    ASSERT_GT(bytes.size(), 11u);
    EXPECT_EQ(bytes[8], c.method) << c.flags;
    const PolygonSoup s = decode_draco(bytes, out.string());
    EXPECT_EQ(s.num_points(), 8u) << c.flags;
    ASSERT_EQ(s.num_faces(), c.faces) << c.flags;
    for (std::size_t f = 0; f < s.num_faces(); ++f) EXPECT_EQ(s.degree(f), c.degree);
    // Lossless: corners of the unit cube exactly, each once.
    std::set<std::array<double, 3>> corners;
    for (const auto& p : s.points) corners.insert({p.x(), p.y(), p.z()});
    EXPECT_EQ(corners.size(), 8u);
    for (const auto& p : corners) {
      for (double x : p) EXPECT_TRUE(x == 0.0 || x == 1.0);
    }
  }
  fs::remove_all(dir);
}

TEST(DracoCodec, DracoDecoderRebuildsOurPolygons) {
  if (!have_tool("/usr/bin/draco_decoder")) GTEST_SKIP() << "/usr/bin/draco_decoder missing";
  const fs::path dir = temp_dir("dec");
  write_bytes(dir / "ours.drc", encode_draco(mixed_soup(), WriteOptions{}));
  const std::string cmd = "/usr/bin/draco_decoder -i '" + (dir / "ours.drc").string() + "' -o '" +
                          (dir / "ours.obj").string() + "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream obj(dir / "ours.obj");
  std::map<std::size_t, std::size_t> face_degrees;
  std::string line;
  while (std::getline(obj, line)) {
    if (line.rfind("f ", 0) != 0) continue;
    std::istringstream words(line.substr(2));
    std::string w;
    std::size_t n = 0;
    while (words >> w) ++n;
    ++face_degrees[n];
  }
  EXPECT_EQ(face_degrees, degrees(mixed_soup()));
  fs::remove_all(dir);
}

// --- hostile input ------------------------------------------------------------------------------

InputError::Kind kind_of(const std::string& bytes, const ReadLimits& limits = {}) {
  try {
    decode_draco(bytes, "hostile", limits);
  } catch (const InputError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no InputError";
  return InputError::Kind::kIo;
}

std::string varint(std::uint64_t v) {
  std::string out;
  do {
    const char b = static_cast<char>(v & 0x7f);
    v >>= 7;
    out.push_back(v ? static_cast<char>(b | 0x80) : b);
  } while (v);
  return out;
}

std::string header(int major, int minor, int method, std::uint16_t flags = 0) {
  std::string h = "DRACO";
  h += {static_cast<char>(major),  static_cast<char>(minor),        1,
        static_cast<char>(method), static_cast<char>(flags & 0xff), static_cast<char>(flags >> 8)};
  return h;
}

TEST(DracoCodec, RejectsEmptyMagicOnlyAndJunk) {
  EXPECT_EQ(kind_of(""), InputError::Kind::kUnknownFormat);
  EXPECT_EQ(kind_of("DRACO"), InputError::Kind::kTruncated);
  EXPECT_EQ(kind_of("ply\nformat ascii 1.0\n"), InputError::Kind::kUnknownFormat);
  std::mt19937 rng(1234);
  for (int len : {1, 7, 64, 1000}) {
    std::string junk(static_cast<std::size_t>(len), '\0');
    for (char& c : junk) c = static_cast<char>(rng());
    EXPECT_THROW(decode_draco(junk, "junk"), InputError);
    junk.replace(0, std::min<std::size_t>(5, junk.size()),
                 std::string("DRACO").substr(0, junk.size()));
    EXPECT_THROW(decode_draco(junk, "junk"), InputError);
  }
}

TEST(DracoCodec, EveryTruncationOfAValidFileThrows) {
  for (const WriteOptions& o : {WriteOptions{}, WriteOptions{true, 11, 5, false}}) {
    const std::string full = encode_draco(unit_cube(), o);
    ASSERT_NO_THROW(decode_draco(full, "full"));
    for (std::size_t n = 0; n < full.size(); ++n) {
      EXPECT_THROW(decode_draco(full.substr(0, n), "prefix"), InputError) << "prefix " << n;
    }
  }
}

TEST(DracoCodec, RejectsLegacyAndUnknownBitstreams) {
  const std::string valid = encode_draco(unit_cube(), WriteOptions{});
  for (auto [major, minor] : {std::pair{1, 0}, {2, 0}, {2, 1}, {2, 3}, {3, 0}}) {
    std::string b = valid;
    b[5] = static_cast<char>(major);
    b[6] = static_cast<char>(minor);
    try {
      decode_draco(b, "old.drc");
      ADD_FAILURE() << major << "." << minor << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), InputError::Kind::kUnknownFormat);
      EXPECT_EQ(e.location(), "byte 5");
      const bool legacy = major < 2 || (major == 2 && minor < 2);
      EXPECT_EQ(e.detail().find("legacy") != std::string::npos, legacy) << e.what();
    }
  }
  std::string point_cloud = valid;
  point_cloud[7] = 0;
  EXPECT_EQ(kind_of(point_cloud), InputError::Kind::kUnknownFormat);
  std::string method = valid;
  method[8] = 2;
  EXPECT_EQ(kind_of(method), InputError::Kind::kUnknownFormat);
}

TEST(DracoCodec, RejectsHugeDeclaredCountsBeforeDecoding) {
  // Edgebreaker: traversal, vertices, faces, attribute data, symbols, splits.
  const std::string eb = header(2, 2, 1) + '\0' + varint(2'000'000'000) + varint(2'000'000'000) +
                         '\0' + varint(2'000'000'000) + varint(0) + std::string(16, '\0');
  try {
    decode_draco(eb, "eb.drc");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::kTooLarge);
    EXPECT_EQ(e.location(), "byte 17");  // the face count follows 11 + 1 + 5 bytes
  }
  // Counts within the 32-bit range that only overflow when summed (vertices + split symbols).
  ReadLimits tight;
  tight.max_vertices = 1000;
  const std::string split = header(2, 2, 1) + '\0' + varint(0xffffff00u) + varint(500) + '\0' +
                            varint(400) + varint(300) + std::string(16, '\0');
  EXPECT_EQ(kind_of(split, tight), InputError::Kind::kTooLarge);
  // Sequential: faces, points.
  const std::string seq =
      header(2, 2, 0) + varint(1) + varint(2'000'000'000) + std::string(16, '\1');
  EXPECT_EQ(kind_of(seq), InputError::Kind::kTooLarge);
  // Limits apply to real files too.
  ReadLimits small;
  small.max_faces = 100;
  const std::string grid = encode_draco(triangle_grid(), WriteOptions{});
  EXPECT_EQ(kind_of(grid, small), InputError::Kind::kTooLarge);
  EXPECT_NO_THROW(check_draco_header(grid, "grid", ReadLimits{}));
  ReadLimits bytes_cap;
  bytes_cap.max_bytes = grid.size() - 1;
  EXPECT_EQ(kind_of(grid, bytes_cap), InputError::Kind::kTooLarge);
}

TEST(DracoCodec, RejectsMalformedMetadataInTheGuard) {
  // A metadata value that declares more bytes than the data holds.
  const std::string big = header(2, 2, 1, 0x8000) + varint(0) + varint(1) + '\1' + 'a' +
                          varint(0xfffffff0u) + std::string(32, '\0');
  EXPECT_EQ(kind_of(big), InputError::Kind::kTruncated);
  // Sub-metadata nested 200 levels deep (each level: empty name, no entries, one child).
  std::string deep = header(2, 2, 1, 0x8000) + varint(0) + varint(0) + varint(1);
  for (int i = 0; i < 200; ++i) deep += std::string("\0\0\1", 3);
  deep += std::string("\0\0\0", 3) + std::string(32, '\0');
  EXPECT_EQ(kind_of(deep), InputError::Kind::kMalformed);
  // Attribute metadata count far beyond what the data can hold.
  const std::string many = header(2, 2, 1, 0x8000) + varint(1'000'000'000) + std::string(64, '\0');
  EXPECT_EQ(kind_of(many), InputError::Kind::kMalformed);
}

TEST(DracoCodec, ByteFlippedFilesDecodeValidlyOrThrow) {
  const std::string valid = encode_draco(mixed_soup(), WriteOptions{});
  std::mt19937 rng(20261213);
  int decoded = 0, rejected = 0;
  for (int i = 0; i < 200; ++i) {
    std::string b = valid;
    const int flips = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < flips; ++k) {
      b[rng() % b.size()] ^= static_cast<char>(1 + rng() % 255);
    }
    try {
      expect_valid_soup(decode_draco(b, "flipped"));
      ++decoded;
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(decoded + rejected, 200);
  EXPECT_GT(rejected, 0);
}

TEST(DracoCodec, StoredBadFilesAreRejected) {
  const fs::path dir = fs::path(ACSMESH_TEST_DATA_DIR) / "bad" / "draco";
  ASSERT_TRUE(fs::exists(dir));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".drc") continue;
    ++files;
    EXPECT_THROW(decode_draco(read_bytes(entry.path()), entry.path().filename().string()),
                 InputError)
        << entry.path();
  }
  EXPECT_GE(files, 5);
}

TEST(DracoCodec, BoolPositionIsRejectedByTypeNotConverted) {
  const fs::path file = fs::path(ACSMESH_TEST_DATA_DIR) / "bad" / "draco" / "bool_position_seq.drc";
  try {
    decode_draco(read_bytes(file), "bool_position_seq.drc");
    ADD_FAILURE() << "DT_BOOL position accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputError::Kind::kMalformed);
    EXPECT_NE(e.detail().find("data type 11"), std::string::npos) << e.what();
  }
  // The same mesh with the data type patched to UINT8 decodes: the rejection is about the type.
  std::string bytes = read_bytes(file);
  const std::string descriptor("\x00\x0b\x03\x00\x00",
                               5);  // POSITION, DT_BOOL, 3, !normalized, id 0
  const std::size_t at = bytes.find(descriptor);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 1] = 2;  // DT_UINT8
  const PolygonSoup s = decode_draco(bytes, "uint8");
  EXPECT_EQ(s.num_faces(), 2u);
  EXPECT_EQ(s.points[0].x(), 250.0);
}

// Encodes triangles with explicit per-corner added-edge flags through Draco's own API
// (sequential, lossless), to feed the decoder flag patterns our encoder never writes.
std::string encode_flagged(const std::vector<std::array<float, 3>>& points,
                           const std::vector<std::array<std::uint32_t, 3>>& tris,
                           const std::vector<std::array<std::uint8_t, 3>>& flags) {
  draco::Mesh mesh;
  mesh.set_num_points(static_cast<std::uint32_t>(3 * tris.size()));  // one point per corner
  mesh.SetNumFaces(tris.size());
  draco::GeometryAttribute pos_desc;
  pos_desc.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
  draco::PointAttribute* pos =
      mesh.attribute(mesh.AddAttribute(pos_desc, false, static_cast<std::uint32_t>(points.size())));
  for (std::size_t i = 0; i < points.size(); ++i) {
    pos->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(i)),
                           points[i].data());
  }
  draco::GeometryAttribute flag_desc;
  flag_desc.Init(draco::GeometryAttribute::GENERIC, nullptr, 1, draco::DT_UINT8, false, 1, 0);
  const int flag_id = mesh.AddAttribute(flag_desc, false, 2);
  draco::PointAttribute* flag = mesh.attribute(flag_id);
  for (const std::uint8_t v : {std::uint8_t{0}, std::uint8_t{1}}) {
    flag->SetAttributeValue(draco::AttributeValueIndex(v), &v);
  }
  for (std::size_t t = 0; t < tris.size(); ++t) {
    draco::Mesh::Face face;
    for (int c = 0; c < 3; ++c) {
      const draco::PointIndex p(static_cast<std::uint32_t>(3 * t + c));
      face[c] = p;
      pos->SetPointMapEntry(p, draco::AttributeValueIndex(tris[t][c]));
      flag->SetPointMapEntry(p, draco::AttributeValueIndex(flags[t][c]));
    }
    mesh.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(t)), face);
  }
  mesh.DeduplicatePointIds();
  auto md = std::make_unique<draco::AttributeMetadata>();
  md->AddEntryString("name", "added_edges");
  mesh.AddAttributeMetadata(flag_id, std::move(md));
  draco::Encoder encoder;
  encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
  draco::EncoderBuffer buffer;
  EXPECT_TRUE(encoder.EncodeMeshToBuffer(mesh, &buffer).ok());
  return std::string(buffer.data(), buffer.size());
}

TEST(DracoCodec, ConsistentForeignFlagsMerge) {
  // A quad 0 1 2 3 split along 1-3 (not a fan from corner 0), the chord flagged on both sides.
  const std::vector<std::array<float, 3>> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const PolygonSoup d =
      decode_draco(encode_flagged(pts, {{0, 1, 3}, {1, 2, 3}}, {{{1, 0, 0}}, {{0, 1, 0}}}), "quad");
  ASSERT_EQ(d.num_faces(), 1u);
  ASSERT_EQ(d.degree(0), 4u);
  // Corner order of the original loop (up to rotation): 0 1 2 3 by position.
  std::vector<double> xy;
  for (std::uint32_t v : d.face(0)) xy.push_back(d.points[v].x() + 2 * d.points[v].y());
  std::rotate(xy.begin(), std::min_element(xy.begin(), xy.end()), xy.end());
  EXPECT_EQ(xy, (std::vector<double>{0, 1, 3, 2}));
}

TEST(DracoCodec, InconsistentFlagsFallBackToTriangles) {
  // Center vertex 4 inside the square 0 1 2 3: four triangles with every spoke flagged would
  // merge into a "polygon" with an inner vertex, which is no simple loop.
  const std::vector<std::array<float, 3>> pts{
      {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 0}};
  const std::vector<std::array<std::uint32_t, 3>> fan{{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}};
  const std::vector<std::array<std::uint8_t, 3>> spokes{
      {{0, 1, 1}}, {{0, 1, 1}}, {{0, 1, 1}}, {{0, 1, 1}}};
  PolygonSoup d = decode_draco(encode_flagged(pts, fan, spokes), "inner vertex");
  expect_valid_soup(d);
  EXPECT_EQ(d.num_faces(), 4u);
  EXPECT_TRUE(d.all_triangles());
  // A flag on a boundary edge (no neighbour across it): the triangle stays.
  d = decode_draco(encode_flagged(pts, {{0, 1, 2}}, {{{1, 1, 1}}}), "boundary flag");
  EXPECT_EQ(d.num_faces(), 1u);
  EXPECT_TRUE(d.all_triangles());
  // A flagged edge shared by three triangles (non-manifold): no merge across it.
  const std::vector<std::array<float, 3>> fin{
      {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  d = decode_draco(encode_flagged(fin, {{0, 1, 2}, {1, 0, 3}, {1, 0, 4}},
                                  {{{0, 0, 1}}, {{0, 0, 1}}, {{0, 0, 0}}}),
                   "fin");
  expect_valid_soup(d);
  EXPECT_EQ(d.num_faces(), 3u);
  EXPECT_TRUE(d.all_triangles());
}

TEST(DracoCodec, NonSimplePolygonIsEncodedAsTriangles) {
  // 0 1 2 0 3 4 visits vertex 0 twice: it cannot be one simple loop, so it is not flagged.
  PolygonSoup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  s.add_face(Face{0, 1, 2, 0, 3, 4});
  const PolygonSoup d = decode_draco(encode_draco(s, WriteOptions{}), "bowtie");
  expect_valid_soup(d);
  EXPECT_EQ(d.num_faces(), 2u);
  EXPECT_TRUE(d.all_triangles());
}

}  // namespace
}  // namespace acsmesh
