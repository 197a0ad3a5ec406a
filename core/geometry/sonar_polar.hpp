// The sonar measurement and the polar image's pixel grid (frame conventions in
// core/types/sonar_frame.hpp).
#pragma once

#include <Eigen/Core>

#include "core/types/sonar_ping.hpp"

namespace sb::geom {

struct SonarPolar {
  double range_m = 0.0;
  double bearing_rad = 0.0;    // atan2(Y, X), positive to starboard
  double elevation_rad = 0.0;  // asin(Z / r), positive below the array's plane
};

// Range, bearing and elevation of a point in the sonar frame. The origin maps to all zeros.
SonarPolar sonar_polar(const Eigen::Vector3d& p_sonar);
// The point at (range, bearing, elevation): r (cos phi cos theta, cos phi sin theta, sin phi).
Eigen::Vector3d sonar_point(double range_m, double bearing_rad, double elevation_rad);

// Fractional column of a bearing and row of a range in a ping's image, interpolating linearly
// between its bearings_rad / ranges_m (which must be strictly monotonic). Values outside the
// image extrapolate from the nearest two entries; in_image() tells whether a pixel lies inside
// ([-0.5, n - 0.5] on both axes).
double beam_of_bearing(const SonarPing& ping, double bearing_rad);
double bin_of_range(const SonarPing& ping, double range_m);
double bearing_of_beam(const SonarPing& ping, double beam);
double range_of_bin(const SonarPing& ping, double bin);
bool in_image(const SonarPing& ping, double beam, double bin);

}  // namespace sb::geom
