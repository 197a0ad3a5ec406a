// The point cloud shared by simulators, log readers and estimators.
//
// Structure of arrays: xyz is contiguous for k-d trees and registration; the per-point attributes
// sit beside it and always have the same length (check with consistent()).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sb {

struct PointCloud {
  std::vector<Eigen::Vector3f> xyz;  // metres, in the sensor frame unless stated otherwise
  std::vector<float> intensity;      // sensor-dependent scale (KITTI reflectance 0..1, NCLT 0..255)
  std::vector<float> time_s;         // offset of the firing from the start of the sweep, seconds
  std::vector<std::uint16_t> ring;   // laser id (0 = first laser of the sensor's table)
  std::vector<std::int32_t> label;   // class, object id or noise flag; -1 = unlabelled

  std::size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }

  void reserve(std::size_t n) {
    xyz.reserve(n);
    intensity.reserve(n);
    time_s.reserve(n);
    ring.reserve(n);
    label.reserve(n);
  }

  void resize(std::size_t n) {
    xyz.resize(n, Eigen::Vector3f::Zero());
    intensity.resize(n, 0.0f);
    time_s.resize(n, 0.0f);
    ring.resize(n, 0);
    label.resize(n, -1);
  }

  void clear() { resize(0); }

  void push_back(const Eigen::Vector3f& p, float intensity_value = 0.0f, float time_value_s = 0.0f,
                 std::uint16_t ring_value = 0, std::int32_t label_value = -1) {
    xyz.push_back(p);
    intensity.push_back(intensity_value);
    time_s.push_back(time_value_s);
    ring.push_back(ring_value);
    label.push_back(label_value);
  }

  // True when every attribute has one entry per point.
  bool consistent() const {
    const std::size_t n = xyz.size();
    return intensity.size() == n && time_s.size() == n && ring.size() == n && label.size() == n;
  }
};

}  // namespace sb
