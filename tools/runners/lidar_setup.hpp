// A simulated LIDAR sequence as a scenario describes it: the world, the platform that carries the
// sensor, the sensor and its mount. Shared by the lidar runner and `statebench generate`.
#pragma once

#include <filesystem>
#include <memory>

#include "core/random/stream.hpp"
#include "core/scenario/schema.hpp"
#include "core/types/scan.hpp"
#include "sim/lidar/sweep.hpp"
#include "sim/platform/platform_schema.hpp"
#include "sim/world/procedural.hpp"
#include "sim/world/world.hpp"

namespace sb::tools {

// Adds the `world`, `platform` and `lidar` sections.
void add_lidar_sections(scenario::Section& top);

// The models folder: $STATEBENCH_MODELS, else the repository's models/ (known at build time).
std::filesystem::path models_dir();

// Validation-time checks: the sensor exists and its spec file is valid, the route moves.
void check_lidar_sections(const scenario::Value& resolved);

struct LidarSetup {
  sim::World world;
  sim::BuiltWorld built;
  sim::PlatformTrajectory platform;
  std::unique_ptr<sim::LidarSimulator> lidar;
  std::size_t sweeps = 0;
  double start_s = 0.0;
  double sweep_s = 0.1;  // one revolution; sweeps follow each other without gaps

  geom::Pose platform_pose(double t_s) const;
  geom::Pose lidar_pose(double t_s) const { return platform_pose(t_s) * lidar->mount(); }
  double sweep_start_s(std::size_t k) const { return start_s + sweep_s * static_cast<double>(k); }
};

// Builds everything; `threads` overrides lidar.options.threads when > 0.
std::unique_ptr<LidarSetup> make_lidar_setup(const scenario::Value& resolved,
                                             const RandomStream& root, int threads = 0);

// Sweep k: keys the world's actors for the sweep window and casts it. The random stream of sweep
// k depends on the root seed and k only.
Scan simulate_sweep(LidarSetup& setup, std::size_t k, const RandomStream& root);

}  // namespace sb::tools
