// Sonar frames as the estimators see them: one ping, where navigation says the sonar head was,
// and, for simulated frames, the ground truth that labels and scores them.
//
// The sonar frame is x forward (the boresight of the array), y to starboard, z down. A point
// p = (X, Y, Z) in it has range r = |p|, bearing theta = atan2(Y, X) (positive to starboard, the
// column order of SonarPing) and elevation phi = asin(Z / r) (positive below the array's
// horizontal plane). The sonar measures (r, theta) and loses phi (core/geometry/sonar_polar.hpp).
// Poses map the sonar frame to the world frame (x east, y north, z up, metres).
#pragma once

#include <cstddef>
#include <vector>

#include "core/geometry/se3.hpp"
#include "core/types/sonar_ping.hpp"

namespace sb {

// Where a scene's distinctive feature (a corner, a pipe end) appears in one frame.
struct SonarFeatureTruth {
  int feature = -1;                                   // landmark id, stable across frames
  Eigen::Vector3d world_m = Eigen::Vector3d::Zero();  // true position in the world
  double range_m = 0.0, bearing_rad = 0.0, elevation_rad = 0.0;  // true, in the sonar frame
  bool in_view = false;   // inside the sector, the elevation aperture and the range window
  bool occluded = false;  // the ray from the sonar hits something else first
  double snr_db = 0.0;    // echo at the feature's pixel over the frame's noise floor
  bool visible = false;   // in_view, not occluded and snr_db >= the visibility threshold
};

struct SonarFrame {
  SonarPing ping;
  bool has_navigation = false;
  geom::Pose nav_pose = geom::Pose::Identity();  // sonar -> world, from navigation (DVL + INS)
  bool has_truth = false;
  geom::Pose true_pose = geom::Pose::Identity();  // sonar -> world, ground truth
  std::vector<SonarFeatureTruth> features;        // every feature of the scene, visible or not
  bool labelled = false;     // `informative` holds a label (simulated, or given in a log)
  bool informative = false;  // label: at least the configured number of visible features
  std::size_t visible_features() const {
    std::size_t n = 0;
    for (const auto& f : features) n += f.visible ? 1 : 0;
    return n;
  }
};

// One operator click: the landmark the operator says it is, and where, in polar-image pixels
// (beam = column, bin = row, both fractional, pixel centres at integers) and in (range, bearing).
struct SonarClick {
  int feature = -1;
  double beam = 0.0, bin = 0.0;
  double range_m = 0.0, bearing_rad = 0.0;
};

// The annotation of one frame: the clicks and how long the operator took.
struct SonarAnnotation {
  std::size_t frame = 0;  // index of the frame in its stream
  double duration_s = 0.0;
  std::vector<SonarClick> clicks;
};

}  // namespace sb
