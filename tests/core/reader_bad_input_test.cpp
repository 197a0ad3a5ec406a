// Every reader against the five classes of bad input of docs/fuzzing.md (its table lists what each
// reader does): an empty file, a truncated file, a count in a header far larger than the file, a
// wrong magic number or header, and NaN / inf values. Each rejection is an sb::InputError whose
// message starts with the file's path and gives the byte offset or the line where the reader
// reports positions. Classes that do not apply to a format (no header, no floats) are absent
// here and marked so in the table; "accepted" cases assert what the reader returns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/io/actuator_table.hpp"
#include "core/io/aris.hpp"
#include "core/io/arm_log.hpp"
#include "core/io/csv.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "core/io/npy.hpp"
#include "core/io/oculus.hpp"
#include "core/io/pcd.hpp"
#include "core/io/ply.hpp"
#include "core/io/sonar_annotations.hpp"
#include "core/io/sonar_image_log.hpp"
#include "core/io/tum.hpp"
#include "core/scenario/loader.hpp"
#include "core/scenario/schema.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

namespace fs = std::filesystem;
using sb::test::input_error_of;
using sb::test::sample_cloud;
using sb::test::slurp;
using sb::test::spit;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

const fs::path& dir() {
  static const fs::path d = sb::test::scratch_dir("reader_bad_input");
  return d;
}

// Writes bytes to dir()/name, runs read on it and returns the InputError's message after checking
// that it holds "<path><where>" (where: ": byte N: ...", ":LINE:COL: ..." or ": ...").
template <class Read>
std::string rejected(const std::string& name, const std::string& bytes, Read read,
                     const std::string& where) {
  const fs::path path = dir() / name;
  spit(path, bytes);
  const std::string msg = input_error_of([&] { read(path); });
  EXPECT_NE(msg.find(path.string() + where), std::string::npos)
      << "expected '" << path.string() + where << "' in: " << msg;
  return msg;
}

fs::path written(const std::string& name, const std::string& bytes) {
  spit(dir() / name, bytes);
  return dir() / name;
}

template <class T>
void poke(std::string& bytes, std::size_t offset, T value) {
  std::memcpy(&bytes[offset], &value, sizeof(T));
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// CSV text with field `column` (named in the header) of data row `row` (from 1) replaced.
std::string with_field(const std::string& csv_text, std::size_t row, const std::string& column,
                       const std::string& value) {
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < csv_text.size();) {
    const std::size_t end = csv_text.find('\n', at);
    lines.push_back(csv_text.substr(at, end - at));
    at = end == std::string::npos ? csv_text.size() : end + 1;
  }
  const auto split = [](const std::string& line) {
    std::vector<std::string> fields(1);
    for (char c : line) {
      if (c == ',') {
        fields.emplace_back();
      } else {
        fields.back().push_back(c);
      }
    }
    return fields;
  };
  const auto names = split(lines.at(0));
  const auto col = std::find(names.begin(), names.end(), column) - names.begin();
  EXPECT_LT(static_cast<std::size_t>(col), names.size()) << column;
  auto fields = split(lines.at(row));
  fields.at(static_cast<std::size_t>(col)) = value;
  std::string joined;
  for (std::size_t i = 0; i < fields.size(); ++i) joined += (i ? "," : "") + fields[i];
  lines[row] = joined;
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// A file written by one of our writers, as bytes.
template <class Write>
std::string bytes_of(const std::string& name, Write write) {
  const fs::path path = dir() / ("good-" + name);
  write(path);
  return slurp(path);
}

const auto kitti_scan = [](const fs::path& p) { (void)sb::io::read_kitti_scan(p); };
const auto kitti_poses = [](const fs::path& p) { (void)sb::io::read_kitti_poses(p); };
const auto kitti_times = [](const fs::path& p) { (void)sb::io::read_kitti_times(p); };
const auto kitti_calib = [](const fs::path& p) { (void)sb::io::read_kitti_calib(p); };
const auto nclt_sync = [](const fs::path& p) { (void)sb::io::read_nclt_sync_scan(p); };
const auto nclt_hits = [](const fs::path& p) { (void)sb::io::read_nclt_hits(p); };
const auto nclt_gt = [](const fs::path& p) { (void)sb::io::read_nclt_ground_truth(p); };
const auto tum = [](const fs::path& p) { (void)sb::io::read_tum(p); };
const auto ply = [](const fs::path& p) { (void)sb::io::read_ply(p); };
const auto pcd = [](const fs::path& p) { (void)sb::io::read_pcd(p); };
const auto npy = [](const fs::path& p) { (void)sb::io::read_npy(p); };
const auto oculus = [](const fs::path& p) { (void)sb::io::read_oculus_file(p); };
const auto aris = [](const fs::path& p) { (void)sb::io::read_aris(p); };
const auto arm_log = [](const fs::path& p) { (void)sb::io::read_arm_log(p); };
const auto actuator_table = [](const fs::path& p) { (void)sb::io::read_actuator_table(p); };
const auto csv = [](const fs::path& p) { (void)sb::io::read_csv(p); };
const auto cloud_text = [](const fs::path& p) { (void)sb::io::read_point_cloud_text(p); };

// --- KITTI -----------------------------------------------------------------------------------

TEST(ReaderBadInput, KittiScan) {
  const std::string good =
      bytes_of("scan.bin", [](const fs::path& p) { sb::io::write_kitti_scan(p, sample_cloud(2)); });
  ASSERT_EQ(good.size(), 32u);
  rejected("trunc.bin", good + "abcde", kitti_scan, ": byte 32: incomplete point record");
  // Empty: a scan of no points. NaN / inf: kept as data (float32 records, no validity flag).
  EXPECT_EQ(sb::io::read_kitti_scan(written("empty.bin", "")).size(), 0u);
  std::string nan = good;
  poke(nan, 16, kNaN);
  poke(nan, 20, std::numeric_limits<float>::infinity());
  const auto cloud = sb::io::read_kitti_scan(written("nan.bin", nan));
  EXPECT_TRUE(std::isnan(cloud.xyz[1].x()));
  EXPECT_TRUE(std::isinf(cloud.xyz[1].y()));
}

TEST(ReaderBadInput, KittiPoses) {
  const std::string line = "1 0 0 0 0 1 0 0 0 0 1 0\n";
  rejected("trunc_poses.txt", line + "1 0 0 0.5 0 1", kitti_poses,
           ":2:1: expected 12 numbers (row-major 3x4 pose) or 13");
  rejected("nan_poses.txt", "1 0 0 nan 0 1 0 0 0 0 1 0\n", kitti_poses,
           ":1:7: expected a finite pose entry, got 'nan'");
  rejected("inf_poses.txt", line + "1 0 0 0 0 1 0 -inf 0 0 1 0\n", kitti_poses,
           ":2:15: expected a finite pose entry, got '-inf'");
  EXPECT_TRUE(sb::io::read_kitti_poses(written("empty_poses.txt", "")).empty());
}

TEST(ReaderBadInput, KittiTimes) {
  rejected("trunc_times.txt", "0\n0.1\n0.2e", kitti_times,
           ":3:1: expected a finite time in seconds, got '0.2e'");
  rejected("nan_times.txt", "0\ninf\n", kitti_times, ":2:1: expected a finite time in seconds");
  rejected("nan2_times.txt", "0 nan\n", kitti_times, ":1:3: expected a finite time in seconds");
  EXPECT_TRUE(sb::io::read_kitti_times(written("empty_times.txt", "")).empty());
}

TEST(ReaderBadInput, KittiCalib) {
  rejected("header_calib.txt", "P0 1 2 3\n", kitti_calib, ":1:1: expected 'Key: numbers'");
  rejected("trunc_calib.txt", "P0: 1 2 3\nTr: 1.0e-", kitti_calib,
           ":2:5: expected a number, got '1.0e-'");
  rejected("nan_calib.txt", "Tr: 1 0 0 nan 0 1 0 0 0 0 1 0\n", kitti_calib,
           ":1:11: expected a finite number, got 'nan'");
  // Empty: no entries; asking it for the Velodyne-to-camera transform names the file.
  const auto calib = sb::io::read_kitti_calib(written("empty_calib.txt", ""));
  EXPECT_TRUE(calib.entries.empty());
  const std::string msg = input_error_of([&] { (void)calib.velo_to_cam(); });
  EXPECT_NE(msg.find((dir() / "empty_calib.txt").string() + ": no Velodyne-to-camera transform"),
            std::string::npos)
      << msg;
}

// --- NCLT ------------------------------------------------------------------------------------

TEST(ReaderBadInput, NcltSyncScan) {
  const std::string good = bytes_of(
      "sync.bin", [](const fs::path& p) { sb::io::write_nclt_sync_scan(p, sample_cloud(2)); });
  ASSERT_EQ(good.size(), 16u);
  rejected("trunc_sync.bin", good + "abc", nclt_sync, ": byte 16: incomplete point record");
  // Empty: no points. NaN / inf: cannot occur (uint16 records).
  EXPECT_EQ(sb::io::read_nclt_sync_scan(written("empty_sync.bin", "")).size(), 0u);
}

TEST(ReaderBadInput, NcltHits) {
  std::vector<sb::io::NcltPacket> packets(2);
  packets[0].utime = 1326030975726043ull;
  packets[0].cloud = sample_cloud(2);
  packets[1].utime = 1326030975727000ull;
  packets[1].cloud = sample_cloud(1);
  const std::string good =
      bytes_of("hits.bin", [&](const fs::path& p) { sb::io::write_nclt_hits(p, packets); });
  ASSERT_EQ(good.size(), 24u + 16u + 24u + 8u);
  rejected("trunc_hits.bin", good.substr(0, 50), nclt_hits,
           ": byte 40: incomplete packet header: 10 bytes left, expected 24");
  rejected("trunc2_hits.bin", good.substr(0, 30), nclt_hits, ": byte 0: packet declares 2 hits");
  std::string big = good;
  poke(big, 40 + 8, std::uint32_t{4000000000u});
  rejected("count_hits.bin", big, nclt_hits, ": byte 40: packet declares 4000000000 hits");
  std::string magic = good;
  magic[2] = 'X';
  rejected("magic_hits.bin", magic, nclt_hits, ": byte 0: bad packet magic: word 1");
  EXPECT_TRUE(sb::io::read_nclt_hits(written("empty_hits.bin", "")).empty());
}

TEST(ReaderBadInput, NcltGroundTruth) {
  const std::string row = "1326030975726043,1.5,-2.25,0.1,0.01,-0.02,1.57\n";
  rejected("trunc_gt.csv", row + "1326030975736043,1.5,-2.2", nclt_gt,
           ":2:1: expected 7 comma-separated fields");
  rejected("inf_gt.csv", row + "1326030975736043,1.5,inf,0.1,0.01,-0.02,1.57\n", nclt_gt,
           ":2:22: expected a finite y");
  // NaN rows are skipped (real files start with some); an empty file has no poses.
  const auto traj = sb::io::read_nclt_ground_truth(
      written("nan_gt.csv", "1326030975716043,nan,nan,nan,nan,nan,nan\n" + row));
  EXPECT_EQ(traj.size(), 1u);
  EXPECT_EQ(sb::io::read_nclt_ground_truth(written("empty_gt.csv", "")).size(), 0u);
}

// --- TUM -------------------------------------------------------------------------------------

TEST(ReaderBadInput, Tum) {
  const std::string line = "1.0 0 0 0 0 0 0 1\n";
  rejected("trunc.tum", line + "1.1 0 0 0 0 0", tum, ":2:1: expected 8 numbers");
  rejected("nan.tum", "1.0 nan 0 0 0 0 0 1\n", tum, ":1:5: expected a finite");
  rejected("inf.tum", line + "1.1 0 0 0 0 0 inf 1\n", tum, ":2:15: expected a finite");
  EXPECT_EQ(sb::io::read_tum(written("empty.tum", "")).size(), 0u);
}

// --- PLY, PCD, NPY, text clouds ----------------------------------------------------------------

TEST(ReaderBadInput, Ply) {
  const std::string good =
      bytes_of("cloud.ply", [](const fs::path& p) { sb::io::write_ply(p, sample_cloud(3)); });
  const std::size_t data_at = good.find("end_header\n") + 11;
  rejected(
      "trunc.ply", good.substr(0, good.size() - 5), ply,
      ": byte " + std::to_string(good.size() - 5) +
          ": data ends here, but the header (line 4) declares 3 vertices of 26 bytes from byte " +
          std::to_string(data_at));
  rejected("count.ply", replaced(good, "element vertex 3", "element vertex 4000000000"), ply,
           ": byte " + std::to_string(good.size() + 9) +
               ": data ends here, but the header (line 4) declares 4000000000 vertices");
  rejected("magic.ply", replaced(good, "ply\n", "plz\n"), ply, ":1:1:");
  rejected("empty.ply", "", ply, ":1:1:");
  // NaN / inf: kept as data (PCL writes NaN for the invalid points of organised clouds).
  const auto cloud = sb::io::read_ply(
      written("nan.ply",
              "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
              "property float z\nend_header\nnan inf 1\n"));
  EXPECT_TRUE(std::isnan(cloud.xyz[0].x()));
  EXPECT_TRUE(std::isinf(cloud.xyz[0].y()));
}

TEST(ReaderBadInput, Pcd) {
  const std::string good = bytes_of("cloud.pcd", [](const fs::path& p) {
    sb::io::write_pcd(p, sample_cloud(3), sb::io::PcdEncoding::binary);
  });
  const std::size_t data_at = good.find("DATA binary\n") + 12;
  rejected("trunc.pcd", good.substr(0, good.size() - 5), pcd,
           ": byte " + std::to_string(good.size() - 5) +
               ": data ends here, but POINTS (line 10) declares 3 points of 26 bytes from byte " +
               std::to_string(data_at));
  rejected("count.pcd",
           replaced(replaced(good, "WIDTH 3", "WIDTH 4000000000"), "POINTS 3", "POINTS 4000000000"),
           pcd,
           ": byte " + std::to_string(good.size() + 18) +
               ": data ends here, but POINTS (line 10) declares 4000000000 points");
  rejected("header.pcd", replaced(good, "FIELDS", "FIELDZ"), pcd, ":3:1: ");
  rejected("empty.pcd", "", pcd, ":1: header ends without a DATA line");
  const auto cloud = sb::io::read_pcd(
      written("nan.pcd",
              "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
              "POINTS 1\nDATA ascii\nnan inf 1\n"));
  EXPECT_TRUE(std::isnan(cloud.xyz[0].x()));
  EXPECT_TRUE(std::isinf(cloud.xyz[0].y()));
}

// An .npy file of format 1.0 with the given header dict (padded as NumPy pads it) and data.
std::string npy_bytes(const std::string& dict, const std::string& data) {
  std::string header = dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = std::string("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  return out + header + data;
}

TEST(ReaderBadInput, Npy) {
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
  const std::string data(24, '\0');
  const std::string good = npy_bytes(dict, data);
  ASSERT_EQ(good.size(), 128u + 24u);
  rejected("trunc.npy", good.substr(0, good.size() - 4), npy, ": byte 128: data of shape (2, 3)");
  rejected("header_trunc.npy", good.substr(0, 40), npy, ": byte 8: header length 118");
  rejected("count.npy",
           npy_bytes("{'descr': '<f4', 'fortran_order': False, 'shape': (4000000000, 3), }", data),
           npy, ": byte 128: data of shape (4000000000, 3)");
  std::string magic = good;
  magic[5] = 'Z';
  rejected("magic.npy", magic, npy, ": byte 0: bad magic");
  rejected("empty.npy", "", npy, ": byte 0: bad magic");
  // NaN / inf: legitimate float data, kept.
  std::string nan = data;
  poke(nan, 0, kNaN);
  poke(nan, 4, std::numeric_limits<float>::infinity());
  const auto values = sb::io::read_npy(written("nan.npy", npy_bytes(dict, nan))).values<float>();
  EXPECT_TRUE(std::isnan(values[0]));
  EXPECT_TRUE(std::isinf(values[1]));
}

TEST(ReaderBadInput, CsvAndTextClouds) {
  rejected("trunc.csv", "x,y,z\n1,\"2", csv, ":2: quoted field opened here is never closed");
  rejected("trunc_cloud.csv", "x,y,z\n1,2,3\n4,5\n", cloud_text,
           ":3: expected 3 fields (as in the first row, line 1), got 2");
  rejected("header_cloud.csv", "a,b,c\n1,2,3\n", cloud_text, ":1: header names no x, y and z");
  // Empty: no rows, no points. NaN / inf: numbers as far as CSV is concerned, kept.
  EXPECT_EQ(sb::io::read_csv(written("empty.csv", "")).row_count(), 0u);
  EXPECT_EQ(sb::io::read_point_cloud_text(written("empty_cloud.csv", "")).size(), 0u);
  const auto table = sb::io::read_csv(written("nan.csv", "a,b\nnan,inf\n"));
  EXPECT_TRUE(std::isnan(table.number(0, 0)));
  const auto cloud = sb::io::read_point_cloud_text(written("nan_cloud.txt", "nan 1 inf\n"));
  EXPECT_TRUE(std::isnan(cloud.xyz[0].x()));
  EXPECT_TRUE(std::isinf(cloud.xyz[0].z()));
}

// --- sonar -----------------------------------------------------------------------------------

std::string oculus_ping() {
  return slurp(sb::test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw");
}

TEST(ReaderBadInput, Oculus) {
  const std::string good = oculus_ping();
  ASSERT_GT(good.size(), 2048u) << "needs the real Oculus sample in shared/data/real";
  rejected("trunc.oculus", good.substr(0, good.size() - 100), oculus, ": byte 10: payload size");
  rejected("trunc_header.oculus", good.substr(0, 10), oculus, ": byte 0: truncated message header");
  std::string big = good;
  poke(big, 106, std::uint16_t{65535});  // range count
  rejected("count.oculus", big, oculus,
           ": byte 114: image size 179968 bytes disagrees with 65535 ranges");
  std::string magic = good;
  magic[0] = 'X';
  rejected("magic.oculus", magic, oculus, ": byte 0: bad magic");
  std::string nan = good;
  poke(nan, 98, std::numeric_limits<double>::quiet_NaN());  // range resolution
  rejected("nan.oculus", nan, oculus, ": byte 98: range resolution nan m");
  rejected("empty.oculus", "", oculus, ": byte 0: empty file");
}

std::vector<sb::SonarPing> aris_pings() {
  std::vector<sb::SonarPing> pings(2);
  const double fov = 28.0 * M_PI / 180.0;
  for (int k = 0; k < 2; ++k) {
    sb::SonarPing& p = pings[static_cast<std::size_t>(k)];
    p.stamp_s = 1.5e9 + 0.1 * k;
    p.index = static_cast<std::uint64_t>(k);
    p.intensity.setConstant(4, 48, 17.0f);
    for (int b = 0; b < 48; ++b) {
      p.bearings_rad.push_back(static_cast<float>(-fov / 2 + (b + 0.5) * fov / 48));
    }
    for (int r = 0; r < 4; ++r) p.ranges_m.push_back(static_cast<float>(1.0 + 0.0148 * r));
    p.sound_speed_mps = 1480.0;
    p.frequency_hz = 1.8e6;
  }
  return pings;
}

TEST(ReaderBadInput, Aris) {
  const std::string good =
      bytes_of("rec.aris", [](const fs::path& p) { sb::io::write_aris(p, aris_pings()); });
  const std::size_t frame = 1024 + 1024 + 4 * 48;  // second frame
  ASSERT_EQ(good.size(), 1024u + 2 * (1024u + 4 * 48));
  rejected("trunc.aris", good.substr(0, good.size() - 10), aris,
           ": byte " + std::to_string(frame) + ": frame 1: truncated frame");
  rejected("short.aris", good.substr(0, 100), aris, ": byte 0: file of 100 bytes is shorter");
  std::string big = good;
  poke(big, 1024 + 468, std::uint32_t{1000000000u});  // SamplesPerBeam of frame 0
  rejected("count.aris", big, aris,
           ": byte 1024: frame 0: truncated frame: 48 beams x 1000000000 samples");
  std::string magic = good;
  magic[0] = 'X';
  rejected("magic.aris", magic, aris, ": byte 0: file signature 0x05464458, expected 0x05464444");
  std::string nan = good;
  poke(nan, frame + 464, kNaN);  // SoundSpeed of frame 1
  rejected("nan.aris", nan, aris,
           ": byte " + std::to_string(frame + 464) + ": frame 1: sound speed nan m/s");
  rejected("empty.aris", "", aris, ": byte 0: file of 0 bytes is shorter");
}

std::vector<sb::SonarFrame> sonar_frames(std::size_t count) {
  std::vector<sb::SonarFrame> frames(count);
  for (std::size_t k = 0; k < count; ++k) {
    sb::SonarPing& p = frames[k].ping;
    p.stamp_s = 0.1 * static_cast<double>(k);
    p.index = k;
    p.intensity.setConstant(20, 16, 40.0f);
    for (int c = 0; c < 16; ++c) p.bearings_rad.push_back(static_cast<float>((c - 7.5) * 0.13));
    for (int r = 0; r < 20; ++r) p.ranges_m.push_back(static_cast<float>(0.25 + 0.5 * r));
  }
  return frames;
}

TEST(ReaderBadInput, SonarAnnotations) {
  const auto frames = sonar_frames(3);
  const auto read = [&](const fs::path& p) { (void)sb::io::read_sonar_annotations(p, frames); };
  const std::string head = "frame,feature,beam,bin\n";
  rejected("trunc.ann.csv", head + "0,1,2.5,3\n1,2,3", read,
           ":3: expected 4 fields (as in the header, line 1), got 3");
  rejected("count.ann.csv", head + "4000000000,1,2.5,3\n", read,
           ":2:1: frame 4000000000 is not a frame of the log (3 frames, 0-based)");
  rejected("header.ann.csv", "frame,feature,beam\n0,1,2\n", read, ":1: no column named 'bin'");
  rejected("nan.ann.csv", head + "0,1,nan,3\n", read,
           ":2:3: 'beam' is nan; expected a finite number");
  rejected("inf.ann.csv", head + "0,1,2,-inf\n", read,
           ":2:4: 'bin' is -inf; expected a finite number");
  rejected("empty.ann.csv", "", read, ":1: no column named 'frame'");
}

TEST(ReaderBadInput, SonarImageLog) {
  const fs::path good = dir() / "good-log";
  sb::io::write_sonar_image_log(good, sonar_frames(2));
  const auto copy = [&](const std::string& name) {
    const fs::path d = dir() / name;
    fs::remove_all(d);
    fs::copy(good, d);
    return d;
  };
  const auto rejected_log = [&](const fs::path& d, const std::string& where) {
    const std::string msg = input_error_of([&] { (void)sb::io::read_sonar_image_log(d); });
    EXPECT_NE(msg.find(where), std::string::npos) << "expected '" << where << "' in: " << msg;
  };
  // Truncated image, and one that is not a PNG at all (wrong magic).
  fs::path d = copy("trunc-log");
  std::string png = slurp(d / "frame_000000.png");
  spit(d / "frame_000000.png", png.substr(0, 40));
  rejected_log(d, (d / "frames.csv").string() + ":2: image 'frame_000000.png' cannot be decoded");
  d = copy("magic-log");
  png[1] = 'Q';
  spit(d / "frame_000000.png", png);
  rejected_log(d, (d / "frames.csv").string() + ":2: image 'frame_000000.png' cannot be decoded");
  // A count far larger than the images (the line of sonar.yaml that gives it replaced: a key may
  // be given once).
  const auto with_line = [](std::string yaml, const std::string& key, const std::string& line) {
    const std::size_t at = yaml.find(key + ": ");
    return yaml.replace(at, yaml.find('\n', at) - at, line);
  };
  d = copy("count-log");
  spit(d / "sonar.yaml", with_line(slurp(d / "sonar.yaml"), "beams", "beams: 5000"));
  rejected_log(d, (d / "frames.csv").string() + ":2: image 'frame_000000.png'");
  d = copy("count2-log");
  spit(d / "sonar.yaml",
       with_line(slurp(d / "sonar.yaml"), "range_bins", "range_bins: 4000000000"));
  rejected_log(d, (d / "sonar.yaml").string() + ":6:13: range_bins: expected a whole number");
  // NaN and inf values.
  d = copy("nan-log");
  spit(d / "frames.csv", "file,stamp_s\nframe_000000.png,nan\nframe_000001.png,1\n");
  rejected_log(d, (d / "frames.csv").string() + ":2:2: field 2 ('stamp_s'): expected a finite");
  d = copy("inf-log");
  spit(d / "sonar.yaml", "max_range_m: .inf\n");
  rejected_log(d, (d / "sonar.yaml").string() + ":1:14: max_range_m: expected a finite number");
  // Empty index, and an empty folder.
  d = copy("empty-log");
  spit(d / "frames.csv", "");
  rejected_log(d, (d / "frames.csv").string() + ":1: no column named 'file'");
  d = dir() / "empty-folder";
  fs::create_directories(d);
  rejected_log(d, d.string() + ": no frames.csv and no *.png");
}

// --- soft arm --------------------------------------------------------------------------------

std::string arm_log_bytes() {
  return bytes_of("arm.csv", [](const fs::path& p) {
    sb::ArmLog log;
    log.configuration = "80-65";
    log.segment_count = 2;
    log.markers_per_plate = 1;
    for (int k = 0; k < 3; ++k) {
      sb::ArmSample s;
      s.stamp_s = 0.5 * k;
      s.configuration = log.configuration;
      s.command_psi = {6.0, 0.0, 0.0, 0.0};
      s.pressure_psi = {1.0 * k, 0.0, 0.5, 0.0};
      s.curvature_per_m = {0.25 * k, -1.0};
      for (int m = 0; m < 12; ++m) {
        s.markers_m.emplace_back(0.5 * m, 0.25 * k, -0.125);
        s.marker_visible.push_back(true);
      }
      log.samples.push_back(s);
    }
    sb::io::write_arm_log(p, log);
  });
}

TEST(ReaderBadInput, ArmLog) {
  const std::string good = arm_log_bytes();
  rejected("trunc.arm.csv", good.substr(0, good.size() - 20), arm_log,
           ":4: expected 61 fields (as in the header, line 1), got 56");
  rejected("header.arm.csv", replaced(good, "time_s", "tyme_s"), arm_log,
           ":1:1: unknown column 'tyme_s'");
  // markers_per_plate far larger than the markers the columns hold.
  rejected("count.arm.csv", with_field(good, 1, "markers_per_plate", "1000000"), arm_log,
           ":2:13: field 13 ('markers_per_plate'): expected an integer >= 1 that divides the 12 "
           "markers");
  rejected("nan.arm.csv", with_field(good, 2, "pressure_psi_1", "nan"), arm_log,
           ":3:8: field 8 ('pressure_psi_1'): expected a finite number, got 'nan'");
  rejected("inf.arm.csv", with_field(good, 1, "curvature_per_m_0", "inf"), arm_log,
           ":2:11: field 11 ('curvature_per_m_0'): expected a finite number, got 'inf'");
  rejected("empty.arm.csv", "", arm_log, ": empty; expected a header row");
}

TEST(ReaderBadInput, ActuatorTable) {
  const std::string good = bytes_of("table.csv", [](const fs::path& p) {
    sb::ActuatorCharacterisation t;
    t.length_m = 0.24;
    t.pressure_psi = {0.0, 6.0, 12.0};
    t.strain = {-0.1, 0.0, 0.2};
    t.force_n = Eigen::MatrixXd::Constant(3, 3, 1.5);
    sb::io::write_actuator_table(p, t);
  });
  rejected("trunc.table.csv", good.substr(0, good.size() - 5), actuator_table,
           ":4: expected 5 fields (as in the header, line 1), got 4");
  rejected("header.table.csv", replaced(good, "strain", "strian"), actuator_table,
           ":1:2: unknown column 'strian'");
  rejected("nan.table.csv", replaced(good, "1.5", "nan"), actuator_table,
           ":2:3: field 3 ('P_0'): expected a finite number, got 'nan'");
  rejected("inf.table.csv", replaced(good, "P_6", "P_inf"), actuator_table,
           ":1:4: column 'P_inf': expected P_ followed by a finite pressure");
  rejected("empty.table.csv", "", actuator_table, ": empty");
}

// --- scenario files --------------------------------------------------------------------------

TEST(ReaderBadInput, Scenario) {
  sb::scenario::Section schema("test");
  schema.add_required_string("name", "name");
  schema.add_float("max_range_m", 100.0, "m", "range").range(0.1, 1000.0);
  schema.add_vector3("origin_m", 0.0, 0.0, 0.0, "m", "a point");
  const auto read = [&](const fs::path& p) {
    (void)sb::scenario::validate(sb::scenario::read_document(p).root, schema);
  };
  rejected("trunc.yaml", "name: a\norigin_m: [1, 2", read, ":2:1: end of sequence flow not found");
  rejected("header.yaml", "- name\n- a\n", read, ":1:1: a scenario file must be a map of keys");
  std::string many = "name: a\norigin_m: [1";
  for (int i = 0; i < 999; ++i) many += ", 1";
  rejected("count.yaml", many + "]\n", read,
           ":2:11: 'origin_m' must be a list of 3 numbers, got 1000");
  rejected("nan.yaml", "name: a\nmax_range_m: .nan\n", read,
           ":2:14: 'max_range_m' must be a number, got '.nan'");
  rejected("inf.yaml", "name: a\norigin_m: [0, .inf, 0]\n", read,
           ":2:15: 'origin_m' must hold numbers, got '.inf'");
  rejected("empty.yaml", "", read, ":1:1: missing required key 'name'");
}

// --- through the CLI: exit code 2 and the message on stderr ------------------------------------

TEST(ReaderBadInput, CliExitsWithTwoOnBadInput) {
  if (!fs::exists(sb::test::statebench_exe())) {
    GTEST_SKIP() << "statebench is not built in this build folder";
  }
  const std::string exe = "'" + sb::test::statebench_exe().string() + "'";
  const auto q = [](const fs::path& p) { return "'" + p.string() + "'"; };
  struct Case {
    std::string name, bytes, args, where;
  };
  const std::string scan =
      bytes_of("cli.bin", [](const fs::path& p) { sb::io::write_kitti_scan(p, sample_cloud(2)); });
  const std::string cloud =
      bytes_of("cli.ply", [](const fs::path& p) { sb::io::write_ply(p, sample_cloud(3)); });
  const std::vector<Case> cases = {
      {"cli_trunc.bin", scan + "xyz", "convert --from kitti", ": byte 32: incomplete point"},
      {"cli_count.ply", replaced(cloud, "element vertex 3", "element vertex 4000000000"), "convert",
       ": byte "},
  };
  for (const auto& c : cases) {
    const fs::path in = written(c.name, c.bytes);
    const auto r = sb::test::run_command(exe + " " + c.args + " " + q(in) + " " +
                                         q(dir() / (c.name + ".out.pcd")));
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find("statebench: error: " + in.string() + c.where), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir() / (c.name + ".out.pcd")));
  }
  const fs::path bad = written("cli_bad.yaml", "- not\n- a map\n");
  const auto r = sb::test::run_command(exe + " validate " + q(bad));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(bad.string() + ":1:1: a scenario file must be a map"), std::string::npos)
      << r.err;
}

}  // namespace
