#include "core/io/arm_log.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "core/types/arm_configuration.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

// A three-segment log with awkward doubles (no short decimal form) and, with markers, dropouts
// both with a last-known position and with none.
sb::ArmLog sample_log(int samples, int markers_per_plate) {
  sb::ArmLog log;
  log.configuration = "80-65-35";
  log.segment_count = 3;
  log.markers_per_plate = markers_per_plate;
  const int markers = markers_per_plate * 3 * 6;
  for (int k = 0; k < samples; ++k) {
    sb::ArmSample s;
    s.stamp_s = 1700000000.0 + k / 3.0;
    s.configuration = log.configuration;
    for (int i = 0; i < 6; ++i) {
      s.command_psi.push_back(
          i == 2 * (k % 3) ? 12.0 * std::sin(0.1 * k + i) * std::sin(0.1 * k + i) : 0.0);
      s.pressure_psi.push_back(std::exp(-0.01 * k) * (i + 1) / 7.0 - 1e-3);
    }
    for (int j = 0; j < 3; ++j) s.curvature_per_m.push_back(std::tan(0.3 * k - j) / 3.0);
    for (int m = 0; m < markers; ++m) {
      s.markers_m.emplace_back(std::cos(m + 0.1 * k) / 3.0, 1.0 / (m + 7.0), -0.1 * m / 9.0);
      const bool visible = (m + k) % 11 != 0;
      s.marker_visible.push_back(visible);
      if (!visible && (m + k) % 2 == 0) {
        s.markers_m.back().setConstant(std::numeric_limits<double>::quiet_NaN());
      }
    }
    log.samples.push_back(s);
  }
  return log;
}

void expect_logs_equal(const sb::ArmLog& a, const sb::ArmLog& b) {
  ASSERT_EQ(a.configuration, b.configuration);
  ASSERT_EQ(a.segment_count, b.segment_count);
  ASSERT_EQ(a.markers_per_plate, b.markers_per_plate);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const sb::ArmSample& x = a.samples[k];
    const sb::ArmSample& y = b.samples[k];
    ASSERT_EQ(x.stamp_s, y.stamp_s) << k;
    ASSERT_EQ(x.configuration, y.configuration) << k;
    ASSERT_EQ(x.command_psi, y.command_psi) << k;
    ASSERT_EQ(x.pressure_psi, y.pressure_psi) << k;
    ASSERT_EQ(x.curvature_per_m, y.curvature_per_m) << k;
    ASSERT_EQ(x.marker_visible, y.marker_visible) << k;
    ASSERT_EQ(x.markers_m.size(), y.markers_m.size()) << k;
    for (std::size_t m = 0; m < x.markers_m.size(); ++m) {
      for (int c = 0; c < 3; ++c) {
        if (std::isnan(x.markers_m[m][c])) {
          ASSERT_TRUE(std::isnan(y.markers_m[m][c])) << k << " " << m;
        } else {
          ASSERT_EQ(x.markers_m[m][c], y.markers_m[m][c]) << k << " " << m;
        }
      }
    }
  }
}

// A valid two-row, one-segment log to corrupt line by line.
const char* const kHeader =
    "time_s,configuration,command_psi_0,command_psi_1,pressure_psi_0,pressure_psi_1,"
    "curvature_per_m_0\n";

// Where each rejected log was written, by name.
std::map<std::string, std::string>& rejected_paths() {
  static std::map<std::string, std::string> paths;
  return paths;
}

// The message of the InputError that reading `text` as a log throws.
std::string reject(const std::string& name, const std::string& text) {
  const auto path = sb::test::scratch_dir("arm_log_bad_" + name) / "log.csv";
  spit(path, text);
  rejected_paths()[name] = path.string();
  return input_error_of([&] { sb::io::read_arm_log(path); });
}

// "FILE:" + where for the log rejected under name.
std::string at(const std::string& name, const std::string& where) {
  return rejected_paths().at(name) + ":" + where;
}

TEST(ArmLog, RoundTripWithMarkersIsBitExactAndRewritesByteIdentical) {
  const auto dir = sb::test::scratch_dir("arm_log_rt");
  const sb::ArmLog log = sample_log(40, 2);
  sb::io::write_arm_log(dir / "a.csv", log);
  const sb::ArmLog back = sb::io::read_arm_log(dir / "a.csv");
  expect_logs_equal(log, back);
  sb::io::write_arm_log(dir / "b.csv", back);
  EXPECT_EQ(slurp(dir / "a.csv"), slurp(dir / "b.csv"));
  const std::string text = slurp(dir / "a.csv");
  EXPECT_EQ(text.substr(0, 40), "time_s,configuration,command_psi_0,comma");
  EXPECT_NE(text.find(",markers_per_plate,marker_0_x_m,marker_0_y_m,marker_0_z_m,marker_0_visible"),
            std::string::npos);
  // One header and 40 rows; a dropout without a position has empty fields.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 41);
  EXPECT_NE(text.find(",,,0"), std::string::npos);
}

TEST(ArmLog, RoundTripWithoutMarkers) {
  const auto dir = sb::test::scratch_dir("arm_log_rt_plain");
  const sb::ArmLog log = sample_log(25, 0);
  sb::io::write_arm_log(dir / "a.csv", log);
  const sb::ArmLog back = sb::io::read_arm_log(dir / "a.csv");
  expect_logs_equal(log, back);
  EXPECT_EQ(slurp(dir / "a.csv").find("marker"), std::string::npos);
}

TEST(ArmLog, ColumnsAreFoundByNameInAnyOrder) {
  const auto path = sb::test::scratch_dir("arm_log_order") / "log.csv";
  spit(path,
       "curvature_per_m_0,pressure_psi_1,time_s,command_psi_1,configuration,pressure_psi_0,"
       "command_psi_0\n"
       "0.5,0,0.25,0,35,3.5,4\n"
       "0.75,0,0.5,0,35,4.25,4\n");
  const sb::ArmLog log = sb::io::read_arm_log(path);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.configuration, "35");
  EXPECT_EQ(log.segment_count, 1);
  EXPECT_EQ(log.markers_per_plate, 0);
  EXPECT_EQ(log.samples[1].stamp_s, 0.5);
  EXPECT_EQ(log.samples[1].pressure_psi, (std::vector<double>{4.25, 0.0}));
  EXPECT_EQ(log.samples[1].command_psi, (std::vector<double>{4.0, 0.0}));
  EXPECT_EQ(log.samples[1].curvature_per_m, (std::vector<double>{0.75}));
  EXPECT_EQ(log.samples[1].configuration, "35");
}

// The text of a written log as a rig's own software might spell it: columns in reverse order,
// numbers in exponent form with a '+' where positive, fields quoted and padded outside the
// quotes, a UTF-8 byte-order mark, line ends `eol` and no line end after the last row.
std::string respelled(const std::string& written, const std::string& eol) {
  std::vector<std::vector<std::string>> rows;
  std::size_t pos = 0;
  while (pos < written.size()) {
    const std::size_t nl = written.find('\n', pos);
    const std::string line = written.substr(pos, nl - pos);
    pos = nl + 1;
    rows.emplace_back();
    for (std::size_t a = 0;;) {
      const std::size_t b = line.find(',', a);
      rows.back().push_back(line.substr(a, b == std::string::npos ? b : b - a));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    std::reverse(rows.back().begin(), rows.back().end());
  }
  std::string out = "\xEF\xBB\xBF";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const std::string& name = rows[0][c];
      std::string f = rows[r][c];
      const bool decimal = name != "configuration" && name != "markers_per_plate" &&
                           name.find("_visible") == std::string::npos;
      if (r > 0 && decimal && !f.empty()) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%+.16e", std::stod(f));
        f = buf;
      }
      out += (c > 0 ? ", \"" : " \"") + f + "\"\t";
    }
    if (r + 1 < rows.size()) out += eol;
  }
  return out;
}

TEST(ArmLog, ARigsSpellingOfTheLogReadsAsTheWrittenOne) {
  const auto dir = sb::test::scratch_dir("arm_log_rig");
  const sb::ArmLog log = sample_log(4, 1);
  sb::io::write_arm_log(dir / "written.csv", log);
  const std::string written = slurp(dir / "written.csv");
  for (const std::string eol : {"\n", "\r\n", "\r"}) {
    const std::string text = respelled(written, eol);
    ASSERT_NE(text.find(" \"+1.7000000000000000e+09\"\t"), std::string::npos) << text;
    spit(dir / "rig.csv", text);
    const sb::ArmLog read = sb::io::read_arm_log(dir / "rig.csv");
    expect_logs_equal(log, read);
    EXPECT_EQ(read.sample_lines, (std::vector<std::size_t>{2, 3, 4, 5}));
  }
}

TEST(ArmLog, MissingColumnNamesFileLineAndColumn) {
  const std::string msg = reject("missing",
                                 "time_s,configuration,command_psi_0,command_psi_1,pressure_psi_0,"
                                 "curvature_per_m_0\n0,35,1,0,1,0\n");
  EXPECT_NE(msg.find(at("missing", "1: missing column 'pressure_psi_1'")), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("has 1 segments"), std::string::npos) << msg;
  const std::string t = reject("missing_time", "configuration,curvature_per_m_0\n35,0\n");
  EXPECT_NE(t.find(at("missing_time", "1: missing column 'time_s'")), std::string::npos) << t;
}

TEST(ArmLog, ColumnBeyondTheConfigurationAndUnknownColumnsAreRejected) {
  const std::string beyond = reject(
      "beyond",
      std::string(kHeader).replace(std::string(kHeader).size() - 1, 1, ",curvature_per_m_1\n") +
          "0,35,1,0,1,0,0.1,0.2\n");
  EXPECT_NE(beyond.find(at("beyond", "1:8: column 'curvature_per_m_1' is beyond the 1 segments")),
            std::string::npos)
      << beyond;
  const std::string unknown = reject("unknown", "time_s,configuration,pressure_psi_00\n0,35,1\n");
  EXPECT_NE(unknown.find(at("unknown", "1:3: unknown column 'pressure_psi_00'")), std::string::npos)
      << unknown;
  const std::string twice = reject("twice", "time_s,configuration,time_s\n0,35,1\n");
  EXPECT_NE(twice.find(at("twice", "1:3: column 'time_s' appears twice (fields 1 and 3)")),
            std::string::npos)
      << twice;
}

TEST(ArmLog, RowWithAnotherFieldCountNamesItsLine) {
  const std::string msg =
      reject("width", std::string(kHeader) + "0,35,1,0,1,0,0.1\n0.1,35,1,0,1,0\n");
  EXPECT_NE(msg.find(at("width", "3: expected 7 fields (as in the header, line 1), got 6")),
            std::string::npos)
      << msg;
}

TEST(ArmLog, NonNumericAndNonFiniteValuesNameLineFieldAndColumn) {
  const std::string text = reject("text", std::string(kHeader) +
                                              "0,35,1,0,1,0,0.1\n"
                                              "0.1,35,1,0,abc,0,0.1\n");
  EXPECT_NE(text.find(at("text",
                         "3:5: field 5 ('pressure_psi_0'): expected a finite number, "
                         "got 'abc'")),
            std::string::npos)
      << text;
  const std::string inf = reject("inf", std::string(kHeader) + "0,35,1,0,1,0,inf\n");
  EXPECT_NE(inf.find(at("inf",
                        "2:7: field 7 ('curvature_per_m_0'): expected a finite number, "
                        "got 'inf'")),
            std::string::npos)
      << inf;
  const std::string empty = reject("empty_field", std::string(kHeader) + "0,35,,0,1,0,0\n");
  EXPECT_NE(empty.find(at("empty_field", "2:3: field 3 ('command_psi_0')")), std::string::npos)
      << empty;
}

TEST(ArmLog, TimeThatDoesNotIncreaseNamesBothTimes) {
  const std::string msg = reject("time", std::string(kHeader) +
                                             "0,35,1,0,1,0,0.1\n"
                                             "1.5,35,1,0,1,0,0.1\n"
                                             "1.25,35,1,0,1,0,0.1\n");
  EXPECT_NE(msg.find(at("time",
                        "4:1: field 1 ('time_s'): time 1.25 s is not after 1.5 s on "
                        "line 3")),
            std::string::npos)
      << msg;
  const std::string same = reject("same_time", std::string(kHeader) +
                                                   "2,35,1,0,1,0,0.1\n"
                                                   "2,35,1,0,1,0,0.1\n");
  EXPECT_NE(same.find(at("same_time", "3:1:")), std::string::npos) << same;
}

TEST(ArmLog, ConfigurationThatChangesOrDoesNotParseIsRejected) {
  const std::string changes = reject("config_change", std::string(kHeader) +
                                                          "0,35,1,0,1,0,0\n"
                                                          "1,50,1,0,1,0,0\n");
  EXPECT_NE(changes.find(at("config_change",
                            "3:2: field 2 ('configuration'): '50' differs from "
                            "'35' on line 2")),
            std::string::npos)
      << changes;
  const std::string bad = reject("config_bad", std::string(kHeader) + "0,80-x,1,0,1,0,0\n");
  EXPECT_NE(bad.find(at("config_bad", "2:2: arm configuration '80-x'")), std::string::npos) << bad;
  const std::string wider = reject("config_wider", std::string(kHeader) + "0,50-65,1,0,1,0,0\n");
  EXPECT_NE(wider.find(at("config_wider", "2:2: arm configuration '50-65'")), std::string::npos)
      << wider;
}

// A rig's calibration sweep of an arm not yet identified: configuration 'unknown', the segments
// counted from the curvature columns. It reads and writes back byte for byte; without curvature
// columns, or with a gap in them, it is rejected at the header.
TEST(ArmLog, AnUnknownConfigurationTakesItsSegmentsFromTheCurvatureColumns) {
  const auto dir = sb::test::scratch_dir("arm_log_unknown");
  sb::ArmLog log = sample_log(12, 1);
  log.configuration = sb::kUnknownArmConfiguration;
  for (auto& s : log.samples) s.configuration = log.configuration;
  sb::io::write_arm_log(dir / "a.csv", log);
  const sb::ArmLog back = sb::io::read_arm_log(dir / "a.csv");
  EXPECT_EQ(back.configuration, "unknown");
  EXPECT_EQ(back.segment_count, 3);
  expect_logs_equal(log, back);
  sb::io::write_arm_log(dir / "b.csv", back);
  EXPECT_EQ(slurp(dir / "a.csv"), slurp(dir / "b.csv"));

  const std::string none = reject("unknown_none", "time_s,configuration\n0,unknown\n");
  EXPECT_NE(none.find(at("unknown_none",
                         "1: missing column 'curvature_per_m_0': the "
                         "configuration is 'unknown' (line 2)")),
            std::string::npos)
      << none;
  const std::string gap =
      reject("unknown_gap",
             "time_s,configuration,command_psi_0,command_psi_1,command_psi_2,command_psi_3,"
             "pressure_psi_0,pressure_psi_1,pressure_psi_2,pressure_psi_3,curvature_per_m_1\n"
             "0,unknown,0,0,0,0,0,0,0,0,0\n");
  EXPECT_NE(gap.find("missing column 'curvature_per_m_0': the curvature columns of the unknown "
                     "configuration (line 2) give 2 segments"),
            std::string::npos)
      << gap;
  log.segment_count = 0;
  EXPECT_NE(input_error_of([&] {
              sb::io::write_arm_log(dir / "c.csv", log);
            }).find("segment_count 0 of a log of the unknown configuration"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "c.csv"));
}

TEST(ArmLog, MarkerColumnsMustBeCompleteAndConsistent) {
  const std::string base = std::string(kHeader).substr(0, std::string(kHeader).size() - 1);
  const std::string no_mpp =
      reject("no_mpp", base +
                           ",marker_0_x_m,marker_0_y_m,marker_0_z_m,marker_0_visible\n"
                           "0,35,1,0,1,0,0,1,2,3,1\n");
  EXPECT_NE(no_mpp.find(at("no_mpp", "1: missing column 'markers_per_plate'")), std::string::npos)
      << no_mpp;
  const std::string partial =
      reject("partial", base +
                            ",markers_per_plate,marker_0_x_m,marker_0_y_m,marker_0_visible\n"
                            "0,35,1,0,1,0,0,1,1,2,1\n");
  EXPECT_NE(partial.find(at("partial", "1: missing column 'marker_0_z_m'")), std::string::npos)
      << partial;
  const std::string header =
      base + ",markers_per_plate,marker_0_x_m,marker_0_y_m,marker_0_z_m,marker_0_visible\n";
  const std::string vis = reject("visible", header + "0,35,1,0,1,0,0,1,1,2,3,yes\n");
  EXPECT_NE(vis.find(at("visible",
                        "2:12: field 12 ('marker_0_visible'): expected 0 (dropout) "
                        "or 1 (seen), got 'yes'")),
            std::string::npos)
      << vis;
  const std::string seen_empty = reject("seen_empty", header + "0,35,1,0,1,0,0,1,,2,3,1\n");
  EXPECT_NE(seen_empty.find(at("seen_empty", "2:9: field 9 ('marker_0_x_m')")), std::string::npos)
      << seen_empty;
  const std::string mpp = reject("mpp", header + "0,35,1,0,1,0,0,2,1,2,3,1\n");
  EXPECT_NE(mpp.find(at("mpp",
                        "2:8: field 8 ('markers_per_plate'): expected an integer >= 1 "
                        "that divides the 1 markers, got '2'")),
            std::string::npos)
      << mpp;
}

TEST(ArmLog, DropoutMayHaveAnEmptyPosition) {
  const auto path = sb::test::scratch_dir("arm_log_dropout") / "log.csv";
  const std::string base = std::string(kHeader).substr(0, std::string(kHeader).size() - 1);
  spit(path, base +
                 ",markers_per_plate,marker_0_x_m,marker_0_y_m,marker_0_z_m,marker_0_visible\n"
                 "0,35,1,0,1,0,0,1,,,,0\n"
                 "1,35,1,0,1,0,0,1,0.5,0.25,-1,1\n");
  const sb::ArmLog log = sb::io::read_arm_log(path);
  EXPECT_EQ(log.markers_per_plate, 1);
  EXPECT_FALSE(log.samples[0].marker_visible[0]);
  EXPECT_TRUE(std::isnan(log.samples[0].markers_m[0].x()));
  EXPECT_EQ(log.samples[1].markers_m[0], Eigen::Vector3d(0.5, 0.25, -1));
}

// A dropout's position written as NaN (MATLAB, NumPy) was refused as no finite number. It reads as
// an empty one; a visible marker at NaN and a dropout at inf are still refused.
TEST(ArmLog, DropoutMayHaveANanPosition) {
  const auto path = sb::test::scratch_dir("arm_log_dropout_nan") / "log.csv";
  const std::string base = std::string(kHeader).substr(0, std::string(kHeader).size() - 1) +
                           ",markers_per_plate,marker_0_x_m,marker_0_y_m,marker_0_z_m,"
                           "marker_0_visible\n";
  spit(path, base + "0,35,1,0,1,0,0,1,NaN,nan,NAN,0\n1,35,1,0,1,0,0,1,0.5,0.25,-1,1\n");
  const sb::ArmLog log = sb::io::read_arm_log(path);
  EXPECT_FALSE(log.samples[0].marker_visible[0]);
  EXPECT_TRUE(std::isnan(log.samples[0].markers_m[0].x()));
  EXPECT_TRUE(std::isnan(log.samples[0].markers_m[0].z()));
  EXPECT_EQ(log.samples[1].markers_m[0], Eigen::Vector3d(0.5, 0.25, -1));
  const std::string visible = reject("visible_nan", base + "0,35,1,0,1,0,0,1,NaN,0,0,1\n");
  EXPECT_NE(visible.find(at("visible_nan",
                            "2:9: field 9 ('marker_0_x_m'): expected a finite "
                            "number, got 'NaN'")),
            std::string::npos)
      << visible;
  const std::string inf = reject("dropout_inf", base + "0,35,1,0,1,0,0,1,inf,0,0,0\n");
  EXPECT_NE(inf.find("field 9 ('marker_0_x_m'): expected a finite number, got 'inf'"),
            std::string::npos)
      << inf;
}

// A log saved with ';' (a spreadsheet set for decimal commas) or tabs between its fields was
// refused as one unknown column; the message now says which delimiter it found.
TEST(ArmLog, AHeaderSeparatedBySemicolonsOrTabsSaysSo) {
  std::string semi = std::string(kHeader) + "0,35,1,0,1,0,0,1\n";
  for (char& ch : semi) ch = ch == ',' ? ';' : ch;
  const std::string s = reject("semicolons", semi);
  EXPECT_NE(s.find(at("semicolons", "1:1: unknown column 'time_s;configuration;")),
            std::string::npos)
      << s;
  EXPECT_NE(s.find(": the header is one field whose names are separated by ';'; separate the "
                   "fields with ','"),
            std::string::npos)
      << s;
  std::string tabs = std::string(kHeader) + "0,35,1,0,1,0,0,1\n";
  for (char& ch : tabs) ch = ch == ',' ? '\t' : ch;
  const std::string t = reject("tabs", tabs);
  EXPECT_NE(t.find("whose names are separated by tabs; separate the fields with ','"),
            std::string::npos)
      << t;
  // An unknown name in a comma-separated header gets no such hint.
  const std::string u = reject("unknown_name", "time_s;x,configuration\n0,35\n");
  EXPECT_NE(u.find("unknown column 'time_s;x'"), std::string::npos) << u;
  EXPECT_EQ(u.find("separated by"), std::string::npos) << u;
}

TEST(ArmLog, EmptyAndHeaderOnlyFilesAreRejected) {
  const std::string header_only = reject("header_only", kHeader);
  EXPECT_NE(header_only.find(at("header_only", "1: the header is followed by no data rows")),
            std::string::npos)
      << header_only;
  const std::string empty = reject("empty", "");
  EXPECT_NE(empty.find(at("empty", " empty; expected a header row")), std::string::npos) << empty;
}

TEST(ArmLog, InconsistentLogIsNotWritten) {
  const auto dir = sb::test::scratch_dir("arm_log_write_bad");
  sb::ArmLog log = sample_log(5, 1);
  log.samples[3].pressure_psi.pop_back();
  std::string msg = input_error_of([&] { sb::io::write_arm_log(dir / "a.csv", log); });
  EXPECT_NE(msg.find((dir / "a.csv").string() + ": sample 3 has 5 measured pressures, expected 6"),
            std::string::npos)
      << msg;
  EXPECT_TRUE(nothing_written(dir / "a.csv"));

  log = sample_log(5, 1);
  log.samples[2].stamp_s = log.samples[1].stamp_s;
  msg = input_error_of([&] { sb::io::write_arm_log(dir / "a.csv", log); });
  EXPECT_NE(msg.find("sample 2 time"), std::string::npos) << msg;

  log = sample_log(5, 1);
  log.samples[4].curvature_per_m[1] = std::numeric_limits<double>::infinity();
  msg = input_error_of([&] { sb::io::write_arm_log(dir / "a.csv", log); });
  EXPECT_NE(msg.find("sample 4 curvature 1 is inf; expected a finite number"), std::string::npos)
      << msg;

  log = sample_log(5, 1);
  log.segment_count = 2;
  msg = input_error_of([&] { sb::io::write_arm_log(dir / "a.csv", log); });
  EXPECT_NE(msg.find("segment_count 2 does not match configuration 80-65-35 (3 segments)"),
            std::string::npos)
      << msg;

  log = sample_log(5, 1);
  log.samples[1].configuration = "80-65-50";
  msg = input_error_of([&] { sb::io::write_arm_log(dir / "a.csv", log); });
  EXPECT_NE(msg.find("sample 1 has configuration '80-65-50'"), std::string::npos) << msg;
  EXPECT_TRUE(nothing_written(dir / "a.csv"));
}

}  // namespace

namespace {

TEST(ArmLog, TheExampleInTheDocsReads) {
  const std::string doc = slurp(sb::test::source_dir() / "docs" / "arm-log.md");
  const std::size_t begin = doc.find("```csv\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("```", begin + 7);
  const auto path = sb::test::scratch_dir("arm_log_doc") / "example.csv";
  spit(path, doc.substr(begin + 7, end - begin - 7));
  const sb::ArmLog log = sb::io::read_arm_log(path);
  EXPECT_EQ(log.configuration, "50-35");
  EXPECT_EQ(log.segment_count, 2);
  EXPECT_EQ(log.markers_per_plate, 1);
  ASSERT_EQ(log.samples.size(), 3u);
  EXPECT_EQ(log.samples[2].pressure_psi, (std::vector<double>{0.83, 0, 0, 0.43}));
  EXPECT_EQ(log.samples[2].curvature_per_m, (std::vector<double>{0.25, -0.15}));
  EXPECT_FALSE(log.samples[2].marker_visible[1]);
  EXPECT_TRUE(std::isnan(log.samples[2].markers_m[1].z()));
}

}  // namespace
