#include <gtest/gtest.h>

#include "core/io/csv.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "core/io/tum.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

const std::filesystem::path kCar = sb::test::real_data_dir() / "libpointmatcher_car";

TEST(IoCsv, RoundTripWithQuotingIsByteExactAndKeepsRowLines) {
  const auto dir = sb::test::scratch_dir("csv_rt");
  const std::vector<std::string> header = {"name", "value", "note"};
  const std::vector<std::vector<std::string>> rows = {
      {"plain", "1.5", ""},
      {"with, comma", "-2", "say \"hi\""},
      {"two\nlines", "3e-7", " padded "},
      {"", "", "x"},
  };
  sb::io::write_csv(dir / "a.csv", header, rows);
  EXPECT_EQ(slurp(dir / "a.csv"),
            "name,value,note\n"
            "plain,1.5,\n"
            "\"with, comma\",-2,\"say \"\"hi\"\"\"\n"
            "\"two\nlines\",3e-7,\" padded \"\n"
            ",,x\n");
  const sb::io::CsvTable t = sb::io::read_csv(dir / "a.csv");
  EXPECT_EQ(t.header, header);
  EXPECT_EQ(t.rows, rows);
  EXPECT_EQ(t.header_line, 1u);
  EXPECT_EQ(t.row_lines, (std::vector<std::size_t>{2, 3, 4, 6}));
  EXPECT_EQ(t.column("note"), 2u);
  EXPECT_DOUBLE_EQ(t.number(2, 1), 3e-7);
  sb::io::write_csv(dir / "b.csv", t.header, t.rows);
  EXPECT_EQ(slurp(dir / "a.csv"), slurp(dir / "b.csv"));
}

TEST(IoCsv, DelimiterHeaderlessBlankLinesBomAndCrlf) {
  const auto path = sb::test::scratch_dir("csv_opts") / "a.csv";
  spit(path,
       "\xEF\xBB\xBF"
       "1;2\r\n\r\n  3 ; 4 \r\n");
  const sb::io::CsvTable t = sb::io::read_csv(path, {';', false});
  EXPECT_TRUE(t.header.empty());
  ASSERT_EQ(t.row_count(), 2u);
  EXPECT_EQ(t.rows[1], (std::vector<std::string>{"3", "4"}));
  EXPECT_EQ(t.row_lines[1], 3u);
  EXPECT_EQ(t.number(1, 1), 4.0);
  EXPECT_EQ(t.column_count(), 2u);
}

TEST(IoCsv, NonNumberNamesTheLineAndField) {
  const auto path = sb::test::scratch_dir("csv_nan") / "a.csv";
  spit(path, "t,x\n0.1,2\n0.2,two\n");
  const sb::io::CsvTable t = sb::io::read_csv(path);
  EXPECT_EQ(t.number(0, 1), 2.0);
  const std::string msg = input_error_of([&] { t.number(1, 1); });
  EXPECT_EQ(msg, path.string() + ":3:2: field 2 ('x'): expected a number, got 'two'");
  const std::string missing = input_error_of([&] { t.column("y"); });
  EXPECT_NE(missing.find(":1: no column named 'y'; the header has t, x"), std::string::npos)
      << missing;
}

TEST(IoCsv, AColumnNamedTwiceIsNotGuessed) {
  const auto path = sb::test::scratch_dir("csv_twice") / "a.csv";
  spit(path, "t,x,y,x\n0.1,2,3,4\n");
  const sb::io::CsvTable t = sb::io::read_csv(path);
  EXPECT_EQ(t.column("y"), 2u);
  const std::string msg = input_error_of([&] { t.column("x"); });
  EXPECT_EQ(msg, path.string() +
                     ":1: column 'x' is given twice (fields 2 and 4); which one is meant is not "
                     "guessed");
}

TEST(IoCsv, RaggedRowsAndBadQuotingNameTheLine) {
  const auto path = sb::test::scratch_dir("csv_bad") / "a.csv";
  spit(path, "a,b,c\n1,2,3\n4,5\n");
  std::string msg = input_error_of([&] { sb::io::read_csv(path); });
  EXPECT_NE(msg.find(":3: expected 3 fields (as in the header, line 1), got 2"), std::string::npos)
      << msg;
  spit(path, "a,b\n1,x\"y\n");
  msg = input_error_of([&] { sb::io::read_csv(path); });
  EXPECT_NE(msg.find(path.string() + ":2:4: malformed CSV quoting"), std::string::npos) << msg;
  spit(path, "a,b\n1,\"open\n2,3\n");
  msg = input_error_of([&] { sb::io::read_csv(path); });
  EXPECT_NE(msg.find(":2: quoted field opened here is never closed"), std::string::npos) << msg;
}

TEST(IoCsv, LoneCarriageReturnsEndLinesAndErrorsNameTheirLine) {
  const auto path = sb::test::scratch_dir("csv_cr") / "a.csv";
  spit(path, "t,x\r0.1,2\r\r0.2,two\r0.3,\"a\rb\"\r0.4,4");
  const sb::io::CsvTable t = sb::io::read_csv(path);
  ASSERT_EQ(t.row_count(), 4u);
  EXPECT_EQ(t.row_lines, (std::vector<std::size_t>{2, 4, 5, 7}));
  EXPECT_EQ(t.rows[2][1], "a\rb");
  const std::string msg = input_error_of([&] { t.number(1, 1); });
  EXPECT_EQ(msg, path.string() + ":4:2: field 2 ('x'): expected a number, got 'two'");
}

TEST(IoCsv, Utf16IsRefusedNamingTheEncoding) {
  const auto path = sb::test::scratch_dir("csv_utf16") / "a.csv";
  spit(path, std::string("\xFF\xFEt\0,\0x\0\n\0", 10));
  const std::string msg = input_error_of([&] { sb::io::read_csv(path); });
  EXPECT_EQ(msg, path.string() +
                     ": byte 0: UTF-16 text (byte-order mark '\\xff\\xfe'); expected UTF-8 or "
                     "ASCII text: save the file as UTF-8 CSV");
}

TEST(IoCsv, AFirstRowOfOneFieldIsNamedWhenTheRowsAreWider) {
  const auto path = sb::test::scratch_dir("csv_one_field") / "a.csv";
  spit(path, "# rig 2\nt,x\n0.1,2\n");
  std::string msg = input_error_of([&] { sb::io::read_csv(path); });
  EXPECT_EQ(msg, path.string() +
                     ":2: expected 1 fields (as in the header, line 1), got 2; line 1 is one "
                     "field, '# rig 2': expected the header there, its fields separated by ',', "
                     "and no line above it");
  spit(path, "t;x\n0,1;2\n");
  msg = input_error_of([&] { sb::io::read_csv(path); });
  EXPECT_NE(msg.find(":2: expected 1 fields (as in the header, line 1), got 2; line 1 is one "
                     "field, 't;x': expected the header there"),
            std::string::npos)
      << msg;
}

TEST(IoCsv, RealCommaCloudWithHeader) {
  ASSERT_TRUE(std::filesystem::exists(kCar / "car_cloud400.csv")) << "set STATEBENCH_SHARED_DIR";
  const sb::PointCloud c = sb::io::read_point_cloud_text(kCar / "car_cloud400.csv");
  ASSERT_EQ(c.size(), 24989u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(-3.5376f, 0.639553f, -1.37678f));
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(-3.70695f, 0.66904f, -1.38125f));
  EXPECT_EQ(c.intensity[0], 0.0f);  // nx, ny, nz are not mapped
  EXPECT_EQ(c.label[0], -1);
}

TEST(IoCsv, RealWhitespaceCloudWithoutHeader) {
  const sb::PointCloud c = sb::io::read_point_cloud_text(kCar / "car_cloud401.csv");
  ASSERT_EQ(c.size(), 25193u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(2.6247663f, 0.052711742f, -1.0169336f));
  EXPECT_EQ(c.xyz.back(), Eigen::Vector3f(0.60271363f, 0.0068006507f, 7.6100353f));
}

TEST(IoCsv, TextCloudsMapNamedColumnsAndNameBadValues) {
  const auto dir = sb::test::scratch_dir("csv_cloud");
  spit(dir / "a.csv", "# exported\nX,Y,Z,Intensity,ring,label,t\n1,2,3,0.5,7,-1,0.05\n");
  const sb::PointCloud a = sb::io::read_point_cloud_text(dir / "a.csv");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a.xyz[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(a.intensity[0], 0.5f);
  EXPECT_EQ(a.ring[0], 7);
  EXPECT_EQ(a.time_s[0], 0.05f);

  spit(dir / "b.txt", "x y z label\n1 2 3 4\n5 6 7 8.5\n");
  std::string msg = input_error_of([&] { sb::io::read_point_cloud_text(dir / "b.txt"); });
  EXPECT_NE(msg.find(":3:7: expected a label that is a 32-bit integer for 'label', got '8.5'"),
            std::string::npos)
      << msg;

  spit(dir / "c.txt", "1 2 3\n4 5\n");
  msg = input_error_of([&] { sb::io::read_point_cloud_text(dir / "c.txt"); });
  EXPECT_NE(msg.find(":2:1: expected 3 values (as on line 1), got 2"), std::string::npos) << msg;

  spit(dir / "d.csv", "x,y,z\n1,2,3\n4,5,six\n");
  msg = input_error_of([&] { sb::io::read_point_cloud_text(dir / "d.csv"); });
  EXPECT_NE(msg.find(":3:3: field 3 ('z'): expected a number within float range, got 'six'"),
            std::string::npos)
      << msg;

  spit(dir / "e.csv", "a,b,c\n1,2,3\n");
  msg = input_error_of([&] { sb::io::read_point_cloud_text(dir / "e.csv"); });
  EXPECT_NE(msg.find(":1: header names no x, y and z columns"), std::string::npos) << msg;
}

// A whitespace-separated cloud with lone-CR line ends (classic Mac OS) was one line of nine values,
// read as a single point with no error. Its lines are lines, as in the CSV reader, and so are a
// trajectory's.
TEST(IoCsv, LoneCarriageReturnsEndTheLinesOfTextCloudsAndTrajectories) {
  const auto dir = sb::test::scratch_dir("text_lone_cr");
  spit(dir / "a.txt", "1 2 3\r4 5 6\r7 8 9\r");
  const sb::PointCloud a = sb::io::read_point_cloud_text(dir / "a.txt");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.xyz[2], Eigen::Vector3f(7, 8, 9));
  spit(dir / "b.txt", "1 2 3\r\n4 5 6\r7 8\n");
  const std::string msg = input_error_of([&] { sb::io::read_point_cloud_text(dir / "b.txt"); });
  EXPECT_NE(msg.find(":3:1: expected 3 values (as on line 1), got 2"), std::string::npos) << msg;
  spit(dir / "t.txt", "0 0 0 0 0 0 0 1\r0.1 1 0 0 0 0 0 1\r0.2 2 0 0 0 0 0 1");
  const sb::Trajectory t = sb::io::read_tum(dir / "t.txt");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.poses[2].translation().x(), 2.0);
}

// A UTF-8 byte-order mark (Windows editors save one) starts no value of line 1 in any of the
// line-based readers, as in the CSV reader; further into a line it is still refused.
TEST(IoCsv, AByteOrderMarkIsSkippedByEveryLineBasedReader) {
  const auto dir = sb::test::scratch_dir("text_bom");
  const std::string bom = "\xEF\xBB\xBF";
  spit(dir / "a.txt", bom + "1 2 3\n4 5 6\n");
  const sb::PointCloud a = sb::io::read_point_cloud_text(dir / "a.txt");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.xyz[0], Eigen::Vector3f(1, 2, 3));
  spit(dir / "t.txt", bom + "# t tx ty tz qx qy qz qw\n0 0 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n");
  EXPECT_EQ(sb::io::read_tum(dir / "t.txt").size(), 2u);
  spit(dir / "p.txt", bom + "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 2 0 1 0 0 0 0 1 0\n");
  const auto poses = sb::io::read_kitti_poses(dir / "p.txt");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[1].translation().x(), 2.0);
  spit(dir / "times.txt", bom + "0\n0.1\n");
  EXPECT_EQ(sb::io::read_kitti_times(dir / "times.txt").size(), 2u);
  spit(dir / "gt.csv", bom + "1000000,1,2,3,0,0,0\n2000000,1,2,3,0,0,0\n");
  EXPECT_EQ(sb::io::read_nclt_ground_truth(dir / "gt.csv").size(), 2u);
  spit(dir / "mid.txt", "0 0 0 0 0 0 0 1\n" + bom + "0.1 1 0 0 0 0 0 1\n");
  const std::string msg = input_error_of([&] { sb::io::read_tum(dir / "mid.txt"); });
  EXPECT_NE(msg.find("mid.txt:2:1: expected a finite time in seconds"), std::string::npos) << msg;
}

TEST(IoCsv, FailedWritesLeaveNoFile) {
  const auto dir = sb::test::scratch_dir("csv_fail");
  const std::string msg = input_error_of([&] {
    sb::io::write_csv(dir / "a.csv", {"a", "b"}, {{"1", "2"}, {"3"}});
  });
  EXPECT_NE(msg.find("row 1 has 1 fields, expected 2"), std::string::npos) << msg;
  EXPECT_TRUE(nothing_written(dir / "a.csv"));
  spit(dir / "plain", "x");
  input_error_of([&] { sb::io::write_csv(dir / "plain" / "a.csv", {"a"}, {{"1"}}); });
  EXPECT_TRUE(nothing_written(dir / "plain" / "a.csv"));
}

}  // namespace
