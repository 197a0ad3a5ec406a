// A stamped trajectory: poses of a body in a fixed frame, sorted by time.
#pragma once

#include <string>
#include <vector>

#include "core/geometry/se3.hpp"

namespace sb {

struct Trajectory {
  std::vector<double> stamps_s;
  std::vector<geom::Pose> poses;
  std::string frame = "world";

  std::size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }

  void push_back(double stamp_s, const geom::Pose& pose) {
    stamps_s.push_back(stamp_s);
    poses.push_back(pose);
  }

  // Pose at time t_s, interpolated between the neighbouring samples (slerp + linear). Throws
  // std::out_of_range outside [front, back]. Stamps must be strictly increasing.
  geom::Pose at(double t_s) const;

  // Cumulative path length at each pose, metres (first entry 0).
  std::vector<double> path_lengths_m() const;

  // The same trajectory seen through a change of body frame: T_i' = T^-1 * P_i * T. With T = the
  // KITTI Tr (velodyne to camera), camera poses become LIDAR poses.
  Trajectory conjugated(const geom::Pose& T) const;
};

}  // namespace sb
