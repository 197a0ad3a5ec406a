#include "tools/runners/lidar_runner.hpp"
#include "tools/runners/odometry_runner.hpp"
#include "tools/runners/softarm_runner.hpp"
#include "tools/runners/sonar_runner.hpp"
#include "tools/runners/trajectory_runner.hpp"

namespace sb::tools {

const std::vector<const Runner*>& runners() {
  static const TrajectoryRunner trajectory;
  static const LidarRunner lidar;
  static const OdometryRunner odometry;
  static const SoftarmRunner softarm;
  static const SonarRunner sonar;
  static const std::vector<const Runner*> all = {&trajectory, &lidar, &odometry, &softarm,
                                                 &sonar};
  return all;
}

const Runner* find_runner(const std::string& name) {
  for (const Runner* r : runners())
    if (r->name() == name) return r;
  return nullptr;
}

std::vector<std::string> runner_names() {
  std::vector<std::string> names;
  for (const Runner* r : runners()) names.push_back(r->name());
  return names;
}

}  // namespace sb::tools
