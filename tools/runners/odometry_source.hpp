// LIDAR sequences for the odometry runner: scans with ground-truth LIDAR poses, from a KITTI
// sequence folder, an NCLT session folder, a simulated scenario, or several simulated sessions
// (each a lidar scenario file of its own, simulated exactly as `statebench generate` makes it).
// Every source gives the same thing, so the estimators cannot tell them apart.
#pragma once

#include <vector>

#include "core/random/stream.hpp"
#include "core/scenario/schema.hpp"
#include "core/types/point_cloud.hpp"
#include "core/types/trajectory.hpp"

namespace sb::tools {

struct LidarSequence {
  std::string name;
  // Sensor frame. A simulated source leaves the scans before `skip_before` empty (not simulated).
  std::vector<PointCloud> scans;
  Trajectory ground_truth;  // LIDAR pose of each scan in a fixed frame, one per scan
};

// The `odometry.source` section.
void add_odometry_source_schema(scenario::Section& source);

// Checks what a source reads before the run starts: a sessions source names at least one; a KITTI
// or NCLT source's `first` and `count` leave at least 2 scans, and (KITTI) the poses, their times
// and the calibration can be read and cover the scans. Throws InputError naming the key or file.
void check_odometry_source(const scenario::Value& source);

// The first scan the pairs protocol may draw from a sequence of `scans` scans whose last
// `held_out_fraction` is held out.
std::size_t held_out_begin(std::size_t scans, double held_out_fraction);

// Loads the sequence(s) the resolved scenario names (`odometry.source`): one, or one per session
// of kind `sessions`. A simulated source uses the scenario's world, platform and lidar sections
// (a session, those of its own file) and simulates only the sweeps from
// held_out_begin(sweeps, skip_fraction) on; skip_fraction 1 simulates every sweep.
std::vector<LidarSequence> load_lidar_sequences(const scenario::Value& resolved,
                                                const RandomStream& root,
                                                double held_out_fraction = 1.0);

}  // namespace sb::tools
