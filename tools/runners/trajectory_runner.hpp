// The trajectory runner: evaluates an estimated trajectory against ground truth.
//
// The ground truth is a real log (KITTI poses, TUM, NCLT ground truth). The estimate is either a
// file written by some other program, or dead reckoning of a simulated odometry sensor riding the
// ground truth with a configured drift (sim/platform/odometry_sensor), which makes a run whose
// true error is known: the metrics must report what was injected.
#pragma once

#include "tools/runners/runner.hpp"

namespace sb::tools {

class TrajectoryRunner : public Runner {
 public:
  std::string name() const override { return "trajectory"; }
  std::string description() const override {
    return "an estimated trajectory (a file, or drifting odometry simulated on the ground truth) "
           "against ground truth";
  }
  void add_schema(scenario::Section& top) const override;
  void check(const scenario::Value& resolved) const override;
  void run(RunContext& context) const override;
};

}  // namespace sb::tools
