#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/geometry/sonar_polar.hpp"
#include "sim/sonar/frame_truth.hpp"
#include "sim/world/shapes.hpp"
#include "sim/world/underwater.hpp"

namespace sb::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A synthetic ping: `beams` bearings evenly over +-30 deg, `bins` ranges from 0.5 m in 5 cm
// steps, every pixel `background`.
SonarPing flat_ping(int beams = 64, int bins = 200, float background = 20.0f) {
  SonarPing ping;
  ping.intensity = SonarPing::Image::Constant(bins, beams, background);
  for (int b = 0; b < beams; ++b) {
    ping.bearings_rad.push_back(static_cast<float>((-30.0 + 60.0 * b / (beams - 1)) * kPi / 180.0));
  }
  for (int r = 0; r < bins; ++r) ping.ranges_m.push_back(0.5f + 0.05f * static_cast<float>(r));
  return ping;
}

// The sonar at `position`, looking east and pitched down by `tilt_rad`: sonar x forward, y
// starboard (south), z down. In FRD a positive pitch raises the nose, so the tilt is negative.
geom::Pose looking_east(const Eigen::Vector3d& position, double tilt_rad = 0.0) {
  Eigen::Matrix3d frd;  // columns: sonar axes in the world, level
  frd << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  geom::Pose pose = geom::Pose::Identity();
  pose.linear() = frd * Eigen::AngleAxisd(-tilt_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = position;
  return pose;
}

// A 0.2 m thick wall, 2 x 2 m, whose front face is at x = 2.9 m.
World wall_world() {
  World world;
  world.add_static(box_at({3.0f, 0.0f, 0.0f}, {0.2f, 2.0f, 2.0f}), geom::Pose::Identity(),
                   {"wall", ObjectClass::kWall, Material{0.5f, 0.1f}});
  world.prepare(0.0, 0.1);
  return world;
}

// Sets the pixel of a world point (seen from `pose`) plus (d_beam, d_bin) to `value`.
void paint(SonarPing& ping, const geom::Pose& pose, const Eigen::Vector3d& world_m, float value,
           int d_beam = 0, int d_bin = 0) {
  const geom::SonarPolar p = geom::sonar_polar(pose.inverse() * world_m);
  const int beam = static_cast<int>(std::lround(geom::beam_of_bearing(ping, p.bearing_rad)));
  const int bin = static_cast<int>(std::lround(geom::bin_of_range(ping, p.range_m)));
  ping.intensity(bin + d_bin, beam + d_beam) = value;
}

TEST(SonarTruth, PolarCoordinatesAndTheFieldOfView) {
  const World world = wall_world();
  const geom::Pose pose = looking_east(Eigen::Vector3d::Zero());
  FrameTruthOptions o;
  o.vertical_aperture_rad = 20.0 * kPi / 180.0;
  const std::vector<Eigen::Vector3d> f = {
      {2.0, -1.0, 0.0},   // starboard, in view
      {2.0, 1.5, 0.0},    // 36.9 deg to port: outside the +-30 deg sector
      {2.0, 0.0, -1.0},   // 26.6 deg below the boresight: outside the +-10 deg aperture
      {2.0, 0.0, 0.3},    // 8.5 deg above: inside
      {0.3, 0.0, 0.0},    // nearer than the first range bin
      {11.0, 0.0, 0.0}};  // beyond the last
  SonarFrame frame;
  frame.ping = flat_ping();
  label_frame(world, f, pose, o, frame);
  ASSERT_EQ(frame.features.size(), f.size());
  EXPECT_TRUE(frame.has_truth);
  EXPECT_TRUE(frame.labelled);
  EXPECT_TRUE(frame.true_pose.isApprox(pose));
  const SonarFeatureTruth& a = frame.features[0];
  EXPECT_EQ(a.feature, 0);
  EXPECT_NEAR(a.range_m, std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(a.bearing_rad, std::atan2(1.0, 2.0), 1e-12);  // positive: starboard
  EXPECT_NEAR(a.elevation_rad, 0.0, 1e-12);
  EXPECT_NEAR(frame.features[3].elevation_rad, -std::asin(0.3 / std::sqrt(4.09)), 1e-12);
  const bool want[] = {true, false, false, true, false, false};
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_EQ(frame.features[i].in_view, want[i]) << i;

  // Tilted 15 deg down, a point 15 deg below the horizon is on the boresight, and one level
  // with the sonar is 15 deg above it: outside the aperture.
  const double tilt = 15.0 * kPi / 180.0;
  SonarFrame tilted;
  tilted.ping = flat_ping();
  label_frame(world, {{2.0, 0.0, -2.0 * std::tan(tilt)}, {2.0, 0.0, 0.0}},
              looking_east(Eigen::Vector3d::Zero(), tilt), o, tilted);
  EXPECT_NEAR(tilted.features[0].elevation_rad, 0.0, 1e-12);
  EXPECT_NEAR(tilted.features[0].bearing_rad, 0.0, 1e-12);
  EXPECT_TRUE(tilted.features[0].in_view);
  EXPECT_NEAR(tilted.features[1].elevation_rad, -tilt, 1e-12);
  EXPECT_FALSE(tilted.features[1].in_view);
}

TEST(SonarTruth, OcclusionBehindAWallNotInTheOpen) {
  const World world = wall_world();
  const geom::Pose pose = looking_east({0.0, 0.0, 0.0});
  const std::vector<Eigen::Vector3d> f = {
      {5.0, 0.0, 0.0},    // behind the wall
      {5.0, -2.5, 0.0},   // beside it, in the open
      {2.9, 0.3, 0.0},    // on its front face: the hit is the feature itself
      {2.85, 0.3, 0.0}};  // just in front of it
  SonarFrame frame;
  frame.ping = flat_ping();
  label_frame(world, f, pose, FrameTruthOptions{}, frame);
  EXPECT_TRUE(frame.features[0].occluded);
  EXPECT_FALSE(frame.features[1].occluded);
  EXPECT_FALSE(frame.features[2].occluded);
  EXPECT_FALSE(frame.features[3].occluded);
  EXPECT_TRUE(frame.features[0].in_view);
  EXPECT_FALSE(frame.features[0].visible);
}

TEST(SonarTruth, SnrIsThePeakNearTheFeatureOverTheNoiseFloor) {
  const World world = wall_world();
  const geom::Pose pose = looking_east({0.0, 0.0, 0.0});
  const std::vector<Eigen::Vector3d> f = {
      {2.0, -1.0, 0.0}, {2.0, 0.5, 0.0}, {2.5, 0.0, 0.2}, {1.5, 0.2, -0.1}};
  SonarFrame frame;
  frame.ping = flat_ping(64, 200, 20.0f);
  paint(frame.ping, pose, f[0], 200.0f, 1, -1);  // within the 2 px search window
  paint(frame.ping, pose, f[1], 200.0f, 3, 0);   // 3 px away: missed
  paint(frame.ping, pose, f[2], 45.0f);          // 25 counts = 5.88 dB: below 6 dB
  paint(frame.ping, pose, f[3], 46.0f);          // 26 counts = 6.12 dB
  FrameTruthOptions o;
  o.display_range_db = 60.0;
  label_frame(world, f, pose, o, frame);
  const double db = 60.0 / 255.0;
  EXPECT_NEAR(frame.features[0].snr_db, 180.0 * db, 1e-5);
  EXPECT_NEAR(frame.features[1].snr_db, 0.0, 1e-9);
  EXPECT_NEAR(frame.features[2].snr_db, 25.0 * db, 1e-5);
  EXPECT_NEAR(frame.features[3].snr_db, 26.0 * db, 1e-5);
  const bool visible[] = {true, false, false, true};
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_EQ(frame.features[i].visible, visible[i]) << i;
  EXPECT_EQ(frame.visible_features(), 2u);
  EXPECT_FALSE(frame.informative);

  // Two visible features are enough when the label asks for two.
  o.min_visible_features = 2;
  label_frame(world, f, pose, o, frame);
  EXPECT_TRUE(frame.informative);
  // A third bright feature makes the frame informative at the default three.
  paint(frame.ping, pose, f[2], 120.0f);
  label_frame(world, f, pose, FrameTruthOptions{}, frame);
  EXPECT_EQ(frame.visible_features(), 3u);
  EXPECT_TRUE(frame.informative);
}

TEST(SonarTruth, NoiseFloorIsTheMedianOfTheRowsAroundTheRange) {
  SonarPing ping = flat_ping(10, 100, 0.0f);
  for (int r = 0; r < 100; ++r) {
    for (int b = 0; b < 10; ++b) ping.intensity(r, b) = static_cast<float>(r < 50 ? 10 + b : 100);
  }
  EXPECT_FLOAT_EQ(noise_floor(ping, 20, 5), 15.0f);   // rows 15..25: values 10..19
  EXPECT_FLOAT_EQ(noise_floor(ping, 80, 5), 100.0f);  // far rows
  EXPECT_FLOAT_EQ(noise_floor(ping, 0, 0), 100.0f);   // whole image: the upper median
}

TEST(SonarTruth, RejectsABrokenPingAndTakesTheSpecsNumbers) {
  const World world = wall_world();
  SonarFrame frame;
  frame.ping = flat_ping();
  frame.ping.ranges_m.pop_back();
  EXPECT_THROW(label_frame(world, {{2, 0, 0}}, looking_east({0, 0, 0}), {}, frame),
               std::invalid_argument);
  SonarSpec spec;
  spec.vertical_aperture_rad = 0.2;
  spec.max_range_m = 40.0;
  spec.display_range_db = 80.0;
  const FrameTruthOptions o = frame_truth_options(spec);
  EXPECT_DOUBLE_EQ(o.vertical_aperture_rad, 0.2);
  EXPECT_DOUBLE_EQ(o.min_range_m, spec.min_range_m);
  EXPECT_DOUBLE_EQ(o.max_range_m, 40.0);
  EXPECT_DOUBLE_EQ(o.display_range_db, 80.0);
}

// Every feature of `scene` painted bright on a dark ping, seen from `pose`, labelled.
SonarFrame bright_features(const World& world, const UnderwaterScene& scene,
                           const geom::Pose& pose) {
  SonarFrame frame;
  frame.ping = flat_ping(256, 200, 20.0f);
  for (const auto& f : scene.features) paint(frame.ping, pose, f, 200.0f);
  label_frame(world, scene.features, pose, FrameTruthOptions{}, frame);
  return frame;
}

TEST(SonarTruth, PipeTargetsSeenFromAboveAreUnoccluded) {
  for (const std::string shape : {"x", "square", "triangle", "t"}) {
    for (double leg : {0.0, 0.3}) {
      UnderwaterParams p;
      p.pool.targets = {PipeTargetParams{shape, 0.0, 0.0, 0.4, 1.0, 0.05, leg}};
      World world;
      const UnderwaterScene scene = build_underwater(p, world);
      world.prepare(0.0, 0.1);
      // 4 m west of the target, 1.5 m above the floor, the boresight on the target's centre.
      const double tilt = std::atan2(1.5, 4.0);
      const SonarFrame frame =
          bright_features(world, scene, looking_east({-4.0, 0.0, -p.pool.depth_m + 1.5}, tilt));
      for (const auto& f : frame.features) {
        EXPECT_TRUE(f.in_view) << shape << " " << scene.feature_names[f.feature];
        EXPECT_FALSE(f.occluded) << shape << " " << scene.feature_names[f.feature];
      }
      EXPECT_EQ(frame.visible_features(), scene.features.size()) << shape;
      EXPECT_TRUE(frame.informative);
    }
  }
}

TEST(SonarTruth, TheCinderBlockHidesItsFarBottomCorners) {
  UnderwaterParams p;
  p.kind = "bay";
  p.bay.slope_rad = 0.0;
  p.bay.roughness_m = 0.0;
  p.bay.block_yaw_rad = 0.0;
  p.bay.extent_m = 20.0;
  World world;
  const UnderwaterScene scene = build_underwater(p, world);
  world.prepare(0.0, 0.1);
  // 3 m west of the block and 1 m above the mud, looking at it: the near face (-x) and the top
  // face are seen; the far bottom edge lies behind the block.
  const SonarFrame frame = bright_features(
      world, scene, looking_east({-3.0, 0.0, scene.floor_z_m + 1.0}, std::atan2(1.0, 3.0)));
  // Corners: bottom_1..4 then top_1..4, counter-clockwise from (+x, +y); 1 and 4 are far.
  const bool occluded[] = {true, false, false, true, false, false, false, false};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_TRUE(frame.features[i].in_view) << scene.feature_names[i];
    EXPECT_EQ(frame.features[i].occluded, occluded[i]) << scene.feature_names[i];
  }
  EXPECT_EQ(frame.visible_features(), 6u);
  EXPECT_TRUE(frame.informative);
}

}  // namespace
}  // namespace sb::sim
