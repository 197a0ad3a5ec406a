#include <gtest/gtest.h>
#include <liblzf/lzf.h>

#include <cmath>
#include <cstring>

#include "core/io/parse_util.hpp"
#include "core/io/pcd.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::io::detail::append_le;
using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

const std::filesystem::path kBunny = sb::test::real_data_dir() / "pcl_bunny";

TEST(IoPcd, RealBun0WithVersion07HeaderAndNormals) {
  ASSERT_TRUE(std::filesystem::exists(kBunny / "bun0.pcd")) << "set STATEBENCH_SHARED_DIR";
  const sb::PointCloud c = sb::io::read_pcd(kBunny / "bun0.pcd");
  ASSERT_EQ(c.size(), 397u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(0.0054215998f, 0.11349f, 0.040748999f));
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(-0.0017447f, 0.11425f, 0.041273002f));
  EXPECT_EQ(c.intensity[0], 0.0f);
  EXPECT_EQ(c.label[0], -1);
}

TEST(IoPcd, RealBun4AndBunnyWithVersion5Headers) {
  const sb::PointCloud bun4 = sb::io::read_pcd(kBunny / "bun4.pcd");
  ASSERT_EQ(bun4.size(), 361u);
  EXPECT_EQ(bun4.xyz[0], Eigen::Vector3f(0.053026f, 0.11349f, 0.077131f));
  const sb::PointCloud bunny = sb::io::read_pcd(kBunny / "bunny.pcd");
  ASSERT_EQ(bunny.size(), 397u);
  EXPECT_EQ(bunny.xyz[0], Eigen::Vector3f(0.0054216f, 0.11349f, 0.040749f));
  EXPECT_EQ(bunny.xyz[3], Eigen::Vector3f(0.026422f, 0.11499f, 0.032623f));
  // bunny.pcd is bun0.pcd's cloud printed with fewer digits.
  const sb::PointCloud bun0 = sb::io::read_pcd(kBunny / "bun0.pcd");
  for (std::size_t i = 0; i < bunny.size(); ++i) {
    ASSERT_LT((bunny.xyz[i] - bun0.xyz[i]).norm(), 1e-6f) << "point " << i;
  }
}

TEST(IoPcd, BinaryAndAsciiRoundTripsAreByteExact) {
  const auto dir = sb::test::scratch_dir("pcd_rt");
  const sb::PointCloud cloud = sb::test::sample_cloud(400, 11);
  for (const auto enc : {sb::io::PcdEncoding::binary, sb::io::PcdEncoding::ascii}) {
    const bool bin = enc == sb::io::PcdEncoding::binary;
    const auto a = dir / (bin ? "a_bin.pcd" : "a_txt.pcd");
    const auto b = dir / (bin ? "b_bin.pcd" : "b_txt.pcd");
    sb::io::write_pcd(a, cloud, enc);
    const sb::PointCloud back = sb::io::read_pcd(a);
    sb::test::expect_clouds_equal(back, cloud);
    sb::io::write_pcd(b, back, enc);
    EXPECT_EQ(slurp(a), slurp(b)) << (bin ? "binary" : "ascii");
  }
  const std::string text = slurp(dir / "a_bin.pcd");
  EXPECT_NE(text.find("FIELDS x y z intensity time ring label\nSIZE 4 4 4 4 4 2 4\n"
                      "TYPE F F F F F U I\n"),
            std::string::npos);
}

TEST(IoPcd, BinaryWithMixedTypesSkipsCountedAndUnknownFields) {
  const auto path = sb::test::scratch_dir("pcd_types") / "t.pcd";
  std::string s =
      "# hand-made\n"
      "VERSION .7\n"
      "FIELDS x y z normal rgb ring label t intensity\n"
      "SIZE 8 4 2 4 4 1 8 8 2\n"
      "TYPE F F I F U U I F U\n"
      "COUNT 1 1 1 3 1 1 1 1 1\n"
      "WIDTH 2\n"
      "HEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS 2\n"
      "DATA binary\n";
  for (int i = 0; i < 2; ++i) {
    append_le(s, 0.5 + i);
    append_le(s, std::nanf(""));
    append_le(s, static_cast<std::int16_t>(-2 - i));
    for (int k = 0; k < 3; ++k) append_le(s, 9.0f);
    append_le(s, std::uint32_t{0xffffff});
    s += static_cast<char>(7 + i);
    append_le(s, std::int64_t{-5});
    append_le(s, 0.125 * i);
    append_le(s, static_cast<std::uint16_t>(1000 + i));
  }
  spit(path, s);
  const sb::PointCloud c = sb::io::read_pcd(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.xyz[1].x(), 1.5f);
  EXPECT_TRUE(std::isnan(c.xyz[0].y()));  // NaN points of organised clouds are kept
  EXPECT_EQ(c.xyz[1].z(), -3.0f);
  EXPECT_EQ(c.ring[1], 8);
  EXPECT_EQ(c.label[0], -5);
  EXPECT_EQ(c.time_s[1], 0.125f);
  EXPECT_EQ(c.intensity[1], 1001.0f);
}

// Ouster's ROS driver: t is uint32 nanoseconds from the start of the scan, ring uint16 or uint8.
TEST(IoPcd, IntegerTimeFieldCountsNanoseconds) {
  const auto dir = sb::test::scratch_dir("pcd_ouster");
  const std::string head =
      "VERSION 0.7\nFIELDS x y z intensity t reflectivity ring\nSIZE 4 4 4 4 4 2 1\n"
      "TYPE F F F F U U U\nCOUNT 1 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  std::string bin = head + "DATA binary\n";
  for (std::uint32_t i = 0; i < 2; ++i) {
    for (float v : {1.0f, 2.0f, 3.0f, 40.0f}) append_le(bin, v);
    append_le(bin, i * 50'000'000u);
    append_le(bin, std::uint16_t{9});
    bin += static_cast<char>(17 + i);
  }
  spit(dir / "b.pcd", bin);
  spit(dir / "a.pcd", head + "DATA ascii\n1 2 3 40 0 9 17\n1 2 3 40 50000000 9 18\n");
  for (const char* name : {"b.pcd", "a.pcd"}) {
    const sb::PointCloud c = sb::io::read_pcd(dir / name);
    ASSERT_EQ(c.size(), 2u) << name;
    EXPECT_EQ(c.time_s[0], 0.0f) << name;
    EXPECT_EQ(c.time_s[1], 0.05f) << name;
    EXPECT_EQ(c.ring[1], 18) << name;
    EXPECT_EQ(c.intensity[1], 40.0f) << name;
  }
}

// Hesai's driver: timestamp is float64 seconds since 1970; a float cannot hold it to 100 s.
TEST(IoPcd, AbsoluteTimestampIsTakenFromTheEarliestPoint) {
  const auto dir = sb::test::scratch_dir("pcd_hesai");
  const std::string head =
      "VERSION 0.7\nFIELDS x y z intensity timestamp ring\nSIZE 4 4 4 4 8 2\n"
      "TYPE F F F F F U\nCOUNT 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\n";
  std::string bin = head + "DATA binary\n";
  for (double t : {1700000000.025, 1700000000.0, 1700000000.1}) {
    for (float v : {1.0f, 2.0f, 3.0f, 4.0f}) append_le(bin, v);
    append_le(bin, t);
    append_le(bin, std::uint16_t{3});
  }
  spit(dir / "b.pcd", bin);
  spit(dir / "a.pcd", head +
                          "DATA ascii\n1 2 3 4 1700000000.025 3\n1 2 3 4 1700000000.0 3\n"
                          "1 2 3 4 1700000000.1 3\n");
  for (const char* name : {"b.pcd", "a.pcd"}) {
    const sb::PointCloud c = sb::io::read_pcd(dir / name);
    ASSERT_EQ(c.size(), 3u) << name;
    EXPECT_NEAR(c.time_s[0], 0.025f, 1e-6f) << name;
    EXPECT_EQ(c.time_s[1], 0.0f) << name;
    EXPECT_NEAR(c.time_s[2], 0.1f, 1e-6f) << name;
  }
}

TEST(IoPcd, UnknownFieldTypeNamesTheHeaderLine) {
  const auto path = sb::test::scratch_dir("pcd_type") / "t.pcd";
  spit(path,
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
       "POINTS 1\nDATA ascii\n1 2 3\n");
  const std::string msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(path.string() + ":4:8: expected a TYPE of F (float), I (signed) or U "
                                     "(unsigned), got 'Q'"),
            std::string::npos)
      << msg;
}

TEST(IoPcd, HeaderMistakesNameTheirLine) {
  const auto path = sb::test::scratch_dir("pcd_header") / "h.pcd";
  spit(path, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n");
  std::string msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(":3:1: expected 3 entries"), std::string::npos) << msg;

  spit(path, "VERSION 0.7\nFIELDS x y z\nSIZE 4 2 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n");
  msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(":4:8: field 'y' has TYPE F with SIZE 2"), std::string::npos) << msg;

  spit(path, "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nPOINTS 1\nDATA ascii\n1 2\n");
  msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(":2: FIELDS lacks x, y or z"), std::string::npos) << msg;

  spit(path,
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\n"
       "DATA ascii\n");
  msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(":7: POINTS 3 differs from WIDTH * HEIGHT = 2 * 2"), std::string::npos) << msg;

  spit(path, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nFRAME 1\nDATA ascii\n");
  msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(":6:1: expected a PCD header key"), std::string::npos) << msg;

  spit(path,
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nDATA ascii\n1 2 3\n"
       "4 5 x\n");
  msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(":8:5: expected a number within float range for field 'z', got 'x'"),
            std::string::npos)
      << msg;
}

TEST(IoPcd, PointsBeyondTheFileAreRejectedBeforeAllocating) {
  const auto dir = sb::test::scratch_dir("pcd_points");
  sb::io::write_pcd(dir / "ok.pcd", sb::test::sample_cloud(3), sb::io::PcdEncoding::binary);
  std::string bytes = slurp(dir / "ok.pcd");
  bytes.replace(bytes.find("POINTS 3\n"), 9, "POINTS 9000000000000\n");
  bytes.replace(bytes.find("WIDTH 3\n"), 8, "WIDTH 9000000000000\n");
  spit(dir / "lie.pcd", bytes);
  std::string msg = input_error_of([&] { sb::io::read_pcd(dir / "lie.pcd"); });
  EXPECT_NE(msg.find(": byte " + std::to_string(bytes.size()) + ": data ends here, but POINTS"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("the file holds 3 points"), std::string::npos) << msg;

  spit(dir / "ascii.pcd",
       "VERSION .5\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 100000\nDATA ascii\n1 2 3\n");
  msg = input_error_of([&] { sb::io::read_pcd(dir / "ascii.pcd"); });
  EXPECT_NE(msg.find("data ends here"), std::string::npos) << msg;
  spit(dir / "short.pcd",
       "VERSION .5\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 3\nDATA ascii\n1.0 2.0 3.0\n4.0 "
       "5.0 6.0\n");
  msg = input_error_of([&] { sb::io::read_pcd(dir / "short.pcd"); });
  EXPECT_NE(msg.find(":8: file ends after 2 of 3 points"), std::string::npos) << msg;
}

TEST(IoPcd, RepeatedHeaderKeyNamesItsLine) {
  const auto path = sb::test::scratch_dir("pcd_repeat") / "r.pcd";
  // A second FIELDS once replaced the first and decoded the data with the other list.
  spit(path,
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nFIELDS y x z\nPOINTS 1\nDATA ascii\n"
       "1 2 3\n");
  std::string msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(path.string() +
                     ":5:1: FIELDS repeats the FIELDS of line 2; expected each header key once"),
            std::string::npos)
      << msg;
  // COLUMNS is the old name of FIELDS, so it repeats it too.
  spit(path,
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOLUMNS x y z\nPOINTS 1\n"
       "DATA ascii\n1 2 3\n");
  msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(path.string() + ":5:1: COLUMNS repeats the FIELDS of line 2"),
            std::string::npos)
      << msg;
  spit(path,
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\n# note\n  POINTS 1\n"
       "DATA ascii\n1 2 3\n");
  msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(path.string() + ":7:3: POINTS repeats the POINTS of line 5"),
            std::string::npos)
      << msg;
}

TEST(IoPcd, CountFromWidthAndHeightNamesTheirLinesWhenTheDataIsShort) {
  const auto dir = sb::test::scratch_dir("pcd_width");
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  // No POINTS line: the count is WIDTH * HEIGHT, and the message once said "POINTS (line 0)".
  std::string bytes = head + "WIDTH 2\nHEIGHT 2\nDATA binary\n" + std::string(3 * 12, '\0');
  spit(dir / "wh.pcd", bytes);
  std::string msg = input_error_of([&] { sb::io::read_pcd(dir / "wh.pcd"); });
  EXPECT_NE(msg.find((dir / "wh.pcd").string() + ": byte " + std::to_string(bytes.size()) +
                     ": data ends here, but WIDTH * HEIGHT (lines 5 and 6) declares 4 points"),
            std::string::npos)
      << msg;
  bytes = head + "WIDTH 2\nDATA binary\n" + std::string(12, '\0');
  spit(dir / "w.pcd", bytes);
  msg = input_error_of([&] { sb::io::read_pcd(dir / "w.pcd"); });
  EXPECT_NE(msg.find(": data ends here, but WIDTH (line 5) declares 2 points"), std::string::npos)
      << msg;
  spit(dir / "w_ascii.pcd", head + "WIDTH 3\nDATA ascii\n1.0 2.0 3.0\n4.0 5.0 6.0\n");
  msg = input_error_of([&] { sb::io::read_pcd(dir / "w_ascii.pcd"); });
  EXPECT_NE(msg.find((dir / "w_ascii.pcd").string() + ":8: file ends after 2 of 3 points (WIDTH, "
                                                      "line 5)"),
            std::string::npos)
      << msg;
}

TEST(IoPcd, DataPastTheDeclaredPointsNamesWhereItStarts) {
  const auto dir = sb::test::scratch_dir("pcd_extra");
  sb::io::write_pcd(dir / "ok.pcd", sb::test::sample_cloud(3), sb::io::PcdEncoding::binary);
  const std::string good = slurp(dir / "ok.pcd");
  spit(dir / "extra.pcd", good + std::string(26, '\0') + "x");
  std::string msg = input_error_of([&] { sb::io::read_pcd(dir / "extra.pcd"); });
  EXPECT_NE(msg.find((dir / "extra.pcd").string() + ": byte " + std::to_string(good.size()) +
                     ": 27 bytes of data after the 3 points of 26 bytes that POINTS (line 10) "
                     "declares; expected the file to end here"),
            std::string::npos)
      << msg;

  // ascii: trailing blank lines carry no data and are fine; a further point is refused.
  const std::string ascii =
      "VERSION .5\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n";
  spit(dir / "blank.pcd", ascii + "\n  \r\n\n");
  EXPECT_EQ(sb::io::read_pcd(dir / "blank.pcd").size(), 2u);
  spit(dir / "more.pcd", ascii + "\n7 8 9\n");
  msg = input_error_of([&] { sb::io::read_pcd(dir / "more.pcd"); });
  EXPECT_NE(msg.find((dir / "more.pcd").string() +
                     ":10:1: a data line after the 2 points that POINTS (line 5) declares"),
            std::string::npos)
      << msg;
}

TEST(IoPcd, ZeroBytesAfterTheDataArePclsPaddingAndAccepted) {
  const auto dir = sb::test::scratch_dir("pcd_pad");
  const sb::PointCloud cloud = sb::test::sample_cloud(3);
  for (const auto enc : {sb::io::PcdEncoding::binary, sb::io::PcdEncoding::binary_compressed}) {
    sb::io::write_pcd(dir / "ok.pcd", cloud, enc);
    spit(dir / "padded.pcd", slurp(dir / "ok.pcd") + std::string(4096, '\0'));
    sb::test::expect_clouds_equal(sb::io::read_pcd(dir / "padded.pcd"), cloud);
  }
}

TEST(IoPcd, BinaryCompressedRoundTripIsByteExactAndFieldMajor) {
  const auto dir = sb::test::scratch_dir("pcd_lzf_rt");
  const sb::PointCloud cloud = sb::test::sample_cloud(400, 5);
  sb::io::write_pcd(dir / "a.pcd", cloud, sb::io::PcdEncoding::binary_compressed);
  const sb::PointCloud back = sb::io::read_pcd(dir / "a.pcd");
  sb::test::expect_clouds_equal(back, cloud);
  sb::io::write_pcd(dir / "b.pcd", back, sb::io::PcdEncoding::binary_compressed);
  const std::string a = slurp(dir / "a.pcd");
  EXPECT_EQ(a, slurp(dir / "b.pcd"));
  // The sizes after the DATA line, then LZF of the planes x..x y..y z..z ... label..label.
  const std::string data_line = "POINTS 400\nDATA binary_compressed\n";
  const std::size_t at = a.find(data_line);
  ASSERT_NE(at, std::string::npos);
  const std::size_t sizes = at + data_line.size();
  const auto packed = sb::io::detail::load_le<std::uint32_t>(a.data() + sizes);
  ASSERT_EQ(sb::io::detail::load_le<std::uint32_t>(a.data() + sizes + 4), 400u * 26);
  EXPECT_EQ(sizes + 8 + packed, a.size());
  std::string planes(400 * 26, '\0');
  ASSERT_EQ(lzf_decompress(a.data() + sizes + 8, packed, planes.data(), 400 * 26), 400u * 26);
  EXPECT_EQ(sb::io::detail::load_le<float>(planes.data() + 4 * 399), cloud.xyz[399].x());
  EXPECT_EQ(sb::io::detail::load_le<float>(planes.data() + 4 * 400), cloud.xyz[0].y());
  EXPECT_EQ(sb::io::detail::load_le<std::int32_t>(planes.data() + 400 * 22 + 4 * 3), 2);
  // An empty cloud is the two sizes 0, as PCL writes it.
  sb::io::write_pcd(dir / "empty.pcd", sb::PointCloud{}, sb::io::PcdEncoding::binary_compressed);
  EXPECT_EQ(slurp(dir / "empty.pcd").substr(slurp(dir / "empty.pcd").size() - 9),
            std::string("\n") + std::string(8, '\0'));
  EXPECT_EQ(sb::io::read_pcd(dir / "empty.pcd").size(), 0u);
}

// A compressed file by hand: mixed types, a COUNT 3 field and PCL's `_` padding, each a plane.
std::string compressed_pcd(std::string planes, std::size_t points, std::uint32_t unpacked_size) {
  std::string packed(planes.size() * 2 + 16, '\0');
  const unsigned size = lzf_compress(planes.data(), static_cast<unsigned>(planes.size()),
                                     packed.data(), static_cast<unsigned>(packed.size()));
  std::string s =
      "VERSION 0.7\nFIELDS x y z _ ring intensity\nSIZE 4 4 8 1 1 2\n"
      "TYPE F F F U U U\nCOUNT 1 1 1 3 1 1\nWIDTH " +
      std::to_string(points) + "\nHEIGHT 1\nPOINTS " + std::to_string(points) +
      "\nDATA binary_compressed\n";
  append_le(s, static_cast<std::uint32_t>(size));
  append_le(s, unpacked_size);
  return s + packed.substr(0, size);
}

std::string sample_planes() {
  std::string planes;
  for (float x : {1.5f, -2.0f}) append_le(planes, x);
  for (float y : {0.25f, 8.0f}) append_le(planes, y);
  for (double z : {-0.5, 3.0}) append_le(planes, z);
  planes += std::string(6, '\x7f');  // `_`: 3 bytes a point
  planes += "\x05\x3f";              // ring
  for (std::uint16_t v : {100, 200}) append_le(planes, v);
  return planes;
}

TEST(IoPcd, BinaryCompressedReadsEveryFieldFromItsPlane) {
  const auto path = sb::test::scratch_dir("pcd_lzf_types") / "c.pcd";
  spit(path, compressed_pcd(sample_planes(), 2, 2 * 22));
  const sb::PointCloud c = sb::io::read_pcd(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(1.5f, 0.25f, -0.5f));
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(-2.0f, 8.0f, 3.0f));
  EXPECT_EQ(c.ring[0], 5);
  EXPECT_EQ(c.ring[1], 63);
  EXPECT_EQ(c.intensity[1], 200.0f);
}

TEST(IoPcd, BinaryCompressedHeaderThatLiesNamesTheByteBeforeAllocating) {
  const auto dir = sb::test::scratch_dir("pcd_lzf_bad");
  const std::string good = compressed_pcd(sample_planes(), 2, 44);
  const std::size_t sizes = good.find("binary_compressed\n") + 18;
  // The uncompressed size disagrees with POINTS x 22 bytes.
  spit(dir / "usize.pcd", compressed_pcd(sample_planes(), 2, 43));
  std::string msg = input_error_of([&] { sb::io::read_pcd(dir / "usize.pcd"); });
  EXPECT_NE(msg.find("usize.pcd: byte " + std::to_string(sizes + 4) +
                     ": uncompressed size 43 differs from the 2 points of 22 bytes that POINTS "
                     "(line 8) declares"),
            std::string::npos)
      << msg;
  // POINTS of 4 GiB with a matching uncompressed size cannot come from a few bytes of LZF.
  std::string huge = good;
  huge.replace(huge.find("WIDTH 2"), 7, "WIDTH 195225786");
  huge.replace(huge.find("POINTS 2"), 8, "POINTS 195225786");
  const std::size_t hsizes = huge.find("binary_compressed\n") + 18;
  const std::uint32_t big = 195225786u * 22;
  std::memcpy(huge.data() + hsizes + 4, &big, 4);
  spit(dir / "huge.pcd", huge);
  msg = input_error_of([&] { sb::io::read_pcd(dir / "huge.pcd"); });
  EXPECT_NE(msg.find("huge.pcd: byte " + std::to_string(hsizes) + ": compressed size "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("cannot hold the uncompressed size 4294967292"), std::string::npos) << msg;
  // The compressed size reaches past the end of the file.
  spit(dir / "cut.pcd", good.substr(0, good.size() - 3));
  msg = input_error_of([&] { sb::io::read_pcd(dir / "cut.pcd"); });
  EXPECT_NE(msg.find("cut.pcd: byte " + std::to_string(good.size() - 3) +
                     ": data ends here, but the compressed size at byte " + std::to_string(sizes)),
            std::string::npos)
      << msg;
  // Fewer than the 8 bytes of the two sizes.
  spit(dir / "short.pcd", good.substr(0, sizes + 5));
  msg = input_error_of([&] { sb::io::read_pcd(dir / "short.pcd"); });
  EXPECT_NE(msg.find("short.pcd: byte " + std::to_string(sizes + 5) +
                     ": data ends here, inside the compressed and uncompressed sizes"),
            std::string::npos)
      << msg;
  // A back-reference before the start of the output: corrupt LZF data.
  std::string corrupt = good;
  corrupt[sizes + 8] = '\x20';
  corrupt[sizes + 9] = '\x7f';
  spit(dir / "corrupt.pcd", corrupt);
  msg = input_error_of([&] { sb::io::read_pcd(dir / "corrupt.pcd"); });
  EXPECT_NE(msg.find("corrupt.pcd: byte " + std::to_string(sizes + 8) + ": LZF data of "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("is corrupt (expected 44 bytes once decompressed)"), std::string::npos) << msg;
  // Bytes after the LZF data.
  spit(dir / "more.pcd", good + "x");
  msg = input_error_of([&] { sb::io::read_pcd(dir / "more.pcd"); });
  EXPECT_NE(
      msg.find("more.pcd: byte " + std::to_string(good.size()) + ": 1 bytes after the LZF data"),
      std::string::npos)
      << msg;
}

TEST(IoPcd, FailedWritesLeaveNoFile) {
  const auto dir = sb::test::scratch_dir("pcd_fail");
  spit(dir / "plain", "x");
  input_error_of([&] { sb::io::write_pcd(dir / "plain" / "a.pcd", sb::test::sample_cloud(2)); });
  EXPECT_TRUE(nothing_written(dir / "plain" / "a.pcd"));
  sb::PointCloud broken = sb::test::sample_cloud(4);
  broken.ring.push_back(1);
  input_error_of([&] { sb::io::write_pcd(dir / "a.pcd", broken, sb::io::PcdEncoding::ascii); });
  EXPECT_TRUE(nothing_written(dir / "a.pcd"));
}

}  // namespace
