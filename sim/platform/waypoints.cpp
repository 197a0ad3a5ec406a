#include "sim/platform/waypoints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sb::sim {

namespace {

constexpr int kSamples = 64;  // arc-length table entries per segment

// Centripetal knot spacing: |P_{i+1} - P_i|^(1/2).
double knot_step(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::sqrt((b - a).norm());
}

double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a.head<2>() - b.head<2>()).norm();
}

}  // namespace

WaypointSpline::WaypointSpline(const std::vector<Eigen::Vector3d>& points, bool closed)
    : closed_(closed) {
  const std::size_t n = points.size();
  if (n < 2 || (closed && n < 3)) {
    throw std::invalid_argument("waypoint spline needs at least " +
                                std::string(closed ? "3 points for a loop" : "2 points") +
                                ", got " + std::to_string(n));
  }
  for (std::size_t i = 0; i + 1 < n + (closed ? 1 : 0); ++i) {
    if ((points[(i + 1) % n] - points[i]).norm() < 1e-6) {
      throw std::invalid_argument("waypoints " + std::to_string(i) + " and " +
                                  std::to_string((i + 1) % n) + " coincide");
    }
  }
  const auto point = [&](long i) -> Eigen::Vector3d {
    const long m = static_cast<long>(n);
    if (closed) return points[static_cast<std::size_t>(((i % m) + m) % m)];
    if (i < 0) return 2.0 * points[0] - points[1];  // mirrored phantom points
    if (i >= m) return 2.0 * points[n - 1] - points[n - 2];
    return points[static_cast<std::size_t>(i)];
  };
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t s = 0; s < segments; ++s) {
    const long i = static_cast<long>(s);
    double t = 0.0;
    for (long k = -1; k <= 2; ++k) {
      if (k > -1) t += knot_step(point(i + k - 1), point(i + k));
      control_.push_back(point(i + k));
      knots_.push_back(t);
    }
  }
  cumulative_.push_back(0.0);
  segment_start_.push_back(0.0);
  Eigen::Vector3d prev = evaluate(0, 0.0);
  for (std::size_t s = 0; s < segments; ++s) {
    for (int k = 1; k <= kSamples; ++k) {
      const Eigen::Vector3d p = evaluate(s, static_cast<double>(k) / kSamples);
      cumulative_.push_back(cumulative_.back() + (p - prev).norm());
      prev = p;
    }
    segment_start_.push_back(cumulative_.back());
  }
}

// Barry-Goldman pyramid for the centripetal Catmull-Rom segment, u in [0, 1] between P1 and P2.
Eigen::Vector3d WaypointSpline::evaluate(std::size_t segment, double u) const {
  const Eigen::Vector3d* P = &control_[4 * segment];
  const double* t = &knots_[4 * segment];
  const double x = t[1] + u * (t[2] - t[1]);
  const auto lerp = [x](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ta, double tb) {
    return ((tb - x) * a + (x - ta) * b) / (tb - ta);
  };
  const Eigen::Vector3d A1 = lerp(P[0], P[1], t[0], t[1]);
  const Eigen::Vector3d A2 = lerp(P[1], P[2], t[1], t[2]);
  const Eigen::Vector3d A3 = lerp(P[2], P[3], t[2], t[3]);
  const Eigen::Vector3d B1 = lerp(A1, A2, t[0], t[2]);
  const Eigen::Vector3d B2 = lerp(A2, A3, t[1], t[3]);
  return lerp(B1, B2, t[1], t[2]);
}

double WaypointSpline::wrap(double s_m) const {
  const double L = length_m();
  if (closed_) {
    const double r = std::fmod(s_m, L);
    return r < 0.0 ? r + L : r;
  }
  return std::clamp(s_m, 0.0, L);
}

Eigen::Vector3d WaypointSpline::position(double s_m) const {
  const double s = wrap(s_m);
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  std::size_t j = static_cast<std::size_t>(it - cumulative_.begin());
  j = std::clamp<std::size_t>(j, 1, cumulative_.size() - 1) - 1;  // table interval [j, j + 1]
  const double span = cumulative_[j + 1] - cumulative_[j];
  const double frac = span > 0.0 ? std::clamp((s - cumulative_[j]) / span, 0.0, 1.0) : 0.0;
  const std::size_t segment = std::min(j / kSamples, segments() - 1);
  const double u_lo = static_cast<double>(j - segment * kSamples) / kSamples;
  const double u_hi = u_lo + 1.0 / kSamples;
  // Regula falsi on the chord length from the table sample: the parameter is not proportional to
  // arc length within a table interval.
  const Eigen::Vector3d p_lo = evaluate(segment, u_lo);
  const double target = s - cumulative_[j];
  double a = u_lo, fa = -target, b = u_hi, fb = span - target;
  double u = u_lo + frac / kSamples;
  for (int it = 0; it < 4 && fb - fa > 1e-15; ++it) {
    u = a - fa * (b - a) / (fb - fa);
    const double f = (evaluate(segment, u) - p_lo).norm() - target;
    if (f < 0) {
      a = u;
      fa = f;
    } else {
      b = u;
      fb = f;
    }
  }
  return evaluate(segment, u);
}

Eigen::Vector3d WaypointSpline::tangent(double s_m) const {
  constexpr double h = 1e-3;
  double a = s_m - h, b = s_m + h;
  if (!closed_) {
    a = std::clamp(a, 0.0, length_m() - 2 * h);
    b = std::clamp(b, 2 * h, length_m());
  }
  const Eigen::Vector3d d = position(b) - position(a);
  return d.norm() > 0.0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
}

double WaypointSpline::curvature(double s_m, double half_span_m) const {
  const Eigen::Vector3d a = position(s_m - half_span_m), b = position(s_m),
                        c = position(s_m + half_span_m);
  const double ab = (b - a).norm(), bc = (c - b).norm(), ac = (c - a).norm();
  if (ab < 1e-9 || bc < 1e-9 || ac < 1e-9) return 0.0;
  // Menger curvature: 4 * triangle area / product of the sides.
  return 2.0 * (b - a).cross(c - a).norm() / (ab * bc * ac);
}

double WaypointSpline::closest_s(const Eigen::Vector3d& p, double s_guess, double window_m) const {
  constexpr double step = 0.05;
  double lo = s_guess - window_m, hi = s_guess + window_m;
  if (!closed_) {
    lo = std::max(lo, 0.0);
    hi = std::min(hi, length_m());
  }
  double best = lo, best_d = std::numeric_limits<double>::infinity();
  for (double s = lo; s <= hi; s += step) {
    const double d = horizontal_distance(position(s), p);
    if (d < best_d) {
      best_d = d;
      best = s;
    }
  }
  // Golden-section refinement within one coarse step either side.
  double a = std::max(lo, best - step), b = std::min(hi, best + step);
  constexpr double g = 0.6180339887498949;
  for (int it = 0; it < 30; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (horizontal_distance(position(c), p) < horizontal_distance(position(d), p)) {
      b = d;
    } else {
      a = c;
    }
  }
  return 0.5 * (a + b);
}

// ---------------------------------------------------------------------------------------------

namespace {

std::vector<Eigen::Vector3d> positions_of(const WaypointPathSpec& spec) {
  std::vector<Eigen::Vector3d> p;
  for (const auto& w : spec.waypoints) p.push_back(w.position_m);
  return p;
}

}  // namespace

WaypointTrajectory::WaypointTrajectory(const WaypointPathSpec& spec, const HeightField* ground)
    : spec_(spec), spline_(positions_of(spec), spec.loop) {
  if (ground && !ground->empty()) ground_ = *ground;
  if (!(spec.max_accel_mps2 > 0.0) || !(spec.max_decel_mps2 > 0.0) ||
      !(spec.max_lateral_accel_mps2 > 0.0) || !(spec.profile_step_m > 0.0)) {
    throw std::invalid_argument("waypoint path: acceleration limits and profile step must be > 0");
  }
  const int laps = spec.loop ? spec.laps : 1;
  if (laps < 1) throw std::invalid_argument("waypoint path: laps must be >= 1");
  const auto& wp = spec.waypoints;
  for (const auto& w : wp) {
    if (!(w.speed_mps >= 0.0) || !(w.stop_s >= 0.0)) {
      throw std::invalid_argument("waypoint path: speeds and stops must be >= 0");
    }
  }

  // Grid nodes, every waypoint on a node; cell k runs from node k to node k + 1.
  std::vector<double> cell_target;  // target speed of each cell
  std::vector<double> dwell;        // dwell at each node
  const std::size_t segments = spline_.segments();
  for (int lap = 0; lap < laps; ++lap) {
    const double base = lap * spline_.length_m();
    for (std::size_t seg = 0; seg < segments; ++seg) {
      const double s0 = spline_.waypoint_s(seg), len = spline_.waypoint_s(seg + 1) - s0;
      const int cells = std::max(1, static_cast<int>(std::ceil(len / spec.profile_step_m)));
      for (int k = 0; k < cells; ++k) {
        node_s_.push_back(base + s0 + len * k / cells);
        dwell.push_back(k == 0 ? wp[seg].stop_s : 0.0);
        cell_target.push_back(wp[seg].speed_mps);
      }
    }
  }
  node_s_.push_back(laps * spline_.length_m());
  dwell.push_back(spec.loop ? wp[0].stop_s : wp.back().stop_s);

  const std::size_t n = node_s_.size();
  node_v_.assign(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    double cap = std::min(cell_target[k - 1], cell_target[k]);
    const double kappa = spline_.curvature(node_s_[k]);
    if (kappa > 1e-9) cap = std::min(cap, std::sqrt(spec.max_lateral_accel_mps2 / kappa));
    node_v_[k] = dwell[k] > 0.0 ? 0.0 : cap;
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double ds = node_s_[k + 1] - node_s_[k];
    node_v_[k + 1] = std::min(node_v_[k + 1],
                              std::sqrt(node_v_[k] * node_v_[k] + 2.0 * spec.max_accel_mps2 * ds));
  }
  for (std::size_t k = n - 1; k > 0; --k) {
    const double ds = node_s_[k] - node_s_[k - 1];
    node_v_[k - 1] = std::min(node_v_[k - 1],
                              std::sqrt(node_v_[k] * node_v_[k] + 2.0 * spec.max_decel_mps2 * ds));
  }

  arrive_s_.assign(n, 0.0);
  depart_s_.assign(n, 0.0);
  depart_s_[0] = dwell[0];
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double v_sum = node_v_[k] + node_v_[k + 1];
    if (!(v_sum > 0.0)) {
      throw std::invalid_argument("waypoint path: zero target speed at arc length " +
                                  std::to_string(node_s_[k]) + " m: the route never gets there");
    }
    arrive_s_[k + 1] = depart_s_[k] + 2.0 * (node_s_[k + 1] - node_s_[k]) / v_sum;
    depart_s_[k + 1] = arrive_s_[k + 1] + dwell[k + 1];
  }
}

std::size_t WaypointTrajectory::cell_at_time(double t_s) const {
  const auto it = std::upper_bound(depart_s_.begin(), depart_s_.end(), t_s);
  const std::size_t k = static_cast<std::size_t>(it - depart_s_.begin());
  return std::clamp<std::size_t>(k, 1, node_s_.size() - 1) - 1;
}

double WaypointTrajectory::arc_length_at(double t_s) const {
  if (t_s <= depart_s_[0]) return 0.0;
  const std::size_t k = cell_at_time(t_s);
  const double ds = node_s_[k + 1] - node_s_[k];
  const double v0 = node_v_[k], v1 = node_v_[k + 1];
  const double a = (v1 * v1 - v0 * v0) / (2.0 * ds);
  const double tau = std::clamp(t_s - depart_s_[k], 0.0, arrive_s_[k + 1] - depart_s_[k]);
  return std::min(node_s_[k] + v0 * tau + 0.5 * a * tau * tau, node_s_[k + 1]);
}

double WaypointTrajectory::speed_at(double t_s) const {
  if (t_s <= depart_s_[0] || t_s >= duration_s()) return 0.0;
  const std::size_t k = cell_at_time(t_s);
  const double tau = t_s - depart_s_[k];
  const double cell_t = arrive_s_[k + 1] - depart_s_[k];
  if (tau >= cell_t) return node_v_[k + 1];  // dwelling (0) or exactly at the node
  const double ds = node_s_[k + 1] - node_s_[k];
  const double v0 = node_v_[k], v1 = node_v_[k + 1];
  return v0 + (v1 * v1 - v0 * v0) / (2.0 * ds) * tau;
}

double WaypointTrajectory::speed_at_arc(double s_m) const {
  const double s = std::clamp(s_m, 0.0, route_length_m());
  const auto it = std::upper_bound(node_s_.begin(), node_s_.end(), s);
  const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - node_s_.begin()), 1,
                                                node_s_.size() - 1) -
                        1;
  const double f = (s - node_s_[k]) / (node_s_[k + 1] - node_s_[k]);
  // Constant acceleration in a cell: v^2 is linear in s.
  return std::sqrt((1.0 - f) * node_v_[k] * node_v_[k] + f * node_v_[k + 1] * node_v_[k + 1]);
}

Eigen::Vector3d WaypointTrajectory::point_at_arc(double s_m) const {
  Eigen::Vector3d p = spline_.position(s_m);
  if (!ground_.empty()) p.z() += ground_.at(p.x(), p.y());
  return p;
}

geom::Pose WaypointTrajectory::pose_at_arc(double s_m) const {
  const Eigen::Vector3d p = point_at_arc(s_m);
  const Eigen::Vector3d t = spline_.tangent(s_m);
  const double yaw = std::atan2(t.y(), t.x());
  Eigen::Matrix3d R = geom::from_euler_rpy(0.0, 0.0, yaw);
  if (spec_.attitude == Attitude::Ground) {
    Eigen::Vector3d x_axis, z_axis;
    if (!ground_.empty()) {
      const double h = 0.5 * ground_.cell_m;
      const double dzdx = (ground_.at(p.x() + h, p.y()) - ground_.at(p.x() - h, p.y())) / (2 * h);
      const double dzdy = (ground_.at(p.x(), p.y() + h) - ground_.at(p.x(), p.y() - h)) / (2 * h);
      z_axis = Eigen::Vector3d(-dzdx, -dzdy, 1.0).normalized();
      const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0.0);
      x_axis = (heading - heading.dot(z_axis) * z_axis).normalized();
    } else {
      x_axis = t;
      const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(x_axis);
      z_axis = left.norm() > 1e-9 ? Eigen::Vector3d(x_axis.cross(left.normalized()))
                                  : Eigen::Vector3d::UnitZ();
    }
    R.col(0) = x_axis;
    R.col(1) = z_axis.cross(x_axis);
    R.col(2) = z_axis;
  }
  geom::Pose pose = geom::Pose::Identity();
  pose.linear() = R;
  pose.translation() = p;
  return pose;
}

geom::Pose WaypointTrajectory::pose_at(double t_s) const { return pose_at_arc(arc_length_at(t_s)); }

Trajectory WaypointTrajectory::sample(double rate_hz) const {
  if (!(rate_hz >= 1.0)) throw std::invalid_argument("trajectory sample rate must be >= 1 Hz");
  Trajectory out;
  const auto count = static_cast<std::size_t>(std::floor(duration_s() * rate_hz + 1e-9)) + 1;
  out.stamps_s.reserve(count);
  out.poses.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    out.push_back(t, pose_at(t));
  }
  return out;
}

}  // namespace sb::sim
