#include "sim/sonar/sonar_renderer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core/geometry/se3.hpp"
#include "core/geometry/sonar_polar.hpp"
#include "core/random/stream.hpp"
#include "sim/sonar/sonar_spec.hpp"
#include "sim/world/shapes.hpp"
#include "sim/world/world.hpp"

namespace sb::sim {
namespace {

using Image = SonarPing::Image;

ObjectInfo info(const char* name, float reflectivity, float specular) {
  return ObjectInfo{name, ObjectClass::kWall, Material{reflectivity, specular}};
}

// A narrow sonar (64 beams over 10 deg, 400 bins over 0.5..12 m) for the echo physics.
SonarSpec narrow_spec() {
  SonarSpec s;
  s.name = "narrow";
  s.beams = 64;
  s.horizontal_fov_rad = geom::deg2rad(10.0);
  s.beam_width_rad = s.horizontal_fov_rad / s.beams;
  s.vertical_aperture_rad = geom::deg2rad(20.0);
  s.range_bins = 400;
  s.min_range_m = 0.5;
  s.max_range_m = 12.0;
  s.pulse_length_s = 20e-6;  // 1.5 cm blur, under one 2.9 cm bin
  return s;
}

// Only the surface echo: no edges, multipath, noise or speckle; dense rays.
SonarRenderOptions echo_only() {
  SonarRenderOptions o;
  o.rays_across_beam = 4;
  o.rays_in_elevation = 512;
  o.elevation_span = 1.0;
  o.multipath = false;
  o.speckle = false;
  o.noise = false;
  o.edge_width_m = 0.0;
  return o;
}

// A 0.3 m x 0.3 m plate, 1 cm thick, centred at (x_m, 0, 0), turned by yaw_rad about z.
World plate_world(double x_m, double yaw_rad, const Material& material) {
  World w;
  geom::Pose p = geom::Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(x_m, 0.0, 0.0);
  w.add_static(box_at({0.005f, 0, 0}, {0.01f, 0.3f, 0.3f}), p,
               ObjectInfo{"plate", ObjectClass::kWall, material});
  w.prepare(0.0, 1.0);
  return w;
}

const geom::Pose kLookingEast = sonar_pose({0, 0, 0}, 0.0, 0.0);

double total(const Image& image) { return static_cast<double>(image.cast<double>().sum()); }

int brightest_row(const Image& image) {
  Eigen::Index row = 0;
  image.rowwise().sum().maxCoeff(&row);
  return static_cast<int>(row);
}

TEST(SimSonarRenderer, TargetAtItsRangeAndTwiceAsFarDimmerBySpreadingAndAbsorption) {
  const SonarSpec spec = narrow_spec();
  const Material lambert{0.5f, 0.0f};
  const World near = plate_world(4.0, 0.0, lambert);
  const World far = plate_world(8.0, 0.0, lambert);
  const Image e4 = SonarRenderer(near, spec, echo_only()).echo(kLookingEast, 0.0);
  const Image e8 = SonarRenderer(far, spec, echo_only()).echo(kLookingEast, 0.0);
  const double bin = spec.bin_size_m();
  EXPECT_NEAR(brightest_row(e4), (4.0 - spec.min_range_m) / bin - 0.5, 1.0);
  EXPECT_NEAR(brightest_row(e8), (8.0 - spec.min_range_m) / bin - 0.5, 1.0);
  // 40 log10(8 / 4) + 2 alpha (8 - 4) = 12.04 + 1.76 dB.
  const double expected_db = 40.0 * std::log10(2.0) + 2.0 * spec.absorption_db_per_m * 4.0;
  EXPECT_NEAR(10.0 * std::log10(total(e4) / total(e8)), expected_db, 0.3);
  // Level: mu rho dOmega_plate / r^2 with dOmega = A / r^2 (the patch fills about 0.3^2 m^2).
  const double mu = std::pow(10.0, -1.0);
  const double expected = mu * 0.5 * 0.09 / std::pow(4.0, 4) * std::pow(10.0, -0.22 * 8.0 / 10.0);
  EXPECT_NEAR(total(e4) / expected, 1.0, 0.05);
}

TEST(SimSonarRenderer, LambertFaceFollowsCosineSquaredAndSmoothFaceOnlyItsEdges) {
  const SonarSpec spec = narrow_spec();
  const double yaw = geom::deg2rad(45.0);
  // Diffuse: projected area cos(45) times Lambert cos(45): half the normal-incidence echo.
  const Material lambert{0.8f, 0.0f};
  const double d0 = total(
      SonarRenderer(plate_world(5.0, 0.0, lambert), spec, echo_only()).echo(kLookingEast, 0.0));
  const double d45 = total(
      SonarRenderer(plate_world(5.0, yaw, lambert), spec, echo_only()).echo(kLookingEast, 0.0));
  EXPECT_NEAR(d45 / d0, 0.5, 0.03);
  // Smooth (specular) face: strong at normal incidence, nothing from the face at 45 deg ...
  const Material mirror{0.8f, 1.0f};
  const World straight = plate_world(5.0, 0.0, mirror), oblique = plate_world(5.0, yaw, mirror);
  const double s0 = total(SonarRenderer(straight, spec, echo_only()).echo(kLookingEast, 0.0));
  const double s45 = total(SonarRenderer(oblique, spec, echo_only()).echo(kLookingEast, 0.0));
  EXPECT_GT(s0, 10.0 * d0);
  EXPECT_LT(s45, 1e-6 * s0);
  // ... but its edges return, and where the plate is.
  SonarRenderOptions with_edges = echo_only();
  with_edges.edge_width_m = 0.05;
  const Image edges = SonarRenderer(oblique, spec, with_edges).echo(kLookingEast, 0.0);
  EXPECT_GT(total(edges), 1e-3 * s0);
  EXPECT_GT(total(edges), 1e4 * s45);
  const double r_row = spec.min_range_m + (brightest_row(edges) + 0.5) * spec.bin_size_m();
  EXPECT_GT(r_row, 4.85);  // the plate spans 4.89..5.11 m
  EXPECT_LT(r_row, 5.15);
}

// Floor at z = -2 m under the sonar, a tall diffuse box with its face 6 m ahead.
World ghost_world(float floor_specular) {
  World w;
  const auto id = geom::Pose::Identity();
  w.add_static(box_at({0, 0, -2.25f}, {60, 60, 0.5f}), id, info("floor", 0.3f, floor_specular));
  w.add_static(box_at({6.5f, 0, 1.0f}, {1, 2, 6}), id, info("box", 0.8f, 0.0f));
  w.prepare(0.0, 1.0);
  return w;
}

SonarSpec ghost_spec() {
  SonarSpec s = narrow_spec();
  s.beams = 32;
  s.horizontal_fov_rad = geom::deg2rad(20.0);
  s.beam_width_rad = s.horizontal_fov_rad / s.beams;
  s.vertical_aperture_rad = geom::deg2rad(30.0);
  s.range_bins = 500;
  s.max_range_m = 10.0;
  return s;
}

// Echo summed over the central beams (|bearing| < 6 deg, all on the box) between two ranges.
double band(const Image& e, const SonarSpec& s, double r0_m, double r1_m) {
  double sum = 0.0;
  for (int b = 0; b < s.beams; ++b) {
    const double bearing = -0.5 * s.horizontal_fov_rad + (b + 0.5) * s.horizontal_fov_rad / s.beams;
    if (std::abs(bearing) > geom::deg2rad(6.0)) continue;
    for (int i = 0; i < s.range_bins; ++i) {
      const double r = s.min_range_m + (i + 0.5) * s.bin_size_m();
      if (r >= r0_m && r < r1_m) sum += e(i, b);
    }
  }
  return sum;
}

TEST(SimSonarRenderer, MultipathGhostBeyondTheObjectAtHalfThePathOnlyWithAMirrorFloor) {
  const SonarSpec spec = ghost_spec();
  SonarRenderOptions o = echo_only();
  o.rays_across_beam = 2;
  o.rays_in_elevation = 96;
  o.elevation_span = 2.0;  // -50 .. +10 deg with the 20 deg tilt
  o.multipath = true;
  const geom::Pose pose = sonar_pose({0, 0, 0}, 0.0, geom::deg2rad(20.0));
  const World mirror_floor = ghost_world(0.9f);
  const Image on = SonarRenderer(mirror_floor, spec, o).echo(pose, 0.0);
  o.multipath = false;
  const Image off = SonarRenderer(mirror_floor, spec, o).echo(pose, 0.0);
  const World rough_floor = ghost_world(0.0f);
  o.multipath = true;
  const Image rough = SonarRenderer(rough_floor, spec, o).echo(pose, 0.0);

  // The box face spans 6.0 m (level with the sonar) to sqrt(6^2 + 2^2) = 6.32 m (its foot). A
  // ghost from height z on the face has range (sqrt(36 + (z + 2)^2) + sqrt(36 + (z - 2)^2)) / 2:
  // 6.32 m at the foot, 8.05 m for the steepest ray (50 deg down); the floor behind the box is in
  // its shadow.
  const double direct = band(on, spec, 5.9, 6.4);
  ASSERT_GT(direct, 0.0);
  EXPECT_EQ(band(off, spec, 6.45, 10.0), 0.0);
  EXPECT_EQ(band(rough, spec, 6.45, 10.0), 0.0);
  const double ghost = band(on, spec, 6.45, 8.15);
  EXPECT_GT(ghost, 1e-3 * direct);
  EXPECT_LT(band(on, spec, 8.15, 10.0), 1e-3 * ghost);
  // Energy-weighted range of the ghost, inside the analytic interval.
  double moment = 0.0, energy = 0.0;
  for (int i = 0; i < spec.range_bins; ++i) {
    const double r = spec.min_range_m + (i + 0.5) * spec.bin_size_m();
    const double e = band(on, spec, r - 1e-6, r + 1e-6) * (r > 6.45 ? 1.0 : 0.0);
    moment += r * e;
    energy += e;
  }
  const double centroid = moment / energy;
  EXPECT_GT(centroid, 6.5);
  EXPECT_LT(centroid, 8.05);
}

// A diffuse floor 1.5 m below the sonar and a 1 m cube on it, 5 m ahead.
World shadow_world() {
  World w;
  const auto id = geom::Pose::Identity();
  w.add_static(box_at({0, 0, -1.75f}, {60, 60, 0.5f}), id, info("floor", 0.6f, 0.0f));
  w.add_static(box_at({5.5f, 0, -1.0f}, {1, 1, 1}), id, info("cube", 0.8f, 0.0f));
  w.prepare(0.0, 1.0);
  return w;
}

SonarSpec wide_spec() {
  SonarSpec s;  // the Gemini-like defaults, smaller
  s.name = "wide";
  s.beams = 96;
  s.horizontal_fov_rad = geom::deg2rad(60.0);
  s.range_bins = 300;
  s.min_range_m = 0.5;
  s.max_range_m = 12.0;
  s.gain_db = -62.0;
  return s;
}

TEST(SimSonarRenderer, ShadowBehindAnObject) {
  const SonarSpec spec = wide_spec();
  const World world = shadow_world();
  const SonarRenderer renderer(world, spec);
  const geom::Pose pose = sonar_pose({0, 0, 0}, 0.0, geom::deg2rad(15.0));
  const SonarPing ping = renderer.render(pose, 0.0, 0, RandomStream(3));
  const Image echo = renderer.echo(pose, 0.0);
  // 7..10 m: behind the cube the floor is shadowed (the ray over its top edge meets the floor
  // at 16.5 m); at 20 deg to either side it is lit.
  double behind = 0.0, beside = 0.0, echo_behind = 0.0, echo_beside = 0.0;
  int n_behind = 0, n_beside = 0;
  for (int b = 0; b < spec.beams; ++b) {
    const double bearing = ping.bearings_rad[static_cast<std::size_t>(b)];
    for (int i = 0; i < spec.range_bins; ++i) {
      const double r = ping.ranges_m[static_cast<std::size_t>(i)];
      if (r < 7.0 || r > 10.0) continue;
      if (std::abs(bearing) < geom::deg2rad(2.0)) {
        behind += ping.intensity(i, b);
        echo_behind += echo(i, b);
        ++n_behind;
      } else if (std::abs(std::abs(bearing) - geom::deg2rad(20.0)) < geom::deg2rad(2.0)) {
        beside += ping.intensity(i, b);
        echo_beside += echo(i, b);
        ++n_beside;
      }
    }
  }
  ASSERT_GT(n_behind, 0);
  ASSERT_GT(n_beside, 0);
  EXPECT_EQ(echo_behind, 0.0);
  EXPECT_GT(echo_beside, 0.0);
  EXPECT_LT(behind / n_behind, 0.25 * beside / n_beside)
      << "behind " << behind / n_behind << " beside " << beside / n_beside;
  EXPECT_LT(behind / n_behind, 10.0);
}

TEST(SimSonarRenderer, SameSeedSameBytesWhateverTheThreadCount) {
  const SonarSpec spec = wide_spec();
  const World world = shadow_world();
  SonarRenderOptions one;
  one.threads = 1;
  SonarRenderOptions two;
  two.threads = 2;
  const geom::Pose pose = sonar_pose({0, 0.2, 0}, 0.05, geom::deg2rad(12.0));
  const SonarPing a = SonarRenderer(world, spec, one).render(pose, 0.0, 5, RandomStream(11));
  const SonarPing b = SonarRenderer(world, spec, two).render(pose, 0.0, 5, RandomStream(11));
  const SonarPing c = SonarRenderer(world, spec, two).render(pose, 0.0, 6, RandomStream(11));
  ASSERT_EQ(a.intensity.size(), b.intensity.size());
  EXPECT_EQ(std::memcmp(a.intensity.data(), b.intensity.data(),
                        sizeof(float) * static_cast<std::size_t>(a.intensity.size())),
            0);
  EXPECT_NE(std::memcmp(a.intensity.data(), c.intensity.data(),
                        sizeof(float) * static_cast<std::size_t>(a.intensity.size())),
            0);
  EXPECT_TRUE(a.consistent());
  EXPECT_EQ(a.index, 5u);
  EXPECT_FLOAT_EQ(a.bearings_rad.front(),
                  static_cast<float>(-geom::deg2rad(30.0) + geom::deg2rad(60.0) / 96 / 2));
  for (int i = 0; i < a.intensity.size(); ++i) {
    const float v = a.intensity.data()[i];
    ASSERT_TRUE(v >= 0.0f && v <= 255.0f && v == std::floor(v)) << v;
  }
}

TEST(SimSonarRenderer, SpeckleAmplitudeIsRayleigh) {
  const SonarSpec spec = wide_spec();
  const World world = shadow_world();
  const SonarRenderer renderer(world, spec);
  const geom::Pose pose = sonar_pose({0, 0, 0}, 0.0, geom::deg2rad(15.0));
  const Image echo = renderer.echo(pose, 0.0);
  const Image power = renderer.received(pose, 0.0, 1, RandomStream(9));
  // Amplitude over its expected power: Rayleigh, mean^2 / mean square = pi / 4.
  double sum_a = 0.0, sum_a2 = 0.0;
  std::size_t n = 0;
  for (int i = 0; i < spec.range_bins; ++i) {
    for (int b = 0; b < spec.beams; ++b) {
      const double a = std::sqrt(power(i, b) / renderer.mean_power(echo(i, b), i));
      sum_a += a;
      sum_a2 += a * a;
      ++n;
    }
  }
  const double mean = sum_a / n, mean_sq = sum_a2 / n;
  EXPECT_NEAR(mean * mean / mean_sq, geom::kPi / 4.0, 0.005);
  EXPECT_NEAR(mean_sq, 1.0, 0.02);
}

TEST(SimSonarRenderer, PingRateBoundedByTheUnitAndTheRoundTrip) {
  SonarSpec s;
  s.name = "gemini";
  s.max_range_m = 30.0;  // round trip 25 Hz, unit 20 Hz
  EXPECT_DOUBLE_EQ(max_ping_rate_hz(s), 20.0);
  EXPECT_NO_THROW(check_ping_rate(s, 20.0));
  EXPECT_THROW(check_ping_rate(s, 0.0), std::invalid_argument);
  s.max_range_m = 120.0;  // 1500 / 240 = 6.25 Hz
  EXPECT_DOUBLE_EQ(max_ping_rate_hz(s), 6.25);
  try {
    check_ping_rate(s, 20.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("ping rate 20 Hz"), std::string::npos) << msg;
    EXPECT_NE(msg.find("round trip to 120 m"), std::string::npos) << msg;
    EXPECT_NE(msg.find("6.25 Hz"), std::string::npos) << msg;
  }
}

TEST(SimSonarRenderer, RejectsBadOptions) {
  const World w = shadow_world();
  SonarRenderOptions o;
  o.rays_in_elevation = 1;
  EXPECT_THROW(SonarRenderer(w, wide_spec(), o), std::invalid_argument);
  SonarSpec s = wide_spec();
  s.min_range_m = 20.0;
  EXPECT_THROW(SonarRenderer(w, s), std::invalid_argument);
}

}  // namespace
}  // namespace sb::sim
