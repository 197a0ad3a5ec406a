#include "estimators/common/dead_reckoning.hpp"

#include <stdexcept>
#include <string>

namespace sb::est {

Trajectory integrate(const geom::Pose& start, const std::vector<geom::Pose>& increments,
                     const std::vector<double>& stamps_s) {
  if (stamps_s.size() != increments.size() + 1) {
    throw std::invalid_argument("dead reckoning needs one stamp per pose: " +
                                std::to_string(increments.size() + 1) + " poses, " +
                                std::to_string(stamps_s.size()) + " stamps");
  }
  Trajectory out;
  out.stamps_s = stamps_s;
  out.poses.reserve(stamps_s.size());
  out.poses.push_back(start);
  for (const auto& inc : increments) out.poses.push_back(geom::compose(out.poses.back(), inc));
  return out;
}

std::vector<geom::Pose> increments_of(const Trajectory& trajectory) {
  std::vector<geom::Pose> out;
  for (std::size_t i = 0; i + 1 < trajectory.size(); ++i) {
    out.push_back(geom::between(trajectory.poses[i], trajectory.poses[i + 1]));
  }
  return out;
}

geom::Pose constant_velocity_guess(const geom::Pose& last_increment, double dt_last_s,
                                   double dt_next_s) {
  if (dt_last_s <= 0.0) return last_increment;
  return geom::exp_se3(geom::log_se3(last_increment) * (dt_next_s / dt_last_s));
}

}  // namespace sb::est
