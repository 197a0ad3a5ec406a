#include "sim/world/route.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sb::sim {

Polyline::Polyline(std::vector<Eigen::Vector2d> points, bool closed)
    : points_(std::move(points)), closed_(closed) {
  if (points_.size() < 2) throw std::invalid_argument("Polyline: needs at least 2 points");
  const std::size_t n = closed_ ? points_.size() : points_.size() - 1;
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (points_[(i + 1) % points_.size()] - points_[i]).norm();
    if (!(d > 0)) throw std::invalid_argument("Polyline: consecutive points must be distinct");
    s += d;
    cumulative_.push_back(s);
  }
}

std::size_t Polyline::segment(double* s_m) const {
  const double total = length_m();
  double s = *s_m;
  if (closed_) {
    s = std::fmod(s, total);
    if (s < 0) s += total;
  } else {
    s = std::clamp(s, 0.0, total);
  }
  const auto it = std::lower_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()),
                                              cumulative_.size() - 1);
  *s_m = s - (i == 0 ? 0.0 : cumulative_[i - 1]);
  return i;
}

Eigen::Vector2d Polyline::at(double s_m) const {
  const std::size_t i = segment(&s_m);
  const Eigen::Vector2d& a = points_[i];
  const Eigen::Vector2d& b = points_[(i + 1) % points_.size()];
  return a + (b - a).normalized() * s_m;
}

Eigen::Vector2d Polyline::tangent(double s_m) const {
  const std::size_t i = segment(&s_m);
  return (points_[(i + 1) % points_.size()] - points_[i]).normalized();
}

double Polyline::distance_m(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < cumulative_.size(); ++i) {
    const Eigen::Vector2d& a = points_[i];
    const Eigen::Vector2d ab = points_[(i + 1) % points_.size()] - a;
    const double u = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + u * ab - p).squaredNorm());
  }
  return std::sqrt(best);
}

Polyline rounded_rectangle(double hx_m, double hy_m, double r_m, int arc_points) {
  r_m = std::clamp(r_m, 0.01, 0.99 * std::min(hx_m, hy_m));
  const Eigen::Vector2d corners[4] = {{hx_m - r_m, hy_m - r_m},
                                      {-hx_m + r_m, hy_m - r_m},
                                      {-hx_m + r_m, -hy_m + r_m},
                                      {hx_m - r_m, -hy_m + r_m}};
  std::vector<Eigen::Vector2d> pts;
  for (int c = 0; c < 4; ++c) {
    for (int k = 0; k <= arc_points; ++k) {
      const double a = (c + static_cast<double>(k) / arc_points) * 0.5 * 3.14159265358979323846;
      pts.push_back(corners[c] + r_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  return Polyline(std::move(pts), true);
}

}  // namespace sb::sim
