// Synthetic scenes and helpers shared by the registration tests.
#pragma once

#include <Eigen/Core>

#include "core/geometry/se3.hpp"
#include "core/random/stream.hpp"
#include "core/types/point_cloud.hpp"

namespace sb::est::test {

// Points on the inside of a 4 x 3 x 2.5 m room (floor, ceiling, four walls) plus two boxes on the
// floor, so every degree of freedom is constrained; count points from the stream.
inline PointCloud room_scene(RandomStream& rng, int count) {
  PointCloud c;
  struct Face {
    Eigen::Vector3d origin, u, v;
  };
  const Face faces[] = {
      {{-2, -1.5, 0}, {4, 0, 0}, {0, 3, 0}},          // floor
      {{-2, -1.5, 2.5}, {4, 0, 0}, {0, 3, 0}},        // ceiling
      {{-2, -1.5, 0}, {4, 0, 0}, {0, 0, 2.5}},        // wall y = -1.5
      {{-2, 1.5, 0}, {4, 0, 0}, {0, 0, 2.5}},         // wall y = +1.5
      {{-2, -1.5, 0}, {0, 3, 0}, {0, 0, 2.5}},        // wall x = -2
      {{2, -1.5, 0}, {0, 3, 0}, {0, 0, 2.5}},         // wall x = +2
      {{0.5, 0.2, 0}, {0.6, 0, 0}, {0, 0, 0.8}},      // box 1 front
      {{0.5, 0.2, 0}, {0, 0.5, 0}, {0, 0, 0.8}},      // box 1 side
      {{0.5, 0.2, 0.8}, {0.6, 0, 0}, {0, 0.5, 0}},    // box 1 top
      {{-1.2, -0.9, 0}, {0.4, 0.3, 0}, {0, 0, 1.2}},  // slanted panel
      {{-1.2, -0.9, 0}, {-0.3, 0.4, 0}, {0, 0, 1.2}},
  };
  const int n_faces = static_cast<int>(sizeof(faces) / sizeof(faces[0]));
  for (int k = 0; k < count; ++k) {
    const Face& f = faces[rng.uniform_index(static_cast<std::uint64_t>(n_faces))];
    const Eigen::Vector3d p = f.origin + rng.uniform() * f.u + rng.uniform() * f.v;
    c.push_back(p.cast<float>());
  }
  return c;
}

// T applied to every point.
inline PointCloud transformed(const PointCloud& c, const geom::Pose& T) {
  PointCloud out = c;
  for (Eigen::Vector3f& p : out.xyz) p = (T * p.cast<double>()).cast<float>();
  return out;
}

// A motion of a few centimetres and degrees about a tilted axis.
inline geom::Pose small_motion() {
  geom::Pose T = geom::Pose::Identity();
  T.linear() = geom::exp_so3(Eigen::Vector3d(0.3, -0.5, 1.0).normalized() * geom::deg2rad(2.0));
  T.translation() = Eigen::Vector3d(0.05, -0.03, 0.02);
  return T;
}

}  // namespace sb::est::test
