// One sample of a staged soft arm: commanded and measured pressures, measured curvatures and the
// motion-capture markers, all indexed by segment from the base.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace sb {

struct ArmSample {
  double stamp_s = 0.0;
  std::string configuration;                 // e.g. "80-65-50" (segment widths in mm, base first)
  std::vector<double> command_psi;           // valve target per actuator (two per segment)
  std::vector<double> pressure_psi;          // measured pressure per actuator
  std::vector<double> curvature_per_m;       // estimated curvature per segment
  std::vector<Eigen::Vector3d> markers_m;    // marker positions in the mocap frame
  std::vector<bool> marker_visible;          // one per marker; false = dropout
};

}  // namespace sb
