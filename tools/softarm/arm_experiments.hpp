// The seed's three soft-arm experiments (dissertation section 4.3) on simulated arms, each filling
// a RunContext with its metrics, tables and figures:
//   classification  Experiment 1: which configuration from one calibration sweep, LSTM vs FC
//   load-model      Experiment 2: each loaded segment driven to curvature goals by every method
//   end-effector    Experiment 3: calibrate, classify, drive whole arms to random states
//   replay          recorded logs driven into the simulated arms by their readings or commands
// and the short CI check that runs a few of each with shipped weights.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/scenario/schema.hpp"
#include "estimators/softarm/config_classifier.hpp"
#include "tools/runners/runner.hpp"
#include "tools/softarm/arm_log_folders.hpp"
#include "tools/softarm/arm_models.hpp"
#include "tools/softarm/arm_setup.hpp"

namespace sb::tools {

// softarm.classification, softarm.load_model, softarm.end_effector and softarm.replay.
void add_arm_experiment_schema(scenario::Section& softarm);
// softarm.replay (called by add_arm_experiment_schema).
void add_arm_replay_schema(scenario::Section& softarm);

// The lab's built segments (softarm.arm_seed): each width's drawn stiffness, rest curvature,
// actuator areas and hinge friction, and the sensors' offsets, in metrics.json
// ("built_segments") and a report table. The quasistatic model knows none of them: it reads the
// nominal actuator's characterisation.
void record_built_segments(const ArmLab& lab, RunContext& ctx);

// The classifier of classification.weights; throws sb::InputError naming the file when its
// classes are not `names` (the scenario's configurations), in order.
est::ConfigClassifier read_scenario_classifier(const scenario::Value& c,
                                               const std::vector<std::string>& names);

// Experiment 1. Returns the classifier of the first kind listed (trained, or read from
// classification.weights), for the end-effector experiment.
est::ConfigClassifier run_classification_experiment(const ArmLab& lab, const scenario::Value& c,
                                                    RunContext& ctx, bool report = true);

// The models of the load experiments: the simulated actuator characterisation, the quasistatic
// model, and the load networks and polynomial baselines trained on simulated sweeps (or the
// networks read from load_model.weights_dir). With `posed`, also the posed load networks
// (arm_posed_load_<width>mm.pt), trained alongside or read from the same folder.
ArmModels build_arm_models(const ArmLab& lab, const scenario::Value& load_model, RunContext& ctx,
                           bool posed = false);

// Experiment 2 and 3.
void run_load_model_experiment(const ArmLab& lab, const ArmModels& models,
                               const scenario::Value& load_model, RunContext& ctx);
void run_end_effector_experiment(const ArmLab& lab, const ArmModels& models,
                                 const est::ConfigClassifier& classifier,
                                 const scenario::Value& end_effector, RunContext& ctx);

// Replays every log of replay.logs on the lab's arm of its configuration
// (sim::replay_log) and compares the simulator's curvature with the log's: metrics
// (replay.*), tables, a figure and, with replay.write_logs, the replayed logs in the run folder.
// Throws InputError naming the folder or file for logs that do not read or are of a
// configuration the scenario does not list.
void run_replay_experiment(const ArmLab& lab, const scenario::Value& replay, RunContext& ctx);
// The logs of replay.logs as the replay experiment reads them, with the same checks (their
// configurations listed in softarm.configurations; with replay.drive: commands, commands the
// pressure loop can take); `statebench validate` reads them too.
ArmLogFolders read_replay_logs(const ArmLab& lab, const scenario::Value& replay);

}  // namespace sb::tools
