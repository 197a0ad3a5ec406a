// A simulated staged-arm lab as a scenario describes it (the `softarm` section): which arm
// configurations, how they are simulated and controlled, and the sweeps recorded on them. Shared
// by the soft-arm runner and its experiments.
//
// The lab has one built segment of each width and one set of pressure sensors, and stages every
// configuration from them, as the seed's lab did: the manufacturing variation is drawn once from
// RandomStream(softarm.arm_seed).substream("softarm/arm"), apart from the scenario's seed, each
// width from its own substream (sim::draw_instance), so the 80 mm base of every configuration is
// the same segment. Every sweep and drive runs on these arms.
// Seeds: run number i of purpose P on the arm of configuration C takes its sensor noise from
// root.substream("softarm/<P>/<C>/<i>"): independent of how many others are made, or in which
// order or thread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/random/stream.hpp"
#include "core/scenario/schema.hpp"
#include "core/types/arm_configuration.hpp"
#include "core/types/arm_sample.hpp"
#include "sim/softarm/arm_model.hpp"
#include "sim/softarm/arm_simulator.hpp"
#include "sim/softarm/arm_spec.hpp"
#include "sim/softarm/procedures.hpp"
#include "tools/softarm/arm_drive.hpp"

namespace sb::tools {

// Adds softarm.{configurations, simulation, control} (the experiment keys are the runner's).
void add_arm_lab_schema(scenario::Section& softarm);

struct ArmLab {
  std::filesystem::path models_dir;
  std::vector<ArmConfiguration> configurations;
  std::map<std::string, sim::ArmSpec> specs;                         // by configuration name
  std::map<std::string, std::shared_ptr<const sim::ArmModel>> arms;  // the lab's built arms
  sim::ArmSimOptions sim;
  ArmDriveOptions drive;
  int threads = 2;
  // softarm.calibration_sweep: each calibration sweep's pump speed from [min, 1] and its lead
  // from [0.2, 0.2 + jitter] s; 1 and 0: every sweep alike.
  double sweep_pump_speed_min = 1.0;
  double sweep_lead_jitter_s = 0.0;
  std::uint64_t arm_seed = 1;  // softarm.arm_seed: which segments were built (arms)
  RandomStream root{0};

  const sim::ArmSpec& spec(const std::string& configuration) const;
  RandomStream stream(const std::string& purpose, const std::string& configuration,
                      std::size_t index) const;
  // A simulator of the lab's arm of a configuration for run `index` of `purpose`.
  std::unique_ptr<sim::ArmSimulator> simulator(const std::string& purpose,
                                               const std::string& configuration,
                                               std::size_t index) const;
};

// Reads the section and loads every configuration's spec (InputError naming the scenario line).
ArmLab make_arm_lab(const scenario::Value& softarm, const RandomStream& root);

// The same lab with the segments of another arm seed built instead (another set of segments of
// the same specs, as another lab would have built them).
ArmLab with_arm_seed(const ArmLab& lab, std::uint64_t arm_seed);

// `count` calibration sweeps of a configuration, numbers first .. first + count - 1 of `purpose`,
// simulated in parallel, each on its own freshly built arm, with the pump speed and lead the
// lab's calibration_sweep draws (from the run's stream, substream "calibration_sweep").
std::vector<ArmLog> simulate_calibration_sweeps(const ArmLab& lab, const std::string& configuration,
                                                const std::string& purpose, std::size_t first,
                                                std::size_t count);
// The same for load-model training sweeps (every segment's lift actuator swept).
std::vector<ArmLog> simulate_training_sweeps(const ArmLab& lab, const std::string& configuration,
                                             const std::string& purpose, std::size_t first,
                                             std::size_t count,
                                             const sim::TrainingSweepOptions& options);

// The load-model training sweeps a softarm.load_model section asks for
// (training_others_max_psi).
sim::TrainingSweepOptions training_sweep_options(const scenario::Value& load_model);

}  // namespace sb::tools
