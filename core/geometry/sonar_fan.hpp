// The Cartesian fan image of a polar sonar ping, as an operator sees it: the apex (the array) at
// the bottom centre, forward up, starboard to the right, square pixels.
//
// Pixel coordinates are (column, row) with pixel centres at integers. A point at range r and
// bearing theta (positive to starboard) sits at
//   column = apex_column + r sin(theta) / metres_per_px,  row = apex_row - r cos(theta) /
//   metres_per_px.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/types/sonar_ping.hpp"

namespace sb::geom {

struct FanImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> gray;  // row-major, width * height; 0 outside the fan
  double metres_per_px = 0.0;
  double apex_column = 0.0;  // the array's position in pixels: the centre of the bottom row
  double apex_row = 0.0;
  std::uint8_t at(int column, int row) const {
    return gray[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(column)];
  }
};

// The fan of `ping`, width_px wide (>= 8), interpolating the polar image bilinearly; values are
// the ping's intensities saturated to 0..255. The fan spans the outer edges of the first and last
// beams and of the last range bin. Throws std::invalid_argument for an inconsistent or empty
// ping, a sector of 180 deg or more, or width_px < 8.
FanImage fan_image(const SonarPing& ping, int width_px);

// Fan pixel of a point at (range, bearing).
Eigen::Vector2d fan_pixel(const FanImage& fan, double range_m, double bearing_rad);
// Fan pixel of a polar-image pixel (beam = column, bin = row, fractional): an annotator's click.
Eigen::Vector2d fan_pixel_of_polar(const FanImage& fan, const SonarPing& ping, double beam,
                                   double bin);
// Range and bearing of a fan pixel: (range_m, bearing_rad).
Eigen::Vector2d fan_polar(const FanImage& fan, double column, double row);

}  // namespace sb::geom
