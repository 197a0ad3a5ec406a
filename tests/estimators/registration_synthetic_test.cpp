// The registration loop on synthetic scenes with a known motion: exact recovery by every method,
// robustness to outliers, bit-exact results for any thread count, and rejected input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/metrics/pose_error.hpp"
#include "estimators/lidar/registration/registration.hpp"
#include "tests/estimators/registration_support.hpp"

namespace sb::est {
namespace {

using test::room_scene;
using test::small_motion;
using test::transformed;

// source = T^-1 * target, so register_clouds(source, target) must give T.
struct Pair {
  PointCloud source, target;
  geom::Pose truth;
};

Pair room_pair(std::uint64_t seed, int count = 12000) {
  RandomStream rng(seed);
  Pair p;
  p.target = room_scene(rng, count);
  p.truth = small_motion();
  p.source = transformed(p.target, p.truth.inverse());
  return p;
}

TEST(EstimatorsRegistrationSynthetic, EveryMethodRecoversAKnownMotion) {
  const Pair p = room_pair(11);
  for (const std::string& method : registration_methods()) {
    const RegistrationResult r = register_clouds(p.source, p.target, registration_preset(method));
    const metrics::PoseError e = metrics::pose_error(r.transform, p.truth);
    EXPECT_LT(e.translation_m, 1e-3) << method;
    EXPECT_LT(e.rotation_deg, 0.01) << method;
    EXPECT_TRUE(r.converged) << method << " iterations " << r.iterations;
    EXPECT_GT(r.inliers, 100u) << method;
    EXPECT_GT(r.time_s, 0.0);
    RecordProperty(method + "_translation_m", std::to_string(e.translation_m));
  }
}

TEST(EstimatorsRegistrationSynthetic, EveryFactorAndKernelRecoversWithoutVoxels) {
  const Pair p = room_pair(12, 6000);
  for (RegistrationFactor f : {RegistrationFactor::kPointToPoint, RegistrationFactor::kPointToPlane,
                               RegistrationFactor::kGicp}) {
    for (RobustKernel k :
         {RobustKernel::kNone, RobustKernel::kHuber, RobustKernel::kCauchy, RobustKernel::kTukey,
          RobustKernel::kGemanMcClure, RobustKernel::kWelsch}) {
      RegistrationOptions o;
      o.factor = f;
      o.kernel = k;
      o.kernel_scale = f == RegistrationFactor::kGicp ? 5.0 : 0.2;
      o.max_iterations = 100;
      const RegistrationResult r = register_clouds(p.source, p.target, o);
      const metrics::PoseError e = metrics::pose_error(r.transform, p.truth);
      EXPECT_LT(e.translation_m, 1e-3) << int(f) << " " << robust_kernel_name(k);
      EXPECT_LT(e.rotation_deg, 0.01) << int(f) << " " << robust_kernel_name(k);
    }
  }
}

// 30% of the source are points spread through the room, not on any surface.
TEST(EstimatorsRegistrationSynthetic, RobustKernelsResistThirtyPercentOutliers) {
  Pair p = room_pair(13);
  RandomStream rng(99);
  const std::size_t n_out = p.source.size() * 3 / 7;  // 30% of the result
  const geom::Pose to_source = p.truth.inverse();
  for (std::size_t k = 0; k < n_out; ++k) {
    const Eigen::Vector3d q(rng.uniform(-2, 2), rng.uniform(-1.5, 1.5), rng.uniform(0, 2.5));
    p.source.push_back((to_source * q).cast<float>());
  }
  auto error_of = [&](RegistrationOptions o) {
    o.source_voxel_m = 0.0;
    return metrics::pose_error(register_clouds(p.source, p.target, o).transform, p.truth);
  };
  const metrics::PoseError point = error_of(registration_preset("point-icp"));
  const metrics::PoseError irls = error_of(registration_preset("irls-icp"));
  RegistrationOptions cauchy = registration_preset("point-icp");
  cauchy.kernel = RobustKernel::kCauchy;
  cauchy.kernel_scale = 0.05;
  const metrics::PoseError robust_point = error_of(cauchy);
  EXPECT_LT(irls.translation_m, 2e-3);
  EXPECT_LT(irls.rotation_deg, 0.02);
  EXPECT_LT(robust_point.translation_m, 5e-3);
  EXPECT_LT(robust_point.rotation_deg, 0.05);
  EXPECT_GT(point.translation_m, 5.0 * irls.translation_m);
  EXPECT_GT(point.translation_m, 2.0 * robust_point.translation_m);
  RecordProperty("point_icp_translation_m", std::to_string(point.translation_m));
  RecordProperty("irls_icp_translation_m", std::to_string(irls.translation_m));
}

TEST(EstimatorsRegistrationSynthetic, SameBytesForOneAndTwoThreads) {
  const Pair p = room_pair(14);
  for (const std::string& method : registration_methods()) {
    RegistrationOptions o = registration_preset(method);
    o.source_voxel_m = 0.0;
    o.threads = 1;
    const RegistrationResult a = register_clouds(p.source, p.target, o);
    o.threads = 2;
    const RegistrationResult b = register_clouds(p.source, p.target, o);
    EXPECT_EQ(
        std::memcmp(a.transform.matrix().data(), b.transform.matrix().data(), sizeof(double) * 16),
        0)
        << method;
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.inliers, b.inliers);
    EXPECT_EQ(std::memcmp(&a.final_cost, &b.final_cost, sizeof(double)), 0);
  }
}

TEST(EstimatorsRegistrationSynthetic, NonFinitePointsAreDropped) {
  Pair p = room_pair(15, 6000);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  p.source.push_back(Eigen::Vector3f(nan, 0, 0));
  p.source.push_back(Eigen::Vector3f(0, inf, 0));
  p.target.push_back(Eigen::Vector3f(0, 0, -inf));
  p.target.push_back(Eigen::Vector3f(nan, nan, nan));
  const RegistrationResult r =
      register_clouds(p.source, p.target, registration_preset("plane-icp"));
  EXPECT_LT(metrics::pose_error(r.transform, p.truth).translation_m, 1e-3);
  EXPECT_TRUE(r.transform.matrix().allFinite());
}

void expect_invalid(const PointCloud& s, const PointCloud& t, const RegistrationOptions& o,
                    const std::string& fragment, const geom::Pose& guess = geom::Pose::Identity()) {
  try {
    register_clouds(s, t, o, guess);
    ADD_FAILURE() << "no exception, expected one mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(EstimatorsRegistrationSynthetic, BadInputThrowsWithAClearMessage) {
  const Pair p = room_pair(16, 3000);
  const RegistrationOptions o = registration_preset("plane-icp");
  PointCloud empty, one, nans;
  one.push_back(Eigen::Vector3f(1, 2, 3));
  for (int i = 0; i < 20; ++i)
    nans.push_back(Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0, 0));
  for (int i = 0; i < 5; ++i) nans.push_back(Eigen::Vector3f(float(i), 0, 0));
  expect_invalid(empty, p.target, o, "source has 0 finite points of 0");
  expect_invalid(p.source, empty, o, "target has 0 finite points");
  expect_invalid(one, p.target, o, "source has 1 finite points of 1");
  expect_invalid(p.source, nans, o, "target has 5 finite points of 25");
  // Too far apart for any correspondence.
  geom::Pose far = geom::Pose::Identity();
  far.translation() = Eigen::Vector3d(100, 0, 0);
  expect_invalid(p.source, p.target, o, "max_correspondence_distance_m = 1 m leaves only 0 of ",
                 far);
  geom::Pose bad_guess = geom::Pose::Identity();
  bad_guess.translation().x() = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(p.source, p.target, o, "initial_guess", bad_guess);
  RegistrationOptions bad = o;
  bad.threads = 0;
  expect_invalid(p.source, p.target, bad, "threads = 0");
  bad = o;
  bad.max_correspondence_distance_m = -1;
  expect_invalid(p.source, p.target, bad, "max_correspondence_distance_m = -1");
  bad = o;
  bad.max_iterations = 0;
  expect_invalid(p.source, p.target, bad, "max_iterations = 0");
  EXPECT_THROW(registration_preset("ndt"), std::invalid_argument);
  try {
    registration_preset("ndt");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point-icp, plane-icp, irls-icp, gicp"),
              std::string::npos);
  }
}

// Source voxels so large that too little is left to register throw a RegistrationOptionError
// naming source_voxel_m (a caller can name its key), not the advice to move the initial guess or
// widen the correspondence distance: fewer than 6 voxels, or voxels whose kept points find no
// target point where the other points of the source would. A guess too far for every point is
// the correspondence distance's error.
TEST(EstimatorsRegistrationSynthetic, VoxelsThatLeaveTooLittleNameSourceVoxel) {
  const auto expect_voxel_error = [](const PointCloud& s, const PointCloud& t,
                                     const RegistrationOptions& o, const std::string& fragment) {
    try {
      register_clouds(s, t, o);
      ADD_FAILURE() << "no exception, expected one mentioning '" << fragment << "'";
    } catch (const RegistrationOptionError& e) {
      EXPECT_EQ(e.option(), "source_voxel_m");
      EXPECT_EQ(e.message().rfind("source_voxel_m = ", 0), 0u) << e.message();
      EXPECT_EQ(std::string(e.what()), "register_clouds: " + e.message());
      EXPECT_NE(e.message().find(fragment), std::string::npos) << e.message();
      EXPECT_NE(e.message().find("give a smaller source_voxel_m (0 keeps every point)"),
                std::string::npos)
          << e.message();
    }
  };
  // The room moved to positive coordinates: one 1 km voxel holds it all.
  geom::Pose shift = geom::Pose::Identity();
  shift.translation() = Eigen::Vector3d(10, 10, 10);
  const Pair p = room_pair(17, 3000);
  RegistrationOptions o = registration_preset("plane-icp");
  o.source_voxel_m = 1000;
  expect_voxel_error(transformed(p.source, shift), transformed(p.target, shift), o,
                     "source_voxel_m = 1000 leaves 1 of the 3000 finite source points, one per "
                     "voxel (need at least 6)");

  // Eight 10 m voxels along x, each kept as its first point, 4.5 m below a floor of 800 points
  // that the target holds too: no kept point has a target point within 1 m, all the others do.
  PointCloud floor, source;
  for (int i = 0; i < 8; ++i) source.push_back(Eigen::Vector3f(10.0f * i + 5.0f, 5.0f, 0.5f));
  for (int i = 0; i < 80; ++i) {
    for (int j = 0; j < 10; ++j) floor.push_back(Eigen::Vector3f(i + 0.5f, j + 0.5f, 5.0f));
  }
  for (const Eigen::Vector3f& q : floor.xyz) source.push_back(q);
  for (const std::string& method : registration_methods()) {
    SCOPED_TRACE(method);
    RegistrationOptions m = registration_preset(method);
    m.source_voxel_m = 10;
    expect_voxel_error(source, floor, m,
                       "source_voxel_m = 10 leaves 8 of the 808 finite source points, of which 0 "
                       "have a target point within the correspondence distance (1 m) in "
                       "iteration 0, where 800 of all the points do (need at least 6)");
    m.source_voxel_m = 0;
    EXPECT_NO_THROW(register_clouds(source, floor, m));
  }

  // Too far apart for any point: the correspondence error, not the voxels'.
  geom::Pose far = geom::Pose::Identity();
  far.translation() = Eigen::Vector3d(100, 0, 0);
  try {
    register_clouds(p.source, p.target, registration_preset("plane-icp"), far);
    ADD_FAILURE() << "no exception";
  } catch (const RegistrationOptionError& e) {
    EXPECT_EQ(e.option(), "max_correspondence_distance_m") << e.what();
    EXPECT_EQ(e.message().rfind("max_correspondence_distance_m = 1 m leaves only 0 of ", 0), 0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("give a closer initial guess or a larger distance"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sb::est
