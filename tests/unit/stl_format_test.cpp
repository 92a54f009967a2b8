#include "io/stl_format.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "acsmesh/input_error.hpp"

namespace acsmesh::io {
namespace {

using Kind = InputError::Kind;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

InputError read_error(const std::string& bytes, const ReadLimits& limits = {}) {
  try {
    read_stl(bytes, "test.stl", limits);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "read_stl accepted bad input";
  return InputError(Kind::kMalformed, "", "", "no error");
}

// A binary STL assembled facet by facet (normals left zero, as the reader ignores them).
class BinaryStl {
 public:
  explicit BinaryStl(std::string header80 = "test", std::uint32_t declared = 0) {
    header80.resize(80, ' ');
    s_ = header80;
    put_u32(declared);
  }
  BinaryStl& facet(const std::array<std::array<float, 3>, 3>& corners) {
    for (int k = 0; k < 3; ++k) put_f(0.f);
    for (auto& c : corners)
      for (float v : c) put_f(v);
    s_.append(2, '\0');
    std::uint32_t n;
    std::memcpy(&n, s_.data() + 80, 4);
    ++n;
    std::memcpy(s_.data() + 80, &n, 4);
    return *this;
  }
  std::string& str() { return s_; }

 private:
  void put_f(float v) { s_.append(reinterpret_cast<const char*>(&v), 4); }
  void put_u32(std::uint32_t v) { s_.append(reinterpret_cast<const char*>(&v), 4); }
  std::string s_;
};

using Tri = std::array<std::array<double, 3>, 3>;

// Triangles as position triples, rotated to start at the smallest corner (orientation kept),
// so that two soups can be compared independently of vertex numbering.
std::vector<Tri> triangles_by_position(const PolygonSoup& soup) {
  std::vector<Tri> out;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    auto ids = soup.face(f);
    for (std::size_t i = 1; i + 1 < ids.size(); ++i) {
      Tri t;
      const std::uint32_t c[3] = {ids[0], ids[i], ids[i + 1]};
      for (int k = 0; k < 3; ++k) {
        for (int a = 0; a < 3; ++a) t[k][a] = soup.points[c[k]][a];
      }
      std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
      out.push_back(t);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(StlFormat, PlateHolesIsBinaryDespiteSolidHeaderAndWeldsClosed) {
  std::string bytes = slurp(std::string(ACSMESH_TEST_DATA_DIR) + "/plate_holes.STL");
  ASSERT_GT(bytes.size(), 84u);
  ASSERT_EQ(bytes.compare(0, 5, "solid"), 0);  // the trap this test is about
  PolygonSoup soup = read_stl(bytes, "plate_holes.STL", {});
  EXPECT_EQ(soup.num_faces(), 1252u);
  EXPECT_EQ(soup.num_points(), 618u);
  EXPECT_TRUE(soup.all_triangles());
  // Closed: every undirected edge is shared by exactly two facets.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    auto t = soup.face(f);
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  EXPECT_EQ(uses.size(), 3 * soup.num_faces() / 2);
  for (const auto& [edge, n] : uses) {
    EXPECT_EQ(n, 2) << "edge " << edge.first << "-" << edge.second;
  }
  // Euler characteristic of a closed plate with holes is even and at most 2.
  long chi = static_cast<long>(soup.num_points()) - static_cast<long>(uses.size()) +
             static_cast<long>(soup.num_faces());
  EXPECT_EQ(chi % 2, 0);
  EXPECT_LE(chi, 2);
}

PolygonSoup float_exact_soup() {
  PolygonSoup soup;
  soup.points = {{0, 0, 0},    {1.5, 0, 0},       {1.5, 2.25, 0},
                 {0, 2.25, 0}, {0.75, 1.0, -0.0}, {0.1f, 0.2f, 3.0e-5f}};
  std::vector<std::uint32_t> quad{0, 1, 2, 3}, tri{1, 5, 2}, tri2{0, 4, 1};
  soup.add_face(quad);
  soup.add_face(tri);
  soup.add_face(tri2);
  return soup;
}

TEST(StlFormat, BinaryRoundTripKeepsTrianglesAfterWelding) {
  PolygonSoup soup = float_exact_soup();
  std::string bytes = write_stl(soup, true);
  EXPECT_EQ(bytes.compare(0, 18, "acsmesh binary STL"), 0);
  EXPECT_EQ(bytes.size(), 84u + 50u * 4u);  // the quad became two triangles
  PolygonSoup back = read_stl(bytes, "rt.stl", {});
  EXPECT_EQ(back.num_faces(), 4u);
  EXPECT_EQ(back.num_points(), soup.num_points());  // welded back to shared vertices
  EXPECT_EQ(triangles_by_position(back), triangles_by_position(soup));
}

TEST(StlFormat, BinaryWriterStoresUnitNormalsFromGeometry) {
  PolygonSoup soup = float_exact_soup();
  std::string bytes = write_stl(soup, true);
  for (std::size_t f = 0; f < 4; ++f) {
    float v[12];
    std::memcpy(v, bytes.data() + 84 + 50 * f, sizeof(v));
    Eigen::Vector3d n(v[0], v[1], v[2]);
    Eigen::Vector3d a(v[3], v[4], v[5]), b(v[6], v[7], v[8]), c(v[9], v[10], v[11]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6) << f;
    EXPECT_GT(n.dot((b - a).cross(c - a)), 0.0) << f;
  }
}

TEST(StlFormat, AsciiRoundTripIsExactInDouble) {
  PolygonSoup soup = float_exact_soup();
  soup.points[5] = {0.1, 1.0 / 3.0, 1e-300};  // not representable in float: ASCII keeps it
  std::string text = write_stl(soup, false);
  EXPECT_EQ(text.compare(0, 6, "solid "), 0);
  PolygonSoup back = read_stl(text, "rt.stl", {});
  EXPECT_EQ(back.num_points(), soup.num_points());
  EXPECT_EQ(triangles_by_position(back), triangles_by_position(soup));
}

TEST(StlFormat, AsciiWithCrlfBlanksMissingNameAndTwoSolids) {
  std::string text =
      "solid\r\n"
      "  facet normal 0 0 1\r\n    outer loop\r\n"
      "      vertex 0 0 0\r\n      vertex 1 0 0\r\n\t vertex   0  1  0 \r\n"
      "    endloop\r\n  endfacet\r\n"
      "endsolid\r\n"
      "SOLID second part\r\n"
      "FACET NORMAL 0 0 -1\r\nOUTER LOOP\r\nVERTEX 1 0 0\r\nVERTEX 0 0 0\r\n"
      "VERTEX 0 -1 0\r\nENDLOOP\r\nENDFACET\r\n"
      "ENDSOLID second part\r\n";
  PolygonSoup soup = read_stl(text, "crlf.stl", {});
  EXPECT_EQ(soup.num_faces(), 2u);
  EXPECT_EQ(soup.num_points(), 4u);  // (0,0,0) and (1,0,0) are shared across the solids
  EXPECT_EQ(soup.face(1)[0], soup.face(0)[1]);
  EXPECT_EQ(soup.face(1)[1], soup.face(0)[0]);
}

TEST(StlFormat, SignedZeroWeldsWithZero) {
  BinaryStl b;
  b.facet({{{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}}});
  b.facet({{{-0.f, 0.f, -0.f}, {0.f, -1.f, 0.f}, {1.f, 0.f, 0.f}}});
  PolygonSoup soup = read_stl(b.str(), "z.stl", {});
  EXPECT_EQ(soup.num_points(), 4u);
}

TEST(StlFormat, DegenerateFacetsAreDroppedAndCounted) {
  BinaryStl b;
  b.facet({{{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}}});
  b.facet({{{0.f, 0.f, 0.f}, {0.f, 0.f, 0.f}, {0.f, 1.f, 0.f}}});  // two equal corners
  b.facet({{{2.f, 2.f, 2.f}, {2.f, 2.f, 2.f}, {2.f, 2.f, 2.f}}});  // a point
  PolygonSoup soup = read_stl(b.str(), "deg.stl", {});
  EXPECT_EQ(soup.num_faces(), 1u);
  EXPECT_EQ(soup.repeated_corners_dropped, 3u);  // 1 + 2 repeated corners
}

// ----- bad inputs ------------------------------------------------------------------------

TEST(StlFormatErrors, TruncatedBinaryNamesDeclaredCountAndSize) {
  std::string bytes = slurp(std::string(ACSMESH_TEST_DATA_DIR) + "/plate_holes.STL");
  ASSERT_FALSE(bytes.empty());
  bytes.resize(bytes.size() - 30);  // "solid" header, but binary bytes: still binary
  InputError e = read_error(bytes);
  EXPECT_EQ(e.kind(), Kind::kTruncated);
  EXPECT_NE(e.detail().find("1252 facets"), std::string::npos) << e.what();
  EXPECT_NE(e.detail().find(std::to_string(bytes.size()) + " bytes"), std::string::npos);

  BinaryStl b("binary");
  b.facet({{{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}}});
  b.str().resize(84 + 49);
  EXPECT_EQ(read_error(b.str()).kind(), Kind::kTruncated);
}

TEST(StlFormatErrors, HeaderClaimingBillionFacetsFailsBeforeAllocating) {
  BinaryStl b("binary", 1'000'000'000u);
  b.str().append(100, '\0');
  InputError e = read_error(b.str());
  EXPECT_EQ(e.kind(), Kind::kTooLarge);
  EXPECT_NE(e.detail().find("1000000000"), std::string::npos);
  EXPECT_EQ(e.location(), "byte 80");
}

TEST(StlFormatErrors, NonFiniteBinaryNamesFacetAndOffset) {
  BinaryStl b;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  b.facet({{{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}}});
  b.facet({{{0.f, 0.f, 0.f}, {1.f, nan, 0.f}, {0.f, 1.f, 0.f}}});
  InputError e = read_error(b.str());
  EXPECT_EQ(e.kind(), Kind::kNonFinite);
  // facet 1 starts at 84 + 50; corner 1, y: + 12 (normal) + 12 + 4.
  EXPECT_EQ(e.location(), "byte " + std::to_string(84 + 50 + 12 + 12 + 4));
  EXPECT_NE(e.detail().find("facet 1"), std::string::npos) << e.what();
}

TEST(StlFormatErrors, NonFiniteAsciiNamesFacetAndLine) {
  std::string text =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n";
  InputError e = read_error(text);
  EXPECT_EQ(e.kind(), Kind::kNonFinite);
  EXPECT_EQ(e.location(), "line 12");
  EXPECT_NE(e.detail().find("facet 1"), std::string::npos) << e.what();
}

TEST(StlFormatErrors, MalformedAndTruncatedAscii) {
  InputError t = read_error("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n");
  EXPECT_EQ(t.kind(), Kind::kTruncated);
  EXPECT_NE(t.detail().find("facet 0"), std::string::npos);
  InputError q = read_error(
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "vertex 1 1 0\nendloop\nendfacet\nendsolid t\n");
  EXPECT_EQ(q.kind(), Kind::kMalformed);
  EXPECT_EQ(q.location(), "line 7");
  EXPECT_EQ(read_error("hello").kind(), Kind::kUnknownFormat);
}

TEST(StlFormatErrors, AsciiFacetCountAboveLimit) {
  std::string facet =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\n";
  ReadLimits limits;
  limits.max_faces = 2;
  std::string text = "solid t\n" + facet + facet + facet + "endsolid t\n";
  EXPECT_EQ(read_error(text, limits).kind(), Kind::kTooLarge);
}

void expect_valid_or_input_error(const std::string& bytes) {
  try {
    PolygonSoup soup = read_stl(bytes, "fuzz.stl", {});
    for (std::uint32_t id : soup.corners) ASSERT_LT(id, soup.num_points());
    ASSERT_TRUE(soup.all_triangles());
  } catch (const InputError&) {
  }
}

TEST(StlFormatErrors, EveryTruncationAndRandomDamageIsHandled) {
  PolygonSoup soup = float_exact_soup();
  for (bool binary : {true, false}) {
    const std::string good = write_stl(soup, binary);
    for (std::size_t n = 0; n < good.size(); ++n) {
      if (binary) {
        EXPECT_THROW(read_stl(good.substr(0, n), "cut.stl", {}), InputError) << n;
      } else {
        expect_valid_or_input_error(good.substr(0, n));
      }
    }
    std::mt19937 rng(binary ? 3 : 5);
    for (int round = 0; round < 3000; ++round) {
      std::string bad = good;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) {
        bad[rng() % bad.size()] = static_cast<char>(rng() & 0xFF);
      }
      expect_valid_or_input_error(bad);
    }
  }
}

}  // namespace
}  // namespace acsmesh::io
