#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/metrics/kitti_drift.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::metrics {
namespace {

using geom::Pose;

Pose at(double x, double y = 0.0, double z = 0.0) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Poses x = spacing * i for i = 0..n-1, identity rotation.
std::vector<Pose> line(std::size_t n, double spacing) {
  std::vector<Pose> poses;
  for (std::size_t i = 0; i < n; ++i) poses.push_back(at(spacing * static_cast<double>(i)));
  return poses;
}

// KITTI poses/XX.txt: 12 numbers a line, row-major [R | t]. (A few lines here while the io
// module's reader is being written.)
std::vector<Pose> read_kitti_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<Pose> poses;
  std::string text;
  while (std::getline(in, text)) {
    std::istringstream ss(text);
    double m[12];
    for (double& v : m) {
      if (!(ss >> v)) throw std::runtime_error(path + ": short line " + text);
    }
    poses.push_back(geom::from_3x4(m));
  }
  return poses;
}

std::vector<Pose> kitti_07() {
  return read_kitti_poses((test::real_data_dir() / "kitti_poses" / "07.txt").string());
}

// 1000 m straight line, 1 m spacing (1001 poses, dist[i] = i exactly). For length L the last
// frame is the first i with i > first + L, i.e. first + L + 1: the devkit's strict ">" makes every
// segment one metre longer than L. Starts 0, 10, ... with first + L + 1 <= 1000: for L = 100 that
// is first <= 899, 90 segments; L = 200: 80; ... L = 800: 20. 440 segments in all.
constexpr std::size_t kSegmentsPerLength[] = {90, 80, 70, 60, 50, 40, 30, 20};

TEST(MetricsKittiDrift, ScaledStraightLine) {
  // est = 1.01 x: the segment's error is 0.01 (L + 1) m, so t_err / L = 0.01 (1 + 1/L): 1.01 % for
  // L = 100, 1.00125 % for L = 800. Not exactly 1 %: averaged over the 440 segments,
  //   100 * 0.01 * (1 + (1/440) sum_L n_L / L)
  //   sum_L n_L / L = 0.9 + 0.4 + 0.2333.. + 0.15 + 0.1 + 0.0666.. + 0.042857.. + 0.025
  //                 = 1.9178571428..,
  // giving 1.0043587662 %. Rotations are all identity, so the rotation error is exactly 0.
  const std::vector<Pose> gt = line(1001, 1.0);
  const std::vector<Pose> est = line(1001, 1.01);
  const KittiDrift d = kitti_drift(est, gt);
  ASSERT_TRUE(d.valid());
  EXPECT_EQ(d.segment_count, 440u);
  double sum_n_over_len = 0.0;
  for (std::size_t k = 0; k < 8; ++k) {
    const double len = 100.0 * static_cast<double>(k + 1);
    EXPECT_EQ(d.per_length[k].length_m, len);
    EXPECT_EQ(d.per_length[k].count, kSegmentsPerLength[k]);
    EXPECT_NEAR(d.per_length[k].translation_pct, 1.0 * (1.0 + 1.0 / len), 1e-9);
    EXPECT_EQ(d.per_length[k].rotation_deg_per_m, 0.0);
    sum_n_over_len += static_cast<double>(kSegmentsPerLength[k]) / len;
  }
  EXPECT_NEAR(sum_n_over_len, 1.9178571428571428, 1e-12);
  EXPECT_NEAR(d.translation_pct, 1.0 * (1.0 + sum_n_over_len / 440.0), 1e-9);
  EXPECT_NEAR(d.translation_pct, 1.0043587662337662, 1e-9);
  EXPECT_EQ(d.rotation_deg_per_m, 0.0);
  EXPECT_EQ(d.rotation_deg_per_100m, 0.0);
  // First segment: frames 0..101 at 100 m, error 0.01 * 101 m over 100 m.
  EXPECT_EQ(d.segments[0].first_frame, 0u);
  EXPECT_EQ(d.segments[0].last_frame, 101u);
  EXPECT_NEAR(d.segments[0].translation_error_per_m, 0.0101, 1e-12);
}

TEST(MetricsKittiDrift, IdenticalEstimateIsZero) {
  const std::vector<Pose> gt = line(1001, 1.0);
  const KittiDrift d = kitti_drift(gt, gt);
  EXPECT_EQ(d.segment_count, 440u);
  EXPECT_EQ(d.translation_pct, 0.0);
  EXPECT_EQ(d.rotation_deg_per_m, 0.0);
}

TEST(MetricsKittiDrift, TooShortGivesZeroSegments) {
  // 50 m: no segment of 100 m fits. count 0, valid() false, averages NaN (not 0 %).
  const std::vector<Pose> gt = line(51, 1.0);
  const KittiDrift d = kitti_drift(gt, gt);
  EXPECT_EQ(d.segment_count, 0u);
  EXPECT_FALSE(d.valid());
  EXPECT_TRUE(d.segments.empty());
  EXPECT_TRUE(std::isnan(d.translation_pct));
  EXPECT_TRUE(std::isnan(d.rotation_deg_per_m));
  EXPECT_TRUE(std::isnan(d.rotation_deg_per_100m));
  ASSERT_EQ(d.per_length.size(), 8u);
  for (const auto& p : d.per_length) {
    EXPECT_EQ(p.count, 0u);
    EXPECT_TRUE(std::isnan(p.translation_pct));
  }
  // Exactly 100 m is still too short: the devkit needs dist > dist[first] + 100.
  EXPECT_EQ(kitti_drift(line(101, 1.0), line(101, 1.0)).segment_count, 0u);
  EXPECT_EQ(kitti_drift(line(102, 1.0), line(102, 1.0)).segment_count, 1u);
}

TEST(MetricsKittiDrift, VerticalOffsetRate) {
  // GT: 1000 m along x every 0.1 m. The estimate rises c = 0.02 m per metre travelled
  // (z = c x), orientation unchanged. Segment error: dgt = (I, (D, 0, 0)), dest = (I, (D, 0, c D))
  // with D = d_last - d_first, so t_err = c D and t_err / L = c D / L. The strict ">" puts D in
  // (L, L + 0.1] (one spacing at most), hence t_err / L in (c, c (1 + 0.1 / L)] and, for
  // L >= 100, the mean in (100 c, 100 c * 1.001] %. Rotation stays exactly 0.
  const double c = 0.02;
  const std::vector<Pose> gt = line(10001, 0.1);
  std::vector<Pose> est;
  for (const Pose& p : gt) est.push_back(at(p.translation().x(), 0.0, c * p.translation().x()));
  const KittiDrift d = kitti_drift(est, gt);
  ASSERT_TRUE(d.valid());
  EXPECT_GT(d.translation_pct, 100.0 * c);
  EXPECT_LE(d.translation_pct, 100.0 * c * 1.001);
  EXPECT_EQ(d.rotation_deg_per_m, 0.0);
}

TEST(MetricsKittiDrift, ConstantYawRate) {
  // 1 m spacing as in ScaledStraightLine, positions exact, but the estimated heading turns
  // k = 0.001 rad per metre: est_i = (Rz(k i), (i, 0, 0)). The segment's rotation error is the
  // angle of Rz(k (L + 1)), so r_err / L = k (L + 1) / L and the mean is
  // k (1 + 1.9178571428 / 440) rad/m = 0.0572957795 * 1.0043587662 deg/m.
  const double k = 0.001;
  const std::vector<Pose> gt = line(1001, 1.0);
  std::vector<Pose> est = gt;
  for (std::size_t i = 0; i < est.size(); ++i) {
    est[i].linear() =
        Eigen::AngleAxisd(k * static_cast<double>(i), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  const KittiDrift d = kitti_drift(est, gt);
  const double expected_deg_per_m = geom::rad2deg(k) * 1.0043587662337662;
  EXPECT_NEAR(d.rotation_deg_per_m, expected_deg_per_m, 1e-9);
  EXPECT_NEAR(d.rotation_deg_per_100m, 100.0 * expected_deg_per_m, 1e-7);
  EXPECT_NEAR(d.per_length[0].rotation_deg_per_m, geom::rad2deg(k) * 1.01, 1e-9);
}

TEST(MetricsKittiDrift, CustomLengthsAndStep) {
  // Lengths {10} m, step 1 on the 1001-pose line: starts 0..989 (first + 11 <= 1000), 990
  // segments.
  const std::vector<Pose> gt = line(1001, 1.0);
  KittiDriftOptions o;
  o.lengths_m = {10.0};
  o.step_frames = 1;
  const KittiDrift d = kitti_drift(gt, gt, o);
  EXPECT_EQ(d.segment_count, 990u);
  ASSERT_EQ(d.per_length.size(), 1u);
  EXPECT_EQ(d.per_length[0].count, 990u);
}

TEST(MetricsKittiDrift, RejectsBadInput) {
  const std::vector<Pose> gt = line(10, 1.0);
  EXPECT_THROW(kitti_drift(line(9, 1.0), gt), std::invalid_argument);
  KittiDriftOptions zero_step;
  zero_step.step_frames = 0;
  EXPECT_THROW(kitti_drift(gt, gt, zero_step), std::invalid_argument);
  KittiDriftOptions bad_length;
  bad_length.lengths_m = {100.0, -5.0};
  EXPECT_THROW(kitti_drift(gt, gt, bad_length), std::invalid_argument);
}

TEST(MetricsKittiDrift, RealSequence07AgainstItself) {
  const std::vector<Pose> gt = kitti_07();
  ASSERT_EQ(gt.size(), 1101u);
  const KittiDrift d = kitti_drift(gt, gt);
  ASSERT_TRUE(d.valid());
  // Zero up to rounding: the general inverses of poses printed to 7 digits leave O(1e-16) in E,
  // which acos turns into O(1e-8) rad (see kitti_drift.hpp). An independent Python
  // reimplementation of the devkit (Gauss-Jordan inverses) gives 6.7e-15 % and 2.1e-10 deg/m.
  EXPECT_LT(d.translation_pct, 1e-12);
  EXPECT_LT(d.rotation_deg_per_m, 1e-8);
  // Sequence 07 is 694.70 m long: 317 segments, and no 700 or 800 m segment fits.
  EXPECT_EQ(d.segment_count, 317u);
  EXPECT_GT(d.per_length[5].count, 0u);
  EXPECT_EQ(d.per_length[6].count, 0u);
  EXPECT_EQ(d.per_length[7].count, 0u);
}

TEST(MetricsKittiDrift, RealSequence07ScaledPositions) {
  // All positions scaled by 1.02, rotations kept. Then dest = (R, 1.02 u) and dgt = (R, u), with
  // R = R_first^-1 R_last and u = R_first^-1 (t_last - t_first), so E = dest^-1 dgt =
  // (I, -0.02 R^-1 u) and t_err / L = 0.02 |t_last - t_first| / L (up to the file's 7-digit
  // rotations). The displacement, not the path length, scales: on a curving path it is shorter
  // than the segment, so the mean lies below 2 %. Sequence 07 turns a lot (it closes a loop):
  // the mean displacement / length is 0.618, giving 1.2367 % (the independent Python devkit
  // gives 1.2367286 %), not the 1.5-2 % a nearly straight sequence would give.
  const std::vector<Pose> gt = kitti_07();
  std::vector<Pose> est = gt;
  for (Pose& p : est) p.translation() *= 1.02;
  const KittiDrift d = kitti_drift(est, gt);
  ASSERT_TRUE(d.valid());
  EXPECT_LT(d.translation_pct, 2.0);
  EXPECT_GT(d.translation_pct, 1.0);
  EXPECT_NEAR(d.translation_pct, 1.2367286, 1e-6);
  EXPECT_LT(d.rotation_deg_per_m, 1e-8);
  // Per segment: t_err / L = 0.02 |t_gt(last) - t_gt(first)| / L, and the mean of these is the
  // result.
  double sum = 0.0;
  for (const KittiSegment& s : d.segments) {
    const double displacement =
        (gt[s.last_frame].translation() - gt[s.first_frame].translation()).norm();
    EXPECT_NEAR(s.translation_error_per_m, 0.02 * displacement / s.length_m, 1e-8);
    sum += 0.02 * displacement / s.length_m;
  }
  EXPECT_NEAR(d.translation_pct, 100.0 * sum / static_cast<double>(d.segment_count), 1e-6);
}

}  // namespace
}  // namespace sb::metrics
