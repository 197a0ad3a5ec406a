// One sample of a staged soft arm: commanded and measured pressures, measured curvatures and the
// motion-capture markers, all indexed from the base. Simulated arms (sim/softarm) and real arm
// logs (core/io/arm_log) both produce these; the soft-arm estimators consume only them.
//
// Conventions shared by the simulator, the logs and the estimators:
// - Actuators: two per segment, actuator 2s is the "lift" actuator of segment s (below the
//   neutral axis of a horizontally mounted arm: pressurising it bends the segment upward,
//   curvature > 0), actuator 2s+1 the opposite one (curvature < 0). Only one actuator of a
//   segment is pressurised at a time.
// - Curvature in 1/m of the segment's centre line in the bending plane; positive bends up.
// - Markers: `markers_per_plate` markers on each support plate, plates of segment 0 first.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstddef>
#include <string>
#include <vector>

namespace sb {

// The state of one solenoid valve group of an actuator.
enum class ValveCommand : std::uint8_t {
  kHold = 0,     // both valves closed: the actuator keeps its air
  kInflate = 1,  // connected to the pump
  kVent = 2,     // connected to the atmosphere
};

struct ArmSample {
  double stamp_s = 0.0;
  std::string configuration;                 // e.g. "80-65-50" (segment widths in mm, base first)
  std::vector<double> command_psi;           // pressure goal per actuator (two per segment)
  std::vector<double> pressure_psi;          // measured pressure per actuator
  std::vector<double> curvature_per_m;       // estimated curvature per segment
  std::vector<Eigen::Vector3d> markers_m;    // marker positions in the mocap frame
  std::vector<bool> marker_visible;          // one per marker; false = dropout
                                             // (sim/softarm then reports the position as NaN)
};

// A recorded sequence of one arm (a calibration sweep, a training sweep, a control run).
struct ArmLog {
  std::string configuration;  // as ArmSample::configuration; every sample carries the same
  int segment_count = 0;
  int markers_per_plate = 0;  // 0: the log has no markers (curvature only)
  std::vector<ArmSample> samples;
  // The line of each sample in the file it was read from (core/io/arm_log), for messages; empty
  // for a log made in memory.
  std::vector<std::size_t> sample_lines;
};

}  // namespace sb
