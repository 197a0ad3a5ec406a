#include "core/geometry/sonar_fan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/geometry/se3.hpp"
#include "core/geometry/sonar_polar.hpp"

namespace sb::geom {
namespace {

// 64 beams over +-30 deg, 100 bins over 1..10 m, all zero.
SonarPing test_ping() {
  SonarPing p;
  p.intensity = SonarPing::Image::Zero(100, 64);
  for (int b = 0; b < 64; ++b) {
    p.bearings_rad.push_back(static_cast<float>(deg2rad(-30.0 + (b + 0.5) * 60.0 / 64)));
  }
  for (int i = 0; i < 100; ++i) p.ranges_m.push_back(static_cast<float>(1.0 + (i + 0.5) * 0.09));
  return p;
}

TEST(GeometrySonarFan, GeometryApexAtTheBottomCentreForwardUp) {
  const SonarPing ping = test_ping();
  const FanImage fan = fan_image(ping, 401);
  // The sector's outer edges at +-30 deg and 10 m span the width: 2 * 10 sin(30) = 10 m.
  EXPECT_NEAR(fan.metres_per_px, 10.0 / 400, 1e-8);  // float tables
  EXPECT_EQ(fan.height, static_cast<int>(std::ceil(10.0 / fan.metres_per_px)) + 1);
  EXPECT_DOUBLE_EQ(fan.apex_column, 200.0);
  EXPECT_DOUBLE_EQ(fan.apex_row, fan.height - 1.0);
  ASSERT_EQ(fan.gray.size(), static_cast<std::size_t>(fan.width * fan.height));
  // 8 m straight ahead: 320 px up from the apex; 8 m at 30 deg to starboard: right and up.
  const Eigen::Vector2d ahead = fan_pixel(fan, 8.0, 0.0);
  EXPECT_NEAR(ahead.x(), 200.0, 1e-3);
  EXPECT_NEAR(ahead.y(), fan.apex_row - 320.0, 1e-3);
  const Eigen::Vector2d right = fan_pixel(fan, 8.0, deg2rad(30.0));
  EXPECT_NEAR(right.x(), 200.0 + 160.0, 1e-3);
  EXPECT_NEAR(right.y(), fan.apex_row - 320.0 * std::cos(deg2rad(30.0)), 1e-3);
  const Eigen::Vector2d back = fan_polar(fan, right.x(), right.y());
  EXPECT_NEAR(back.x(), 8.0, 1e-9);
  EXPECT_NEAR(back.y(), deg2rad(30.0), 1e-12);
}

TEST(GeometrySonarFan, PolarPixelLandsWhereItsRangeAndBearingAre) {
  SonarPing ping = test_ping();
  // A bright 3 x 3 patch around beam 50, bin 70 (r = 7.345 m, theta = 16.875 deg).
  for (int i = 69; i <= 71; ++i) {
    for (int b = 49; b <= 51; ++b) ping.intensity(i, b) = 250.0f;
  }
  const FanImage fan = fan_image(ping, 401);
  const Eigen::Vector2d px = fan_pixel_of_polar(fan, ping, 50.0, 70.0);
  const double r = 1.0 + 70.5 * 0.09, theta = deg2rad(-30.0 + 50.5 * 60.0 / 64);
  EXPECT_NEAR(px.x(), 200.0 + r * std::sin(theta) / fan.metres_per_px, 1e-3);
  EXPECT_NEAR(px.y(), fan.apex_row - r * std::cos(theta) / fan.metres_per_px, 1e-3);
  EXPECT_EQ(fan.at(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))),
            250);
  // Elsewhere in the fan it is dark, and outside the fan (a top corner, beyond the apex's
  // sides) it is 0.
  const Eigen::Vector2d other = fan_pixel_of_polar(fan, ping, 10.0, 30.0);
  EXPECT_EQ(
      fan.at(static_cast<int>(std::lround(other.x())), static_cast<int>(std::lround(other.y()))),
      0);
  EXPECT_EQ(fan.at(0, 0), 0);
  EXPECT_EQ(fan.at(0, fan.height - 1), 0);
}

TEST(GeometrySonarFan, RejectsInconsistentPingsAndTinyWidths) {
  SonarPing ping = test_ping();
  EXPECT_THROW(fan_image(ping, 4), std::invalid_argument);
  ping.ranges_m.pop_back();
  EXPECT_THROW(fan_image(ping, 200), std::invalid_argument);
}

}  // namespace
}  // namespace sb::geom
