#include <gtest/gtest.h>

#include "core/io/kitti.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

const std::filesystem::path kSeq07 = sb::test::real_data_dir() / "kitti_seq07";
const std::filesystem::path kPoses = sb::test::real_data_dir() / "kitti_poses";

TEST(IoKitti, RealScanHasAllPointsAndFirstPointValues) {
  const auto path = kSeq07 / "0000000000.bin";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing; set STATEBENCH_SHARED_DIR";
  const sb::PointCloud cloud = sb::io::read_kitti_scan(path);
  ASSERT_EQ(cloud.size(), 1962016u / 16u);
  EXPECT_TRUE(cloud.consistent());
  // Read once with a hex dump: 643b6f42 8fc2f53c 17d90e40 00000000.
  EXPECT_EQ(cloud.xyz[0].x(), 59.808f);
  EXPECT_EQ(cloud.xyz[0].y(), 0.03f);
  EXPECT_EQ(cloud.xyz[0].z(), 2.232f);
  EXPECT_EQ(cloud.intensity[0], 0.0f);
  EXPECT_EQ(cloud.xyz.back(), Eigen::Vector3f(3.718f, -1.386f, -1.734f));
  EXPECT_EQ(cloud.ring[0], 0);
  EXPECT_EQ(cloud.time_s[0], 0.0f);
  EXPECT_EQ(cloud.label[0], -1);
}

TEST(IoKitti, ScanWriteReproducesTheRealFileByteForByte) {
  const auto src = kSeq07 / "0000000001.bin";
  const auto out = sb::test::scratch_dir("kitti_scan") / "scan.bin";
  sb::io::write_kitti_scan(out, sb::io::read_kitti_scan(src));
  EXPECT_EQ(slurp(out), slurp(src));
}

TEST(IoKitti, ScanRoundTripKeepsXyzAndIntensity) {
  const auto out = sb::test::scratch_dir("kitti_scan_rt") / "a.bin";
  const sb::PointCloud cloud = sb::test::sample_cloud(1000);
  sb::io::write_kitti_scan(out, cloud);
  EXPECT_EQ(std::filesystem::file_size(out), 16000u);
  const sb::PointCloud back = sb::io::read_kitti_scan(out);
  ASSERT_EQ(back.size(), 1000u);
  for (std::size_t i = 0; i < back.size(); ++i) {
    ASSERT_EQ(back.xyz[i], cloud.xyz[i]);
    ASSERT_EQ(back.intensity[i], cloud.intensity[i]);
  }
}

TEST(IoKitti, TruncatedScanNamesTheOffsetOfTheIncompleteRecord) {
  const auto path = sb::test::scratch_dir("kitti_trunc") / "bad.bin";
  spit(path, std::string(3 * 16 + 5, '\0'));
  const std::string msg = input_error_of([&] { sb::io::read_kitti_scan(path); });
  EXPECT_NE(msg.find(path.string() + ": byte 48:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("5 bytes left"), std::string::npos) << msg;
}

TEST(IoKitti, RealPosesCountAndOneTranslation) {
  const auto poses = sb::io::read_kitti_poses(kPoses / "07.txt");
  ASSERT_EQ(poses.size(), 1101u);
  // Line 101 of 07.txt (frame 100).
  EXPECT_DOUBLE_EQ(poses[100].translation().x(), -52.12276);
  EXPECT_DOUBLE_EQ(poses[100].translation().y(), 0.8219496);
  EXPECT_DOUBLE_EQ(poses[100].translation().z(), 1.493752);
  EXPECT_DOUBLE_EQ(poses[100].linear()(0, 0), -0.09301301);
  EXPECT_DOUBLE_EQ(poses[100].linear()(2, 1), 0.02306714);
  EXPECT_DOUBLE_EQ(poses[1100].translation().z(), 9.367453);
}

TEST(IoKitti, ThirteenColumnPosesWithCommentsMatchTheStandardFile) {
  const auto subset = sb::io::read_kitti_poses(kSeq07 / "poses_seq07_subset.txt");
  const auto full = sb::io::read_kitti_poses(kPoses / "07.txt");
  ASSERT_EQ(subset.size(), 5u);
  for (std::size_t i = 0; i < subset.size(); ++i) {
    EXPECT_TRUE(subset[i].matrix().isApprox(full[i].matrix(), 1e-12)) << "frame " << i;
  }
}

TEST(IoKitti, PosesRoundTripIsByteExact) {
  const auto dir = sb::test::scratch_dir("kitti_poses_rt");
  const auto poses = sb::io::read_kitti_poses(kPoses / "07.txt");
  sb::io::write_kitti_poses(dir / "a.txt", poses);
  const auto back = sb::io::read_kitti_poses(dir / "a.txt");
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    ASSERT_TRUE(back[i].matrix().isApprox(poses[i].matrix(), 1e-9)) << "pose " << i;
  }
  sb::io::write_kitti_poses(dir / "b.txt", back);
  EXPECT_EQ(slurp(dir / "a.txt"), slurp(dir / "b.txt"));
  const std::string text = slurp(dir / "a.txt");
  EXPECT_EQ(text.substr(0, text.find(' ')), "1.000000000e+00");
}

TEST(IoKitti, MalformedPoseNumberNamesLineColumnAndValue) {
  const auto path = sb::test::scratch_dir("kitti_bad_pose") / "p.txt";
  spit(path,
       "# comment\n"
       "1 0 0 0 0 1 0 0 0 0 1 0\n"
       "1 0 0 0 0 1 0 0 0 0 1 1.5x\n");
  const std::string msg = input_error_of([&] { sb::io::read_kitti_poses(path); });
  EXPECT_NE(msg.find(path.string() + ":3:23:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got '1.5x'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
}

TEST(IoKitti, PoseLineWithWrongCountIsRejected) {
  const auto path = sb::test::scratch_dir("kitti_short_pose") / "p.txt";
  spit(path, "1 0 0 0 0 1 0 0 0 0 1\n");
  const std::string msg = input_error_of([&] { sb::io::read_kitti_poses(path); });
  EXPECT_NE(msg.find(":1:1: expected 12 numbers"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 11"), std::string::npos) << msg;
}

TEST(IoKitti, TimesInOneAndTwoColumnsAgree) {
  const auto one = sb::io::read_kitti_times(kPoses / "07_times.txt");
  const auto two = sb::io::read_kitti_times(kSeq07 / "times_seq07_subset.txt");
  ASSERT_EQ(one.size(), 1101u);
  ASSERT_EQ(two.size(), 5u);
  for (std::size_t i = 0; i < two.size(); ++i) EXPECT_EQ(one[i], two[i]);
  EXPECT_EQ(two[4], 0.415622);
}

TEST(IoKitti, TimesRoundTripIsExact) {
  const auto dir = sb::test::scratch_dir("kitti_times_rt");
  const std::vector<double> times = {0.0, 0.1038752, 1.0 / 3.0, 1317.123456789012, 1e-9};
  sb::io::write_kitti_times(dir / "t.txt", times);
  EXPECT_EQ(sb::io::read_kitti_times(dir / "t.txt"), times);
  EXPECT_EQ(slurp(dir / "t.txt").substr(0, 12), "0\n0.1038752\n");
}

TEST(IoKitti, CalibGivesTrAndAllEntries) {
  const auto calib = sb::io::read_kitti_calib(kSeq07 / "calib.txt");
  ASSERT_EQ(calib.entries.count("Tr"), 1u);
  EXPECT_EQ(calib.entries.at("Tr").size(), 12u);
  const sb::geom::Pose Tr = calib.velo_to_cam();
  EXPECT_DOUBLE_EQ(Tr.linear()(0, 0), -1.857739385241e-03);
  EXPECT_DOUBLE_EQ(Tr.linear()(2, 0), 9.999773098287e-01);
  EXPECT_DOUBLE_EQ(Tr.translation().z(), -3.339968064433e-01);

  const auto groups = sb::io::read_kitti_calib(kPoses / "calib_Tr_velo_to_cam.txt");
  EXPECT_EQ(groups.entries.size(), 3u);
  EXPECT_TRUE(groups.pose("Tr_04_10").isApprox(Tr, 1e-15));
  const std::string msg = input_error_of([&] { groups.velo_to_cam(); });
  EXPECT_EQ(msg.rfind(groups.source + ": no Velodyne-to-camera transform", 0), 0u) << msg;
}

TEST(IoKitti, CalibWithBadNumberNamesLineAndColumn) {
  const auto path = sb::test::scratch_dir("kitti_calib_bad") / "calib.txt";
  spit(path, "P0: 1 2 3\nTr: 1 2 abc 4\n");
  const std::string msg = input_error_of([&] { sb::io::read_kitti_calib(path); });
  EXPECT_NE(msg.find(path.string() + ":2:9: expected a number, got 'abc'"), std::string::npos)
      << msg;
}

TEST(IoKitti, TrajectoryStampsFromTimesOrTenHertz) {
  const auto with_times = sb::io::read_kitti_trajectory(kSeq07 / "poses_seq07_subset.txt",
                                                        kSeq07 / "times_seq07_subset.txt");
  ASSERT_EQ(with_times.size(), 5u);
  EXPECT_EQ(with_times.stamps_s[1], 0.1038752);
  const auto without = sb::io::read_kitti_trajectory(kSeq07 / "poses_seq07_subset.txt");
  ASSERT_EQ(without.size(), 5u);
  EXPECT_DOUBLE_EQ(without.stamps_s[3], 0.3);
  EXPECT_DOUBLE_EQ(with_times.poses[4].translation().z(), 3.873100000e-01);

  const std::string msg = input_error_of(
      [&] { sb::io::read_kitti_trajectory(kPoses / "07.txt", kSeq07 / "times_seq07_subset.txt"); });
  EXPECT_NE(msg.find("holds 5 times, expected one per pose"), std::string::npos) << msg;
}

TEST(IoKitti, EveryRealPoseFileAndCalibReads) {
  // The rotation check must let the printed round-off of real files through: every ground-truth
  // pose of sequences 00-08 and every Tr of the calib files.
  static const std::size_t kLines[] = {4541, 1101, 4661, 801, 271, 2761, 1101, 1101, 4071};
  for (int seq = 0; seq <= 8; ++seq) {
    const std::string name = "0" + std::to_string(seq);
    const auto traj =
        sb::io::read_kitti_trajectory(kPoses / (name + ".txt"), kPoses / (name + "_times.txt"));
    EXPECT_EQ(traj.size(), kLines[seq]) << name;
  }
  EXPECT_EQ(sb::io::read_kitti_trajectory(kSeq07 / "poses_seq07_subset.txt").size(), 5u);
  const auto groups = sb::io::read_kitti_calib(kPoses / "calib_Tr_velo_to_cam.txt");
  for (const char* key : {"Tr_00_02", "Tr_03", "Tr_04_10"}) {
    const sb::geom::Pose Tr = groups.pose(key);
    EXPECT_NEAR(Tr.linear().determinant(), 1.0, 1e-6) << key;
  }
  EXPECT_NEAR(sb::io::read_kitti_calib(kSeq07 / "calib.txt").velo_to_cam().linear().determinant(),
              1.0, 1e-6);
}

TEST(IoKitti, PoseWhoseRotationBlockIsNoRotationNamesItsLine) {
  const auto path = sb::test::scratch_dir("kitti_not_rotation") / "p.txt";
  const std::string good = "1 0 0 0 0 1 0 0 0 0 1 0\n";
  // All zeros and 2 * I were once projected onto some rotation by the SVD without a word.
  spit(path, good + "0 0 0 1 0 0 0 2 0 0 0 3\n");
  std::string msg = input_error_of([&] { sb::io::read_kitti_poses(path); });
  EXPECT_NE(
      msg.find(path.string() + ":2:1: the rotation block R (pose entries 1-3, 5-7, 9-11) is not a "
                               "rotation: max |R^T R - I| = 1, expected at most 0.001"),
      std::string::npos)
      << msg;
  spit(path, good + good + "2 0 0 0 0 2 0 0 0 0 2 0\n");
  msg = input_error_of([&] { sb::io::read_kitti_trajectory(path); });
  EXPECT_NE(msg.find(path.string() + ":3:1: the rotation block R (pose entries 1-3, 5-7, 9-11) "
                                     "is not a rotation: max |R^T R - I| = 3"),
            std::string::npos)
      << msg;
  // Orthonormal but a reflection; with a leading frame index the column is the first entry's.
  spit(path, "000000 1 0 0 0 0 1 0 0 0 0 -1 0\n");
  msg = input_error_of([&] { sb::io::read_kitti_poses(path); });
  EXPECT_NE(msg.find(path.string() + ":1:8: the rotation block R (pose entries 1-3, 5-7, 9-11) "
                                     "is not a rotation: det(R) = -1 (a reflection), expected +1"),
            std::string::npos)
      << msg;
  // Just past the tolerance is refused; round-off well within it is kept as printed.
  spit(path, "1.0011 0 0 0 0 1 0 0 0 0 1 0\n");
  msg = input_error_of([&] { sb::io::read_kitti_poses(path); });
  EXPECT_NE(msg.find(path.string() + ":1:1: the rotation block R"), std::string::npos) << msg;
  spit(path, "0.9999995 0 0 0 0 1.0000004 0 0 0 0 1 0\n");
  EXPECT_EQ(sb::io::read_kitti_poses(path).at(0).linear()(0, 0), 0.9999995);
}

TEST(IoKitti, CalibTransformWhoseRotationIsNoRotationNamesItsLine) {
  const auto path = sb::test::scratch_dir("kitti_calib_not_rotation") / "calib.txt";
  spit(path,
       "P0: 7.18e+02 0 6.07e+02 0 0 7.18e+02 1.85e+02 0 0 0 1 0\n"
       "Tr: 0 0 0 1 0 0 0 2 0 0 0 3\n");
  const auto calib = sb::io::read_kitti_calib(path);
  std::string msg = input_error_of([&] { (void)calib.velo_to_cam(); });
  EXPECT_NE(msg.find(path.string() + ":2: 'Tr:' is not a rigid transform [R | t]: R is not a "
                                     "rotation: max |R^T R - I| = 1"),
            std::string::npos)
      << msg;
  // A projection matrix is no rigid transform either.
  msg = input_error_of([&] { (void)calib.pose("P0"); });
  EXPECT_NE(msg.find(path.string() + ":1: 'P0:' is not a rigid transform"), std::string::npos)
      << msg;
  // The raw files' R and T: a reflection in R names R's line.
  spit(path, "calib_time: 15-Mar-2012 11:37:16\nT: 1 2 3\nR: 1 0 0 0 -1 0 0 0 1\n");
  msg = input_error_of([&] { (void)sb::io::read_kitti_calib(path).velo_to_cam(); });
  EXPECT_NE(msg.find(path.string() + ":3: 'R:' is not a rotation: det(R) = -1"), std::string::npos)
      << msg;
  spit(path, "T: 1 2 3\nR: 0 -1 0 0 0 -1 1 0 0\n");
  EXPECT_EQ(sb::io::read_kitti_calib(path).velo_to_cam().translation(), Eigen::Vector3d(1, 2, 3));
}

TEST(IoKitti, FailedWritesLeaveNoFile) {
  const auto dir = sb::test::scratch_dir("kitti_fail");
  spit(dir / "plain", "x");
  const auto under_file = dir / "plain" / "scan.bin";
  const std::string msg =
      input_error_of([&] { sb::io::write_kitti_scan(under_file, sb::test::sample_cloud(3)); });
  EXPECT_NE(msg.find(under_file.string()), std::string::npos) << msg;
  EXPECT_TRUE(nothing_written(under_file));

  sb::PointCloud broken = sb::test::sample_cloud(3);
  broken.intensity.pop_back();
  const std::string msg2 = input_error_of([&] { sb::io::write_kitti_scan(dir / "b.bin", broken); });
  EXPECT_NE(msg2.find("inconsistent point cloud"), std::string::npos) << msg2;
  EXPECT_TRUE(nothing_written(dir / "b.bin"));
  input_error_of([&] { sb::io::write_kitti_poses(under_file, {sb::geom::Pose::Identity()}); });
  EXPECT_TRUE(nothing_written(under_file));
}

}  // namespace
