// A 2-D polyline parameterised by arc length: the paths pedestrians and cars follow in the
// procedural worlds, and the suggested routes handed to the platform. Units: metres.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace sb::sim {

class Polyline {
 public:
  Polyline() = default;
  // `points` (>= 2, consecutive points distinct); `closed` joins the last point to the first.
  Polyline(std::vector<Eigen::Vector2d> points, bool closed);

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  bool closed() const { return closed_; }
  double length_m() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  // Point at arc length s_m: wraps around a closed polyline, clamped on an open one.
  Eigen::Vector2d at(double s_m) const;
  // Unit tangent at arc length s_m (the direction of its segment).
  Eigen::Vector2d tangent(double s_m) const;
  // Shortest distance from p to the polyline.
  double distance_m(const Eigen::Vector2d& p) const;

 private:
  std::size_t segment(double* s_m) const;  // segment index; s_m becomes the offset within it
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;  // arc length at the end of each segment
  bool closed_ = false;
};

// A closed rectangle of half sizes (hx_m, hy_m) centred on the origin with corners rounded to
// radius r_m (each quarter arc in `arc_points` steps), counter-clockwise from (hx_m, hy_m - r_m).
Polyline rounded_rectangle(double hx_m, double hy_m, double r_m, int arc_points = 8);

}  // namespace sb::sim
