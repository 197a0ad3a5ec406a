// Acoustic structure from motion (estimators/sonar/asfm): the frame-count bound, rejected input,
// recovery of a synthetic box from exact and from noisy clicks, and the reconstruction scores.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>

#include "estimators/sonar/asfm.hpp"
#include "tests/estimators/sonar_asfm_scene.hpp"

namespace sb::est {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

// Noise of the realistic cases: 1 cm range and 0.2 deg bearing per click, navigation drifting by
// 1 cm (each axis) and 0.2 deg of yaw per frame step; the solver is told the same sigmas.
test::AsfmSceneOptions noisy_scene(int frames, double arc_deg, double heave_m) {
  test::AsfmSceneOptions o;
  o.frames = frames;
  o.arc_rad = geom::deg2rad(arc_deg);
  o.heave_m = heave_m;
  o.nav_step_sigma_m = 0.01;
  o.nav_step_sigma_rad = geom::deg2rad(0.2);
  o.range_sigma_m = 0.01;
  o.bearing_sigma_rad = geom::deg2rad(0.2);
  return o;
}

AsfmOptions matched_options(const test::AsfmSceneOptions& scene) {
  AsfmOptions o;
  o.range_sigma_m = scene.range_sigma_m;
  o.bearing_sigma_rad = scene.bearing_sigma_rad;
  o.odometry_sigma_m = scene.nav_step_sigma_m;
  o.odometry_sigma_rad = scene.nav_step_sigma_rad;
  return o;
}

std::vector<AsfmFrame> keep_landmarks(std::vector<AsfmFrame> frames, int below_id) {
  for (auto& f : frames) {
    std::vector<SonarClick> kept;
    for (const auto& c : f.clicks) {
      if (c.feature < below_id) kept.push_back(c);
    }
    f.clicks = kept;
  }
  return frames;
}

TEST(EstimatorsSonarAsfm, FrameCountBoundMatchesEquation52) {
  // n >= (3m - 6) / (2m - 6): m = 4: 6/2 = 3; m = 5: 9/4 = 2.25 -> 3; m = 6: 12/6 = 2;
  // m = 7: 15/8 -> 2; m = 10: 24/14 = 1.71 -> 2.
  EXPECT_EQ(min_frames_for_reconstruction(4), 3);
  EXPECT_EQ(min_frames_for_reconstruction(5), 3);
  EXPECT_EQ(min_frames_for_reconstruction(6), 2);
  EXPECT_EQ(min_frames_for_reconstruction(7), 2);
  EXPECT_EQ(min_frames_for_reconstruction(10), 2);
  EXPECT_NE(error_of([] { min_frames_for_reconstruction(3); }).find("m = 3"), std::string::npos);
  EXPECT_NE(error_of([] { min_frames_for_reconstruction(0); }).find("m <= 3"), std::string::npos);
}

TEST(EstimatorsSonarAsfm, RejectsFewerFramesThanTheBound) {
  RandomStream rng(1);
  test::AsfmSceneOptions o;
  o.frames = 3;
  const auto scene = test::make_asfm_scene(o, rng);
  // 4 landmarks need 3 frames: 2 is rejected, 3 is solved.
  auto four = keep_landmarks(scene.frames, 4);
  const std::vector<AsfmFrame> two(four.begin(), four.begin() + 2);
  const std::string message = error_of([&] { solve_asfm(two); });
  EXPECT_NE(message.find("n = 2 frames for m = 4 landmarks"), std::string::npos) << message;
  EXPECT_NE(message.find("n >= 3"), std::string::npos) << message;
  EXPECT_NO_THROW(solve_asfm(four));
  // 3 landmarks: no frame count is enough.
  EXPECT_NE(error_of([&] { solve_asfm(keep_landmarks(scene.frames, 3)); }).find("m = 3"),
            std::string::npos);
}

TEST(EstimatorsSonarAsfm, RejectsBadClicksAndOptions) {
  RandomStream rng(2);
  const auto scene = test::make_asfm_scene(test::AsfmSceneOptions{}, rng);
  EXPECT_EQ(error_of([] { solve_asfm({}); }), "solve_asfm: no frames");

  auto frames = scene.frames;
  frames[2].clicks.clear();
  EXPECT_NE(error_of([&] { solve_asfm(frames); }).find("frame 2 has no clicks"), std::string::npos);

  frames = scene.frames;
  frames[1].clicks[3].range_m = -1.0;
  EXPECT_NE(error_of([&] { solve_asfm(frames); }).find("frame 1 click 3: range -1"),
            std::string::npos);

  frames = scene.frames;
  frames[0].clicks[1].feature = frames[0].clicks[0].feature;
  EXPECT_NE(error_of([&] { solve_asfm(frames); }).find("clicked twice"), std::string::npos);

  frames = scene.frames;
  frames[4].clicks[0].feature = -2;
  EXPECT_NE(error_of([&] { solve_asfm(frames); }).find("feature id -2"), std::string::npos);

  AsfmOptions bad;
  bad.range_sigma_m = 0.0;
  EXPECT_NE(error_of([&] { solve_asfm(scene.frames, bad); }).find("range_sigma_m = 0"),
            std::string::npos);
}

TEST(EstimatorsSonarAsfm, SingleViewLandmarkIsRejectedOrDropped) {
  RandomStream rng(3);
  auto frames = test::make_asfm_scene(test::AsfmSceneOptions{}, rng).frames;
  SonarClick stray;
  stray.feature = 7;
  stray.range_m = 4.0;
  stray.bearing_rad = 0.1;
  frames[3].clicks.push_back(stray);
  const std::string message = error_of([&] { solve_asfm(frames); });
  EXPECT_NE(message.find("landmark 7 is seen in 1 frame"), std::string::npos) << message;

  AsfmOptions drop;
  drop.drop_single_view_landmarks = true;
  const AsfmResult r = solve_asfm(frames, drop);
  EXPECT_EQ(r.dropped_landmarks, std::vector<int>{7});
  EXPECT_EQ(r.landmark_count, 6);
  EXPECT_EQ(r.landmarks.count(7), 0u);
  EXPECT_LT(landmark_error(r.landmarks, test::asfm_box_landmarks()).max_m, 1e-3);
}

TEST(EstimatorsSonarAsfm, ExactClicksRecoverTheLandmarksAndResolveElevation) {
  RandomStream rng(4);
  test::AsfmSceneOptions o;  // 5 frames, 45 deg level arc, exact navigation and clicks
  const auto scene = test::make_asfm_scene(o, rng);
  const AsfmResult r = solve_asfm(scene.frames);
  EXPECT_TRUE(r.converged) << r.report;
  EXPECT_EQ(r.frames, 5);
  EXPECT_EQ(r.landmark_count, 6);
  // The elevation-0 start is wrong by decimetres (elevations of 1-9 deg at 4 m); the solution
  // is exact to the solver's tolerance.
  const LandmarkError start = landmark_error(r.initial_landmarks, scene.landmarks);
  const LandmarkError end = landmark_error(r.landmarks, scene.landmarks);
  EXPECT_GT(start.rms_m, 0.10);
  EXPECT_LT(end.max_m, 1e-3);
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    EXPECT_LT((r.poses[i].translation() - scene.true_poses[i].translation()).norm(), 1e-3);
  }
  EXPECT_LT(r.final_cost, 1e-6);
  EXPECT_GT(r.initial_cost, 1.0);
}

TEST(EstimatorsSonarAsfm, ElevationIsResolvedUnderNavigationDrift) {
  // Exact clicks, drifting navigation (1 cm and 0.2 deg a step), a 60 deg arc rising 1.5 m.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    RandomStream rng(seed);
    test::AsfmSceneOptions o = noisy_scene(7, 60.0, 1.5);
    o.range_sigma_m = 0.0;
    o.bearing_sigma_rad = 0.0;
    const auto scene = test::make_asfm_scene(o, rng);
    AsfmOptions options = matched_options(o);
    options.range_sigma_m = 0.002;
    options.bearing_sigma_rad = geom::deg2rad(0.02);
    const AsfmResult r = solve_asfm(scene.frames, options);
    EXPECT_GT(landmark_error(r.initial_landmarks, scene.landmarks).rms_m, 0.10) << seed;
    EXPECT_LT(landmark_error(r.landmarks, scene.landmarks).rms_aligned_m, 0.01) << seed;
  }
}

// Mean over 10 seeds of the aligned RMS and of 2 * final cost / degrees of freedom.
struct NoisyStats {
  double mean_rms_m = 0.0, worst_rms_m = 0.0, mean_chi2_per_dof = 0.0, mean_sse_cm2 = 0.0;
};
NoisyStats noisy_stats(int frames, double arc_deg, double heave_m) {
  NoisyStats s;
  const int seeds = 10;
  for (int seed = 1; seed <= seeds; ++seed) {
    RandomStream rng(static_cast<std::uint64_t>(seed));
    const test::AsfmSceneOptions o = noisy_scene(frames, arc_deg, heave_m);
    const auto scene = test::make_asfm_scene(o, rng);
    const AsfmResult r = solve_asfm(scene.frames, matched_options(o));
    const double rms = landmark_error(r.landmarks, scene.landmarks).rms_aligned_m;
    // Residuals: prior 6, odometry 6 (n - 1), clicks 2 n m; unknowns 6 n + 3 m.
    const int n = frames, m = 6;
    const double dof = 6.0 + 6.0 * (n - 1) + 2.0 * n * m - (6.0 * n + 3.0 * m);
    s.mean_rms_m += rms / seeds;
    s.worst_rms_m = std::max(s.worst_rms_m, rms);
    s.mean_chi2_per_dof += 2.0 * r.final_cost / dof / seeds;
    s.mean_sse_cm2 += dimension_sse_cm2(r.landmarks, scene.landmarks) / seeds;
  }
  return s;
}

TEST(EstimatorsSonarAsfm, RealisticNoiseGivesCentimetreLandmarks) {
  // 1 cm / 0.2 deg clicks at 4 m leave each view's landmark uncertain by 1-1.4 cm across the
  // beam; the elevation comes only from parallax, which a 60 deg arc with 1.5 m of heave gives
  // about as well again: about 2 cm RMS is what the geometry allows (the solver sits at the noise
  // floor: chi^2 per degree of freedom about 1, so a better optimiser cannot do better).
  const NoisyStats helix = noisy_stats(7, 60.0, 1.5);
  EXPECT_LT(helix.mean_rms_m, 0.03);
  EXPECT_LT(helix.worst_rms_m, 0.045);
  EXPECT_GT(helix.mean_chi2_per_dof, 0.6);
  EXPECT_LT(helix.mean_chi2_per_dof, 1.3);
  // A level orbit hardly observes heights (a height change moves a landmark along nearly the same
  // elevation arc from every view): the same noise costs much more.
  const NoisyStats level = noisy_stats(7, 60.0, 0.0);
  EXPECT_GT(level.mean_rms_m, 1.5 * helix.mean_rms_m);
  EXPECT_GT(level.mean_sse_cm2, helix.mean_sse_cm2);
}

TEST(EstimatorsSonarAsfm, SameInputGivesSameBits) {
  RandomStream a(9), b(9);
  const auto o = noisy_scene(5, 45.0, 1.0);
  const AsfmResult ra = solve_asfm(test::make_asfm_scene(o, a).frames, matched_options(o));
  const AsfmResult rb = solve_asfm(test::make_asfm_scene(o, b).frames, matched_options(o));
  for (const auto& [id, l] : ra.landmarks) {
    EXPECT_EQ(std::memcmp(l.data(), rb.landmarks.at(id).data(), sizeof(double) * 3), 0) << id;
  }
  EXPECT_EQ(ra.final_cost, rb.final_cost);
}

TEST(EstimatorsSonarAsfm, HuberLossLimitsAMisclick) {
  RandomStream rng(5);
  const auto o = noisy_scene(7, 60.0, 1.5);
  auto scene = test::make_asfm_scene(o, rng);
  scene.frames[3].clicks[2].range_m += 0.30;  // one click 30 cm off in range
  AsfmOptions plain = matched_options(o), robust = plain;
  robust.click_huber_sigmas = 3.0;
  const double e_plain =
      landmark_error(solve_asfm(scene.frames, plain).landmarks, scene.landmarks).rms_aligned_m;
  const double e_robust =
      landmark_error(solve_asfm(scene.frames, robust).landmarks, scene.landmarks).rms_aligned_m;
  EXPECT_LT(e_robust, e_plain);
}

TEST(EstimatorsSonarAsfm, DimensionSseAndLandmarkError) {
  const std::map<int, Eigen::Vector3d> est = {{0, {0, 0, 0}}, {1, {1.01, 0, 0}}, {2, {0, 0.5, 0}}};
  // |0-1| = 1.01 against 1.00: 1 cm -> 1 cm^2; |0-2| = 0.50 against 0.52: 2 cm -> 4 cm^2.
  EXPECT_NEAR(dimension_sse_cm2(est, {{0, 1, 1.00}, {0, 2, 0.52}}), 5.0, 1e-9);
  EXPECT_NE(error_of([&] {
              dimension_sse_cm2(est, {{0, 9, 1.0}});
            }).find("landmark 9"),
            std::string::npos);
  // Against true positions: every pair.
  const std::map<int, Eigen::Vector3d> truth = {{0, {0, 0, 0}}, {1, {1, 0, 0}}, {2, {0, 0.5, 0}}};
  const double d12 = 100.0 * (std::hypot(1.01, 0.5) - std::hypot(1.0, 0.5));
  EXPECT_NEAR(dimension_sse_cm2(est, truth), 1.0 + d12 * d12, 1e-9);

  // A shifted copy: 10 cm as estimated, zero after the rigid alignment.
  std::map<int, Eigen::Vector3d> shifted;
  for (const auto& [id, p] : truth) shifted[id] = p + Eigen::Vector3d(0.1, 0, 0);
  const LandmarkError e = landmark_error(shifted, truth);
  EXPECT_EQ(e.matched, 3);
  EXPECT_NEAR(e.rms_m, 0.1, 1e-12);
  EXPECT_NEAR(e.max_m, 0.1, 1e-12);
  EXPECT_LT(e.rms_aligned_m, 1e-9);
  EXPECT_NE(error_of([&] { landmark_error({}, truth); }).find("no landmark"), std::string::npos);
}

}  // namespace
}  // namespace sb::est
