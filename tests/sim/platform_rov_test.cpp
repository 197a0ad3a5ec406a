#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/error.hpp"
#include "sim/platform/inspection_path.hpp"
#include "sim/platform/rov.hpp"

namespace sb::sim {
namespace {

using ::testing::HasSubstr;

InspectionPathParams orbit_path() {
  InspectionPathParams p;
  p.kind = InspectionKind::Orbit;
  p.orbit_centre_m = Eigen::Vector2d(1.0, 2.0);
  p.orbit_radius_m = 3.0;
  p.depth_m = 2.0;
  p.orbit_angular_speed_rad_s = geom::deg2rad(6.0);
  return p;
}

InspectionPathParams hover_path() {
  InspectionPathParams p;
  p.kind = InspectionKind::Hover;
  p.hover_point_m = Eigen::Vector2d(0.0, -3.0);
  p.hover_heading_rad = geom::deg2rad(90.0);
  p.depth_m = 2.0;
  return p;
}

double yaw_of(const geom::Pose& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); }

double wrap_pi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

TEST(SimPlatformRov, OrbitInACurrentKeepsRadiusDepthAndFacesTheCentre) {
  const InspectionPathParams path = orbit_path();
  RovSpec spec;
  spec.current.speed_mps = 0.1;  // across the orbit: the vehicle flies with and against it
  spec.current.variation_mps = 0.03;
  spec.current.variation_time_constant_s = 20.0;
  const RovRun run = simulate_rov(spec, path, 70.0, 20.0, RandomStream(1));
  ASSERT_EQ(run.truth.size(), 70u * 20u + 1u);
  double radial_sq = 0.0, track_sq = 0.0, max_depth = 0.0, max_facing = 0.0, max_tilt = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    if (run.truth.stamps_s[i] < 20.0) continue;  // settled after the start from rest
    const Eigen::Vector3d p = run.truth.poses[i].translation();
    const Eigen::Vector2d to_centre = path.orbit_centre_m - p.head<2>();
    radial_sq += std::pow(to_centre.norm() - 3.0, 2);
    track_sq += (p - run.reference.poses[i].translation()).squaredNorm();
    max_depth = std::max(max_depth, std::abs(p.z() + 2.0));
    const double facing =
        wrap_pi(std::atan2(to_centre.y(), to_centre.x()) - yaw_of(run.truth.poses[i]));
    max_facing = std::max(max_facing, std::abs(facing));
    const Eigen::Vector3d rpy = geom::euler_rpy(run.truth.poses[i].linear());
    max_tilt = std::max({max_tilt, std::abs(rpy.x()), std::abs(rpy.y())});
    ++n;
  }
  const double radial_rms = std::sqrt(radial_sq / n), track_rms = std::sqrt(track_sq / n);
  std::printf(
      "orbit: radial rms %.4f m, along-path rms %.4f m, depth max %.4f m, facing max %.3f "
      "deg, tilt max %.3f deg\n",
      radial_rms, track_rms, max_depth, geom::rad2deg(max_facing), geom::rad2deg(max_tilt));
  EXPECT_LT(radial_rms, 0.05);
  EXPECT_LT(track_rms, 0.2);
  EXPECT_LT(max_depth, 0.02);
  EXPECT_LT(geom::rad2deg(max_facing), 2.0);
  EXPECT_LT(geom::rad2deg(max_tilt), 3.0);  // the buoyancy moment keeps it near level
}

TEST(SimPlatformRov, HoverInStillWaterHoldsToCentimetres) {
  const InspectionPathParams path = hover_path();
  const RovRun run = simulate_rov(RovSpec{}, path, 30.0, 10.0, RandomStream(1));
  double max_dev = 0.0, max_yaw = 0.0;
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    const Eigen::Vector3d d = run.truth.poses[i].translation() - Eigen::Vector3d(0.0, -3.0, -2.0);
    max_dev = std::max(max_dev, d.norm());
    max_yaw = std::max(max_yaw, std::abs(wrap_pi(yaw_of(run.truth.poses[i]) - geom::kPi / 2)));
  }
  std::printf("hover, still water: max deviation %.5f m, max yaw error %.4f deg\n", max_dev,
              geom::rad2deg(max_yaw));
  EXPECT_LT(max_dev, 0.01);
  EXPECT_LT(geom::rad2deg(max_yaw), 0.5);
}

TEST(SimPlatformRov, HoverInCurrentDriftsAndTheControllerBoundsIt) {
  RovSpec spec;
  spec.current.speed_mps = 0.15;
  spec.current.direction_rad = geom::deg2rad(30.0);
  spec.current.variation_mps = 0.05;
  spec.current.variation_time_constant_s = 20.0;
  const RovRun run = simulate_rov(spec, hover_path(), 90.0, 10.0, RandomStream(3));
  double max_dev = 0.0, late_dev = 0.0, max_depth = 0.0, mean_current = 0.0;
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    const Eigen::Vector3d p = run.truth.poses[i].translation();
    const double dev = (p.head<2>() - Eigen::Vector2d(0.0, -3.0)).norm();
    max_dev = std::max(max_dev, dev);
    if (run.truth.stamps_s[i] > 45.0) late_dev = std::max(late_dev, dev);
    max_depth = std::max(max_depth, std::abs(p.z() + 2.0));
    mean_current += run.current_mps[i].head<2>().norm() / static_cast<double>(run.truth.size());
  }
  std::printf("hover, current %.3f m/s mean: max drift %.4f m, after 45 s %.4f m, depth %.4f m\n",
              mean_current, max_dev, late_dev, max_depth);
  EXPECT_GT(max_dev, 0.03);    // the current pushes it off the point
  EXPECT_LT(max_dev, 0.5);     // and the controller brings it back
  EXPECT_GT(late_dev, 0.002);  // the slowly varying part keeps it moving
  EXPECT_LT(late_dev, max_dev);
  EXPECT_LT(max_depth, 0.02);
  EXPECT_GT(mean_current, 0.05);
}

TEST(SimPlatformRov, WithThrustersOffItRisesAtTheTerminalSpeedOfTheDragModel) {
  RovSpec spec;
  spec.controller.enabled = false;
  InspectionPathParams path = hover_path();
  path.depth_m = 20.0;
  const RovRun run = simulate_rov(spec, path, 20.0, 10.0, RandomStream(1));
  // Net buoyancy F = 2 N against heave drag 5.18 w + 36.99 w^2:
  // w = (-5.18 + sqrt(5.18^2 + 4 * 36.99 * 2)) / (2 * 36.99) = 0.17282 m/s.
  const double d1 = spec.linear_drag_n_per_mps.z(), d2 = spec.quadratic_drag_n_per_mps2.z();
  const double expected = (-d1 + std::sqrt(d1 * d1 + 4.0 * d2 * spec.net_buoyancy_n)) / (2.0 * d2);
  EXPECT_NEAR(expected, 0.17282, 1e-4);
  const double rise =
      (run.truth.poses.back().translation().z() - run.truth.at(15.0).translation().z()) / 5.0;
  std::printf("terminal rise speed %.5f m/s, drag model %.5f m/s\n", rise, expected);
  EXPECT_NEAR(rise, expected, 0.005 * expected);
  EXPECT_LT((run.truth.poses.back().translation().head<2>() - Eigen::Vector2d(0.0, -3.0)).norm(),
            1e-4);  // no current: straight up
  EXPECT_LT(geom::rotation_angle(run.truth.poses.back().linear() *
                                 run.truth.poses.front().linear().transpose()),
            1e-4);
}

TEST(SimPlatformRov, WithThrustersOffItSurfacesAndFloats) {
  RovSpec spec;
  spec.controller.enabled = false;
  const RovRun run = simulate_rov(spec, hover_path(), 60.0, 10.0, RandomStream(1));
  // Floating when the submerged fraction f of the hull height carries the weight: f = W / B.
  const double weight = spec.mass_kg * spec.gravity_mps2, h = spec.hull_size_m.z();
  const double f = weight / (weight + spec.net_buoyancy_n);
  const double expected_z = 0.0 + 0.5 * h - f * h;  // surface_z_m = 0: CG 0.1225 m below
  const double z = run.truth.poses.back().translation().z();
  std::printf("floating: CG z %.5f m, expected %.5f m\n", z, expected_z);
  EXPECT_NEAR(expected_z, -0.1225, 1e-4);
  EXPECT_NEAR(z, expected_z, 0.005);
  EXPECT_NEAR(run.truth.at(59.0).translation().z(), z, 0.005);
}

TEST(SimPlatformRov, SonarTrajectoryIsTheBodyTrajectoryTimesTheMount) {
  const RovRun run = simulate_rov(RovSpec{}, orbit_path(), 5.0, 10.0, RandomStream(1));
  const geom::Pose mount = sonar_mount_pose(RovSpec{}.sonar_offset_m, geom::deg2rad(10.0));
  const Trajectory sonar = mounted_trajectory(run.truth, mount);
  ASSERT_EQ(sonar.size(), run.truth.size());
  for (std::size_t i = 0; i < sonar.size(); ++i) {
    EXPECT_EQ(sonar.stamps_s[i], run.truth.stamps_s[i]);
    const Eigen::Vector3d boresight = sonar.poses[i].linear().col(0);
    const Eigen::Vector3d expected =
        run.truth.poses[i].linear() *
        Eigen::Vector3d(std::cos(geom::deg2rad(10.0)), 0.0, -std::sin(geom::deg2rad(10.0)));
    EXPECT_NEAR((boresight - expected).norm(), 0.0, 1e-9);
    EXPECT_NEAR(
        (sonar.poses[i].translation() - run.truth.poses[i] * RovSpec{}.sonar_offset_m).norm(), 0.0,
        1e-9);
  }
}

TEST(SimPlatformRov, SchemaReadsTheRovBlock) {
  scenario::Section root;
  add_rov_schema(root.add_section("rov", "vehicle"));
  const auto resolve_rov = [&](const std::string& yaml) {
    return rov_spec(scenario::validate(scenario::parse_yaml(yaml, "rov.yaml"), root).at("rov"));
  };
  const RovSpec s = resolve_rov(
      "rov:\n  mass_kg: 12\n  sonar_offset_m: [0.2, 0, -0.15]\n"
      "  current: {speed_mps: 0.2, direction_deg: 90}\n  control: {enabled: false}\n");
  EXPECT_DOUBLE_EQ(s.mass_kg, 12.0);
  EXPECT_EQ(s.sonar_offset_m, Eigen::Vector3d(0.2, 0.0, -0.15));
  EXPECT_DOUBLE_EQ(s.current.speed_mps, 0.2);
  EXPECT_NEAR(s.current.direction_rad, geom::kPi / 2, 1e-15);
  EXPECT_FALSE(s.controller.enabled);
  EXPECT_DOUBLE_EQ(s.net_buoyancy_n, RovSpec{}.net_buoyancy_n);
  try {
    resolve_rov("rov:\n  current:\n    speed_mps: -0.1\n");
    ADD_FAILURE() << "negative current accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rov.yaml:3:16"));
    EXPECT_THAT(e.what(), HasSubstr("speed_mps"));
  }
  try {
    resolve_rov("rov:\n  mas_kg: 12\n");
    ADD_FAILURE() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rov.yaml:2:3"));
    EXPECT_THAT(e.what(), HasSubstr("mass_kg"));
  }
}

TEST(SimPlatformRov, SameSeedGivesTheSameBytes) {
  RovSpec spec;
  spec.current.speed_mps = 0.1;
  spec.current.variation_mps = 0.1;
  spec.current.variation_time_constant_s = 5.0;
  const RovRun a = simulate_rov(spec, orbit_path(), 10.0, 20.0, RandomStream(11));
  const RovRun b = simulate_rov(spec, orbit_path(), 10.0, 20.0, RandomStream(11));
  const RovRun c = simulate_rov(spec, orbit_path(), 10.0, 20.0, RandomStream(12));
  ASSERT_EQ(a.truth.size(), b.truth.size());
  double diff_c = 0.0;
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.truth.poses[i].data(), b.truth.poses[i].data(), 16 * sizeof(double)),
              0);
    diff_c =
        std::max(diff_c, (a.truth.poses[i].translation() - c.truth.poses[i].translation()).norm());
  }
  EXPECT_GT(diff_c, 1e-3);  // another seed, another current
}

TEST(SimPlatformRov, RejectsBadSpecs) {
  EXPECT_THROW(simulate_rov(RovSpec{}, hover_path(), 0.0, 10.0, RandomStream(1)),
               std::invalid_argument);
  RovSpec two;
  two.horizontal_thrusters.resize(2);  // two forward thrusters cannot sway
  EXPECT_THROW(simulate_rov(two, hover_path(), 1.0, 10.0, RandomStream(1)), std::invalid_argument);
  RovSpec light;
  light.mass_kg = 0.0;
  EXPECT_THROW(simulate_rov(light, hover_path(), 1.0, 10.0, RandomStream(1)),
               std::invalid_argument);
}

TEST(SimPlatformRov, SonarMountLooksForwardAndDown) {
  const double tilt = geom::deg2rad(10.0);
  const geom::Pose mount = sonar_mount_pose(Eigen::Vector3d(0.3, 0.0, -0.1), tilt);
  const Eigen::Matrix3d& R = mount.linear();
  EXPECT_NEAR(
      (R * Eigen::Vector3d::UnitX() - Eigen::Vector3d(std::cos(tilt), 0.0, -std::sin(tilt))).norm(),
      0.0, 1e-12);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitY() - Eigen::Vector3d(0.0, -1.0, 0.0)).norm(), 0.0,
              1e-12);  // starboard
  EXPECT_NEAR(
      (R * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(-std::sin(tilt), 0.0, -std::cos(tilt)))
          .norm(),
      0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // A point straight ahead of the body at the sonar's height sits above the boresight: negative
  // elevation asin(Z / r) = -tilt in the sonar frame.
  const Eigen::Vector3d p = geom::inverse(mount) * Eigen::Vector3d(5.3, 0.0, -0.1);
  EXPECT_NEAR(std::asin(p.z() / p.norm()), -tilt, 1e-12);
  EXPECT_NEAR(std::atan2(p.y(), p.x()), 0.0, 1e-12);
  // A point to port has negative bearing.
  const Eigen::Vector3d q = geom::inverse(mount) * Eigen::Vector3d(5.3, 1.0, -0.1);
  EXPECT_LT(std::atan2(q.y(), q.x()), 0.0);
}

TEST(SimPlatformInspection, ReferencePosesFollowTheGeometry) {
  const InspectionPathParams orbit = orbit_path();
  for (double t : {0.0, 7.0, 31.0}) {
    const geom::Pose p = inspection_reference(orbit, t);
    const Eigen::Vector2d to_centre = orbit.orbit_centre_m - p.translation().head<2>();
    EXPECT_NEAR(to_centre.norm(), 3.0, 1e-12);
    EXPECT_NEAR(wrap_pi(std::atan2(to_centre.y(), to_centre.x()) - yaw_of(p)), 0.0, 1e-12);
    EXPECT_NEAR(p.translation().z(), -2.0, 1e-12);
  }
  // Starts south of the centre and turns counter-clockwise: 15 s at 6 deg/s is 90 deg.
  EXPECT_NEAR(
      (inspection_reference(orbit, 15.0).translation().head<2>() - Eigen::Vector2d(4.0, 2.0))
          .norm(),
      0.0, 1e-12);
  EXPECT_NEAR(inspection_duration_s(orbit), 60.0, 1e-9);

  InspectionPathParams pass;
  pass.kind = InspectionKind::Pass;
  pass.pass_start_m = Eigen::Vector2d(-5.0, -3.0);
  pass.pass_end_m = Eigen::Vector2d(5.0, -3.0);
  pass.pass_speed_mps = 0.25;
  EXPECT_NEAR(inspection_duration_s(pass), 40.0, 1e-12);
  EXPECT_NEAR(inspection_reference(pass, 20.0).translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(inspection_reference(pass, 99.0).translation().x(), 5.0, 1e-12);  // holds at B
  EXPECT_NEAR(yaw_of(inspection_reference(pass, 5.0)), 0.0, 1e-12);
  pass.pass_facing = PassFacing::Target;
  pass.pass_target_m = Eigen::Vector2d(0.0, 0.0);
  EXPECT_NEAR(yaw_of(inspection_reference(pass, 20.0)), geom::kPi / 2, 1e-12);
  EXPECT_NEAR(yaw_of(inspection_reference(pass, 0.0)), std::atan2(3.0, 5.0), 1e-12);

  pass.pass_end_m = pass.pass_start_m;
  EXPECT_THROW(inspection_reference(pass, 1.0), std::invalid_argument);
}

TEST(SimPlatformInspection, PassFlownByTheRovTracksTheLine) {
  InspectionPathParams pass;
  pass.kind = InspectionKind::Pass;
  pass.pass_facing = PassFacing::Target;
  const RovRun run = simulate_rov(RovSpec{}, pass, 45.0, 10.0, RandomStream(1));
  double max_cross = 0.0;
  for (const auto& p : run.truth.poses)
    max_cross = std::max(max_cross, std::abs(p.translation().y() + 3.0));
  std::printf("pass: max cross-track %.4f m, end %.4f m from B\n", max_cross,
              (run.truth.poses.back().translation().head<2>() - pass.pass_end_m).norm());
  EXPECT_LT(max_cross, 0.05);
  EXPECT_LT((run.truth.poses.back().translation().head<2>() - pass.pass_end_m).norm(), 0.05);
}

TEST(SimPlatformInspection, OrbitWithABobChangesDepthAndTheRovFollows) {
  InspectionPathParams orbit;
  orbit.kind = InspectionKind::Orbit;
  orbit.depth_m = 2.0;
  orbit.depth_amplitude_m = 0.5;
  orbit.depth_period_s = 20.0;
  // z = -(2 + 0.5 sin(2 pi t / 20)): deepest a quarter period in, back at the mean at half.
  EXPECT_NEAR(inspection_reference(orbit, 5.0).translation().z(), -2.5, 1e-12);
  EXPECT_NEAR(inspection_reference(orbit, 10.0).translation().z(), -2.0, 1e-12);
  EXPECT_NEAR(inspection_reference(orbit, 15.0).translation().z(), -1.5, 1e-12);
  const RovRun run = simulate_rov(RovSpec{}, orbit, 40.0, 10.0, RandomStream(2));
  double max_dz = 0.0;
  for (std::size_t k = 100; k < run.truth.size(); ++k) {
    max_dz = std::max(max_dz, std::abs(run.truth.poses[k].translation().z() -
                                       run.reference.poses[k].translation().z()));
  }
  EXPECT_LT(max_dz, 0.05);
  orbit.depth_period_s = 0.0;
  EXPECT_THROW(inspection_reference(orbit, 1.0), std::invalid_argument);
}

scenario::Value resolve(const std::string& yaml) {
  scenario::Section root;
  add_inspection_schema(root.add_section("inspection", "inspection path"));
  return scenario::validate(scenario::parse_yaml(yaml, "test.yaml"), root).at("inspection");
}

std::string error_of(const std::string& yaml) {
  try {
    inspection_params(resolve(yaml));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SimPlatformInspection, SchemaReadsUnitsAndDefaults) {
  const InspectionPathParams p = inspection_params(resolve(R"(inspection:
  kind: orbit
  depth_m: 3.5
  orbit: {centre_m: [2, -1], radius_m: 4, angular_speed_deg_s: -3, start_angle_deg: 180}
)"));
  EXPECT_EQ(p.kind, InspectionKind::Orbit);
  EXPECT_DOUBLE_EQ(p.depth_m, 3.5);
  EXPECT_DOUBLE_EQ(inspection_height_m(p), -3.5);
  EXPECT_EQ(p.orbit_centre_m, Eigen::Vector2d(2.0, -1.0));
  EXPECT_DOUBLE_EQ(p.orbit_radius_m, 4.0);
  EXPECT_NEAR(p.orbit_angular_speed_rad_s, -geom::kPi / 60.0, 1e-15);
  EXPECT_NEAR(p.orbit_start_angle_rad, geom::kPi, 1e-15);
  const InspectionPathParams d = inspection_params(resolve("inspection: {kind: hover}\n"));
  EXPECT_EQ(d.kind, InspectionKind::Hover);
  EXPECT_EQ(d.hover_point_m, Eigen::Vector2d(0.0, -3.0));
  EXPECT_NEAR(d.hover_heading_rad, geom::kPi / 2, 1e-15);
}

TEST(SimPlatformInspection, SchemaRejectsBadValuesWithTheirLocation) {
  std::string msg = error_of("inspection:\n  kind: orbit\n  orbit: {radius_m: -1}\n");
  EXPECT_THAT(msg, HasSubstr("test.yaml:3:21"));
  EXPECT_THAT(msg, HasSubstr("radius_m"));
  msg = error_of("inspection:\n  kind: orbitt\n");
  EXPECT_THAT(msg, HasSubstr("test.yaml:2:9"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'orbit'"));
  msg = error_of("inspection:\n  hover:\n    point_m: [1, 2, 3]\n");
  EXPECT_THAT(msg, HasSubstr("test.yaml:3:14"));
  EXPECT_THAT(msg, HasSubstr("'inspection.hover.point_m' must be a list of 2 numbers, got 3"));
  msg = error_of("inspection:\n  kind: pass\n  pass:\n    start_m: [1, 1]\n    end_m: [1, 1]\n");
  EXPECT_THAT(msg, HasSubstr("test.yaml:5:12"));
  EXPECT_THAT(msg, HasSubstr("coincides with start_m"));
  msg = error_of(
      "inspection:\n  kind: pass\n  pass: {start_m: [-5, 0], end_m: [5, 0], facing: target, "
      "target_m: [1, 0.05]}\n");
  EXPECT_THAT(msg, HasSubstr("test.yaml:3:"));
  EXPECT_THAT(msg, HasSubstr("lies on the pass"));
  msg = error_of("inspection:\n  depth_m: 2\n  pass: {speed_mps: 0}\n");
  EXPECT_THAT(msg, HasSubstr("test.yaml:3:21"));
  EXPECT_THAT(msg, HasSubstr("speed_mps"));
}

}  // namespace
}  // namespace sb::sim
