#include <gtest/gtest.h>

#include <cmath>

#include "core/io/nclt.hpp"
#include "core/io/parse_util.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

std::string record(std::uint16_t x, std::uint16_t y, std::uint16_t z, std::uint8_t i,
                   std::uint8_t l) {
  std::string r;
  sb::io::detail::append_le(r, x);
  sb::io::detail::append_le(r, y);
  sb::io::detail::append_le(r, z);
  r += static_cast<char>(i);
  r += static_cast<char>(l);
  return r;
}

std::string packet_header(std::uint32_t hits, std::uint64_t utime, std::uint16_t magic = 44444) {
  std::string h;
  for (int k = 0; k < 4; ++k) sb::io::detail::append_le(h, magic);
  sb::io::detail::append_le(h, hits);
  sb::io::detail::append_le(h, utime);
  sb::io::detail::append_le(h, std::uint32_t{0});
  return h;
}

sb::PointCloud nclt_cloud(std::size_t n, std::uint32_t seed) {
  sb::PointCloud c = sb::test::sample_cloud(n, seed);
  for (std::size_t i = 0; i < n; ++i) {
    c.intensity[i] = static_cast<float>((i * 37) % 256);
    c.ring[i] = static_cast<std::uint16_t>(i % 32);
    c.label[i] = -1;
    c.time_s[i] = 0.0f;
  }
  return c;
}

TEST(IoNclt, SyncRecordsDecodeWithScaleOffsetAndUnsignedValues) {
  const auto path = sb::test::scratch_dir("nclt_decode") / "1.bin";
  spit(path, record(20000, 0, 65535, 255, 31) + record(20200, 19000, 40000, 7, 0));
  const sb::PointCloud c = sb::io::read_nclt_sync_scan(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(0.0f, -100.0f, 227.675f));
  EXPECT_EQ(c.intensity[0], 255.0f);
  EXPECT_EQ(c.ring[0], 31);
  EXPECT_FLOAT_EQ(c.xyz[1].x(), 1.0f);
  EXPECT_FLOAT_EQ(c.xyz[1].y(), -5.0f);
  EXPECT_FLOAT_EQ(c.xyz[1].z(), 100.0f);  // z-down frame kept: positive z is below the sensor
  EXPECT_EQ(c.label[1], -1);
}

TEST(IoNclt, SyncRoundTripIsWithinHalfAStepAndThenByteExact) {
  const auto dir = sb::test::scratch_dir("nclt_sync_rt");
  const sb::PointCloud cloud = nclt_cloud(2000, 3);
  sb::io::write_nclt_sync_scan(dir / "a.bin", cloud);
  EXPECT_EQ(std::filesystem::file_size(dir / "a.bin"), 2000u * 8u);
  const sb::PointCloud back = sb::io::read_nclt_sync_scan(dir / "a.bin");
  ASSERT_EQ(back.size(), cloud.size());
  float worst = 0.0f;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    worst = std::max(worst, (back.xyz[i] - cloud.xyz[i]).cwiseAbs().maxCoeff());
    ASSERT_EQ(back.intensity[i], cloud.intensity[i]);
    ASSERT_EQ(back.ring[i], cloud.ring[i]);
  }
  EXPECT_LE(worst, 0.0025f + 1e-5f);
  EXPECT_GT(worst, 0.002f);  // the values really were quantised
  sb::io::write_nclt_sync_scan(dir / "b.bin", back);
  EXPECT_EQ(slurp(dir / "a.bin"), slurp(dir / "b.bin"));
}

TEST(IoNclt, SyncWriterRejectsUnrepresentablePointsAndLeavesNoFile) {
  const auto dir = sb::test::scratch_dir("nclt_range");
  sb::PointCloud c = nclt_cloud(10, 4);
  c.xyz[6].y() = 300.0f;
  std::string msg = input_error_of([&] { sb::io::write_nclt_sync_scan(dir / "a.bin", c); });
  EXPECT_NE(msg.find("point 6: y = 300 m cannot be stored"), std::string::npos) << msg;
  EXPECT_TRUE(nothing_written(dir / "a.bin"));

  c.xyz[6].y() = -100.004f;  // rounds below step 0
  msg = input_error_of([&] { sb::io::write_nclt_sync_scan(dir / "a.bin", c); });
  EXPECT_NE(msg.find("point 6: y"), std::string::npos) << msg;
  c.xyz[6].y() = -100.002f;  // rounds to step 0: representable
  sb::io::write_nclt_sync_scan(dir / "a.bin", c);
  EXPECT_EQ(sb::io::read_nclt_sync_scan(dir / "a.bin").xyz[6].y(), -100.0f);
  std::filesystem::remove(dir / "a.bin");

  c.intensity[2] = 256.0f;
  msg = input_error_of([&] { sb::io::write_nclt_sync_scan(dir / "a.bin", c); });
  EXPECT_NE(msg.find("point 2: intensity 256"), std::string::npos) << msg;
  c.intensity[2] = 1.0f;
  c.xyz[0].x() = std::nanf("");
  msg = input_error_of([&] { sb::io::write_nclt_sync_scan(dir / "a.bin", c); });
  EXPECT_NE(msg.find("point 0: x"), std::string::npos) << msg;
  EXPECT_TRUE(nothing_written(dir / "a.bin"));
}

TEST(IoNclt, SyncFileWithPartialRecordNamesItsOffset) {
  const auto path = sb::test::scratch_dir("nclt_partial") / "1.bin";
  spit(path, record(1, 2, 3, 4, 5) + std::string(3, '\0'));
  const std::string msg = input_error_of([&] { sb::io::read_nclt_sync_scan(path); });
  EXPECT_NE(msg.find(path.string() + ": byte 8:"), std::string::npos) << msg;
}

TEST(IoNclt, HitsRoundTripKeepsPacketsAndIsByteExact) {
  const auto dir = sb::test::scratch_dir("nclt_hits_rt");
  std::vector<sb::io::NcltPacket> packets(3);
  packets[0].utime = 1326030975726043ull;
  packets[0].cloud = nclt_cloud(17, 5);
  packets[1].utime = 1326030975727000ull;  // an empty packet is legal
  packets[2].utime = 1326030975728111ull;
  packets[2].cloud = nclt_cloud(300, 6);
  sb::io::write_nclt_hits(dir / "hits.bin", packets);
  EXPECT_EQ(std::filesystem::file_size(dir / "hits.bin"), 3u * 24u + (17u + 300u) * 8u);
  const auto back = sb::io::read_nclt_hits(dir / "hits.bin");
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back[k].utime, packets[k].utime);
    ASSERT_EQ(back[k].cloud.size(), packets[k].cloud.size());
    for (std::size_t i = 0; i < back[k].cloud.size(); ++i) {
      ASSERT_LE((back[k].cloud.xyz[i] - packets[k].cloud.xyz[i]).cwiseAbs().maxCoeff(),
                0.0025f + 1e-5f);
      ASSERT_EQ(back[k].cloud.ring[i], packets[k].cloud.ring[i]);
    }
  }
  sb::io::write_nclt_hits(dir / "again.bin", back);
  EXPECT_EQ(slurp(dir / "hits.bin"), slurp(dir / "again.bin"));
}

TEST(IoNclt, HitsWithBadMagicNameThePacketOffset) {
  const auto path = sb::test::scratch_dir("nclt_magic") / "hits.bin";
  const std::string first = packet_header(2, 100) + record(1, 1, 1, 1, 1) + record(2, 2, 2, 2, 2);
  spit(path, first + packet_header(1, 200, 44443) + record(3, 3, 3, 3, 3));
  const std::string msg = input_error_of([&] { sb::io::read_nclt_hits(path); });
  EXPECT_NE(msg.find(path.string() + ": byte 40: bad packet magic"), std::string::npos) << msg;
  EXPECT_NE(msg.find("44443"), std::string::npos) << msg;
}

TEST(IoNclt, HitCountPastTheEndIsRejectedBeforeAllocating) {
  const auto path = sb::test::scratch_dir("nclt_count") / "hits.bin";
  spit(path, packet_header(1, 5) + record(1, 1, 1, 1, 1) + packet_header(0xffffffffu, 6) +
                 record(1, 1, 1, 1, 1));
  const std::string msg = input_error_of([&] { sb::io::read_nclt_hits(path); });
  EXPECT_NE(msg.find(": byte 32: packet declares 4294967295 hits"), std::string::npos) << msg;
  spit(path, packet_header(0, 5).substr(0, 20));
  const std::string msg2 = input_error_of([&] { sb::io::read_nclt_hits(path); });
  EXPECT_NE(msg2.find(": byte 0: incomplete packet header"), std::string::npos) << msg2;
}

TEST(IoNclt, GroundTruthSkipsNanRowsAndBuildsPosesFromEuler) {
  const auto path = sb::test::scratch_dir("nclt_gt") / "groundtruth.csv";
  spit(path,
       "1335704127712909,nan,nan,nan,nan,nan,nan\n"
       "1335704127762909,NaN,NaN,NaN,NaN,NaN,NaN\n"
       "1335704127812909,1.5,-2.25,0.125,0.01,-0.02,1.5\n"
       "1335704127822909, 1.6, -2.35, 0.13, 0.02, -0.03, -3.1\n");
  std::vector<std::size_t> nan_lines;
  const sb::Trajectory t = sb::io::read_nclt_ground_truth(path, &nan_lines);
  ASSERT_EQ(t.size(), 2u);
  // The rows left out are told, for a warning: skipping them in silence hid them.
  EXPECT_EQ(nan_lines, (std::vector<std::size_t>{1, 2}));
  EXPECT_DOUBLE_EQ(t.stamps_s[0], 1335704127812909.0 * 1e-6);
  EXPECT_NEAR(t.stamps_s[1] - t.stamps_s[0], 0.01, 1e-6);
  EXPECT_EQ(t.poses[0].translation(), Eigen::Vector3d(1.5, -2.25, 0.125));
  EXPECT_TRUE(t.poses[1].linear().isApprox(sb::geom::from_euler_rpy(0.02, -0.03, -3.1), 1e-15));
  const Eigen::Vector3d rpy = sb::geom::euler_rpy(t.poses[0].linear());
  EXPECT_NEAR(rpy.z(), 1.5, 1e-12);
}

TEST(IoNclt, GroundTruthUtimeNotAfterThePreviousNamesItsLine) {
  const auto path = sb::test::scratch_dir("nclt_gt_order") / "gt.csv";
  // A stamp that goes back would later fail associate_by_stamp as an internal error. The NaN row
  // is skipped, so the row before line 4 is line 2.
  spit(path,
       "1335704127812909,1.5,-2.25,0.125,0.01,-0.02,1.5\n"
       "1335704127822909,1.6,-2.35,0.13,0.02,-0.03,1.5\n"
       "1335704127832909,nan,nan,nan,nan,nan,nan\n"
       "1335704127817909,1.7,-2.45,0.14,0.02,-0.03,1.5\n");
  std::string msg = input_error_of([&] { sb::io::read_nclt_ground_truth(path); });
  EXPECT_NE(msg.find(path.string() +
                     ":4:1: utime 1335704127817909 is not after the previous 1335704127822909 "
                     "(line 2); expected strictly increasing utimes"),
            std::string::npos)
      << msg;
  // A repeated utime is refused as well, as the KITTI times reader refuses a repeated time.
  spit(path,
       "1335704127812909,1.5,-2.25,0.125,0.01,-0.02,1.5\n"
       "1335704127812909,1.6,-2.35,0.13,0.02,-0.03,1.5\n");
  msg = input_error_of([&] { sb::io::read_nclt_ground_truth(path); });
  EXPECT_NE(msg.find(path.string() + ":2:1: utime 1335704127812909 is not after the previous"),
            std::string::npos)
      << msg;
}

TEST(IoNclt, GroundTruthRoundTripIsByteExactAfterTheFirstWrite) {
  const auto dir = sb::test::scratch_dir("nclt_gt_rt");
  sb::Trajectory t;
  for (int i = 0; i < 50; ++i) {
    sb::geom::Pose p = sb::geom::Pose::Identity();
    p.linear() = sb::geom::from_euler_rpy(0.01 * i, -0.005 * i, 0.1 * i - 2.0);
    p.translation() = Eigen::Vector3d(0.37 * i, -1.1 * i, 0.013 * i);
    t.push_back(1335704127.812909 + 0.01 * i, p);
  }
  sb::io::write_nclt_ground_truth(dir / "a.csv", t);
  const sb::Trajectory back = sb::io::read_nclt_ground_truth(dir / "a.csv");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back.stamps_s[i], t.stamps_s[i], 0.5e-6);
    EXPECT_TRUE(back.poses[i].translation() == t.poses[i].translation());
    EXPECT_LT(sb::geom::rotation_angle(back.poses[i].linear().transpose() * t.poses[i].linear()),
              1e-9);
  }
  sb::io::write_nclt_ground_truth(dir / "b.csv", back);
  EXPECT_EQ(slurp(dir / "a.csv"), slurp(dir / "b.csv"));
  EXPECT_EQ(slurp(dir / "a.csv").substr(0, 17), "1335704127812909,");
}

TEST(IoNclt, GroundTruthBadNumberNamesLineAndColumn) {
  const auto path = sb::test::scratch_dir("nclt_gt_bad") / "gt.csv";
  spit(path,
       "1335704127812909,1.5,-2.25,0.125,0.01,-0.02,1.5\n"
       "1335704127822909,1.5,abc,0.125,0.01,-0.02,1.5\n");
  std::string msg = input_error_of([&] { sb::io::read_nclt_ground_truth(path); });
  EXPECT_NE(msg.find(path.string() + ":2:22: expected a number (y), got 'abc'"), std::string::npos)
      << msg;
  spit(path, "1335704127812909,1.5,-2.25\n");
  msg = input_error_of([&] { sb::io::read_nclt_ground_truth(path); });
  EXPECT_NE(msg.find(":1:1: expected 7 comma-separated fields"), std::string::npos) << msg;
}

}  // namespace
