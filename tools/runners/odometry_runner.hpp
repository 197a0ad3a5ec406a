// The odometry runner: registration methods (with their pre-processing) on a LIDAR sequence from
// KITTI, NCLT or the simulator, by the seed protocol (random pairs from the held-out end of the
// sequence) or as sequential odometry with a constant-velocity guess.
#pragma once

#include "tools/runners/runner.hpp"

namespace sb::tools {

class OdometryRunner : public Runner {
 public:
  std::string name() const override { return "odometry"; }
  std::string description() const override {
    return "LIDAR scan registration and odometry against ground truth";
  }
  void add_schema(scenario::Section& top) const override;
  void check(const scenario::Value& resolved) const override;
  void run(RunContext& context) const override;
};

// Every "pre+method" name the runner accepts.
std::vector<std::string> odometry_method_names();

}  // namespace sb::tools
