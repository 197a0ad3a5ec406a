#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "core/error.hpp"
#include "sim/world/mesh_io.hpp"
#include "sim/world/shapes.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim {
namespace {

std::filesystem::path write(const std::string& name, const std::string& bytes) {
  const auto p = test::scratch_dir("world-mesh-io") / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// The InputError message of loading `path`, "" when it loads.
template <typename Load>
std::string error_of(Load load, const std::filesystem::path& path) {
  try {
    load(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_same(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]) << i;
  for (std::size_t i = 0; i < a.triangles.size(); ++i)
    EXPECT_EQ(a.triangles[i], b.triangles[i]) << i;
}

TEST(SimWorldMeshIo, ObjRoundTripIsExact) {
  Mesh m = icosphere(1.37f, 2);
  m.append(box(0.3f, 0.1f, 7.25f));
  const auto p = test::scratch_dir("world-obj") / "m.obj";
  save_obj(m, p, "test");
  expect_same(load_obj(p), m);
  expect_same(load_mesh(p), m);
}

TEST(SimWorldMeshIo, ObjPolygonsBecomeFansAndNegativeIndicesWork) {
  const auto p = write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf -4 -2 -1\n");
  const Mesh m = load_obj(p);
  ASSERT_EQ(m.triangle_count(), 3u);
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(m.triangles[2], Eigen::Vector3i(0, 2, 3));
}

TEST(SimWorldMeshIo, BadObjNamesFileAndLine) {
  const auto range = write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n# c\nf 1 2 3\nf 1 2 9\n");
  EXPECT_NE(error_of(load_obj, range).find("range.obj:6: face names vertex 9"), std::string::npos)
      << error_of(load_obj, range);
  const auto zero = write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 0 1 2\n");
  EXPECT_NE(error_of(load_obj, zero).find("zero.obj:5:"), std::string::npos)
      << error_of(load_obj, zero);
  const auto missing = test::scratch_dir("world-obj-missing") / "nothing.obj";
  EXPECT_NE(error_of(load_obj, missing).find("nothing.obj: no such mesh file"), std::string::npos);
  EXPECT_NE(error_of(load_mesh, write("m.stl", "solid")).find("unknown mesh format"),
            std::string::npos);
}

const char* kAsciiPly =
    "ply\nformat ascii 1.0\ncomment unit square\nelement vertex 4\nproperty float x\n"
    "property float y\nproperty float z\nproperty uchar red\nelement face 1\n"
    "property list uchar int vertex_indices\nend_header\n"
    "0 0 0 255\n1 0 0 255\n1 1 0 255\n0 1 0 255\n4 0 1 2 3\n";

TEST(SimWorldMeshIo, AsciiPlyWithAQuadAndExtraProperties) {
  const Mesh m = load_ply_mesh(write("a.ply", kAsciiPly));
  ASSERT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.triangle_count(), 2u);
  EXPECT_EQ(m.vertices[2], Eigen::Vector3f(1, 1, 0));
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(0, 2, 3));
}

std::string binary_ply(const Mesh& m) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                  std::to_string(m.vertices.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.triangles.size()) +
                  "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) s.append(reinterpret_cast<const char*>(v.data()), 12);
  for (const auto& t : m.triangles) {
    s.push_back(3);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = static_cast<std::uint32_t>(t(k));
      s.append(reinterpret_cast<const char*>(&i), 4);
    }
  }
  return s;
}

TEST(SimWorldMeshIo, BinaryPlyRoundTrip) {
  const Mesh m = icosphere(2.5f, 2);
  expect_same(load_ply_mesh(write("b.ply", binary_ply(m))), m);
  expect_same(load_mesh(write("B.PLY", binary_ply(m))), m);
}

TEST(SimWorldMeshIo, BadPlyNamesFileAndLineOrByte) {
  const Mesh m = box(1, 1, 1);
  const std::string good = binary_ply(m);
  const auto truncated = write("trunc.ply", good.substr(0, good.size() - 7));
  const std::string t = error_of(load_ply_mesh, truncated);
  EXPECT_NE(t.find("trunc.ply: byte "), std::string::npos) << t;
  EXPECT_NE(t.find("truncated"), std::string::npos) << t;

  std::string bad = good;
  const std::uint32_t big = 99;
  std::memcpy(&bad[bad.size() - 4], &big, 4);
  const std::string r = error_of(load_ply_mesh, write("range.ply", bad));
  EXPECT_NE(r.find("range.ply: byte "), std::string::npos) << r;
  EXPECT_NE(r.find("names vertex 99"), std::string::npos) << r;

  std::string ascii = kAsciiPly;
  ascii.replace(ascii.rfind("4 0 1 2 3"), 9, "4 0 1 2 7");
  const std::string a = error_of(load_ply_mesh, write("range_a.ply", ascii));
  EXPECT_NE(a.find("range_a.ply:16: face 0 names vertex 7"), std::string::npos) << a;

  std::string header = kAsciiPly;
  header.replace(header.find("property float y"), 16, "property flot y");
  const std::string h = error_of(load_ply_mesh, write("header.ply", header));
  EXPECT_NE(h.find("header.ply:6: unknown property type 'flot'"), std::string::npos) << h;

  const std::string big_endian =
      error_of(load_ply_mesh, write("be.ply", "ply\nformat binary_big_endian 1.0\nend_header\n"));
  EXPECT_NE(big_endian.find("be.ply:2:"), std::string::npos) << big_endian;
  const auto missing = test::scratch_dir("world-ply-missing") / "nothing.ply";
  EXPECT_NE(error_of(load_ply_mesh, missing).find("nothing.ply: no such mesh file"),
            std::string::npos);
}

}  // namespace
}  // namespace sb::sim
