// The simulated sonar lab a scenario describes: the sonar (a spec from models/sensors with the
// range window the operator set), the ROV that carries it and its navigation, the renderer, the
// ground-truth rules and the simulated operator. Shared by the sonar runner, `statebench generate`
// and `statebench train sonar-scorer`'s data.
//
// A pass is one contiguous stream: a scene is built, the ROV flies an inspection path in it, and
// every ping is rendered from the true sonar pose, labelled against the scene's features and
// stamped with the navigation (DVL + INS) pose the estimators get. Every pass draws its numbers
// from its own stream (purpose and index), never from the order passes are made in.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/random/stream.hpp"
#include "core/scenario/schema.hpp"
#include "core/types/sonar_frame.hpp"
#include "core/types/trajectory.hpp"
#include "sim/platform/dvl_ins.hpp"
#include "sim/platform/inspection_path.hpp"
#include "sim/platform/rov.hpp"
#include "sim/sonar/annotator.hpp"
#include "sim/sonar/frame_truth.hpp"
#include "sim/sonar/sonar_renderer.hpp"
#include "sim/sonar/sonar_spec.hpp"
#include "sim/world/underwater.hpp"

namespace sb::tools {

// Adds sensor, max_range_m, range_bins, ping_rate_hz, threads and the sections render, rov,
// navigation, truth, annotator, underwater (the scene) and path (the inspection path) to `sonar`.
void add_sonar_lab_schema(scenario::Section& sonar);

struct SonarLab {
  sim::SonarSpec spec;
  sim::SonarRenderOptions render;
  double ping_rate_hz = 10.0;
  sim::RovSpec rov;
  sim::DvlInsSpec navigation;
  sim::FrameTruthOptions truth;
  sim::AnnotatorOptions annotator;
  sim::UnderwaterParams scene;     // the scenario's underwater block
  sim::InspectionPathParams path;  // the scenario's path block
  RandomStream root{0};

  RandomStream stream(const std::string& purpose, std::size_t index) const {
    return root.substream("sonar/" + purpose + "/" + std::to_string(index));
  }
};

// Throws InputError naming the file and line for an unknown sensor, a bad spec file or a ping
// rate the sonar's range does not allow.
SonarLab make_sonar_lab(const scenario::Value& sonar, const RandomStream& root);

struct SonarPass {
  sim::UnderwaterScene scene;
  std::vector<SonarFrame> frames;  // ping, nav_pose, truth, label
  Trajectory vehicle_truth;        // ROV body -> world at the ping rate
  Trajectory sonar_nav;            // sonar -> world from navigation at the ping rate
  double duration_s = 0.0;
};

// Simulates one pass of `duration_s` seconds (pings at lab.ping_rate_hz from t = 0) through
// `scene` along `path`, with numbers from `stream`. The label counts visible features per target:
// a frame is informative when one target shows truth.min_visible_features of its features.
// `progress` (optional) is called with the number of pings rendered so far.
SonarPass simulate_pass(const SonarLab& lab, const sim::UnderwaterParams& scene,
                        const sim::InspectionPathParams& path, double duration_s,
                        const RandomStream& stream,
                        const std::function<void(std::size_t)>& progress = {});

// A random inspection path around `centre_m` (world x, y) for training data: an orbit (radius
// 3-8 m, either way round, random start) or a straight pass (offset 2-7 m, facing along or
// towards the target), at a depth drawn over depth_min_m..depth_max_m.
sim::InspectionPathParams random_inspection(const Eigen::Vector2d& centre_m, double depth_min_m,
                                            double depth_max_m, double duration_s,
                                            RandomStream& rng);

}  // namespace sb::tools
