// The lidar runner: simulates LIDAR sweeps in a procedural world from a moving platform and
// measures them: points per scan, noise and drop rates, a byte-identical rerun on another thread
// count, throughput, and (optionally) realism against real KITTI scans.
#pragma once

#include "tools/runners/runner.hpp"

namespace sb::tools {

class LidarRunner : public Runner {
 public:
  std::string name() const override { return "lidar"; }
  std::string description() const override {
    return "simulated Velodyne sweeps in a procedural world, measured";
  }
  void add_schema(scenario::Section& top) const override;
  void check(const scenario::Value& resolved) const override;
  void run(RunContext& context) const override;
};

}  // namespace sb::tools
