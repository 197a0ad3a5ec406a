#include <gtest/gtest.h>

#include <cmath>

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

TEST(IoPcd, BinaryCompressedIsRejectedWithAFix) {
  const auto path = sb::test::scratch_dir("pcd_lzf") / "c.pcd";
  spit(path,
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
       "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA binary_compressed\n\x01\x02");
  const std::string msg = input_error_of([&] { sb::io::read_pcd(path); });
  EXPECT_NE(msg.find(":10:6: DATA binary_compressed (LZF) is not supported"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("pcl_convert_pcd_ascii_binary"), std::string::npos) << msg;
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
