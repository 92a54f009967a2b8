// Format names, sniffing and file-level dispatch of mesh_io.hpp.
#include "acsmesh/mesh_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "acsmesh/input_error.hpp"

namespace acsmesh {
namespace {

namespace fs = std::filesystem;
using Kind = InputError::Kind;
using ::testing::HasSubstr;

const fs::path kData = ACSMESH_TEST_DATA_DIR;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A scratch directory of this test process, removed at the end of each test.
class MeshIoFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("acsmesh_mesh_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path put(const std::string& name, std::string_view bytes) {
    fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }
  fs::path dir_;
};

template <class F>
std::optional<InputError> error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// A binary STL of `n` zero triangles whose 80-byte header begins with "solid" like many
// exporters write it.
std::string binary_stl_with_solid_header(std::uint32_t n) {
  std::string header = "solid exported by a CAD tool";
  header.resize(80, ' ');
  std::string bytes = header;
  for (int i = 0; i < 4; ++i) bytes += static_cast<char>((n >> (8 * i)) & 0xff);
  bytes.append(std::size_t{50} * n, '\0');
  return bytes;
}

TEST(MeshIo, FormatNames) {
  EXPECT_STREQ(to_string(MeshFormat::kObj), "obj");
  EXPECT_STREQ(to_string(MeshFormat::kOff), "off");
  EXPECT_STREQ(to_string(MeshFormat::kPly), "ply");
  EXPECT_STREQ(to_string(MeshFormat::kStl), "stl");
  EXPECT_STREQ(to_string(MeshFormat::kDraco), "drc");
}

TEST(MeshIo, FormatFromExtensionIgnoresCase) {
  EXPECT_EQ(format_from_extension("a/b.obj"), MeshFormat::kObj);
  EXPECT_EQ(format_from_extension("B.OBJ"), MeshFormat::kObj);
  EXPECT_EQ(format_from_extension("x.Off"), MeshFormat::kOff);
  EXPECT_EQ(format_from_extension("x.ply"), MeshFormat::kPly);
  EXPECT_EQ(format_from_extension("plate_holes.STL"), MeshFormat::kStl);
  EXPECT_EQ(format_from_extension("m.drc"), MeshFormat::kDraco);
  EXPECT_EQ(format_from_extension("m.DRACO"), MeshFormat::kDraco);
  EXPECT_EQ(format_from_extension("m.obj.txt"), std::nullopt);
  EXPECT_EQ(format_from_extension("obj"), std::nullopt);
  EXPECT_EQ(format_from_extension(""), std::nullopt);
}

TEST(MeshIo, SniffsEveryTestFile) {
  std::size_t checked = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(kData)) {
    std::optional<MeshFormat> by_ext = format_from_extension(e.path());
    if (!e.is_regular_file() || !by_ext) continue;
    SCOPED_TRACE(e.path().filename().string());
    EXPECT_EQ(format_from_content(slurp(e.path())), by_ext);
    ++checked;
  }
  EXPECT_GE(checked, 10u);  // the ten meshes listed in tests/data/SOURCES.md
}

TEST(MeshIo, BinaryStlWithSolidHeaderIsStlByTheSizeRule) {
  std::string stl = binary_stl_with_solid_header(3);
  EXPECT_EQ(format_from_content(stl), MeshFormat::kStl);
  // One byte more or less breaks the size rule, and "solid" is not followed by "facet".
  EXPECT_EQ(format_from_content(stl + '\0'), std::nullopt);
  stl.pop_back();
  EXPECT_EQ(format_from_content(stl), std::nullopt);
  // The real file in tests/data is such a case too.
  EXPECT_EQ(slurp(kData / "plate_holes.STL").substr(0, 5), "solid");
}

TEST(MeshIo, SniffsCraftedHeaders) {
  EXPECT_EQ(format_from_content("DRACO\x02\x02"), MeshFormat::kDraco);
  EXPECT_EQ(format_from_content("ply\nformat ascii 1.0\n"), MeshFormat::kPly);
  EXPECT_EQ(format_from_content("ply\r\nformat ascii 1.0\r\n"), MeshFormat::kPly);
  EXPECT_EQ(format_from_content("plywood"), std::nullopt);
  EXPECT_EQ(format_from_content("OFF\n3 1 0\n"), MeshFormat::kOff);
  EXPECT_EQ(format_from_content("COFF\n"), MeshFormat::kOff);
  EXPECT_EQ(format_from_content("# comment\nNOFF 3 1 0\n"), MeshFormat::kOff);
  EXPECT_EQ(format_from_content("OFFICE\n"), std::nullopt);
  EXPECT_EQ(format_from_content("solid cube\n  facet normal 0 0 1\n"), MeshFormat::kStl);
  EXPECT_EQ(format_from_content("solid empty\nendsolid empty\n"), MeshFormat::kStl);
  EXPECT_EQ(format_from_content("solid cube\nsomething else\n"), std::nullopt);
  EXPECT_EQ(format_from_content("v 1 2 3\n"), MeshFormat::kObj);
  EXPECT_EQ(format_from_content("\n\nmtllib x.mtl\n"), MeshFormat::kObj);
  EXPECT_EQ(format_from_content("# just a comment\n"), MeshFormat::kObj);
  EXPECT_EQ(format_from_content("g group\nv 0 0 0\n"), MeshFormat::kObj);
  EXPECT_EQ(format_from_content("\xEF\xBB\xBFv 0 0 0\n"), MeshFormat::kObj);
  EXPECT_EQ(format_from_content("\xEF\xBB\xBFOFF\n"), MeshFormat::kOff);
  EXPECT_EQ(format_from_content(""), std::nullopt);
  EXPECT_EQ(format_from_content("hello world\n"), std::nullopt);
  EXPECT_EQ(format_from_content(std::string("\x89PNG\r\n\x1a\n\0\0", 10)), std::nullopt);
}

TEST(MeshIo, ReadMeshBytesChecksTheByteLimit) {
  ReadLimits tiny;
  tiny.max_bytes = 8;
  std::optional<InputError> e =
      error_of([&] { read_mesh_bytes("v 0 0 0\nv 1 0 0\n", MeshFormat::kObj, "mem", tiny); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kTooLarge);
  EXPECT_THAT(e->what(), HasSubstr("mem"));
}

TEST_F(MeshIoFiles, ReadsTestFilesAndNamesThePathInErrors) {
  EXPECT_EQ(read_mesh_file(kData / "suzanne.obj").num_faces(), 500u);
  EXPECT_EQ(read_mesh_file(kData / "chamfer-cube.off").num_faces(), 26u);

  fs::path bad = put("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  std::optional<InputError> e = error_of([&] { read_mesh_file(bad); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kIndexOutOfRange);
  EXPECT_THAT(e->what(), HasSubstr(bad.string() + ":line 4:"));
}

TEST_F(MeshIoFiles, FileErrorsAreIoErrorsNamingThePath) {
  fs::path missing = dir_ / "missing.obj";
  std::optional<InputError> e = error_of([&] { read_mesh_file(missing); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kIo);
  EXPECT_THAT(e->what(), HasSubstr(missing.string()));

  e = error_of([&] { read_mesh_file(dir_); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kIo);

  e = error_of([&] { write_mesh_file(dir_ / "no_such_dir" / "out.obj", PolygonSoup{}); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kIo);
  EXPECT_THAT(e->what(), HasSubstr("no_such_dir"));
}

TEST_F(MeshIoFiles, FileSizeIsCheckedBeforeReading) {
  ReadLimits tiny;
  tiny.max_bytes = 100;
  std::optional<InputError> e = error_of([&] { read_mesh_file(kData / "fandisk.off", tiny); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kTooLarge);
  EXPECT_THAT(e->what(), HasSubstr("fandisk.off"));

  e = error_of([&] { read_mesh_file(put("empty.obj", "")); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kTruncated);
}

TEST_F(MeshIoFiles, ContentWinsOverExtensionWhichIsTheFallback) {
  const std::string off = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  // OFF bytes under an .obj name are read as OFF (as OBJ they would fail on line 1).
  PolygonSoup soup = read_mesh_file(put("misnamed.obj", off));
  EXPECT_EQ(soup.num_faces(), 1u);
  EXPECT_EQ(soup.degree(0), 4u);
  // OFF without its optional header word is only recognised by the extension.
  const std::string headerless = off.substr(4);
  ASSERT_EQ(format_from_content(headerless), std::nullopt);
  EXPECT_EQ(read_mesh_file(put("headerless.off", headerless)).num_faces(), 1u);

  std::optional<InputError> e =
      error_of([&] { read_mesh_file(put("headerless.dat", headerless)); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kUnknownFormat);
  EXPECT_THAT(e->what(), HasSubstr("headerless.dat"));
  EXPECT_THAT(e->what(), HasSubstr("'.dat'"));
}

TEST_F(MeshIoFiles, WriteThenReadFilesRoundTrip) {
  PolygonSoup a = read_mesh_file(kData / "spot_control_mesh.obj");
  for (const char* name : {"spot.obj", "spot.OFF"}) {
    SCOPED_TRACE(name);
    write_mesh_file(dir_ / name, a);
    PolygonSoup b = read_mesh_file(dir_ / name);
    EXPECT_EQ(b.points, a.points);
    EXPECT_EQ(b.face_start, a.face_start);
    EXPECT_EQ(b.corners, a.corners);
  }
  EXPECT_EQ(format_from_content(slurp(dir_ / "spot.OFF")), MeshFormat::kOff);
  EXPECT_EQ(format_from_content(slurp(dir_ / "spot.obj")), MeshFormat::kObj);

  std::optional<InputError> e = error_of([&] { write_mesh_file(dir_ / "spot.vrml", a); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), Kind::kUnknownFormat);
  EXPECT_FALSE(fs::exists(dir_ / "spot.vrml"));
}

}  // namespace
}  // namespace acsmesh
