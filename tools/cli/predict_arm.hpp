// `statebench predict arm-configuration` and `statebench predict arm-pressures`: the trained
// soft-arm networks applied on their own, as a rig uses them (dissertation figure 4.2). One
// calibration sweep tells which arm is mounted; after that, the pressure of every actuator for a
// goal pose comes from the quasistatic model of the actuator table plus the load network, with no
// motion capture. The calls are the runner's (est::ConfigClassifier::predict,
// tools::ArmModels::actuator_goals_psi), so a log on disk is treated as a simulated sweep is.
#pragma once

#include <string>
#include <vector>

namespace sb::tools {

struct PredictArmConfigurationArgs {
  std::string weights;            // a classifier written by `train arm-classifier` or a run
  std::vector<std::string> logs;  // arm-log files, or folders searched for *.csv
  std::string out;                // optional CSV of the predictions
  bool force = false;             // replace an existing --out file
};

// Reads the classifier, then every log (folders: their *.csv files, recursively, in sorted
// order), and prints per log the most probable configuration, the class probabilities and the
// configuration the log names; then how many of the logs whose configuration is one of the
// classes are classified as that configuration, and precision and recall per configuration over
// those logs. A log that does not look like a calibration sweep is warned about. With --out, writes
// the same as CSV (columns log, logged, predicted, p_<class>...) atomically. Throws UsageError when
// --out exists without --force, --out is one of the files read, or no log is found; InputError
// naming the file (and line) for a weights file or log that does not read, or a sweep the
// classifier cannot take. Returns 0.
int predict_arm_configuration_command(const PredictArmConfigurationArgs& args);

struct PredictArmPressuresArgs {
  std::string actuators;      // the actuator table (core/io/actuator_table.hpp)
  std::string configuration;  // "80-65-50"
  // One goal: a curvature per segment (1/m), base first, comma-separated ("1.5,2,-0.5"). Or
  // goals_file, not both.
  std::string curvatures;
  // CSV with a column curvature_per_m_<s> per segment (other columns are ignored), one goal a row.
  std::string goals_file;
  // quasistatic | quasistatic+load | quasistatic+posed-load (tools/softarm/arm_models.hpp).
  std::string method = "quasistatic+posed-load";
  std::string load_dir;   // arm_load_<w>mm.pt / arm_posed_load_<w>mm.pt; not for quasistatic
  double max_psi = 12.0;  // the actuators' safe range is [0, max_psi]
  std::string out;        // optional CSV of the commands
  bool force = false;
};

// Per goal and segment: the quasistatic pressure, the load network's pressure, and which actuator
// gets how much (u = P_qs + P_load on the lift actuator for u >= 0, |u| on the opposite one
// otherwise, clamped into [0, max_psi], the other actuator 0); the per-actuator commands are the
// goals a rig's pressure loop drives to. A goal the model needs more than max_psi for is clamped
// and reported on stderr. Throws UsageError for a count of curvatures other than the segments or
// an item of --curvatures that is not a decimal number, both or neither of --curvatures and
// --goals, an unknown method, a load method without --load-dir, an --out that exists without
// --force, or an --out that is one of the files read; InputError naming the file (and line) for
// an unreadable table, goals file or network, a --load-dir that is no folder, a goals file with a
// curvature column beyond the configuration's segments, a network of another width or without
// this configuration's load state, and a goal that is not a finite number. Returns 0.
int predict_arm_pressures_command(const PredictArmPressuresArgs& args);

}  // namespace sb::tools
