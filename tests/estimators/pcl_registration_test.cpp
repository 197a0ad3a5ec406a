#include "estimators/lidar/pcl_registration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/geometry/se3.hpp"
#include "core/io/kitti.hpp"
#include "core/io/pcd.hpp"
#include "core/metrics/pose_error.hpp"
#include "core/random/stream.hpp"
#include "estimators/lidar/filters.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::est {
namespace {

geom::Pose make_pose(const Eigen::Vector3d& t,
                     const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  geom::Pose T = geom::Pose::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

PointCloud transformed(const PointCloud& c, const geom::Pose& T) {
  PointCloud out = c;
  for (auto& p : out.xyz) p = (T * p.cast<double>()).cast<float>();
  return out;
}

// Three walls, a floor and a sphere (about 3000 points): every direction is constrained.
PointCloud synthetic_scene() {
  RandomStream rng(11);
  PointCloud c;
  auto u = [&](double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); };
  for (int i = 0; i < 600; ++i) c.push_back({u(-4, 4), u(-4, 4), -1.5f});    // floor
  for (int i = 0; i < 500; ++i) c.push_back({4.0f, u(-4, 4), u(-1.5, 1)});   // wall x
  for (int i = 0; i < 500; ++i) c.push_back({u(-4, 4), 4.0f, u(-1.5, 1)});   // wall y
  for (int i = 0; i < 400; ++i) c.push_back({u(-4, 0), -3.0f, u(-1.5, 0)});  // low wall
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector3f d(u(-1, 1), u(-1, 1), u(-1, 1));
    if (d.norm() < 1e-3f) continue;
    c.push_back(Eigen::Vector3f(1.0f, 0.5f, 0.0f) + 0.8f * d.normalized());
  }
  return c;
}

TEST(EstimatorsPclRegistration, MethodNames) {
  EXPECT_EQ(pcl_registration_methods(), (std::vector<std::string>{"pcl-icp", "pcl-gicp"}));
}

// PCL's own regression oracle (test/registration/test_registration.cpp, TEST(PCL,
// IterativeClosestPoint)), as recorded in pcl_bunny/SOURCE.txt.
TEST(EstimatorsPclRegistration, PclIcpReproducesThePclBunnyOracle) {
  const auto dir = test::real_data_dir() / "pcl_bunny";
  const PointCloud source = io::read_pcd(dir / "bun0.pcd");
  const PointCloud target = io::read_pcd(dir / "bun4.pcd");
  ASSERT_EQ(source.size(), 397u);
  ASSERT_EQ(target.size(), 361u);
  PclRegistrationOptions options;
  options.max_correspondence_m = 0.05;
  options.max_iterations = 50;
  const PclRegistrationResult r = register_with_pcl("pcl-icp", source, target, options);
  const Eigen::Matrix4d T = r.transform.matrix();
  const double oracle[3][4] = {{0.8806, 0.0365, -0.4724, 0.03453},
                               {-0.02354, 0.9992, 0.03326, -0.001519},
                               {0.4732, -0.01817, 0.8808, 0.04116}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(T(i, j), oracle[i][j], (i == 0 && j == 1) ? 1e-2 : 1e-3) << i << "," << j;
    }
  }
  std::printf("[bunny] pcl-icp: %d iterations, converged %d, fitness %.3e m^2\n", r.iterations,
              int(r.converged), r.fitness);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.iterations, 50);
  EXPECT_GT(r.fitness, 0.0);
  EXPECT_LT(r.fitness, 0.05 * 0.05);
}

TEST(EstimatorsPclRegistration, BothMethodsRecoverASyntheticTransform) {
  const PointCloud target = synthetic_scene();
  // p_target = T p_source, so the source is the target moved by T^-1.
  const geom::Pose T =
      make_pose({0.25, -0.15, 0.05},
                geom::from_euler_rpy(geom::deg2rad(1.0), geom::deg2rad(-2.0), geom::deg2rad(6.0)));
  const PointCloud source = transformed(target, geom::inverse(T));
  for (const std::string method : {"pcl-icp", "pcl-gicp"}) {
    const PclRegistrationResult r = register_with_pcl(method, source, target, {});
    const metrics::PoseError e = metrics::pose_error(r.transform, T);
    EXPECT_LT(e.translation_m, 1e-3) << method;
    EXPECT_LT(e.rotation_deg, 0.01) << method;
    EXPECT_TRUE(r.converged) << method << " after " << r.iterations;
    EXPECT_LT(r.fitness, 1e-6) << method;
    std::printf("[synthetic] %s: %.2e m, %.2e deg, %d iterations, %.3f s\n", method.c_str(),
                e.translation_m, e.rotation_deg, r.iterations, r.time_s);
  }
}

TEST(EstimatorsPclRegistration, InitialGuessIsComposedIn) {
  const PointCloud target = synthetic_scene();
  const geom::Pose T = make_pose({1.5, 0.0, 0.0});
  const PointCloud source = transformed(target, geom::inverse(T));
  PclRegistrationOptions options;
  options.max_correspondence_m = 0.3;  // too short to find 1.5 m without the guess
  const geom::Pose guess = make_pose({1.45, 0.03, 0.0});
  const PclRegistrationResult r = register_with_pcl("pcl-icp", source, target, options, guess);
  EXPECT_LT(metrics::pose_error(r.transform, T).translation_m, 1e-3);
}

TEST(EstimatorsPclRegistration, TheIterationCapIsNotConvergence) {
  const PointCloud target = synthetic_scene();
  const geom::Pose T = make_pose({0.3, 0.0, 0.0}, geom::from_euler_rpy(0.0, 0.0, 0.1));
  const PointCloud source = transformed(target, geom::inverse(T));
  PclRegistrationOptions options;
  options.max_iterations = 1;
  for (const std::string method : {"pcl-icp", "pcl-gicp"}) {
    const PclRegistrationResult r = register_with_pcl(method, source, target, options);
    EXPECT_EQ(r.iterations, 1) << method;
    EXPECT_FALSE(r.converged) << method;  // PCL's own flag says true here
  }
}

TEST(EstimatorsPclRegistration, NonFinitePointsAreDroppedBeforePcl) {
  const PointCloud target = synthetic_scene();
  const geom::Pose T = make_pose({0.1, 0.05, 0.0});
  const PointCloud source = transformed(target, geom::inverse(T));
  PointCloud dirty_source = source, dirty_target = target;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  dirty_source.push_back({nan, 0.0f, 0.0f});
  dirty_target.push_back({0.0f, std::numeric_limits<float>::infinity(), 0.0f});
  for (const std::string method : {"pcl-icp", "pcl-gicp"}) {
    const auto clean = register_with_pcl(method, source, target, {});
    const auto dirty = register_with_pcl(method, dirty_source, dirty_target, {});
    EXPECT_TRUE(dirty.transform.matrix().allFinite()) << method;
    EXPECT_EQ(dirty.transform.matrix(), clean.transform.matrix()) << method;
    EXPECT_EQ(dirty.iterations, clean.iterations) << method;
  }
}

TEST(EstimatorsPclRegistration, BadInputsThrow) {
  const PointCloud cloud = synthetic_scene();
  try {
    register_with_pcl("icp", cloud, cloud, {});
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'icp'"), std::string::npos) << what;
    EXPECT_NE(what.find("pcl-icp, pcl-gicp"), std::string::npos) << what;
  }
  PointCloud few;
  for (int i = 0; i < 19; ++i) few.push_back({float(i), float(i % 3), float(i % 5)});
  few.push_back({std::nanf(""), 0.0f, 0.0f});  // 20 points, 19 finite
  EXPECT_THROW(register_with_pcl("pcl-icp", few, cloud, {}), std::invalid_argument);
  EXPECT_THROW(register_with_pcl("pcl-gicp", cloud, few, {}), std::invalid_argument);
  EXPECT_THROW(register_with_pcl("pcl-icp", PointCloud{}, cloud, {}), std::invalid_argument);

  PclRegistrationOptions o;
  o.max_correspondence_m = 0.0;
  EXPECT_THROW(register_with_pcl("pcl-icp", cloud, cloud, o), std::invalid_argument);
  o = {};
  o.max_iterations = 0;
  EXPECT_THROW(register_with_pcl("pcl-gicp", cloud, cloud, o), std::invalid_argument);
  o = {};
  o.transformation_epsilon = -1.0;
  EXPECT_THROW(register_with_pcl("pcl-icp", cloud, cloud, o), std::invalid_argument);
  o = {};
  o.threads = -2;
  EXPECT_THROW(register_with_pcl("pcl-icp", cloud, cloud, o), std::invalid_argument);
  geom::Pose bad_guess = geom::Pose::Identity();
  bad_guess.translation().x() = std::nan("");
  EXPECT_THROW(register_with_pcl("pcl-icp", cloud, cloud, {}, bad_guess), std::invalid_argument);
}

// T_01 from gt_relative_velo.txt: maps points of scan 1 into scan 0.
geom::Pose kitti_gt_01() {
  const auto path = test::real_data_dir() / "kitti_seq07" / "gt_relative_velo.txt";
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string i, j;
    if (!(s >> i >> j) || i != "000000" || j != "000001") continue;
    double m[12];
    for (double& v : m) s >> v;
    if (!s) break;
    geom::Pose T = geom::from_3x4(m);
    T.linear() = geom::orthonormalize(T.linear());
    return T;
  }
  ADD_FAILURE() << "no line '000000 000001' in " << path;
  return geom::Pose::Identity();
}

// Real KITTI seq 07 scans 1 onto 0 after a 0.5 m voxel grid (about 7.5k points each), identity
// guess, default options. Measured: pcl-gicp 0.51 cm / 0.0094 deg (3 iterations), pcl-icp
// 2.12 cm / 0.0285 deg (9 iterations); see the printed lines.
TEST(EstimatorsPclRegistration, KittiPairWithinAFewCentimetres) {
  const auto dir = test::real_data_dir() / "kitti_seq07";
  VoxelOptions voxel;
  voxel.leaf_m = 0.5;
  const PointCloud scan0 = voxel_grid(io::read_kitti_scan(dir / "0000000000.bin"), voxel).cloud;
  const PointCloud scan1 = voxel_grid(io::read_kitti_scan(dir / "0000000001.bin"), voxel).cloud;
  const geom::Pose gt = kitti_gt_01();
  for (const std::string method : {"pcl-icp", "pcl-gicp"}) {
    const PclRegistrationResult r = register_with_pcl(method, scan1, scan0, {});
    const metrics::PoseError e = metrics::pose_error(r.transform, gt);
    std::printf("[kitti 1->0, %zu/%zu pts] %s: %.2f cm, %.4f deg, %d iterations, %.3f s\n",
                scan1.size(), scan0.size(), method.c_str(), 100.0 * e.translation_m, e.rotation_deg,
                r.iterations, r.time_s);
    if (method == "pcl-gicp") {
      EXPECT_LT(e.translation_m, 0.03);
      EXPECT_LT(e.rotation_deg, 0.1);
    } else {
      EXPECT_LT(e.translation_m, 0.06);
      EXPECT_LT(e.rotation_deg, 0.2);
    }
  }
}

}  // namespace
}  // namespace sb::est
