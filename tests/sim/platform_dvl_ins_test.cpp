#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/error.hpp"
#include "sim/platform/dvl_ins.hpp"

namespace sb::sim {
namespace {

constexpr double kHeading = geom::deg2rad(30.0);

// A straight, level run at speed_mps along kHeading for duration_s, sampled at 100 Hz.
Trajectory straight_run(double speed_mps, double duration_s) {
  Trajectory t;
  const Eigen::Vector3d dir(std::cos(kHeading), std::sin(kHeading), 0.0);
  for (int i = 0; i <= static_cast<int>(std::lround(duration_s * 100.0)); ++i) {
    const double s = i / 100.0;
    geom::Pose p = geom::Pose::Identity();
    p.linear() = geom::from_euler_rpy(0.0, 0.0, kHeading);
    p.translation() = Eigen::Vector3d(1.0, 2.0, -3.0) + speed_mps * s * dir;
    t.push_back(s, p);
  }
  return t;
}

// A wavy circle with roll, pitch and depth changes: every term of the dead reckoning is used.
Trajectory wavy_orbit(double duration_s) {
  Trajectory t;
  for (int i = 0; i <= static_cast<int>(std::lround(duration_s * 100.0)); ++i) {
    const double s = i / 100.0, a = 0.1 * s;
    geom::Pose p = geom::Pose::Identity();
    p.linear() =
        geom::from_euler_rpy(0.05 * std::sin(0.7 * s), 0.04 * std::cos(0.3 * s), a + geom::kPi);
    p.translation() =
        Eigen::Vector3d(3.0 * std::cos(a), 3.0 * std::sin(a), -2.0 + 0.2 * std::sin(s));
    t.push_back(s, p);
  }
  return t;
}

DvlInsSpec no_noise() {
  DvlInsSpec s;
  s.dvl_velocity_noise_mps = 0.0;
  s.heading_random_walk_deg_per_sqrt_h = 0.0;
  s.depth_noise_m = 0.0;
  s.attitude_noise_deg = 0.0;
  return s;
}

// Error of the navigation's last pose in the run's along-track / cross-track frame.
Eigen::Vector2d final_error(const Trajectory& nav, const Trajectory& truth) {
  const Eigen::Vector2d e =
      (nav.poses.back().translation() - truth.at(nav.stamps_s.back()).translation()).head<2>();
  const Eigen::Vector2d along(std::cos(kHeading), std::sin(kHeading));
  return {e.dot(along), e.dot(Eigen::Vector2d(-along.y(), along.x()))};
}

TEST(SimPlatformDvlIns, WithoutNoiseItReproducesTheTruth) {
  const Trajectory truth = wavy_orbit(60.0);
  const Trajectory nav = simulate_navigation(truth, no_noise(), RandomStream(1));
  ASSERT_EQ(nav.size(), 60u * 20u + 1u);
  double max_p = 0.0, max_r = 0.0;
  for (std::size_t i = 0; i < nav.size(); ++i) {
    EXPECT_NEAR(nav.stamps_s[i], 0.05 * static_cast<double>(i), 1e-9);
    const geom::Pose t = truth.at(nav.stamps_s[i]);
    max_p = std::max(max_p, (nav.poses[i].translation() - t.translation()).norm());
    max_r = std::max(max_r, geom::rotation_angle(nav.poses[i].linear() * t.linear().transpose()));
  }
  EXPECT_LT(max_p, 1e-9);
  EXPECT_LT(max_r, 1e-9);
}

TEST(SimPlatformDvlIns, DvlNoiseGrowsAsARandomWalk) {
  // Stationary vehicle, DVL noise only: each horizontal axis errs by sigma_v sqrt(dt T).
  DvlInsSpec spec = no_noise();
  spec.dvl_velocity_noise_mps = 0.01;
  const Trajectory truth = straight_run(0.0, 60.0);
  double var_60 = 0.0, var_15 = 0.0;
  const int seeds = 200;
  for (int s = 0; s < seeds; ++s) {
    const Trajectory nav = simulate_navigation(truth, spec, RandomStream(100 + s));
    const Eigen::Vector3d p0 = truth.poses.front().translation();
    var_60 += (nav.poses.back().translation() - p0).head<2>().squaredNorm() / (2.0 * seeds);
    var_15 += (nav.poses[300].translation() - p0).head<2>().squaredNorm() / (2.0 * seeds);
  }
  const double expected_60 = 0.01 * std::sqrt(0.05 * 60.0);  // 0.0173 m
  std::printf("DVL noise: error std after 60 s %.4f m (expected %.4f), after 15 s %.4f m\n",
              std::sqrt(var_60), expected_60, std::sqrt(var_15));
  EXPECT_NEAR(std::sqrt(var_60), expected_60, 0.12 * expected_60);
  EXPECT_NEAR(std::sqrt(var_15), 0.5 * expected_60, 0.12 * 0.5 * expected_60);
}

TEST(SimPlatformDvlIns, HeadingRandomWalkGivesCrossTrackErrorGrowingAsTToTheThreeHalves) {
  DvlInsSpec spec = no_noise();
  spec.heading_random_walk_deg_per_sqrt_h = 10.0;
  const double sigma_w = geom::deg2rad(10.0) / 60.0;  // rad / sqrt(s)
  const double speed = 0.5, T = 60.0;
  const Trajectory truth = straight_run(speed, T);
  double cross_sq = 0.0, along_sq = 0.0, yaw_sq = 0.0;
  const int seeds = 200;
  for (int s = 0; s < seeds; ++s) {
    const Trajectory nav = simulate_navigation(truth, spec, RandomStream(500 + s));
    const Eigen::Vector2d e = final_error(nav, truth);
    cross_sq += e.y() * e.y() / seeds;
    along_sq += e.x() * e.x() / seeds;
    const double yaw = geom::euler_rpy(nav.poses.back().linear()).z();
    yaw_sq += std::pow(yaw - kHeading, 2) / seeds;
  }
  const double expected_cross = speed * sigma_w * std::sqrt(T * T * T / 3.0);  // 0.390 m
  const double expected_yaw = sigma_w * std::sqrt(T);                          // 1.29 deg
  std::printf("heading walk: cross-track std %.4f m (expected %.4f), yaw std %.3f deg (%.3f)\n",
              std::sqrt(cross_sq), expected_cross, geom::rad2deg(std::sqrt(yaw_sq)),
              geom::rad2deg(expected_yaw));
  EXPECT_NEAR(std::sqrt(cross_sq), expected_cross, 0.12 * expected_cross);
  EXPECT_NEAR(std::sqrt(yaw_sq), expected_yaw, 0.12 * expected_yaw);
  EXPECT_LT(std::sqrt(along_sq), 0.1 * expected_cross);  // second order along the track
}

TEST(SimPlatformDvlIns, ScaleErrorAndHeadingBiasDriftAsComputed) {
  DvlInsSpec spec = no_noise();
  spec.dvl_scale_error = 0.01;
  spec.heading_bias_deg_per_h = 36.0;  // 0.01 deg/s
  const double speed = 0.5, T = 60.0, b = geom::deg2rad(0.01);
  const Trajectory truth = straight_run(speed, T);
  const Trajectory nav = simulate_navigation(truth, spec, RandomStream(1));
  // Travelled (1 + k) s T along a heading turning at b: ((1 + k) s / b) (sin bT, 1 - cos bT),
  // minus the true s T along the track.
  const double r = 1.01 * speed / b;
  const Eigen::Vector2d expected(r * std::sin(b * T) - speed * T, r * (1.0 - std::cos(b * T)));
  const Eigen::Vector2d e = final_error(nav, truth);
  std::printf("scale + bias: along %.5f m (expected %.5f), cross %.5f m (expected %.5f)\n", e.x(),
              expected.x(), e.y(), expected.y());
  EXPECT_NEAR(e.x(), expected.x(), 1e-5);
  EXPECT_NEAR(e.y(), expected.y(), 1e-5);
  EXPECT_NEAR(geom::euler_rpy(nav.poses.back().linear()).z() - kHeading, b * T, 1e-9);
}

TEST(SimPlatformDvlIns, DepthAndAttitudeNoiseAreWhiteAndLeaveThePositionAlone) {
  DvlInsSpec quiet = no_noise();
  quiet.dvl_velocity_noise_mps = 0.003;
  DvlInsSpec noisy = quiet;
  noisy.depth_noise_m = 0.02;
  noisy.attitude_noise_deg = 0.1;
  const Trajectory truth = wavy_orbit(60.0);
  const Trajectory a = simulate_navigation(truth, quiet, RandomStream(9));
  const Trajectory b = simulate_navigation(truth, noisy, RandomStream(9));
  double z_sq = 0.0, roll_sq = 0.0, pitch_sq = 0.0;
  for (std::size_t i = 1; i < b.size(); ++i) {
    // The depth and attitude draws come from their own streams: x, y are bit-identical.
    ASSERT_EQ(a.poses[i].translation().x(), b.poses[i].translation().x());
    ASSERT_EQ(a.poses[i].translation().y(), b.poses[i].translation().y());
    const geom::Pose t = truth.at(b.stamps_s[i]);
    z_sq += std::pow(b.poses[i].translation().z() - t.translation().z(), 2);
    const Eigen::Vector3d d = geom::euler_rpy(b.poses[i].linear()) - geom::euler_rpy(t.linear());
    roll_sq += d.x() * d.x();
    pitch_sq += d.y() * d.y();
  }
  const double n = static_cast<double>(b.size() - 1);
  EXPECT_NEAR(std::sqrt(z_sq / n), 0.02, 0.002);
  EXPECT_NEAR(geom::rad2deg(std::sqrt(roll_sq / n)), 0.1, 0.01);
  EXPECT_NEAR(geom::rad2deg(std::sqrt(pitch_sq / n)), 0.1, 0.01);
}

TEST(SimPlatformDvlIns, SameSeedSameBytesAndBadInputThrows) {
  const Trajectory truth = wavy_orbit(10.0);
  const DvlInsSpec spec;  // defaults: every noise term on
  const Trajectory a = simulate_navigation(truth, spec, RandomStream(4));
  const Trajectory b = simulate_navigation(truth, spec, RandomStream(4));
  const Trajectory c = simulate_navigation(truth, spec, RandomStream(5));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.poses[i].data(), b.poses[i].data(), 16 * sizeof(double)), 0);
  }
  EXPECT_NE(a.poses.back().translation(), c.poses.back().translation());
  Trajectory one;
  one.push_back(0.0, geom::Pose::Identity());
  EXPECT_THROW(simulate_navigation(one, spec, RandomStream(1)), std::invalid_argument);
  DvlInsSpec bad;
  bad.rate_hz = 0.0;
  EXPECT_THROW(simulate_navigation(truth, bad, RandomStream(1)), std::invalid_argument);
}

TEST(SimPlatformDvlIns, SchemaReadsUnitsAndRejectsBadValues) {
  scenario::Section root;
  add_navigation_schema(root.add_section("navigation", "DVL + INS"));
  const auto resolve = [&](const std::string& yaml) {
    return dvl_ins_spec(
        scenario::validate(scenario::parse_yaml(yaml, "nav.yaml"), root).at("navigation"));
  };
  const DvlInsSpec s = resolve(
      "navigation:\n  rate_hz: 10\n  dvl_scale_error_pct: 0.5\n  heading_bias_deg_per_h: 2\n");
  EXPECT_DOUBLE_EQ(s.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(s.dvl_scale_error, 0.005);
  EXPECT_DOUBLE_EQ(s.heading_bias_deg_per_h, 2.0);
  EXPECT_DOUBLE_EQ(s.depth_noise_m, DvlInsSpec{}.depth_noise_m);
  try {
    resolve("navigation:\n  depth_noise_m: -1\n");
    ADD_FAILURE() << "negative noise accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("nav.yaml:2:18"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("depth_noise_m"));
  }
}

}  // namespace
}  // namespace sb::sim
