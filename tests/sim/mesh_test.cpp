// The OBJ and PLY readers: polygons triangulated, every index form, binary and ASCII PLY,
// and errors that name the file and line or element.
#include "harmex/sim/mesh.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sim {
namespace {

namespace fs = std::filesystem;

class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("harmex_mesh_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& content) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  std::string error_of(const std::string& path) {
    try {
      load_mesh(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

TEST_F(MeshFiles, ObjPolygonsAreFanTriangulatedAndAllIndexFormsRead) {
  const std::string path = write("m.obj",
                                 "# a quad and a triangle\n"
                                 "o thing\n"
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0  # trailing comment\n"
                                 "vt 0 0\nvn 0 0 1\n"
                                 "f 1/1/1 2/1/1 3//1 4\n"
                                 "v 0 0 1\n"
                                 "f -1 -5 -4\n"
                                 "usemtl x\ns off\n");
  const TriangleMesh m = load_mesh(path);
  ASSERT_EQ(m.vertices.size(), 5u);
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 2, 3}));
  EXPECT_EQ(m.triangles[2], (std::array<int, 3>{4, 0, 1}));
  EXPECT_TRUE(m.vertices[2].isApprox(Eigen::Vector3d(1, 1, 0)));
}

TEST_F(MeshFiles, ObjErrorsNameTheLine) {
  EXPECT_NE(error_of(write("a.obj", "v 0 0 0\nv 1 0\n")).find("a.obj:2: v"), std::string::npos);
  EXPECT_NE(error_of(write("b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")).find("b.obj:4: f"),
            std::string::npos);
  EXPECT_NE(error_of(write("c.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n")).find("at least three"),
            std::string::npos);
  EXPECT_NE(error_of(write("d.obj", "v 0 0 0\nf x y z\n")).find("d.obj:2"), std::string::npos);
  EXPECT_NE(error_of(write("e.obj", "v 0 0 0\nv nan 0 0\n")).find("e.obj:2"), std::string::npos);
  EXPECT_NE(error_of(write("f.obj", "v 0 0 0\n")).find("no triangle"), std::string::npos);
  EXPECT_THROW(load_mesh((dir_ / "missing.obj").string()), IoError);
  EXPECT_THROW(load_mesh(write("g.stl", "solid x\n")), ParseError);
}

TEST_F(MeshFiles, AsciiPlyWithExtraPropertiesAndElements) {
  const std::string path = write("m.ply",
                                 "ply\nformat ascii 1.0\ncomment made by hand\n"
                                 "element vertex 4\nproperty float x\nproperty float y\n"
                                 "property float z\nproperty uchar red\n"
                                 "element face 1\nproperty list uchar int vertex_indices\n"
                                 "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                                 "end_header\n"
                                 "0 0 0 255\n2 0 0 0\n2 3 0 0\n0 3 0.5 9\n"
                                 "4 0 1 2 3\n"
                                 "0 1\n");
  const TriangleMesh m = load_mesh(path);
  ASSERT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_TRUE(m.vertices[3].isApprox(Eigen::Vector3d(0, 3, 0.5)));
  EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 2, 3}));
}

template <typename T>
void put(std::string& s, T v, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

std::string binary_ply(bool big_endian) {
  std::string s = std::string("ply\nformat ") +
                  (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                  "property double z\nproperty ushort flags\nelement face 1\n"
                  "property list uchar uint vertex_indices\nend_header\n";
  const double v[3][3] = {{0, 0, 0}, {1.5, 0, 0}, {0, 2.5, -1}};
  for (const auto& p : v) {
    for (double c : p) put(s, c, big_endian);
    put<std::uint16_t>(s, 7, big_endian);
  }
  put<std::uint8_t>(s, 3, big_endian);
  for (std::uint32_t i : {2u, 1u, 0u}) put(s, i, big_endian);
  return s;
}

TEST_F(MeshFiles, BinaryPlyBothByteOrders) {
  for (bool big : {false, true}) {
    const TriangleMesh m = load_mesh(write(big ? "be.ply" : "le.PLY", binary_ply(big)));
    ASSERT_EQ(m.vertices.size(), 3u);
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_TRUE(m.vertices[2].isApprox(Eigen::Vector3d(0, 2.5, -1))) << big;
    EXPECT_EQ(m.triangles[0], (std::array<int, 3>{2, 1, 0}));
  }
}

TEST_F(MeshFiles, PlyErrorsNameWhatIsWrong) {
  std::string truncated = binary_ply(false);
  truncated.resize(truncated.size() - 3);
  EXPECT_NE(error_of(write("t.ply", truncated)).find("face 0: unexpected end"), std::string::npos);
  EXPECT_NE(error_of(write("h.ply", "plx\n")).find("expected 'ply'"), std::string::npos);
  EXPECT_NE(error_of(write("f.ply", "ply\nformat weird 1.0\nend_header\n")).find("format"),
            std::string::npos);
  EXPECT_NE(error_of(write("x.ply",
                           "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                           "property float y\nend_header\n0 0\n"))
                .find("x, y and z"),
            std::string::npos);
  EXPECT_NE(error_of(write("i.ply",
                           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"))
                .find("face 0: vertex index 5"),
            std::string::npos);
  EXPECT_NE(error_of(write("n.ply", "ply\nformat ascii 1.0\nelement vertex 1\n")).find("header"),
            std::string::npos);
}

TEST(TriangleMesh, TransformAndBounds) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 2, 3}};
  m.transform(2.0, {1, 1, 1});
  const Eigen::AlignedBox3d b = m.bounds();
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3d(1, 1, 1)));
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3d(3, 5, 7)));
}

}  // namespace
}  // namespace harmex::sim
