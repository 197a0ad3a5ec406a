#include <gtest/gtest.h>

#include "core/io/parse_util.hpp"
#include "core/io/ply.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::io::detail::append_le;
using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

TEST(IoPly, BinaryRoundTripKeepsEveryAttributeAndIsByteExact) {
  const auto dir = sb::test::scratch_dir("ply_rt");
  const sb::PointCloud cloud = sb::test::sample_cloud(500, 7);
  sb::io::write_ply(dir / "a.ply", cloud);
  const std::string bytes = slurp(dir / "a.ply");
  EXPECT_EQ(bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  const std::size_t data = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - data, 500u * 26u);  // 5 floats + ushort + int
  const sb::PointCloud back = sb::io::read_ply(dir / "a.ply");
  sb::test::expect_clouds_equal(back, cloud);
  sb::io::write_ply(dir / "b.ply", back);
  EXPECT_EQ(slurp(dir / "b.ply"), bytes);
}

TEST(IoPly, AsciiWithAliasesExtraPropertiesAndFacesAfterTheVertices) {
  const auto path = sb::test::scratch_dir("ply_ascii") / "a.ply";
  spit(path,
       "ply\r\n"
       "format ascii 1.0\r\n"
       "comment made by hand\r\n"
       "element vertex 3\r\n"
       "property float32 x\r\n"
       "property float32 y\r\n"
       "property float32 z\r\n"
       "property uchar reflectance\r\n"
       "property uint8 laser_id\r\n"
       "property double t\r\n"
       "property float nx\r\n"
       "element face 1\r\n"
       "property list uchar int vertex_indices\r\n"
       "end_header\r\n"
       "1 2 3 200 5 0.25 0.1\r\n"
       "-1.5 0 1e-3 0 31 0.5 zzz\r\n"
       "4 5 6 255 0 1 0\r\n"
       "3 0 1 2\r\n");
  const sb::PointCloud c = sb::io::read_ply(path);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(-1.5f, 0.0f, 1e-3f));
  EXPECT_EQ(c.intensity[0], 200.0f);
  EXPECT_EQ(c.ring[1], 31);
  EXPECT_EQ(c.time_s[0], 0.25f);
  EXPECT_EQ(c.label[2], -1);  // no label property: the default
}

TEST(IoPly, BinaryWithMixedScalarTypes) {
  const auto path = sb::test::scratch_dir("ply_types") / "t.ply";
  std::string s =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "element vertex 2\n"
      "property double x\n"
      "property float y\n"
      "property short z\n"
      "property char junk\n"
      "property uint16 ring\n"
      "property int32 label\n"
      "property uchar intensity\n"
      "end_header\n";
  for (int i = 0; i < 2; ++i) {
    append_le(s, 1.25 + i);
    append_le(s, -2.5f * (i + 1));
    append_le(s, static_cast<std::int16_t>(-300 + i));
    s += static_cast<char>(-7);
    append_le(s, static_cast<std::uint16_t>(60000 + i));
    append_le(s, static_cast<std::int32_t>(-123456 * (i + 1)));
    s += static_cast<char>(static_cast<unsigned char>(250 + i));
  }
  spit(path, s);
  const sb::PointCloud c = sb::io::read_ply(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(2.25f, -5.0f, -299.0f));
  EXPECT_EQ(c.ring[0], 60000);
  EXPECT_EQ(c.label[1], -246912);
  EXPECT_EQ(c.intensity[1], 251.0f);
  EXPECT_EQ(c.time_s[0], 0.0f);
}

TEST(IoPly, IntegerTimeCountsNanosecondsAndAbsoluteTimesStartAtTheEarliest) {
  const auto dir = sb::test::scratch_dir("ply_times");
  spit(dir / "ns.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nproperty uint t\nend_header\n1 2 3 0\n1 2 3 2500000\n");
  sb::PointCloud c = sb::io::read_ply(dir / "ns.ply");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.time_s[1], 0.0025f);
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
      "property float y\nproperty float z\nproperty double timestamp\nend_header\n";
  for (double t : {1700000000.5, 1700000000.0}) {
    for (float v : {1.0f, 2.0f, 3.0f}) append_le(bin, v);
    append_le(bin, t);
  }
  spit(dir / "abs.ply", bin);
  c = sb::io::read_ply(dir / "abs.ply");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.time_s[0], 0.5f);
  EXPECT_EQ(c.time_s[1], 0.0f);
}

TEST(IoPly, CloudComparesCapitalisedScalarFieldIsTheIntensity) {
  const auto path = sb::test::scratch_dir("ply_cc") / "cc.ply";
  spit(path,
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty float scalar_Intensity\nend_header\n1 2 3 77\n");
  EXPECT_EQ(sb::io::read_ply(path).intensity[0], 77.0f);
}

// Appends v with its bytes in big-endian order.
template <class T>
void append_be(std::string& out, T v) {
  std::string le;
  append_le(le, v);
  out.append(le.rbegin(), le.rend());
}

// Open3D's layout (double x y z, float normals, uchar colours) plus the mapped attributes, written
// big-endian: every property byte-swapped, the colours and normals skipped.
TEST(IoPly, BinaryBigEndianSwapsEveryProperty) {
  const auto path = sb::test::scratch_dir("ply_be") / "be.ply";
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\n"
      "property double y\nproperty double z\nproperty float nx\nproperty float ny\n"
      "property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property float intensity\nproperty ushort ring\nproperty int label\nend_header\n";
  for (int i = 0; i < 2; ++i) {
    append_be(s, 1.5 + i);
    append_be(s, -2.25);
    append_be(s, 1e3 * i);
    for (float n : {0.0f, 0.6f, 0.8f}) append_be(s, n);
    s += "\x10\x20\x30";
    append_be(s, 12.5f * static_cast<float>(i));
    append_be(s, static_cast<std::uint16_t>(300 + i));
    append_be(s, static_cast<std::int32_t>(-70000 * i));
  }
  spit(path, s);
  const sb::PointCloud c = sb::io::read_ply(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(1.5f, -2.25f, 0.0f));
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(2.5f, -2.25f, 1000.0f));
  EXPECT_EQ(c.intensity[1], 12.5f);
  EXPECT_EQ(c.ring[1], 301);
  EXPECT_EQ(c.label[1], -70000);
  // A vertex count beyond the data is named as for little-endian files.
  spit(path, s.substr(0, s.size() - 1));
  const std::string msg = input_error_of([&] { sb::io::read_ply(path); });
  EXPECT_NE(msg.find(": data ends here, but the header (line 3) declares 2 vertices"),
            std::string::npos)
      << msg;
}

TEST(IoPly, HeaderThatLiesAboutTheVertexCountNamesWhereTheDataEnds) {
  const auto dir = sb::test::scratch_dir("ply_lie");
  sb::io::write_ply(dir / "ok.ply", sb::test::sample_cloud(2));
  std::string bytes = slurp(dir / "ok.ply");
  const std::string from = "element vertex 2\n";
  bytes.replace(bytes.find(from), from.size(), "element vertex 4000000000\n");
  spit(dir / "lie.ply", bytes);
  const std::string msg = input_error_of([&] { sb::io::read_ply(dir / "lie.ply"); });
  EXPECT_NE(msg.find((dir / "lie.ply").string() + ": byte " + std::to_string(bytes.size()) +
                     ": data ends here"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("declares 4000000000 vertices"), std::string::npos) << msg;
  EXPECT_NE(msg.find("the file holds 2 vertices"), std::string::npos) << msg;

  spit(dir / "ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 18446744073709551615\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n1 2 3\n");
  const std::string msg2 = input_error_of([&] { sb::io::read_ply(dir / "ascii.ply"); });
  EXPECT_NE(msg2.find("data ends here"), std::string::npos) << msg2;
}

TEST(IoPly, DataPastTheLastDeclaredVerticesNamesWhereItStarts) {
  const auto dir = sb::test::scratch_dir("ply_extra");
  sb::io::write_ply(dir / "ok.ply", sb::test::sample_cloud(3));
  const std::string good = slurp(dir / "ok.ply");
  // The vertices are the last element: bytes after them were once dropped without a word.
  spit(dir / "extra.ply", good + "abcd");
  std::string msg = input_error_of([&] { sb::io::read_ply(dir / "extra.ply"); });
  EXPECT_NE(msg.find((dir / "extra.ply").string() + ": byte " + std::to_string(good.size()) +
                     ": 4 bytes of data after the 3 vertices of 26 bytes declared in the header "
                     "(line 4), and the header declares no element after them"),
            std::string::npos)
      << msg;
  // With an element declared after the vertices, the bytes after them are its data.
  std::string faces = good;
  faces.replace(faces.find("end_header\n"), 11,
                "element face 1\nproperty list uchar int vertex_indices\nend_header\n");
  faces += '\x03';
  for (std::int32_t k = 0; k < 3; ++k) append_le(faces, k);
  spit(dir / "faces.ply", faces);
  EXPECT_EQ(sb::io::read_ply(dir / "faces.ply").size(), 3u);

  // ascii: trailing blank lines are fine; a further line is refused naming it.
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6\n";
  spit(dir / "blank.ply", ascii + "\n \t\r\n\n");
  EXPECT_EQ(sb::io::read_ply(dir / "blank.ply").size(), 2u);
  spit(dir / "more.ply", ascii + "\n  7 8 9\n");
  msg = input_error_of([&] { sb::io::read_ply(dir / "more.ply"); });
  EXPECT_NE(msg.find((dir / "more.ply").string() +
                     ":11:3: a data line after the 2 vertices declared in the header (line 3)"),
            std::string::npos)
      << msg;
}

TEST(IoPly, HeaderErrorsNameTheLine) {
  const auto path = sb::test::scratch_dir("ply_header") / "h.ply";
  const std::string props = "property float x\nproperty float y\nproperty float z\n";
  spit(path, "ply\nformat binary_middle_endian 1.0\nelement vertex 1\n" + props + "end_header\n");
  std::string msg = input_error_of([&] { sb::io::read_ply(path); });
  EXPECT_NE(msg.find(path.string() +
                     ":2:8: expected format ascii, binary_little_endian or binary_big_endian, "
                     "got 'binary_middle_endian'"),
            std::string::npos)
      << msg;

  spit(path, "ply\nformat ascii 1.0\nelement vertex 1\n" + props +
                 "property list uchar int vertex_indices\nend_header\n");
  msg = input_error_of([&] { sb::io::read_ply(path); });
  EXPECT_NE(msg.find(":7:10: list properties in the vertex element are not supported"),
            std::string::npos)
      << msg;

  spit(path, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float16 x\nend_header\n");
  msg = input_error_of([&] { sb::io::read_ply(path); });
  EXPECT_NE(msg.find(":4:10: expected a property type"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 'float16'"), std::string::npos) << msg;

  spit(path, "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int v\nend_header\n");
  msg = input_error_of([&] { sb::io::read_ply(path); });
  EXPECT_NE(msg.find(":3:9: expected the vertex element first, got element 'face'"),
            std::string::npos)
      << msg;

  spit(path, "plx\n");
  msg = input_error_of([&] { sb::io::read_ply(path); });
  EXPECT_NE(msg.find(":1:1: expected 'ply'"), std::string::npos) << msg;

  spit(path, "ply\nformat ascii 1.0\nelement vertex 1\n" + props);
  msg = input_error_of([&] { sb::io::read_ply(path); });
  EXPECT_NE(msg.find("without an 'end_header' line"), std::string::npos) << msg;
}

TEST(IoPly, ValuesThatDoNotFitTheirAttributeAreRejected) {
  const auto dir = sb::test::scratch_dir("ply_values");
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nproperty int ring\nend_header\n";
  const std::size_t header = s.size();
  append_le(s, 1.0f);
  append_le(s, 2.0f);
  append_le(s, 3.0f);
  append_le(s, std::int32_t{-4});
  spit(dir / "ring.ply", s);
  std::string msg = input_error_of([&] { sb::io::read_ply(dir / "ring.ply"); });
  EXPECT_NE(msg.find(": byte " + std::to_string(header + 12) + ": vertex 0 property 'ring'"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("got -4"), std::string::npos) << msg;

  spit(dir / "text.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n1 2 3\n1 two 3\n");
  msg = input_error_of([&] { sb::io::read_ply(dir / "text.ply"); });
  EXPECT_NE(msg.find(":9:3: expected a number within float range for 'y', got 'two'"),
            std::string::npos)
      << msg;
}

TEST(IoPly, FailedWritesLeaveNoFile) {
  const auto dir = sb::test::scratch_dir("ply_fail");
  spit(dir / "plain", "x");
  input_error_of([&] { sb::io::write_ply(dir / "plain" / "a.ply", sb::test::sample_cloud(2)); });
  EXPECT_TRUE(nothing_written(dir / "plain" / "a.ply"));
  sb::PointCloud broken = sb::test::sample_cloud(4);
  broken.label.resize(2);
  const std::string msg = input_error_of([&] { sb::io::write_ply(dir / "a.ply", broken); });
  EXPECT_NE(msg.find("2 labels"), std::string::npos) << msg;
  EXPECT_TRUE(nothing_written(dir / "a.ply"));
}

}  // namespace
