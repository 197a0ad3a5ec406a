// A platform trajectory from waypoints: a smooth path through them, a speed profile along it, and
// the pose at any time.
//
// Path: a centripetal Catmull-Rom spline (alpha = 1/2, Barry-Goldman evaluation) through the
// waypoints. It passes through every waypoint, has a continuous tangent (C1), and the centripetal
// knots keep it free of cusps and self-intersections within a segment. Open paths extend the end
// segments with mirrored phantom points; closed paths (loops) wrap around. The spline is arc-length
// parameterised through a dense table (64 samples per segment, linear in the parameter).
//
// Speed profile on a grid of `profile_step_m` cells, with every waypoint on a grid node:
//   cap(s) = min(target speed of the segments at s, sqrt(a_lat_max / curvature(s))), 0 at stops
//   and at both ends of the route; then a forward pass v_{k+1} <= sqrt(v_k^2 + 2 a_max ds) and a
//   backward pass v_k <= sqrt(v_{k+1}^2 + 2 d_max ds). Each cell is driven at constant
//   acceleration, so s(t) is exact and every sample respects the limits.
//
// Body frame: x forward along the tangent, y left, z up; the origin is the path point (on the
// ground when a HeightField is given).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/trajectory.hpp"
#include "sim/world/height_field.hpp"

namespace sb::sim {

struct Waypoint {
  // World position, metres. With a HeightField, z is the height above the ground (default 0).
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  // Target speed on the segment that leaves this waypoint, m/s (>= 0; the last waypoint's speed of
  // an open path is unused). Default 2 m/s.
  double speed_mps = 2.0;
  // Dwell time at this waypoint, seconds: the platform stops here and waits. Default 0.
  double stop_s = 0.0;
};

enum class Attitude {
  Level,   // roll = pitch = 0, yaw along the tangent
  Ground,  // z axis along the ground normal (HeightField), or the path slope without one
};

struct WaypointPathSpec {
  std::vector<Waypoint> waypoints;      // at least 2 (3 for a loop), consecutive ones distinct
  bool loop = false;                    // closed path back to the first waypoint
  int laps = 1;                         // loops only: number of times round
  double max_accel_mps2 = 1.0;          // longitudinal acceleration limit, m/s^2 (default 1)
  double max_decel_mps2 = 2.0;          // braking limit, m/s^2 (default 2)
  double max_lateral_accel_mps2 = 2.0;  // v^2 * curvature limit in curves, m/s^2 (default 2)
  double profile_step_m = 0.05;         // speed-profile grid spacing, metres (default 5 cm)
  Attitude attitude = Attitude::Ground;
};

// Centripetal Catmull-Rom spline through points, parameterised by arc length s (metres).
class WaypointSpline {
 public:
  // points: >= 2 (>= 3 when closed), consecutive points distinct. Throws std::invalid_argument.
  WaypointSpline(const std::vector<Eigen::Vector3d>& points, bool closed);

  bool closed() const { return closed_; }
  // Length of one pass (one lap for closed paths), metres.
  double length_m() const { return cumulative_.back(); }
  // Arc length at waypoint i (i == number of points gives length_m() on closed paths).
  double waypoint_s(std::size_t i) const { return segment_start_[i]; }
  std::size_t segments() const { return segment_start_.size() - 1; }

  // Position at arc length s: clamped to [0, length] on open paths, wrapped on closed ones.
  Eigen::Vector3d position(double s_m) const;
  // Unit tangent (central difference over 1 mm).
  Eigen::Vector3d tangent(double s_m) const;
  // Curvature, 1/m, from three points `half_span_m` either side (Menger curvature).
  double curvature(double s_m, double half_span_m = 0.1) const;
  // Arc length of the path point nearest p (horizontal distance), searched in
  // [s_guess - window_m, s_guess + window_m] (s unrolled on closed paths, so laps count up).
  double closest_s(const Eigen::Vector3d& p, double s_guess, double window_m) const;

 private:
  Eigen::Vector3d evaluate(std::size_t segment, double u) const;
  double wrap(double s_m) const;

  bool closed_;
  std::vector<Eigen::Vector3d> control_;  // with the phantom / wrapped neighbours, 4 per segment
  std::vector<double> knots_;             // 4 per segment
  std::vector<double> segment_start_;     // arc length at each waypoint
  std::vector<double> cumulative_;        // arc-length table: kSamples + 1 entries a segment
};

// A waypoint path with its speed profile: pose and speed as functions of time, t in [0, duration].
class WaypointTrajectory {
 public:
  // ground: optional uneven ground (z and attitude follow it); nullptr or empty = flat z from the
  // waypoints. Throws std::invalid_argument on a spec that cannot be driven.
  explicit WaypointTrajectory(const WaypointPathSpec& spec, const HeightField* ground = nullptr);

  double duration_s() const { return depart_s_.back(); }
  // Length of the whole route (all laps), metres.
  double route_length_m() const { return node_s_.back(); }
  const WaypointSpline& spline() const { return spline_; }

  // Arc length travelled at time t (clamped to [0, duration]), metres.
  double arc_length_at(double t_s) const;
  double speed_at(double t_s) const;
  // Profile speed at an arc length (the speed the route is driven at there), m/s.
  double speed_at_arc(double s_m) const;
  // Exact pose at time t (not interpolated between samples).
  geom::Pose pose_at(double t_s) const;
  geom::Pose pose_at_arc(double s_m) const;
  // World position of the path at arc length s, z on the ground when there is one.
  Eigen::Vector3d point_at_arc(double s_m) const;

  // Samples k / rate_hz for k = 0 .. while <= duration (rate_hz >= 1). Interpolate with
  // Trajectory::at.
  Trajectory sample(double rate_hz) const;

 private:
  std::size_t cell_at_time(double t_s) const;

  WaypointPathSpec spec_;
  WaypointSpline spline_;
  HeightField ground_;
  std::vector<double> node_s_;    // grid nodes along the unrolled route
  std::vector<double> node_v_;    // profile speed at each node
  std::vector<double> arrive_s_;  // time of arrival at each node
  std::vector<double> depart_s_;  // time of departure (arrival + dwell)
};

}  // namespace sb::sim
