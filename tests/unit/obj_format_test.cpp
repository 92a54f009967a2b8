// OBJ reading and writing through the public mesh_io.hpp entry points.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "acsmesh/input_error.hpp"
#include "acsmesh/mesh_io.hpp"

namespace acsmesh {
namespace {

using Kind = InputError::Kind;
using ::testing::HasSubstr;

std::string slurp(const std::string& name) {
  std::ifstream in(std::string(ACSMESH_TEST_DATA_DIR) + "/" + name, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

PolygonSoup obj(std::string_view text, const ReadLimits& limits = {}) {
  return read_mesh_bytes(text, MeshFormat::kObj, "test.obj", limits);
}

std::optional<InputError> obj_error(std::string_view text, const ReadLimits& limits = {}) {
  try {
    obj(text, limits);
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// Asserts that reading fails with `kind` and that the message names the source and `line`.
void expect_obj_error(std::string_view text, Kind kind, int line, const ReadLimits& limits = {}) {
  std::optional<InputError> e = obj_error(text, limits);
  ASSERT_TRUE(e.has_value()) << "no error for:\n" << text;
  EXPECT_EQ(e->kind(), kind) << e->what();
  EXPECT_THAT(e->what(), HasSubstr("test.obj:line " + std::to_string(line) + ":"));
}

std::map<std::size_t, std::size_t> degree_histogram(const PolygonSoup& soup) {
  std::map<std::size_t, std::size_t> h;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) ++h[soup.degree(f)];
  return h;
}

bool all_indices_valid(const PolygonSoup& soup) {
  for (std::uint32_t v : soup.corners) {
    if (v >= soup.num_points()) return false;
  }
  return true;
}

// Counts coordinates whose bit patterns differ (so -0.0 vs 0.0 and last-bit errors show up).
std::size_t bit_differences(const PolygonSoup& a, const PolygonSoup& b) {
  std::size_t diff = 0;
  for (std::size_t i = 0; i < a.num_points(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::bit_cast<std::uint64_t>(a.points[i][k]) !=
          std::bit_cast<std::uint64_t>(b.points[i][k])) {
        ++diff;
      }
    }
  }
  return diff;
}

void expect_identical(const PolygonSoup& a, const PolygonSoup& b) {
  ASSERT_EQ(a.num_points(), b.num_points());
  EXPECT_EQ(bit_differences(a, b), 0u);
  EXPECT_EQ(a.face_start, b.face_start);
  EXPECT_EQ(a.corners, b.corners);
}

TEST(ObjFormat, CylinderKeepsItsTwoCapPolygons) {
  PolygonSoup soup = obj(slurp("cylinder.obj"));
  EXPECT_EQ(soup.num_points(), 220u);
  auto h = degree_histogram(soup);
  EXPECT_EQ(h.size(), 2u);
  EXPECT_EQ(h[20], 2u);
  EXPECT_EQ(h[4], 200u);
  EXPECT_TRUE(all_indices_valid(soup));
}

TEST(ObjFormat, SpotControlMeshHasMixedDegrees) {
  PolygonSoup soup = obj(slurp("spot_control_mesh.obj"));
  EXPECT_EQ(soup.num_points(), 188u);
  auto h = degree_histogram(soup);
  EXPECT_EQ(h.size(), 3u);
  EXPECT_EQ(h[3], 4u);
  EXPECT_EQ(h[4], 160u);
  EXPECT_EQ(h[5], 16u);
  EXPECT_TRUE(all_indices_valid(soup));
}

TEST(ObjFormat, SuzanneQuadsAndTriangles) {
  PolygonSoup soup = obj(slurp("suzanne.obj"));
  EXPECT_EQ(soup.num_points(), 507u);
  auto h = degree_histogram(soup);
  EXPECT_EQ(h.size(), 2u);
  EXPECT_EQ(h[4], 468u);
  EXPECT_EQ(h[3], 32u);
  // First face is "f 47//1 1//1 3//1 45//1".
  ASSERT_GE(soup.num_faces(), 1u);
  EXPECT_THAT(std::vector<std::uint32_t>(soup.face(0).begin(), soup.face(0).end()),
              ::testing::ElementsAre(46u, 0u, 2u, 44u));
  EXPECT_EQ(soup.points[0], Eigen::Vector3d(1.691193, 0.955321, 1.116992));
}

TEST(ObjFormat, BeetleWithNormalsReads) {
  PolygonSoup soup = obj(slurp("beetle.obj"));
  EXPECT_EQ(soup.num_points(), 1148u);
  EXPECT_EQ(soup.num_faces(), 2053u);
  EXPECT_TRUE(all_indices_valid(soup));
}

TEST(ObjFormat, RoundTripOfRealFilesIsExact) {
  for (const char* name : {"suzanne.obj", "cylinder.obj", "spot_control_mesh.obj"}) {
    SCOPED_TRACE(name);
    PolygonSoup a = obj(slurp(name));
    PolygonSoup b = obj(write_mesh_bytes(a, MeshFormat::kObj));
    expect_identical(a, b);
  }
}

TEST(ObjFormat, RoundTripOfHardDoublesIsBitExact) {
  PolygonSoup soup;
  const double hard[] = {1.0 / 3.0,
                         -0.0,
                         0.1,
                         1e-300,
                         std::numeric_limits<double>::denorm_min(),
                         std::numeric_limits<double>::max(),
                         -std::numeric_limits<double>::min(),
                         123456789.123456789,
                         std::nextafter(1.0, 2.0)};
  for (double a : hard) soup.points.emplace_back(a, -a, a * 0.5);
  std::vector<std::uint32_t> f{0, 1, 2, 3, 4, 5, 6, 7, 8};
  soup.add_face(f);
  PolygonSoup back = obj(write_mesh_bytes(soup, MeshFormat::kObj));
  expect_identical(soup, back);
}

TEST(ObjFormat, NegativeIndicesAreRelativeToTheLatestVertex) {
  PolygonSoup soup =
      obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n"
          "v 2 0 0\nv 2 1 0\nf -4 -2 -1 -3\n");
  ASSERT_EQ(soup.num_faces(), 2u);
  EXPECT_THAT(std::vector<std::uint32_t>(soup.face(0).begin(), soup.face(0).end()),
              ::testing::ElementsAre(0u, 1u, 2u, 3u));
  EXPECT_THAT(std::vector<std::uint32_t>(soup.face(1).begin(), soup.face(1).end()),
              ::testing::ElementsAre(2u, 4u, 5u, 3u));
}

TEST(ObjFormat, CornerFormsWithTextureAndNormalIndices) {
  PolygonSoup soup =
      obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
          "f 1/1 2/1 3/1\nf 1//1 3//1 4//1\nf 1/1/1 2/1/1 3/1/1 4/1/1\n");
  ASSERT_EQ(soup.num_faces(), 3u);
  EXPECT_EQ(soup.degree(2), 4u);
  EXPECT_EQ(soup.face(1)[2], 3u);
}

TEST(ObjFormat, IgnoresAttributesGroupsMaterialsAndComments) {
  PolygonSoup soup =
      obj("# header\nmtllib a b.mtl\no thing\ng left right\ns 1\nusemtl red\n"
          "v 0 0 0 1\nv 1 0 0 0.5 0.25 0.125\nv 0 1 0  # trailing comment\n"
          "vt 0.5 0.5\nvn 0 0 1\nl 1 2\nf 1 2 3 # comment after a face\ns off\n");
  EXPECT_EQ(soup.num_points(), 3u);
  EXPECT_EQ(soup.num_faces(), 1u);
  EXPECT_EQ(soup.points[1], Eigen::Vector3d(1, 0, 0));
}

TEST(ObjFormat, BackslashContinuesALine) {
  PolygonSoup soup = obj("v 0 0 0\nv 1 \\\n 0 0\nv 1 1 0\nv 0 1\\\n 0\nf 1 2 \\\n3 \\\n 4\n");
  ASSERT_EQ(soup.num_points(), 4u);
  EXPECT_EQ(soup.points[3], Eigen::Vector3d(0, 1, 0));
  ASSERT_EQ(soup.num_faces(), 1u);
  EXPECT_EQ(soup.degree(0), 4u);
}

TEST(ObjFormat, ErrorsAfterAContinuationNameThePhysicalLine) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 \\\n 2 \\\n 7\n", Kind::kIndexOutOfRange, 6);
}

TEST(ObjFormat, CrlfReadsLikeLf) {
  std::string lf = slurp("suzanne.obj");
  std::string crlf;
  for (char c : lf) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  ASSERT_NE(crlf.size(), lf.size());
  expect_identical(obj(lf), obj(crlf));
  expect_obj_error("v 0 0 0\r\nv 1 0 0\r\nv 0 1 x\r\n", Kind::kMalformed, 3);
}

TEST(ObjFormat, Utf8ByteOrderMarkIsSkipped) {
  EXPECT_EQ(obj("\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").num_faces(), 1u);
  EXPECT_EQ(read_mesh_bytes("\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                            MeshFormat::kOff, "bom.off")
                .num_faces(),
            1u);
}

TEST(ObjFormat, ConsecutiveRepeatedCornersAreDroppedAndCounted) {
  PolygonSoup soup = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 2 3 4 1\n");
  ASSERT_EQ(soup.num_faces(), 1u);
  EXPECT_EQ(soup.degree(0), 4u);
  EXPECT_EQ(soup.repeated_corners_dropped, 2u);
}

TEST(ObjFormat, ForwardReferencesAreAllowedButCheckedAtTheEnd) {
  PolygonSoup soup = obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_EQ(soup.num_faces(), 1u);
  std::optional<InputError> e = obj_error("v 0 0 0\nf 1 2 4\nv 1 0 0\nv 0 1 0\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kIndexOutOfRange);
  EXPECT_THAT(e->what(), HasSubstr("line 2"));
  EXPECT_THAT(e->what(), HasSubstr("index 4"));
  EXPECT_THAT(e->what(), HasSubstr("3 vertices"));
}

constexpr const char* kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjFormat, MalformedTokensNameTheLine) {
  expect_obj_error("v 0 0 0\nv 1 0.0.1 0\n", Kind::kMalformed, 2);
  expect_obj_error("v 0 0 0\nv 1 0\n", Kind::kMalformed, 2);  // missing z
  expect_obj_error(std::string(kTri) + "f 1 2 x\n", Kind::kMalformed, 4);
  expect_obj_error(std::string(kTri) + "f 1 2 3/z\n", Kind::kMalformed, 4);
  expect_obj_error(std::string(kTri) + "f 1 2 3/1/1/1\n", Kind::kMalformed, 4);
  expect_obj_error(std::string(kTri) + "\x01\x02\x03 binary\n", Kind::kMalformed, 4);
}

TEST(ObjFormat, IndexOutOfRangeSaysWhichAndHowMany) {
  std::optional<InputError> e = obj_error(std::string(kTri) + "f 1 2 9\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kIndexOutOfRange);
  EXPECT_THAT(e->what(), HasSubstr("line 4"));
  EXPECT_THAT(e->what(), HasSubstr("index 9"));
  EXPECT_THAT(e->what(), HasSubstr("3 vertices"));
  expect_obj_error(std::string(kTri) + "f 0 1 2\n", Kind::kIndexOutOfRange, 4);
  expect_obj_error(std::string(kTri) + "f -1 -2 -4\n", Kind::kIndexOutOfRange, 4);
  expect_obj_error(std::string(kTri) + "f 1 2 99999999999\n", Kind::kIndexOutOfRange, 4);
  expect_obj_error(std::string(kTri) + "f 1 2 99999999999999999999999\n", Kind::kTooLarge, 4);
}

TEST(ObjFormat, NonFiniteCoordinatesAreRejected) {
  expect_obj_error("v 0 0 0\nv nan 0 0\n", Kind::kNonFinite, 2);
  expect_obj_error("v 0 0 0\nv 0 inf 0\n", Kind::kNonFinite, 2);
  expect_obj_error("v 0 0 0\nv 0 0 -Infinity\n", Kind::kNonFinite, 2);
  expect_obj_error("v 0 0 0\nv 0 0 1e999\n", Kind::kNonFinite, 2);
}

TEST(ObjFormat, DegenerateFacesAreRejected) {
  expect_obj_error(std::string(kTri) + "f 1 2\n", Kind::kDegenerate, 4);
  expect_obj_error(std::string(kTri) + "f\n", Kind::kDegenerate, 4);
  expect_obj_error(std::string(kTri) + "f 1 1 1\n", Kind::kDegenerate, 4);
  expect_obj_error(std::string(kTri) + "f 1 2 2\n", Kind::kDegenerate, 4);
  expect_obj_error(std::string(kTri) + "f 1 2 1 2\n", Kind::kDegenerate, 4);
}

TEST(ObjFormat, LimitsAreCheckedWhileGrowing) {
  ReadLimits small;
  small.max_vertices = 2;
  expect_obj_error(kTri, Kind::kTooLarge, 3, small);
  ReadLimits one_face;
  one_face.max_faces = 1;
  expect_obj_error(std::string(kTri) + "f 1 2 3\nf 3 2 1\n", Kind::kTooLarge, 5, one_face);
  ReadLimits low_degree;
  low_degree.max_face_degree = 4;
  std::string pentagon = std::string(kTri) + "v 1 1 0\nv 2 2 0\nf 1 2 3 4 5\n";
  expect_obj_error(pentagon, Kind::kTooLarge, 6, low_degree);
  EXPECT_EQ(obj(pentagon).degree(0), 5u);  // the same file is fine under default limits
}

TEST(ObjFormat, EmptyInputIsAnError) {
  expect_obj_error("", Kind::kTruncated, 1);
  expect_obj_error("# only a comment\n\n", Kind::kTruncated, 2);
  expect_obj_error(kTri, Kind::kDegenerate, 3);  // vertices but no faces
}

}  // namespace
}  // namespace acsmesh
