#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/geometry/se3.hpp"
#include "core/io/image_header.hpp"
#include "core/io/sonar_image_log.hpp"
#include "core/random/stream.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::slurp;
using sb::test::spit;

// Frames on a 64-beam, 90 deg, 0.5 .. 10.5 m grid (40 bins of 0.25 m) with navigation and labels.
std::vector<sb::SonarFrame> sample_frames(std::size_t n) {
  sb::RandomStream rng = sb::RandomStream(11).substream("image_log");
  std::vector<sb::SonarFrame> frames(n);
  for (std::size_t k = 0; k < n; ++k) {
    sb::SonarFrame& f = frames[k];
    sb::SonarPing& p = f.ping;
    p.stamp_s = 0.05 * static_cast<double>(k) + 100.0;
    p.index = k;
    p.sound_speed_mps = 1480.0;
    p.frequency_hz = 720e3;
    for (std::size_t c = 0; c < 64; ++c) {
      p.bearings_rad.push_back(
          static_cast<float>(sb::geom::deg2rad(-45.0 + (c + 0.5) * 90.0 / 64)));
    }
    for (std::size_t i = 0; i < 40; ++i) p.ranges_m.push_back(0.5f + 0.25f * (i + 0.5f));
    p.intensity.resize(40, 64);
    for (Eigen::Index j = 0; j < p.intensity.size(); ++j) {
      p.intensity.data()[j] = static_cast<float>(rng.uniform_index(256));
    }
    f.has_navigation = true;
    f.nav_pose.linear() = sb::geom::from_euler_rpy(0.1, -0.2, 0.3 + 0.01 * k);
    f.nav_pose.translation() = Eigen::Vector3d(1.5 + k, -2.25, -3.0);
    f.labelled = true;
    f.informative = k % 2 == 1;
  }
  return frames;
}

TEST(IoSonarImageLog, WriteReadRoundTripIsExact) {
  const auto dir = sb::test::scratch_dir("image_log_round_trip") / "log";
  const auto frames = sample_frames(3);
  sb::io::write_sonar_image_log(dir, frames);
  // Only the log itself beside it: no partial folder of any name is left.
  std::size_t beside = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.parent_path())) beside += e.exists();
  EXPECT_EQ(beside, 1u);
  EXPECT_EQ(slurp(dir / "frames.csv").substr(0, 84),
            "file,stamp_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,informative\n"
            "frame_000000.png,100");
  const auto back = sb::io::read_sonar_image_log(dir);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const sb::SonarFrame& a = back[k];
    const sb::SonarFrame& b = frames[k];
    EXPECT_EQ(a.ping.intensity, b.ping.intensity) << "frame " << k;
    EXPECT_EQ(a.ping.stamp_s, b.ping.stamp_s);
    EXPECT_EQ(a.ping.index, k);
    EXPECT_EQ(a.ping.sound_speed_mps, 1480.0);
    EXPECT_EQ(a.ping.frequency_hz, 720e3);
    ASSERT_TRUE(a.ping.consistent());
    for (std::size_t j = 0; j < 64; ++j) {
      EXPECT_NEAR(a.ping.bearings_rad[j], b.ping.bearings_rad[j], 1e-6);
    }
    for (std::size_t i = 0; i < 40; ++i) EXPECT_NEAR(a.ping.ranges_m[i], b.ping.ranges_m[i], 1e-6);
    EXPECT_TRUE(a.has_navigation);
    EXPECT_EQ(a.nav_pose.translation(), b.nav_pose.translation());
    EXPECT_LT((a.nav_pose.linear() - b.nav_pose.linear()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_TRUE(a.labelled);
    EXPECT_EQ(a.informative, b.informative);
  }
  // A second write of what was read gives the same bytes.
  const auto again = dir.parent_path() / "again";
  sb::io::write_sonar_image_log(again, back);
  for (const char* name : {"frame_000000.png", "frame_000002.png", "sonar.yaml", "frames.csv"}) {
    EXPECT_EQ(slurp(again / name), slurp(dir / name)) << name;
  }
}

TEST(IoSonarImageLog, ExistingFoldersAreNotReplacedSilently) {
  const auto dir = sb::test::scratch_dir("image_log_existing") / "log";
  std::filesystem::create_directories(dir);
  spit(dir / "mine.txt", "keep me");
  const std::string e =
      input_error_of([&] { sb::io::write_sonar_image_log(dir, sample_frames(1)); });
  EXPECT_NE(e.find("folder exists and is not empty; refusing to replace it"), std::string::npos);
  EXPECT_EQ(slurp(dir / "mine.txt"), "keep me");
  sb::io::write_sonar_image_log(dir, sample_frames(2), {true});
  EXPECT_FALSE(std::filesystem::exists(dir / "mine.txt"));
  EXPECT_EQ(sb::io::read_sonar_image_log(dir).size(), 2u);
  // An empty existing folder is fine; a failed write leaves nothing.
  const auto empty = dir.parent_path() / "empty";
  std::filesystem::create_directories(empty);
  auto bad = sample_frames(2);
  bad[1].ping.intensity(0, 0) = 300.0f;
  EXPECT_NE(input_error_of([&] {
              sb::io::write_sonar_image_log(empty, bad);
            }).find("frame 1: intensity 300 at bin 0, beam 0 cannot be stored"),
            std::string::npos);
  EXPECT_TRUE(std::filesystem::is_empty(empty));
  EXPECT_FALSE(std::filesystem::exists(empty.string() + ".partial"));
}

void write_gray(const std::filesystem::path& p, int rows, int cols, int value) {
  cv::imwrite(p.string(), cv::Mat(rows, cols, CV_8UC1, cv::Scalar(value)));
}

TEST(IoSonarImageLog, AFolderThatHasThePartialNameAlreadyIsNeverEnteredOrRemoved) {
  // "<dir>.partial" was once the fixed name of the folder the log is assembled in, and a folder
  // of that name was removed first, with all that it held.
  const auto dir = sb::test::scratch_dir("image_log_taken") / "log";
  const std::filesystem::path taken = dir.string() + ".partial";
  std::filesystem::create_directories(taken);
  std::ofstream(taken / "notes.txt") << "mine\n";
  sb::io::write_sonar_image_log(dir, sample_frames(2));
  EXPECT_EQ(sb::io::read_sonar_image_log(dir).size(), 2u);
  EXPECT_EQ(slurp(taken / "notes.txt"), "mine\n");
  std::size_t inside = 0;
  for (const auto& e : std::filesystem::directory_iterator(taken)) inside += e.exists();
  EXPECT_EQ(inside, 1u);
}

TEST(IoSonarImageLog, FolderWithoutCsvUsesFilenameOrderColourAndDefaults) {
  const auto dir = sb::test::scratch_dir("image_log_plain");
  write_gray(dir / "b.png", 10, 20, 7);
  cv::imwrite((dir / "a.jpg").string(), cv::Mat(10, 20, CV_8UC3, cv::Scalar(100, 100, 100)));
  cv::imwrite((dir / "c.png").string(), cv::Mat(10, 20, CV_8UC4, cv::Scalar(90, 90, 90, 128)));
  spit(dir / "notes.txt", "not an image");
  const auto frames = sb::io::read_sonar_image_log(dir);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].ping.intensity(0, 0), 100.0f);  // a.jpg: gray stays gray through JPEG
  EXPECT_EQ(frames[1].ping.intensity(9, 19), 7.0f);   // b.png
  EXPECT_EQ(frames[2].ping.intensity(0, 0), 90.0f);   // c.png: gray in BGRA, alpha dropped
  EXPECT_EQ(frames[2].ping.stamp_s, 0.2);             // k * 0.1 s
  EXPECT_FALSE(frames[0].has_navigation);
  EXPECT_FALSE(frames[0].labelled);
  // Default geometry: 120 deg, 0 .. 10 m.
  EXPECT_NEAR(sb::geom::rad2deg(frames[0].ping.bearings_rad[0]), -60.0 + 3.0, 1e-5);
  EXPECT_NEAR(frames[0].ping.ranges_m[9], 9.5, 1e-6);
  // sonar.yaml sets the geometry and the period.
  spit(dir / "sonar.yaml",
       "layout: polar\nfield_of_view_deg: 30\nmin_range_m: 1\nmax_range_m: 2\n"
       "frame_period_s: 0.5\n");
  const auto with_yaml = sb::io::read_sonar_image_log(dir);
  EXPECT_NEAR(sb::geom::rad2deg(with_yaml[0].ping.bearings_rad[19]), 15.0 - 0.75, 1e-5);
  EXPECT_NEAR(with_yaml[0].ping.ranges_m[0], 1.05, 1e-6);
  EXPECT_EQ(with_yaml[1].ping.stamp_s, 0.5);
}

// Without frames.csv, numbers in file names are ordered by value: a tool that numbers its frames
// without zeros in front (ping_2, ping_10) gets them in time order, not as ping_10, ping_2.
TEST(IoSonarImageLog, FolderWithoutCsvOrdersNumberedNamesByValue) {
  const auto dir = sb::test::scratch_dir("image_log_numbered");
  const std::vector<std::string> names = {"ping_10.png", "ping_2.png", "ping_1.png", "ping_02b.png",
                                          "ping_009.png"};
  const std::vector<int> values = {10, 2, 1, 3, 9};
  for (std::size_t k = 0; k < names.size(); ++k) write_gray(dir / names[k], 4, 6, values[k]);
  const auto frames = sb::io::read_sonar_image_log(dir);
  ASSERT_EQ(frames.size(), 5u);
  std::vector<float> order;
  for (const auto& f : frames) order.push_back(f.ping.intensity(0, 0));
  EXPECT_EQ(order, (std::vector<float>{1, 2, 3, 9, 10}));
  EXPECT_EQ(frames[4].ping.stamp_s, 0.4);
}

// A colour-mapped image is refused: its luminance is not the sonar's intensity (jet maps the
// strongest echoes to a dark red). Gray stored as colour, as the ARIS crops are, is read as gray.
TEST(IoSonarImageLog, ColourMappedImagesAreRefused) {
  const auto dir = sb::test::scratch_dir("image_log_colour");
  cv::Mat gray(4, 6, CV_8UC1, cv::Scalar(200));
  gray.at<std::uint8_t>(2, 3) = 255;
  cv::Mat jet;
  cv::applyColorMap(gray, jet, cv::COLORMAP_JET);
  cv::imwrite((dir / "a.png").string(), jet);
  spit(dir / "frames.csv", "file,stamp_s\na.png,0\n");
  const std::string e = input_error_of([&] { sb::io::read_sonar_image_log(dir); });
  EXPECT_NE(e.find("frames.csv:2: image 'a.png' is in colour: pixel (row 0, column 0) has blue, "
                   "green, red "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("expected gray (equal channels)"), std::string::npos) << e;
  cv::Mat gray_bgr;
  cv::cvtColor(gray, gray_bgr, cv::COLOR_GRAY2BGR);
  cv::imwrite((dir / "a.png").string(), gray_bgr);
  const auto frames = sb::io::read_sonar_image_log(dir);
  EXPECT_EQ(frames[0].ping.intensity(2, 3), 255.0f);
  EXPECT_EQ(frames[0].ping.intensity(0, 0), 200.0f);
}

// 16-bit samples are refused, saying so: 0..65535 or 0..255 stored wide cannot be told apart.
TEST(IoSonarImageLog, SixteenBitImagesAreRefusedSayingSo) {
  const auto dir = sb::test::scratch_dir("image_log_16bit");
  cv::imwrite((dir / "a.png").string(), cv::Mat(4, 6, CV_16UC1, cv::Scalar(200 * 257)));
  spit(dir / "frames.csv", "file,stamp_s\na.png,0\n");
  const std::string e = input_error_of([&] { sb::io::read_sonar_image_log(dir); });
  EXPECT_NE(e.find("frames.csv:2: image 'a.png' has 16-bit samples; expected 8-bit gray "
                   "(intensities 0..255): convert the image to 8 bits"),
            std::string::npos)
      << e;
}

// A log folder with frames.csv text and two 4 x 6 images; returns the error reading it gives.
std::string csv_error(const std::string& name, const std::string& csv,
                      const std::string& yaml = "") {
  const auto dir = sb::test::scratch_dir("image_log_bad_" + name);
  write_gray(dir / "a.png", 4, 6, 1);
  write_gray(dir / "b.png", 4, 6, 2);
  write_gray(dir / "small.png", 3, 6, 2);
  spit(dir / "broken.png", "not a png");
  spit(dir / "frames.csv", csv);
  if (!yaml.empty()) spit(dir / "sonar.yaml", yaml);
  return input_error_of([&] { sb::io::read_sonar_image_log(dir); });
}

TEST(IoSonarImageLog, BadInputIsRejectedWithFileAndLine) {
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  std::string e = csv_error("no_stamp", "file\na.png\n");
  EXPECT_TRUE(has(e, "frames.csv:1: no column named 'stamp_s'; the header has file")) << e;
  e = csv_error("partial_pose", "file,stamp_s,x_m,y_m\na.png,0,1,2\n");
  EXPECT_TRUE(has(e,
                  "frames.csv:1: pose columns are all or none: missing z_m, roll_deg, "
                  "pitch_deg, yaw_deg"))
      << e;
  e = csv_error("time", "file,stamp_s\na.png,1\nb.png,1\n");
  EXPECT_TRUE(has(e, "frames.csv:3:2: field 2 ('stamp_s'): time 1 s is not after 1 s on line 2"))
      << e;
  e = csv_error("nan", "file,stamp_s\na.png,nan\n");
  EXPECT_TRUE(has(e, "frames.csv:2:2: field 2 ('stamp_s'): expected a finite number, got 'nan'"))
      << e;
  e = csv_error("text", "file,stamp_s\na.png,soon\n");
  EXPECT_TRUE(has(e, "frames.csv:2:2: ")) << e;
  EXPECT_TRUE(has(e, "'soon'")) << e;
  e = csv_error("pose_inf",
                "file,stamp_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n"
                "a.png,0,1,2,3,0,0,inf\n");
  EXPECT_TRUE(has(e, "frames.csv:2:8: field 8 ('yaw_deg'): expected a finite number")) << e;
  e = csv_error("label", "file,stamp_s,informative\na.png,0,yes\n");
  EXPECT_TRUE(has(e, "frames.csv:2:3: field 3 ('informative'): expected 0 or 1, got 'yes'")) << e;
  e = csv_error("listed_twice", "file,stamp_s,informative\na.png,0,1\nb.png,1,0\na.png,2,0\n");
  EXPECT_TRUE(has(e,
                  "frames.csv:4:1: field 1 ('file'): image 'a.png' is listed again (first on "
                  "line 2); expected one row for each frame"))
      << e;
  e = csv_error("label_twice", "file,stamp_s,informative,informative\na.png,0,1,0\n");
  EXPECT_TRUE(has(e, "frames.csv:1: column 'informative' is given twice (fields 3 and 4)")) << e;
  e = csv_error("pose_twice",
                "file,stamp_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,x_m\n"
                "a.png,0,1,2,3,0,0,0,5\n");
  EXPECT_TRUE(has(e, "frames.csv:1: column 'x_m' is given twice (fields 3 and 9)")) << e;
  e = csv_error("missing", "file,stamp_s\na.png,0\nnone.png,1\n");
  EXPECT_TRUE(has(e, "frames.csv:3: image 'none.png' does not exist")) << e;
  e = csv_error("broken", "file,stamp_s\nbroken.png,0\n");
  EXPECT_TRUE(has(e, "frames.csv:2: image 'broken.png' cannot be decoded")) << e;
  e = csv_error("size", "file,stamp_s\na.png,0\nsmall.png,1\n");
  EXPECT_TRUE(has(e,
                  "frames.csv:3: image 'small.png' is 3 x 6 (range bins x beams), expected 4 x "
                  "6 like the first image"))
      << e;
  e = csv_error("yaml_size", "file,stamp_s\na.png,0\n", "beams: 6\nrange_bins: 5\n");
  EXPECT_TRUE(has(e, "is 4 x 6 (range bins x beams), expected 5 x 6 from ")) << e;
  e = csv_error("empty", "file,stamp_s\n");
  EXPECT_TRUE(has(e, "frames.csv:1: the header is followed by no frames")) << e;
  e = csv_error("yaml_key", "file,stamp_s\na.png,0\n", "layout: polar\nfov: 30\n");
  EXPECT_TRUE(has(e, "sonar.yaml:2:6: fov: unknown key")) << e;
  e = csv_error("yaml_layout", "file,stamp_s\na.png,0\n", "layout: cartesian\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:9: layout: layout 'cartesian' is not supported")) << e;
  e = csv_error("yaml_fov", "file,stamp_s\na.png,0\n", "field_of_view_deg: .nan\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:20: field_of_view_deg: expected a finite number")) << e;
  e = csv_error("yaml_range", "file,stamp_s\na.png,0\n", "min_range_m: 3\nmax_range_m: 2\n");
  EXPECT_TRUE(has(e, "ranges 3 .. 2 m; expected 0 <= min_range_m < max_range_m")) << e;
  e = csv_error("yaml_count", "file,stamp_s\na.png,0\n", "beams: -4\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:8: beams: expected a whole number")) << e;
  e = input_error_of([] { sb::io::read_sonar_image_log(sb::test::scratch_dir("image_log_none")); });
  EXPECT_TRUE(has(e, "no frames.csv and no *.png, *.jpg or *.jpeg image")) << e;
}

// sonar.yaml holds one map of named keys, each given once; a range error names its line.
TEST(IoSonarImageLog, SonarYamlKeysAreNamesGivenOnce) {
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  const std::string csv = "file,stamp_s\na.png,0\n";
  std::string e = csv_error("yaml_seq_key", csv, "? [a, b]\n: 1\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:3: a key is a list; expected a key name")) << e;
  e = csv_error("yaml_map_key", csv, "field_of_view_deg: 30\n? {a: 1}\n: 1\n");
  EXPECT_TRUE(has(e, "sonar.yaml:2:3: a key is a map; expected a key name")) << e;
  e = csv_error("yaml_dup_key", csv, "beams: 6\nlayout: polar\nbeams: 8\n");
  EXPECT_TRUE(
      has(e, "sonar.yaml:3:1: beams: given again (first on line 1); expected each key once"))
      << e;
  e = csv_error("yaml_range_line", csv, "layout: polar\nmin_range_m: 3\nmax_range_m: 2\n");
  EXPECT_TRUE(has(e, "sonar.yaml:3: ranges 3 .. 2 m; expected 0 <= min_range_m < max_range_m"))
      << e;
  e = csv_error("yaml_min_line", csv, "layout: polar\nmin_range_m: 30\n");
  EXPECT_TRUE(has(e, "sonar.yaml:2: ranges 30 .. 10 m")) << e;
}

// What no imaging sonar produces is refused by the reader, with the line or the image: the
// realism report and the fan drawing cannot use it (they failed with exit 3 before).
TEST(IoSonarImageLog, GeometryNoSonarProducesIsRejected) {
  auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  const std::string csv = "file,stamp_s\na.png,0\n";
  std::string e = csv_error("fov_200", csv, "field_of_view_deg: 200\n");
  EXPECT_TRUE(has(e,
                  "sonar.yaml:1:20: field_of_view_deg: expected a sector of at least 1 deg and "
                  "under 180 deg"))
      << e;
  e = csv_error("fov_360", csv, "field_of_view_deg: 360\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:20: field_of_view_deg: expected a sector")) << e;
  e = csv_error("fov_180", csv, "field_of_view_deg: 180\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:20: field_of_view_deg: expected a sector")) << e;
  e = csv_error("fov_tiny", csv, "field_of_view_deg: 1e-300\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:20: field_of_view_deg: expected a sector")) << e;
  e = csv_error("max_huge", csv, "max_range_m: 1e300\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:14: max_range_m: expected a range of at most 10000 m")) << e;
  e = csv_error("max_tiny", csv, "min_range_m: 0\nmax_range_m: 1e-300\n");
  EXPECT_TRUE(has(e,
                  "sonar.yaml:2: ranges 0 .. 1e-300 m over 4 range bins give bin centres that "
                  "do not increase as 32-bit floats (bin 0)"))
      << e;
  e = csv_error("one_beam_count", csv, "beams: 1\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:8: beams: expected a whole number 2..1000000, got '1'")) << e;
  // Images of one beam or one range bin.
  for (const auto& [rows, cols] : {std::pair{1, 1}, std::pair{10, 1}, std::pair{1, 10}}) {
    const auto dir = sb::test::scratch_dir("image_log_thin_" + std::to_string(rows) + "x" +
                                           std::to_string(cols));
    write_gray(dir / "a.png", rows, cols, 9);
    e = input_error_of([&] { sb::io::read_sonar_image_log(dir); });
    EXPECT_TRUE(has(e, (dir / "a.png").string() + ": image 'a.png' is " + std::to_string(rows) +
                           " x " + std::to_string(cols) +
                           " (range bins x beams); expected at least 2 range bins and 2 beams"))
        << e;
  }
  // The bounds themselves are accepted.
  const auto dir = sb::test::scratch_dir("image_log_bounds");
  write_gray(dir / "a.png", 2, 2, 9);
  spit(dir / "sonar.yaml", "field_of_view_deg: 179.9\nmax_range_m: 10000\n");
  EXPECT_EQ(sb::io::read_sonar_image_log(dir).size(), 1u);
  spit(dir / "sonar.yaml", "field_of_view_deg: 1\nmax_range_m: 0.01\n");
  EXPECT_EQ(sb::io::read_sonar_image_log(dir).size(), 1u);
}

// A JPEG whose SOF follows bytes that are no marker: libjpeg skips them ("extraneous bytes") and
// honours the SOF, so the size guard must find it too. 20000 x 20000 pixels from 545 bytes.
// Bearings spaced evenly in their sine, as an Oculus table is (not an even spread): sonar.yaml
// lists them as bearings_deg, they read back to the bit, and a second write gives the same bytes.
// A table within a thousandth of a beam of the even spread is written as the field of view.
TEST(IoSonarImageLog, ABearingTableOffTheEvenSpreadIsKept) {
  const auto dir = sb::test::scratch_dir("image_log_bearing_table") / "log";
  auto frames = sample_frames(2);
  for (auto& f : frames) {
    for (std::size_t c = 0; c < 64; ++c) {
      const double s = std::sin(sb::geom::deg2rad(45.0)) * (-1.0 + (2.0 * c + 1.0) / 64.0);
      f.ping.bearings_rad[c] = static_cast<float>(std::asin(s));
    }
  }
  sb::io::write_sonar_image_log(dir, frames);
  const std::string yaml = slurp(dir / "sonar.yaml");
  EXPECT_EQ(yaml.find("field_of_view_deg"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.substr(0, 52), "layout: polar\nbearings_deg: [-44.111605, -42.37353, ") << yaml;
  const auto back = sb::io::read_sonar_image_log(dir);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back[k].ping.bearings_rad, frames[k].ping.bearings_rad) << "frame " << k;
  }
  const auto again = dir.parent_path() / "again";
  sb::io::write_sonar_image_log(again, back);
  EXPECT_EQ(slurp(again / "sonar.yaml"), yaml);

  // A later frame's beam may lie up to half the spacing to its nearer neighbour from frame 0's.
  auto moved = frames;
  moved[1].ping.bearings_rad[0] +=
      0.6f * (frames[0].ping.bearings_rad[1] - frames[0].ping.bearings_rad[0]);
  const std::string e =
      input_error_of([&] { sb::io::write_sonar_image_log(dir.parent_path() / "moved", moved); });
  EXPECT_NE(e.find("frame 1: beam 0 is off the bearing grid of frame 0"), std::string::npos) << e;

  // Float noise on the even spread is the even spread.
  auto even = sample_frames(1);
  even[0].ping.bearings_rad[5] = std::nextafter(even[0].ping.bearings_rad[5], 1.0f);
  sb::io::write_sonar_image_log(dir.parent_path() / "even", even);
  const std::string even_yaml = slurp(dir.parent_path() / "even" / "sonar.yaml");
  EXPECT_EQ(even_yaml.substr(0, 34), "layout: polar\nfield_of_view_deg: 8") << even_yaml;
  EXPECT_EQ(even_yaml.find("bearings_deg"), std::string::npos) << even_yaml;
}

// bearings_deg: a list of finite bearings increasing within (-90, 90) deg, one per beam, and not
// together with field_of_view_deg.
TEST(IoSonarImageLog, ABadBearingTableIsNamedAtItsLine) {
  const std::string csv = "file,stamp_s\na.png,0\n";  // a.png: 4 range bins x 6 beams
  const auto has = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  std::string e = csv_error("table_scalar", csv, "bearings_deg: 30\n");
  EXPECT_TRUE(has(e,
                  "sonar.yaml:1:15: bearings_deg: expected a list of beam centres in degrees, "
                  "got a scalar"))
      << e;
  e = csv_error("table_text", csv, "bearings_deg: [-3, -2, x, 0, 1, 2]\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1:24: bearings_deg: beam 2: expected a finite number, got 'x'"))
      << e;
  e = csv_error("table_order", csv, "bearings_deg:\n  - -3\n  - -2\n  - -2\n");
  EXPECT_TRUE(has(e,
                  "sonar.yaml:4:5: bearings_deg: beam 2: bearing -2 deg is not after -2 deg; "
                  "expected bearings increasing from port to starboard"))
      << e;
  e = csv_error("table_wide", csv, "bearings_deg: [-90, -2, -1, 0, 1, 2]\n");
  EXPECT_TRUE(has(e,
                  "bearings_deg: beam 0: bearing -90 deg; expected strictly between -90 and "
                  "90 deg"))
      << e;
  e = csv_error("table_and_fov", csv,
                "field_of_view_deg: 30\nbearings_deg: [-3, -2, -1, 0, 1, 2]\n");
  EXPECT_TRUE(has(e,
                  "sonar.yaml:2: field_of_view_deg (line 1) and bearings_deg (line 2) both give "
                  "the bearings; expected one of them"))
      << e;
  e = csv_error("table_beams", csv, "beams: 6\nbearings_deg: [-3, -2, -1, 0, 1]\n");
  EXPECT_TRUE(has(e, "sonar.yaml:2: bearings_deg lists 5 bearings, beams is 6")) << e;
  e = csv_error("table_image", csv, "bearings_deg: [-3, -2, -1, 0, 1]\n");
  EXPECT_TRUE(has(e, "sonar.yaml:1: bearings_deg lists 5 bearings, but image 'a.png' has 6 beams"))
      << e;
  // Six increasing bearings read as given.
  const auto dir = sb::test::scratch_dir("image_log_table_ok");
  write_gray(dir / "a.png", 4, 6, 1);
  spit(dir / "sonar.yaml", "bearings_deg: [-3, -2, -1.5, 0, 1, 2.25]\n");
  const auto frames = sb::io::read_sonar_image_log(dir);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].ping.bearings_rad[5], static_cast<float>(sb::geom::deg2rad(2.25)));
  EXPECT_EQ(frames[0].ping.bearings_rad[2], static_cast<float>(sb::geom::deg2rad(-1.5)));
}

TEST(IoSonarImageLog, JpegSizeGuardSkipsExtraneousBytesAsLibjpegDoes) {
  std::string jpeg("\xff\xd8", 2);
  // APP0 (JFIF), 16 bytes long.
  jpeg += std::string("\xff\xe0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00", 18);
  jpeg += std::string("\x12\x34", 2);      // two bytes that start no marker
  jpeg += std::string("\xff\xff\xff", 3);  // fill bytes
  // SOF0: 8-bit, 20000 x 20000 (0x4e20), one component.
  jpeg += std::string("\xff\xc0\x00\x0b\x08\x4e\x20\x4e\x20\x01\x01\x11\x00", 13);
  jpeg += std::string(545 - 2 - jpeg.size(), '\0');
  jpeg += std::string("\xff\xd9", 2);
  ASSERT_EQ(jpeg.size(), 545u);
  const auto d = sb::io::detail::declared_image(jpeg);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->width, 20000u);
  EXPECT_EQ(d->height, 20000u);
  EXPECT_EQ(d->header_offset, 2u + 18u + 2u + 3u + 5u);
  const auto dir = sb::test::scratch_dir("image_log_jpeg_bomb");
  spit(dir / "a.jpg", jpeg);
  const std::string e = input_error_of([&] { sb::io::read_sonar_image_log(dir); });
  EXPECT_NE(e.find((dir / "a.jpg").string() +
                   ": image 'a.jpg': byte 30: the JPEG header declares 20000 x 20000 pixels, but "
                   "545 bytes can code at most"),
            std::string::npos)
      << e;
}

TEST(IoSonarImageLog, WriterRejectsMixedFramesAndOffGridPings) {
  const auto root = sb::test::scratch_dir("image_log_writer");
  auto expect = [&](const std::vector<sb::SonarFrame>& frames, const std::string& part) {
    const auto dir = root / "out";
    const std::string e = input_error_of([&] { sb::io::write_sonar_image_log(dir, frames); });
    EXPECT_NE(e.find(part), std::string::npos) << e;
    EXPECT_FALSE(std::filesystem::exists(dir));
    EXPECT_FALSE(std::filesystem::exists(dir.string() + ".partial"));
  };
  expect({}, "no frames");
  auto f = sample_frames(2);
  f[1].has_navigation = false;
  expect(f, "frame 1: navigation on some frames only");
  f = sample_frames(2);
  f[1].labelled = false;
  expect(f, "frame 1: a label on some frames only");
  f = sample_frames(2);
  f[1].ping.stamp_s = f[0].ping.stamp_s;
  expect(f, "frame 1: stamp 100 s; expected finite, strictly increasing stamps");
  f = sample_frames(2);
  f[1].ping.bearings_rad[3] += 0.1f;
  expect(f, "frame 1: beam 3 is off the bearing grid of frame 0");
  f = sample_frames(2);
  f[0].ping.intensity(2, 3) = std::numeric_limits<float>::quiet_NaN();
  expect(f, "frame 0: intensity nan at bin 2, beam 3");
}

}  // namespace
