// OFF reading and writing through the public mesh_io.hpp entry points.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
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
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string slurp(const std::string& name) {
  std::ifstream in(std::string(ACSMESH_TEST_DATA_DIR) + "/" + name, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

PolygonSoup off(std::string_view text, const ReadLimits& limits = {}) {
  return read_mesh_bytes(text, MeshFormat::kOff, "test.off", limits);
}

std::optional<InputError> off_error(std::string_view text, const ReadLimits& limits = {}) {
  try {
    off(text, limits);
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// Asserts that reading fails with `kind` and that the message names the source and `line`.
InputError expect_off_error(std::string_view text, Kind kind, int line,
                            const ReadLimits& limits = {}) {
  std::optional<InputError> e = off_error(text, limits);
  if (!e) {
    ADD_FAILURE() << "no error for:\n" << text;
    return InputError(Kind::kMalformed, "", "", "");
  }
  EXPECT_EQ(e->kind(), kind) << e->what();
  EXPECT_THAT(e->what(), HasSubstr("test.off:line " + std::to_string(line) + ":"));
  return *e;
}

std::vector<std::uint32_t> face_of(const PolygonSoup& soup, std::size_t f) {
  return {soup.face(f).begin(), soup.face(f).end()};
}

std::map<std::size_t, std::size_t> degree_histogram(const PolygonSoup& soup) {
  std::map<std::size_t, std::size_t> h;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) ++h[soup.degree(f)];
  return h;
}

void expect_identical(const PolygonSoup& a, const PolygonSoup& b) {
  ASSERT_EQ(a.num_points(), b.num_points());
  std::size_t diff = 0;
  for (std::size_t i = 0; i < a.num_points(); ++i) {
    for (int k = 0; k < 3; ++k) {
      diff += std::bit_cast<std::uint64_t>(a.points[i][k]) !=
              std::bit_cast<std::uint64_t>(b.points[i][k]);
    }
  }
  EXPECT_EQ(diff, 0u);
  EXPECT_EQ(a.face_start, b.face_start);
  EXPECT_EQ(a.corners, b.corners);
}

TEST(OffFormat, ChamferCubeQuadsAndTriangles) {
  PolygonSoup soup = off(slurp("chamfer-cube.off"));  // no newline at its end
  EXPECT_EQ(soup.num_points(), 24u);
  auto h = degree_histogram(soup);
  EXPECT_EQ(h.size(), 2u);
  EXPECT_EQ(h[4], 18u);
  EXPECT_EQ(h[3], 8u);
  EXPECT_EQ(soup.points[1], Eigen::Vector3d(0.6, -0.6, 1.0));
}

TEST(OffFormat, FandiskAndCamelhead) {
  PolygonSoup fandisk = off(slurp("fandisk.off"));
  EXPECT_EQ(fandisk.num_points(), 6475u);
  EXPECT_EQ(fandisk.num_faces(), 12946u);
  EXPECT_TRUE(fandisk.all_triangles());
  // Last line of the file: "3 3440 3969 3449".
  EXPECT_THAT(face_of(fandisk, 12945), ElementsAre(3440u, 3969u, 3449u));

  PolygonSoup camel = off(slurp("camelhead.off"));
  EXPECT_EQ(camel.num_points(), 11381u);
  EXPECT_EQ(camel.num_faces(), 22704u);
  EXPECT_TRUE(camel.all_triangles());
  EXPECT_EQ(camel.points[8].x(), 6.14986e-005);  // exponent with three digits

  PolygonSoup quads = off(slurp("fandisk_quads.off"));
  EXPECT_EQ(quads.num_points(), 766u);
  EXPECT_EQ(degree_histogram(quads)[4], 764u);
}

TEST(OffFormat, RoundTripIsExact) {
  for (const char* name : {"fandisk.off", "chamfer-cube.off", "camelhead.off"}) {
    SCOPED_TRACE(name);
    PolygonSoup a = off(slurp(name));
    std::string text = write_mesh_bytes(a, MeshFormat::kOff);
    EXPECT_EQ(text.rfind("OFF\n", 0), 0u);
    expect_identical(a, off(text));
  }
  PolygonSoup hard;
  for (double v : {1.0 / 3.0, -0.0, 1e-310, std::numeric_limits<double>::max(), 0.1 + 0.2}) {
    hard.points.emplace_back(v, -v, v / 7.0);
  }
  std::vector<std::uint32_t> f{4, 3, 2, 1, 0};
  hard.add_face(f);
  expect_identical(hard, off(write_mesh_bytes(hard, MeshFormat::kOff)));
}

TEST(OffFormat, FacesSplitOverSeveralLines) {
  PolygonSoup soup =
      off("OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 0\n"
          "4\n0 1\n  2\n3\n"
          "3 2\n# a comment between indices\n4 3\n");
  ASSERT_EQ(soup.num_faces(), 2u);
  EXPECT_THAT(face_of(soup, 0), ElementsAre(0u, 1u, 2u, 3u));
  EXPECT_THAT(face_of(soup, 1), ElementsAre(2u, 4u, 3u));
}

TEST(OffFormat, PlainOffIsATokenStream) {
  // Counts on the header line, two vertices on one line, a vertex split over two lines.
  PolygonSoup soup = off("OFF 4 1 0\n0 0 0 1 0 0\n1 1\n0\n0 1 0\n4 0 1 2 3\n");
  ASSERT_EQ(soup.num_points(), 4u);
  EXPECT_EQ(soup.points[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(soup.points[2], Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(soup.degree(0), 4u);
}

TEST(OffFormat, PerFaceColoursOnTheFaceLineAreIgnored) {
  PolygonSoup soup =
      off("OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
          "3 0 1 2 255 0 0\n3 0 2 3 0.5 0.5 0.5 1.0\n");
  ASSERT_EQ(soup.num_faces(), 2u);
  EXPECT_THAT(face_of(soup, 1), ElementsAre(0u, 2u, 3u));
}

TEST(OffFormat, VertexExtrasOnlyWhenTheHeaderAnnouncesThem) {
  const std::string body =
      "3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n";
  PolygonSoup coff = off("COFF\n" + body);
  ASSERT_EQ(coff.num_points(), 3u);
  EXPECT_EQ(coff.points[2], Eigen::Vector3d(0, 1, 0));
  PolygonSoup noff = off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  EXPECT_EQ(noff.points[1], Eigen::Vector3d(1, 0, 0));
  PolygonSoup stcnoff =
      off("STCNOFF\n3 1 0\n0 0 0 0 0 1 1 1 1 0 0\n1 0 0 0 0 1 1 1 1 1 0\n"
          "0 1 0 0 0 1 1 1 1 0 1\n3 0 1 2\n");
  EXPECT_EQ(stcnoff.points[2], Eigen::Vector3d(0, 1, 0));
  // Plain OFF reads the colours as coordinates of further vertices, so the faces misalign.
  EXPECT_TRUE(off_error("OFF\n" + body).has_value());
}

TEST(OffFormat, CommentsCrlfAndMissingHeaderWord) {
  PolygonSoup soup =
      off("# made by hand\r\nOFF\r\n# counts next\r\n3 1 0\r\n0 0 0\r\n"
          "1 0 0 # trailing\r\n0 1 0\r\n3 0 1 2\r\n");
  EXPECT_EQ(soup.num_points(), 3u);
  EXPECT_EQ(soup.num_faces(), 1u);
  EXPECT_EQ(off("3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").num_faces(), 1u);
}

TEST(OffFormat, RepeatedCornersAreDroppedAndCounted) {
  PolygonSoup soup = off("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n6 0 1 1 2 3 0\n");
  EXPECT_THAT(face_of(soup, 0), ElementsAre(0u, 1u, 2u, 3u));
  EXPECT_EQ(soup.repeated_corners_dropped, 2u);
}

constexpr const char* kHead = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";  // face on line 6

TEST(OffFormat, TruncatedInputSaysWhatIsMissing) {
  InputError v = expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n", Kind::kTruncated, 5);
  EXPECT_THAT(v.what(), HasSubstr("vertex 2 of 3 is missing"));
  InputError f = expect_off_error(std::string(kHead), Kind::kTruncated, 6);
  EXPECT_THAT(f.what(), HasSubstr("face 0 of 1 is missing"));
  InputError i = expect_off_error(std::string(kHead) + "3 0 1", Kind::kTruncated, 6);
  EXPECT_THAT(i.what(), HasSubstr("face 0"));
  expect_off_error("OFF\n3\n", Kind::kTruncated, 3);  // header without face count
}

TEST(OffFormat, MalformedTokensNameTheLine) {
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", Kind::kMalformed, 4);
  expect_off_error(std::string(kHead) + "3 0 1 2.5\n", Kind::kMalformed, 6);
  expect_off_error(std::string(kHead) + "three 0 1 2\n", Kind::kMalformed, 6);
  expect_off_error("OFF\n3 one 0\n", Kind::kMalformed, 2);
  expect_off_error("OFF\n-3 1 0\n", Kind::kMalformed, 2);
  expect_off_error("PLY\n3 1 0\n", Kind::kUnknownFormat, 1);
}

TEST(OffFormat, IndexOutOfRangeSaysWhichAndHowMany) {
  InputError e = expect_off_error(std::string(kHead) + "3 0 1 3\n", Kind::kIndexOutOfRange, 6);
  EXPECT_THAT(e.what(), HasSubstr("index 3"));
  EXPECT_THAT(e.what(), HasSubstr("3 vertices"));
  expect_off_error(std::string(kHead) + "3 0 -1 2\n", Kind::kIndexOutOfRange, 6);
}

TEST(OffFormat, NonFiniteCoordinatesAreRejected) {
  expect_off_error("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", Kind::kNonFinite, 4);
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 -inf 0\n0 1 0\n3 0 1 2\n", Kind::kNonFinite, 4);
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 1e999\n3 0 1 2\n", Kind::kNonFinite, 5);
}

TEST(OffFormat, DegenerateFacesAreRejected) {
  expect_off_error(std::string(kHead) + "2 0 1\n", Kind::kDegenerate, 6);
  expect_off_error(std::string(kHead) + "3 1 1 1\n", Kind::kDegenerate, 6);
  expect_off_error(std::string(kHead) + "4 0 1 0 1\n", Kind::kDegenerate, 6);
  expect_off_error("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", Kind::kDegenerate, 5);  // no faces
}

TEST(OffFormat, HugeDeclaredCountsFailFast) {
  // Over the default limit: rejected from the header alone.
  expect_off_error("OFF\n2000000000 1 0\n", Kind::kTooLarge, 2);
  expect_off_error("OFF\n3 2000000000 0\n", Kind::kTooLarge, 2);
  expect_off_error("OFF\n99999999999999999999999 1 0\n", Kind::kTooLarge, 2);
  // Within raised limits: nothing is reserved beyond what the bytes could hold (the declared
  // count alone would need 48 GB), and reading stops at the first missing vertex.
  ReadLimits big;
  big.max_vertices = std::size_t{3'000'000'000};
  big.max_faces = std::size_t{3'000'000'000};
  InputError e = expect_off_error("OFF\n2000000000 1 0\n0 0 0\n", Kind::kTruncated, 4, big);
  EXPECT_THAT(e.what(), HasSubstr("vertex 1 of 2000000000 is missing"));
  expect_off_error(std::string("OFF\n3 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                   Kind::kTruncated, 7, big);
  ReadLimits small;
  small.max_face_degree = 3;
  expect_off_error("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", Kind::kTooLarge, 7,
                   small);
  expect_off_error("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n1000000000000 0 1 2 3\n",
                   Kind::kTooLarge, 7);
}

TEST(OffFormat, BinaryAndHomogeneousOffAreRejectedClearly) {
  std::string binary = "OFF BINARY\n";
  binary += std::string("\x00\x00\x00\x03\x00\x00\x00\x01", 8);
  InputError b = expect_off_error(binary, Kind::kUnknownFormat, 1);
  EXPECT_THAT(b.what(), HasSubstr("binary OFF is not supported"));
  expect_off_error("4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", Kind::kUnknownFormat, 1);
}

TEST(OffFormat, EmptyInputIsAnError) {
  expect_off_error("", Kind::kTruncated, 1);
  expect_off_error("# nothing\n", Kind::kTruncated, 2);
}

}  // namespace
}  // namespace acsmesh
