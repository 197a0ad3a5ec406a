// LIDAR sequences for the odometry runner: scans with ground-truth LIDAR poses, from a KITTI
// sequence folder, an NCLT session folder, or a simulated scenario. Every source gives the same
// thing, so the estimators cannot tell them apart.
#pragma once

#include <vector>

#include "core/random/stream.hpp"
#include "core/scenario/schema.hpp"
#include "core/types/point_cloud.hpp"
#include "core/types/trajectory.hpp"

namespace sb::tools {

struct LidarSequence {
  std::string name;
  std::vector<PointCloud> scans;  // sensor frame
  Trajectory ground_truth;        // LIDAR pose of each scan in a fixed frame, one per scan
};

// The `odometry.source` section.
void add_odometry_source_schema(scenario::Section& source);

// Loads the sequence the resolved scenario names (`odometry.source`); a simulated source uses the
// scenario's world, platform and lidar sections.
LidarSequence load_lidar_sequence(const scenario::Value& resolved, const RandomStream& root);

}  // namespace sb::tools
