#include <gtest/gtest.h>

#include "core/io/tum.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using sb::test::input_error_of;
using sb::test::nothing_written;
using sb::test::slurp;
using sb::test::spit;

sb::Trajectory spiral(int n) {
  sb::Trajectory t;
  for (int i = 0; i < n; ++i) {
    sb::geom::Pose p = sb::geom::Pose::Identity();
    p.linear() = sb::geom::from_euler_rpy(0.02 * i, 0.3 * std::sin(0.1 * i), 0.25 * i - 3.0);
    p.translation() = Eigen::Vector3d(std::cos(0.1 * i), std::sin(0.1 * i), 0.01 * i);
    t.push_back(1305031102.175304 + 0.0333 * i, p);
  }
  return t;
}

TEST(IoTum, RoundTripKeepsTimesAndTranslationsExactlyAndRotationsToRoundOff) {
  const auto dir = sb::test::scratch_dir("tum_rt");
  const sb::Trajectory t = spiral(200);
  sb::io::write_tum(dir / "a.txt", t);
  const sb::Trajectory back = sb::io::read_tum(dir / "a.txt");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_EQ(back.stamps_s[i], t.stamps_s[i]);
    ASSERT_TRUE(back.poses[i].translation() == t.poses[i].translation());
    ASSERT_LT(sb::geom::rotation_angle(back.poses[i].linear().transpose() * t.poses[i].linear()),
              1e-14);
  }
  // The second generation agrees with the first to round-off (normalisation on read moves the
  // quaternion by about one ulp, so the text is not byte-identical).
  sb::io::write_tum(dir / "b.txt", back);
  const sb::Trajectory again = sb::io::read_tum(dir / "b.txt");
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_EQ(again.stamps_s[i], t.stamps_s[i]);
    ASSERT_TRUE(again.poses[i].translation() == t.poses[i].translation());
    ASSERT_TRUE(again.poses[i].linear().isApprox(back.poses[i].linear(), 1e-15));
  }
  EXPECT_EQ(slurp(dir / "a.txt").substr(0, 34), "# timestamp tx ty tz qx qy qz qw\n1");
}

TEST(IoTum, ReadsScalarLastQuaternionsAndNormalisesThem) {
  const auto path = sb::test::scratch_dir("tum_read") / "t.txt";
  // 90 degrees about z, scaled by 1.05 (within tolerance), then the identity.
  spit(path,
       "# ground truth trajectory\n"
       "\n"
       "1305031102.1753 1.0 2.0 3.0 0 0 0.742462120 0.742462120\n"
       "1305031102.2 -1 -2 -3 0 0 0 1\n");
  const sb::Trajectory t = sb::io::read_tum(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.stamps_s[0], 1305031102.1753);
  EXPECT_EQ(t.poses[0].translation(), Eigen::Vector3d(1, 2, 3));
  const Eigen::Matrix3d Rz = sb::geom::from_euler_rpy(0, 0, sb::geom::kPi / 2);
  EXPECT_TRUE(t.poses[0].linear().isApprox(Rz, 1e-9));
  EXPECT_NEAR(t.poses[0].linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(t.poses[1].linear().isIdentity(0.0));
}

TEST(IoTum, QuaternionFarFromUnitIsRejectedWithItsLine) {
  const auto path = sb::test::scratch_dir("tum_norm") / "t.txt";
  spit(path,
       "0 0 0 0 0 0 0 1\n"
       "1 0 0 0 0 0 0 0.5\n");
  const std::string msg = input_error_of([&] { sb::io::read_tum(path); });
  EXPECT_NE(msg.find(path.string() + ":2:9: quaternion (qx qy qz qw) has norm 0.5"),
            std::string::npos)
      << msg;
}

TEST(IoTum, MalformedNumberAndWrongCountNameLineAndColumn) {
  const auto path = sb::test::scratch_dir("tum_bad") / "t.txt";
  spit(path, "0 0 0 0 0 0 0 1\n0.1 0 nan 0 0 0 0 1\n");
  std::string msg = input_error_of([&] { sb::io::read_tum(path); });
  EXPECT_NE(msg.find(path.string() + ":2:7: expected a finite ty, got 'nan'"), std::string::npos)
      << msg;
  spit(path, "0 0 0 0 0 0 1\n");
  msg = input_error_of([&] { sb::io::read_tum(path); });
  EXPECT_NE(msg.find(":1:1: expected 8 numbers (t tx ty tz qx qy qz qw), got 7"), std::string::npos)
      << msg;
}

TEST(IoTum, TimeNotAfterThePreviousNamesItsLine) {
  const auto path = sb::test::scratch_dir("tum_order") / "t.txt";
  // A stamp that goes back would later fail associate_by_stamp as an internal error.
  spit(path,
       "# t tx ty tz qx qy qz qw\n"
       "0.5 0 0 0 0 0 0 1\n"
       "\n"
       "1.25 0 0 0 0 0 0 1\n"
       "1 0 0 0 0 0 0 1\n");
  std::string msg = input_error_of([&] { sb::io::read_tum(path); });
  EXPECT_NE(
      msg.find(path.string() + ":5:1: time 1 s is not after the previous 1.25 s (line 4); expected "
                               "strictly increasing times"),
      std::string::npos)
      << msg;
  // A repeated stamp is refused as well, as the KITTI times reader refuses it.
  spit(path, "0.5 0 0 0 0 0 0 1\n  0.5 1 0 0 0 0 0 1\n");
  msg = input_error_of([&] { sb::io::read_tum(path); });
  EXPECT_NE(msg.find(path.string() + ":2:3: time 0.5 s is not after the previous 0.5 s (line 1)"),
            std::string::npos)
      << msg;
}

TEST(IoTum, TimesThatAreOneDoubleAreNamedAsWrittenWithTheReason) {
  const auto path = sb::test::scratch_dir("tum_ns") / "t.txt";
  // Nanosecond counts 16 ns apart are one double; the message printed that double for both.
  spit(path,
       "1403636579763555584 0 0 0 0 0 0 1\n"
       "1403636579763555600 0 0 0 0 0 0 1\n");
  const std::string msg = input_error_of([&] { sb::io::read_tum(path); });
  EXPECT_NE(msg.find(path.string() +
                     ":2:1: time 1403636579763555600 s is not after the previous "
                     "1403636579763555584 s (line 1); expected strictly increasing times; as "
                     "doubles (about 16 significant digits) both are "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find(": nanosecond stamps? TUM times are seconds"), std::string::npos) << msg;
}

TEST(IoTum, CommaSeparatedLinesAreRefusedAsAnotherFormat) {
  const auto path = sb::test::scratch_dir("tum_csv") / "t.txt";
  // A EuRoC ground-truth CSV: the header is a '#' line, then w before x, y, z and nanoseconds.
  spit(path,
       "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y "
       "[], q_RS_z []\n"
       "1403636579758555392,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152\n");
  std::string msg = input_error_of([&] { sb::io::read_tum(path); });
  EXPECT_NE(
      msg.find(path.string() +
               ":2:20: fields separated by ','; expected TUM's 8 numbers separated by spaces"),
      std::string::npos)
      << msg;
  EXPECT_NE(msg.find("its quaternion starts with w and its times are nanoseconds"),
            std::string::npos)
      << msg;
  // Comma and space: refused at the comma, not as an unreadable time.
  spit(path, "0.5, 0, 0, 0, 0, 0, 0, 1\n");
  msg = input_error_of([&] { sb::io::read_tum(path); });
  EXPECT_NE(msg.find(path.string() + ":1:4: fields separated by ','"), std::string::npos) << msg;
}

TEST(IoTum, FailedWritesLeaveNoFile) {
  const auto dir = sb::test::scratch_dir("tum_fail");
  spit(dir / "plain", "x");
  const auto under_file = dir / "plain" / "t.txt";
  input_error_of([&] { sb::io::write_tum(under_file, spiral(3)); });
  EXPECT_TRUE(nothing_written(under_file));
  sb::Trajectory broken = spiral(3);
  broken.stamps_s.pop_back();
  const std::string msg = input_error_of([&] { sb::io::write_tum(dir / "t.txt", broken); });
  EXPECT_NE(msg.find("2 stamps and 3 poses"), std::string::npos) << msg;
  EXPECT_TRUE(nothing_written(dir / "t.txt"));
}

}  // namespace
