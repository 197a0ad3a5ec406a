#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/metrics/trajectory_error.hpp"

namespace sb::metrics {
namespace {

using geom::deg2rad;
using geom::Pose;

Pose make_pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Pose at(double x, double y = 0.0, double z = 0.0) {
  return make_pose(Eigen::Matrix3d::Identity(), {x, y, z});
}

// A helix with the body facing along it: not planar, so Umeyama's rotation is unique.
Trajectory helix(int n) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double a = 0.2 * i;
    t.push_back(0.1 * i, make_pose(geom::from_euler_rpy(0.0, 0.0, a + geom::kPi / 2),
                                   {5.0 * std::cos(a), 5.0 * std::sin(a), 0.3 * i}));
  }
  return t;
}

Trajectory transformed(const Trajectory& t, const Pose& T) {
  Trajectory out = t;
  for (auto& p : out.poses) p = T * p;
  return out;
}

Pose known_transform() { return make_pose(geom::from_euler_rpy(0.2, -0.1, 0.7), {3.0, -1.0, 2.0}); }

// --- association ---------------------------------------------------------------------------

TEST(MetricsAssociation, ByIndexPairsEveryPose) {
  const Trajectory gt = helix(5);
  const Association a = associate_by_index(helix(5), gt);
  EXPECT_EQ(a.matched(), 5u);
  EXPECT_EQ(a.estimate_count, 5u);
  EXPECT_EQ(a.ground_truth_index[3], 3u);
  EXPECT_THROW(associate_by_index(helix(4), gt), std::invalid_argument);
}

TEST(MetricsAssociation, ByStampIsNearestOneToOneWithinTolerance) {
  // GT at 0, 1, 2, 3 s; estimate at 0.9, 1.05, 2.5, 3.2 s; tolerance 0.3 s.
  // Candidates: (0.9, 1) dt 0.1, (1.05, 1) dt 0.05, (3.2, 3) dt 0.2; 2.5 is 0.5 s from both
  // neighbours. Greedy by dt: 1.05 takes GT 1 first, so 0.9 is left without a partner.
  Trajectory gt, est;
  for (int j = 0; j < 4; ++j) gt.push_back(j, at(10.0 * j));
  const double stamps[] = {0.9, 1.05, 2.5, 3.2};
  for (int i = 0; i < 4; ++i) est.push_back(stamps[i], at(100.0 + i));
  const Association a = associate_by_stamp(est, gt, 0.3);
  ASSERT_EQ(a.matched(), 2u);
  EXPECT_EQ(a.estimate_count, 4u);
  EXPECT_EQ(a.ground_truth_count, 4u);
  EXPECT_EQ(a.estimate_index[0], 1u);
  EXPECT_EQ(a.ground_truth_index[0], 1u);
  EXPECT_EQ(a.estimate_index[1], 3u);
  EXPECT_EQ(a.ground_truth_index[1], 3u);
  // The paired trajectories hold the paired poses in pair order.
  EXPECT_DOUBLE_EQ(a.estimate.poses[1].translation().x(), 103.0);
  EXPECT_DOUBLE_EQ(a.ground_truth.poses[1].translation().x(), 30.0);
  EXPECT_DOUBLE_EQ(a.estimate.stamps_s[0], 1.05);
  // A zero tolerance matches only equal stamps.
  EXPECT_EQ(associate_by_stamp(gt, gt, 0.0).matched(), 4u);
  EXPECT_EQ(associate_by_stamp(est, gt, 0.0).matched(), 0u);
}

TEST(MetricsAssociation, ByStampRejectsBadInput) {
  Trajectory gt;
  gt.push_back(1.0, at(0));
  gt.push_back(0.5, at(1));
  EXPECT_THROW(associate_by_stamp(gt, gt, 0.1), std::invalid_argument);  // decreasing stamps
  Trajectory ok;
  ok.push_back(0.0, at(0));
  EXPECT_THROW(associate_by_stamp(ok, ok, -0.1), std::invalid_argument);
  EXPECT_THROW(associate_by_stamp(ok, ok, std::nan("")), std::invalid_argument);
}

// --- ATE -----------------------------------------------------------------------------------

TEST(MetricsAte, ConstantOffsetWithoutAlignment) {
  // Every estimated position is 0.1 m off along x: each error, the mean and the RMSE are 0.1.
  const Trajectory gt = helix(20);
  const Trajectory est = transformed(gt, at(0.1));
  const AteResult r = absolute_trajectory_error(est, gt, {AlignmentMode::kNone});
  ASSERT_EQ(r.errors_m.size(), 20u);
  for (double e : r.errors_m) EXPECT_NEAR(e, 0.1, 1e-12);
  EXPECT_NEAR(r.rmse_m, 0.1, 1e-12);
  EXPECT_NEAR(r.summary.mean, 0.1, 1e-12);
  EXPECT_NEAR(r.summary.std, 0.0, 1e-12);
  EXPECT_TRUE(r.alignment.transform.isApprox(Pose::Identity()));
}

TEST(MetricsAte, Se3AlignmentRemovesRigidTransform) {
  // est = T * gt for every pose: the aligning transform is T^-1 and the ATE after it is 0.
  const Trajectory gt = helix(30);
  const Pose T = known_transform();
  const Trajectory est = transformed(gt, T);
  const AteResult r = absolute_trajectory_error(est, gt);
  EXPECT_LT(r.rmse_m, 1e-9);
  EXPECT_LT(r.summary.max, 1e-9);
  EXPECT_EQ(r.alignment.scale, 1.0);
  EXPECT_TRUE(r.alignment.transform.isApprox(geom::inverse(T), 1e-12));
  // Without alignment the same estimate is far off.
  EXPECT_GT(absolute_trajectory_error(est, gt, {AlignmentMode::kNone}).rmse_m, 1.0);
}

TEST(MetricsAte, Sim3AlignmentRecoversScale) {
  // est positions = 0.5 R p + t: Sim(3) alignment finds scale 2 and ATE 0; SE(3) cannot.
  const Trajectory gt = helix(30);
  const Pose T = known_transform();
  Trajectory est = gt;
  for (auto& p : est.poses)
    p.translation() = 0.5 * (T.linear() * p.translation()) + T.translation();
  const AteResult sim3 = absolute_trajectory_error(est, gt, {AlignmentMode::kSim3});
  EXPECT_NEAR(sim3.alignment.scale, 2.0, 1e-12);
  EXPECT_LT(sim3.rmse_m, 1e-9);
  EXPECT_GT(absolute_trajectory_error(est, gt, {AlignmentMode::kSE3}).rmse_m, 0.5);
}

TEST(MetricsAte, FirstPoseAlignment) {
  // est = T * gt: the first poses differ by T, so gt_0 est_0^-1 = T^-1 aligns every pose.
  const Trajectory gt = helix(10);
  const Pose T = known_transform();
  const AteResult r =
      absolute_trajectory_error(transformed(gt, T), gt, {AlignmentMode::kFirstPose});
  EXPECT_TRUE(r.alignment.transform.isApprox(geom::inverse(T), 1e-12));
  EXPECT_LT(r.rmse_m, 1e-9);
  // A drift that starts after the first pose stays: pose 9 off by 1 m, others exact. Errors
  // {0 x 9, 1}: mean 0.1, rmse sqrt(1 / 10).
  Trajectory est = gt;
  est.poses[9].translation().z() += 1.0;
  const AteResult d = absolute_trajectory_error(est, gt, {AlignmentMode::kFirstPose});
  EXPECT_NEAR(d.summary.mean, 0.1, 1e-12);
  EXPECT_NEAR(d.rmse_m, std::sqrt(0.1), 1e-12);
}

TEST(MetricsAte, RejectsMismatchedOrEmpty) {
  EXPECT_THROW(absolute_trajectory_error(helix(3), helix(4)), std::invalid_argument);
  EXPECT_THROW(absolute_trajectory_error(Trajectory{}, Trajectory{}), std::invalid_argument);
}

// --- RPE -----------------------------------------------------------------------------------

// Straight line x = 0, 1, ..., 5 m; the estimate jumps 0.5 m forward between frames 2 and 3.
struct JumpCase {
  Trajectory gt, est;
  JumpCase() {
    for (int i = 0; i < 6; ++i) {
      gt.push_back(i, at(i));
      est.push_back(i, at(i < 3 ? i : i + 0.5));
    }
  }
};

TEST(MetricsRpe, OneFrameStepSeesTheJumpOnce) {
  // Pairs (0,1) .. (4,5): errors {0, 0, 0.5, 0, 0} m. Mean 0.1, max 0.5, median 0,
  // rmse sqrt(0.25 / 5) = sqrt(0.05); sample std sqrt((4 * 0.01 + 0.16) / 4) = sqrt(0.05).
  const JumpCase c;
  const RpeResult r = relative_pose_error_frames(c.est, c.gt, 1);
  ASSERT_EQ(r.errors.size(), 5u);
  EXPECT_EQ(r.first_index[2], 2u);
  EXPECT_EQ(r.last_index[2], 3u);
  EXPECT_NEAR(r.errors[2].translation_m, 0.5, 1e-12);
  EXPECT_NEAR(r.errors[0].translation_m, 0.0, 1e-12);
  EXPECT_NEAR(r.translation_m.mean, 0.1, 1e-12);
  EXPECT_NEAR(r.translation_m.max, 0.5, 1e-12);
  EXPECT_NEAR(r.translation_m.median, 0.0, 1e-12);
  EXPECT_NEAR(r.translation_m.rmse, std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(r.translation_m.std, std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(r.rotation_deg.max, 0.0, 1e-9);
}

TEST(MetricsRpe, TwoFrameStepSeesTheJumpTwice) {
  // Pairs (0,2), (1,3), (2,4), (3,5): the jump lies inside (1,3) and (2,4).
  const JumpCase c;
  const RpeResult r = relative_pose_error_frames(c.est, c.gt, 2);
  ASSERT_EQ(r.errors.size(), 4u);
  EXPECT_NEAR(r.errors[0].translation_m, 0.0, 1e-12);
  EXPECT_NEAR(r.errors[1].translation_m, 0.5, 1e-12);
  EXPECT_NEAR(r.errors[2].translation_m, 0.5, 1e-12);
  EXPECT_NEAR(r.errors[3].translation_m, 0.0, 1e-12);
  // A step longer than the trajectory gives no pair and NaN summaries.
  const RpeResult none = relative_pose_error_frames(c.est, c.gt, 6);
  EXPECT_EQ(none.translation_m.count, 0u);
  EXPECT_TRUE(std::isnan(none.translation_m.mean));
}

TEST(MetricsRpe, HeadingErrorShowsUpAsLaterTranslationError) {
  // Same positions as the GT line, but from frame 3 on the estimate faces 10 deg to the left.
  // Pair (2,3): est delta (Rz(10), (1,0,0)), gt delta (I, (1,0,0)): E = (Rz(10), 0), so 10 deg and
  // 0 m. Pair (3,4): est delta (I, Rz(-10) (1,0,0)) against (I, (1,0,0)): 0 deg and
  // |Rz(-10) e_x - e_x| = 2 sin(5 deg) m.
  Trajectory gt, est;
  const Eigen::Matrix3d R10 =
      Eigen::AngleAxisd(deg2rad(10), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int i = 0; i < 6; ++i) {
    gt.push_back(i, at(i));
    est.push_back(i, make_pose(i < 3 ? Eigen::Matrix3d::Identity() : R10, {double(i), 0, 0}));
  }
  const RpeResult r = relative_pose_error_frames(est, gt, 1);
  EXPECT_NEAR(r.errors[2].rotation_deg, 10.0, 1e-9);
  EXPECT_NEAR(r.errors[2].euler_deg.z(), 10.0, 1e-9);
  EXPECT_NEAR(r.errors[2].translation_m, 0.0, 1e-12);
  EXPECT_NEAR(r.errors[3].rotation_deg, 0.0, 1e-6);
  EXPECT_NEAR(r.errors[3].translation_m, 2.0 * std::sin(deg2rad(5)), 1e-12);
  EXPECT_NEAR(r.rotation_deg.max, 10.0, 1e-9);
}

TEST(MetricsRpe, DistanceStepOnUniformSpacing) {
  // GT every 0.5 m along x (11 poses, 5 m), exact path lengths 0, 0.5, ..., 5. With d = 1 m the
  // first j with d_j >= d_i + 1 is i + 2 (reached exactly), so pairs (0,2) .. (8,10). The estimate
  // is scaled by 1.1: each 1 m step is estimated as 1.1 m, error 0.1 m.
  Trajectory gt, est;
  for (int i = 0; i <= 10; ++i) {
    gt.push_back(i, at(0.5 * i));
    est.push_back(i, at(0.55 * i));
  }
  const RpeResult r = relative_pose_error_distance(est, gt, 1.0);
  ASSERT_EQ(r.errors.size(), 9u);
  for (std::size_t k = 0; k < 9; ++k) {
    EXPECT_EQ(r.first_index[k], k);
    EXPECT_EQ(r.last_index[k], k + 2);
    EXPECT_NEAR(r.errors[k].translation_m, 0.1, 1e-12);
  }
  EXPECT_NEAR(r.translation_m.mean, 0.1, 1e-12);
}

TEST(MetricsRpe, DistanceStepOnUnevenSpacing) {
  // x = 0, 0.3, 1.5, 1.6, 3.0 (path lengths the same), d = 1 m:
  // i=0: first d_j >= 1.0 is 1.5 (j=2); i=1: >= 1.3 -> j=2; i=2: >= 2.5 -> j=4; i=3: >= 2.6 ->
  // j=4; i=4: none.
  Trajectory gt;
  for (double x : {0.0, 0.3, 1.5, 1.6, 3.0}) gt.push_back(x, at(x));
  const RpeResult r = relative_pose_error_distance(gt, gt, 1.0);
  ASSERT_EQ(r.errors.size(), 4u);
  const std::size_t first[] = {0, 1, 2, 3}, last[] = {2, 2, 4, 4};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(r.first_index[k], first[k]);
    EXPECT_EQ(r.last_index[k], last[k]);
  }
  EXPECT_NEAR(r.translation_m.max, 0.0, 1e-12);
  EXPECT_EQ(relative_pose_error_distance(gt, gt, 3.5).translation_m.count, 0u);
}

TEST(MetricsRpe, ADistanceBelowThePathsRoundOffStillPairsEachPoseWithALaterOne) {
  // d[i] + 1e-300 == d[i]: every pose once paired with itself (5 pairs of zero motion).
  Trajectory gt;
  for (double x : {0.0, 0.3, 1.5, 1.6, 3.0}) gt.push_back(x, at(x));
  const RpeResult r = relative_pose_error_distance(gt, gt, 1e-300);
  ASSERT_EQ(r.errors.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(r.first_index[k], k);
    EXPECT_EQ(r.last_index[k], k + 1);
  }
}

TEST(MetricsRpe, RejectsBadInput) {
  const JumpCase c;
  EXPECT_THROW(relative_pose_error_frames(c.est, c.gt, 0), std::invalid_argument);
  EXPECT_THROW(relative_pose_error_distance(c.est, c.gt, 0.0), std::invalid_argument);
  EXPECT_THROW(relative_pose_error_distance(c.est, c.gt, -1.0), std::invalid_argument);
  EXPECT_THROW(relative_pose_error_frames(helix(3), c.gt, 1), std::invalid_argument);
}

}  // namespace
}  // namespace sb::metrics
