// `statebench convert` on sonar logs: the real Oculus M1200d ping and ARIS recordings written by
// write_aris, each converted into an image-folder log and read back (the same intensities,
// ranges, stamps and bearing table), an image log back into
// ARIS byte for byte, and every refusal an exit code 2 naming the input or the output, with
// nothing written and nothing of the user's replaced.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/io/aris.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/oculus.hpp"
#include "core/io/sonar_image_log.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
fs::path real_ping() { return test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw"; }

test::CommandResult convert(const fs::path& in, const std::string& out,
                            const std::string& extra = "") {
  return test::run_command(exe() + " -q convert " + q(in) + " '" + out + "'" + extra);
}

// Nothing at out, and no partial folder or file beside it.
void expect_nothing_written(const fs::path& out) {
  EXPECT_FALSE(fs::exists(fs::symlink_status(out))) << out;
  for (const auto& e : fs::directory_iterator(out.parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(out.filename().string() + "."), std::string::npos)
        << e.path();
  }
}

// Frames of an ARIS 3000 (128 beams, 30 deg) or its telephoto lens (14 deg), 60 samples from
// 0.75 m, a pattern of every level, stamped as a PC clock stamps them (us since 1970).
std::vector<SonarPing> aris_pings(bool large_lens) {
  const double fov_deg = large_lens ? 14.0 : 30.0;
  std::vector<SonarPing> pings(3);
  for (std::size_t k = 0; k < pings.size(); ++k) {
    SonarPing& p = pings[k];
    p.index = k;
    p.stamp_s = 1.7e9 + 0.125 * static_cast<double>(k) + 1e-6;
    p.sound_speed_mps = 1480.0;
    p.frequency_hz = 1.8e6;
    for (int c = 0; c < 128; ++c) {
      p.bearings_rad.push_back(
          static_cast<float>(geom::deg2rad(-0.5 * fov_deg + (c + 0.5) * fov_deg / 128)));
    }
    for (int i = 0; i < 60; ++i) p.ranges_m.push_back(static_cast<float>(0.75 + 0.0074 * i));
    p.intensity.resize(60, 128);
    for (int i = 0; i < 60; ++i) {
      for (int c = 0; c < 128; ++c) {
        p.intensity(i, c) = static_cast<float>((7 * i + 3 * c + 11 * static_cast<int>(k)) % 256);
      }
    }
  }
  return pings;
}

// The real ping as 16-bit samples: level v becomes v * 257 + 100 (65535 for 255), which the
// reader divides by 257 to v + 0.39, between whole levels.
std::string sixteen_bit_ping() {
  std::string b = io::read_file(real_ping());
  const std::uint32_t image_offset = 2048, samples = 703 * 256;
  std::string wide = b.substr(0, image_offset);
  for (std::uint32_t s = 0; s < samples; ++s) {
    const auto v = static_cast<std::uint8_t>(b[image_offset + s]);
    const std::uint16_t w = v == 255 ? 65535 : static_cast<std::uint16_t>(v * 257 + 100);
    wide.push_back(static_cast<char>(w & 0xff));
    wide.push_back(static_cast<char>(w >> 8));
  }
  const auto put32 = [&wide](std::size_t at, std::uint32_t v) { std::memcpy(&wide[at], &v, 4); };
  wide[97] = 1;                                // data size: 16-bit
  put32(114, 2 * samples);                     // image size
  put32(118, image_offset + 2 * samples);      // message size
  put32(10, image_offset + 2 * samples - 16);  // payload size
  return wide;
}

double max_abs_deg(const std::vector<float>& a, const std::vector<float>& b) {
  double m = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) m = std::max(m, std::abs(double(a[j]) - b[j]));
  return geom::rad2deg(m);
}

// The real ping, 8-bit: the same intensities and ranges, its stamp, and its bearing table to the
// bit (the Oculus table is spaced evenly in the sine of the bearing, up to 2.3 beams off an even
// spread, so sonar.yaml lists it); the log reads as every reader of sonar logs reads it.
TEST(CliSonarConvert, TheRealOculusPingReadsBackWithItsBearingTable) {
  const fs::path dir = test::scratch_dir("sonar-convert-oculus");
  const auto r = convert(real_ping(), (dir / "ping").string() + "/");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, real_ping().string() + " (oculus) -> " + (dir / "ping").string() +
                       " (sonar-images): 1 frame(s) of 703 range bins 0.001421 .. 1.997 m x 256 "
                       "beams -30 .. 30 deg\n");
  EXPECT_EQ(r.err, "");  // 8-bit, one grid: nothing rounded, nothing lost
  const std::string yaml = io::read_file(dir / "ping" / "sonar.yaml");
  EXPECT_EQ(yaml.find("field_of_view_deg"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("bearings_deg: [-30, "), std::string::npos) << yaml;

  const SonarPing real = io::read_oculus_file(real_ping())[0].ping;
  const std::vector<SonarFrame> back = io::read_sonar_image_log(dir / "ping");
  ASSERT_EQ(back.size(), 1u);
  const SonarPing& p = back[0].ping;
  EXPECT_EQ(p.intensity, real.intensity);
  ASSERT_EQ(p.ranges_m.size(), real.ranges_m.size());
  for (std::size_t i = 0; i < p.ranges_m.size(); ++i) {
    EXPECT_NEAR(p.ranges_m[i], real.ranges_m[i], 1e-6) << "bin " << i;
  }
  ASSERT_EQ(p.bearings_rad.size(), real.bearings_rad.size());
  EXPECT_EQ(p.bearings_rad, real.bearings_rad);
  EXPECT_EQ(p.stamp_s, 0.0);
  EXPECT_FALSE(back[0].labelled);  // no blank `informative` column: the log stays readable
  EXPECT_EQ(io::read_file(dir / "ping" / "frames.csv"), "file,stamp_s\nframe_000000.png,0\n");
  EXPECT_NEAR(p.sound_speed_mps, real.sound_speed_mps, 1e-9);
  EXPECT_NEAR(p.frequency_hz, real.frequency_hz, 1e-6);
}

// Oculus pings of message version 0 carry no time: two are refused as stamps that do not
// increase (the image-log reader would refuse the folder), with the option that fixes it.
TEST(CliSonarConvert, VersionZeroPingsNeedAFramePeriod) {
  const fs::path dir = test::scratch_dir("sonar-convert-period");
  const std::string one = io::read_file(real_ping());
  io::write_file_atomic(dir / "two.raw", one + one);
  const auto r = convert(dir / "two.raw", (dir / "frames").string() + "/");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "two.raw").string() +
                       ": frame 1 is stamped 0 s and frame 0 0 s; a sonar log is written with "
                       "increasing stamps (Oculus pings of message version 0 and 1 carry none): "
                       "pass --frame-period-s SECONDS to stamp frame k at k x SECONDS"),
            std::string::npos)
      << r.err;
  expect_nothing_written(dir / "frames");
  // --frame-period-s tells a sonar conversion without a folder OUT or --to.
  const auto p = convert(dir / "two.raw", (dir / "frames").string(), " --frame-period-s 0.5");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const std::vector<SonarFrame> back = io::read_sonar_image_log(dir / "frames");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].ping.stamp_s, 0.0);
  EXPECT_EQ(back[1].ping.stamp_s, 0.5);
  EXPECT_EQ(back[1].ping.intensity, back[0].ping.intensity);
}

// 16-bit samples are divided by 257 by the reader: the PNGs hold them rounded, with a warning.
TEST(CliSonarConvert, SixteenBitSamplesAreRoundedWithAWarning) {
  const fs::path dir = test::scratch_dir("sonar-convert-16bit");
  io::write_file_atomic(dir / "wide.raw", sixteen_bit_ping());
  ASSERT_EQ(io::read_oculus_file(dir / "wide.raw")[0].bytes_per_sample, 2u);
  const auto r = convert(dir / "wide.raw", (dir / "frames").string(), " --to sonar-images");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find((dir / "wide.raw").string() +
                       ": 1 of 1 frame(s) hold intensities between whole levels (16-bit Oculus "
                       "samples are divided by 257); they are written rounded to the nearest of "
                       "0..255, up to 0.5 away"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(io::read_sonar_image_log(dir / "frames")[0].ping.intensity,
            io::read_oculus_file(real_ping())[0].ping.intensity);
}

// An ARIS recording (both lenses) into an image log, told by the names alone, with no warning:
// the same intensities, stamps to the microsecond, ranges and bearings; and the image log back
// into ARIS gives the recording's bytes.
TEST(CliSonarConvert, ArisRecordingsRoundTripThroughAnImageLogToTheSameBytes) {
  const fs::path dir = test::scratch_dir("sonar-convert-aris");
  for (const bool large_lens : {false, true}) {
    const std::string name = large_lens ? "tele" : "wide";
    const fs::path rec = dir / (name + ".ARIS"), frames = dir / name;
    io::ArisWriteOptions w;
    w.large_lens = large_lens;
    io::write_aris(rec, aris_pings(large_lens), w);
    const auto r = convert(rec, frames.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "") << name;
    EXPECT_NE(r.out.find("(aris) -> " + frames.string() +
                         " (sonar-images): 3 frame(s) of 60 "
                         "range bins"),
              std::string::npos)
        << r.out;
    const std::vector<SonarPing> read = io::read_aris(rec).frames;
    const std::vector<SonarFrame> back = io::read_sonar_image_log(frames);
    ASSERT_EQ(back.size(), read.size());
    for (std::size_t k = 0; k < read.size(); ++k) {
      const SonarPing& p = back[k].ping;
      EXPECT_EQ(p.intensity, read[k].intensity) << name << " frame " << k;
      EXPECT_EQ(p.stamp_s, read[k].stamp_s) << name << " frame " << k;
      EXPECT_LT(max_abs_deg(p.bearings_rad, read[k].bearings_rad), 1e-5) << name;
      for (std::size_t i = 0; i < p.ranges_m.size(); ++i) {
        EXPECT_NEAR(p.ranges_m[i], read[k].ranges_m[i], 1e-5) << name << " bin " << i;
      }
    }
    const fs::path again = dir / (name + "_again.aris");
    const auto a = convert(frames, again.string());
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(io::read_file(again), io::read_file(rec)) << name;
  }
}

// A range change mid-recording: the image log holds one grid, so the log is refused, naming the
// first frame of another grid and both grids.
TEST(CliSonarConvert, AFrameOfAnotherGridIsRefusedNamingIt) {
  const fs::path dir = test::scratch_dir("sonar-convert-grid");
  const std::string one = io::read_file(real_ping());
  std::string other = one;
  const double resolution_m = 0.004;  // 2.8 m over the 703 bins in place of 2 m
  std::memcpy(&other[98], &resolution_m, 8);
  io::write_file_atomic(dir / "changed.raw", one + one + other);
  const auto r = convert(dir / "changed.raw", (dir / "frames").string(), " --frame-period-s 0.1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "changed.raw").string() +
                       ": frame 2 has 703 range bins 0.002 .. 2.81 m x 256 beams -30 .. 30 deg, "
                       "frame 0 703 range bins 0.001421 .. 1.997 m x 256 beams -30 .. 30 deg; a "
                       "converted log holds one grid: convert the frames of each grid as a log of "
                       "their own"),
            std::string::npos)
      << r.err;
  expect_nothing_written(dir / "frames");
}

// Bad input names the file and the byte; bad formats are usage errors; the output is never
// written over a folder of the user's, nor over the log it reads.
TEST(CliSonarConvert, RefusalsExitWith2AndLeaveEverythingAsItWas) {
  const fs::path dir = test::scratch_dir("sonar-convert-refusals");
  const auto expect_error = [&](const fs::path& in, const fs::path& out, const std::string& extra,
                                const std::string& message) {
    const auto e = convert(in, out.string(), extra);
    EXPECT_EQ(e.exit_code, 2) << in << " " << out << extra << "\n" << e.err;
    EXPECT_NE(e.err.find(message), std::string::npos) << in << " " << out << extra << "\n" << e.err;
    EXPECT_EQ(e.err.find("internal error"), std::string::npos) << e.err;
    EXPECT_EQ(e.out, "");
  };
  const fs::path never = dir / "never";
  // A truncated Oculus log: its reader's byte offset.
  const std::string one = io::read_file(real_ping());
  io::write_file_atomic(dir / "cut.raw", one.substr(0, one.size() - 100));
  expect_error(dir / "cut.raw", never, " --from oculus",
               (dir / "cut.raw").string() + ": byte 10: payload size 182000 needs 182016 bytes");
  expect_nothing_written(never);
  // Formats that are not a sonar log's, or that disagree with the path.
  expect_error(real_ping(), dir / "x.ply", " --from oculus",
               "'" + (dir / "x.ply").string() + "' names a point cloud (ply), but " +
                   real_ping().string() + " is a sonar log; write sonar-images (a folder) or aris");
  expect_error(real_ping(), never, " --to oculus",
               "--to oculus: Oculus ping logs are read only; write sonar-images (a folder) or "
               "aris");
  expect_error(real_ping(), never, " --from aris --to sonar-images",
               "--from aris, but " + real_ping().string() +
                   " is read as an Oculus ping log by every command that reads sonar logs");
  expect_error(real_ping(), dir / "x.aris", " --from kitti",
               "--from kitti is a point-cloud format, but " + (dir / "x.aris").string() +
                   " (ARIS) is a sonar log");
  expect_error(real_ping(), never, " --from oculus --compressed",
               "--compressed sets the encoding of PCD output, but " + never.string() +
                   " (an image-folder log) is a sonar log; leave it out");
  expect_nothing_written(never);

  // An image log of 256 beams is no ARIS recording: the writer names the target and the ping.
  const fs::path log = dir / "log";
  ASSERT_EQ(convert(real_ping(), log.string(), " --from oculus").exit_code, 0);
  expect_error(log, dir / "log.aris", "",
               (dir / "log.aris").string() +
                   ": ping 0: 256 beams; an ARIS file holds 48, 64, 96 "
                   "or 128");
  expect_nothing_written(dir / "log.aris");

  // A folder of the user's is refused without --force, and with it when it holds anything
  // convert does not write; a file is no folder to write; the log read is not replaced.
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "precious";
  expect_error(log, dir / "mine", "",
               (dir / "mine").string() + " exists and is not empty; pass --force to replace it");
  expect_error(log, dir / "mine", " --force",
               (dir / "mine").string() +
                   " holds 'notes.txt', which convert does not write; --force replaces only an "
                   "image-folder log as convert writes it (frame_NNNNNN.png, frames.csv, "
                   "sonar.yaml): move it away, or name another folder");
  EXPECT_EQ(io::read_file(dir / "mine" / "notes.txt"), "precious");
  std::ofstream(dir / "file") << "precious";
  expect_error(log, dir / "file", " --to sonar-images --force",
               (dir / "file").string() +
                   " exists and is not a folder; name a new folder for the image-folder log");
  EXPECT_EQ(io::read_file(dir / "file"), "precious");
  io::write_file_atomic(dir / "mine" / "rec.raw", one);
  expect_error(dir / "mine" / "rec.raw", dir / "mine", " --force",
               (dir / "mine").string() + " would replace " + (dir / "mine" / "rec.raw").string() +
                   ", which this command reads; name another folder for the output");
  expect_error(log, log, " --force",
               log.string() + " would replace " + log.string() + ", which this command reads");
  EXPECT_EQ(io::read_file(dir / "mine" / "rec.raw"), one);

  // An empty folder is filled, and --force replaces a log convert wrote (labels added by hand
  // included: --force says so).
  fs::create_directories(dir / "empty");
  ASSERT_EQ(convert(real_ping(), (dir / "empty").string(), " --from oculus").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "empty" / "frame_000000.png"));
  const fs::path copy = dir / "copy";
  ASSERT_EQ(convert(log, copy.string()).exit_code, 0);
  expect_error(log, copy, "", copy.string() + " exists and is not empty; pass --force");
  const auto forced = convert(log, copy.string(), " --force");
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(test::file_tree(copy), test::file_tree(log));
}

}  // namespace
}  // namespace sb
