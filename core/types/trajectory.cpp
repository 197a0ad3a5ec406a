#include "core/types/trajectory.hpp"

#include <algorithm>
#include <stdexcept>

namespace sb {

geom::Pose Trajectory::at(double t_s) const {
  if (empty() || t_s < stamps_s.front() || t_s > stamps_s.back()) {
    throw std::out_of_range("trajectory has no pose at t = " + std::to_string(t_s) + " s");
  }
  const auto it = std::lower_bound(stamps_s.begin(), stamps_s.end(), t_s);
  const std::size_t hi = static_cast<std::size_t>(it - stamps_s.begin());
  if (stamps_s[hi] == t_s) return poses[hi];
  const std::size_t lo = hi - 1;
  const double alpha = (t_s - stamps_s[lo]) / (stamps_s[hi] - stamps_s[lo]);
  return geom::interpolate(poses[lo], poses[hi], alpha);
}

std::vector<double> Trajectory::path_lengths_m() const {
  std::vector<double> d(size(), 0.0);
  for (std::size_t i = 1; i < size(); ++i) {
    d[i] = d[i - 1] + (poses[i].translation() - poses[i - 1].translation()).norm();
  }
  return d;
}

Trajectory Trajectory::conjugated(const geom::Pose& T) const {
  Trajectory out = *this;
  const geom::Pose T_inv = geom::inverse(T);
  for (auto& p : out.poses) p = geom::compose(geom::compose(T_inv, p), T);
  return out;
}

}  // namespace sb
