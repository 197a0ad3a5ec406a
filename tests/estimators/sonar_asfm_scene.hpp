// A synthetic ASFM scene for the sonar estimator tests and benchmarks: an ROV on an arc of an
// orbit around a ~1 m box on the floor, its forward-looking sonar tilted down at the box, noisy
// navigation and clicks.
#pragma once

#include <cmath>
#include <map>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/geometry/sonar_polar.hpp"
#include "core/random/stream.hpp"
#include "estimators/sonar/asfm.hpp"

namespace sb::test {

struct AsfmSceneOptions {
  int frames = 5;
  double arc_rad = geom::deg2rad(45.0);  // azimuth swept by the orbit, first to last frame
  double orbit_radius_m = 4.0;
  double height_m =
      1.5;  // sonar above the floor at the middle of the arc (the box stands on z = 0)
  // Depth change over the arc (the ROV rises by this much from the first to the last frame). A
  // level orbit about a vertical axis barely observes the landmarks' heights (a height change moves
  // a landmark along nearly the same elevation arc from every view); heave gives the parallax.
  double heave_m = 0.0;
  double tilt_rad = geom::deg2rad(15.0);  // boresight below the horizontal
  // Navigation drift: random walk per frame step, starting from the true first pose.
  double nav_step_sigma_m = 0.0;
  double nav_step_sigma_rad = 0.0;  // yaw
  // Click noise.
  double range_sigma_m = 0.0;
  double bearing_sigma_rad = 0.0;
};

struct AsfmScene {
  std::map<int, Eigen::Vector3d> landmarks;  // true, world
  std::vector<geom::Pose> true_poses;
  std::vector<est::AsfmFrame> frames;  // nav poses and clicks
};

// The 6 landmarks: the 4 floor corners of a 1.0 x 0.6 m box and 2 corners of its 0.4 m high top.
inline std::map<int, Eigen::Vector3d> asfm_box_landmarks() {
  return {{0, {-0.5, -0.3, 0.0}}, {1, {0.5, -0.3, 0.0}},  {2, {0.5, 0.3, 0.0}},
          {3, {-0.5, 0.3, 0.0}},  {4, {-0.5, -0.3, 0.4}}, {5, {0.5, -0.3, 0.4}}};
}

// Sonar pose (FRD sonar -> world, z up) at orbit azimuth `azimuth_rad`, looking at the origin.
inline geom::Pose asfm_orbit_pose(const AsfmSceneOptions& o, double azimuth_rad, double height_m) {
  const Eigen::Vector3d position(o.orbit_radius_m * std::cos(azimuth_rad),
                                 o.orbit_radius_m * std::sin(azimuth_rad), height_m);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d heading = Eigen::Vector3d(-position.x(), -position.y(), 0.0).normalized();
  const Eigen::Vector3d forward = std::cos(o.tilt_rad) * heading - std::sin(o.tilt_rad) * up;
  const Eigen::Vector3d starboard = heading.cross(up);
  geom::Pose pose = geom::Pose::Identity();
  pose.linear().col(0) = forward;
  pose.linear().col(1) = starboard;
  pose.linear().col(2) = forward.cross(starboard);  // down
  pose.translation() = position;
  return pose;
}

inline AsfmScene make_asfm_scene(const AsfmSceneOptions& o, RandomStream& rng) {
  AsfmScene scene;
  scene.landmarks = asfm_box_landmarks();
  Eigen::Vector3d drift_m = Eigen::Vector3d::Zero();
  double drift_yaw_rad = 0.0;
  for (int i = 0; i < o.frames; ++i) {
    const double s = o.frames > 1 ? static_cast<double>(i) / (o.frames - 1) - 0.5 : 0.0;
    const geom::Pose truth = asfm_orbit_pose(o, o.arc_rad * s, o.height_m + o.heave_m * s);
    if (i > 0) {
      for (int k = 0; k < 3; ++k) drift_m[k] += rng.normal(0.0, o.nav_step_sigma_m);
      drift_yaw_rad += rng.normal(0.0, o.nav_step_sigma_rad);
    }
    est::AsfmFrame frame;
    frame.nav_pose = truth;
    frame.nav_pose.linear() =
        Eigen::AngleAxisd(drift_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        truth.linear();
    frame.nav_pose.translation() += drift_m;
    for (const auto& [id, l] : scene.landmarks) {
      const geom::SonarPolar polar = geom::sonar_polar(truth.inverse() * l);
      SonarClick click;
      click.feature = id;
      click.range_m = polar.range_m + rng.normal(0.0, o.range_sigma_m);
      click.bearing_rad = polar.bearing_rad + rng.normal(0.0, o.bearing_sigma_rad);
      frame.clicks.push_back(click);
    }
    scene.true_poses.push_back(truth);
    scene.frames.push_back(frame);
  }
  return scene;
}

}  // namespace sb::test
