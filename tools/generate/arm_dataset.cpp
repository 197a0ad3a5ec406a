#include "tools/generate/arm_dataset.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/error.hpp"
#include "core/io/actuator_table.hpp"
#include "core/io/arm_log.hpp"
#include "core/io/atomic_file.hpp"
#include "sim/softarm/procedures.hpp"
#include "tools/generate/generate_command.hpp"
#include "tools/generate/generation.hpp"
#include "tools/generate/manifest.hpp"
#include "tools/softarm/arm_setup.hpp"

namespace sb::tools {

namespace {

// One folder of sweeps of one configuration.
struct SweepSet {
  const char* folder;   // kArmCalibrationDir, ...
  const char* purpose;  // ArmLab purpose: the runner's stream names for the same sweeps
  std::size_t count;
  bool training;  // load-model training sweeps (else calibration sweeps)
};

// The log as the dataset stores it without --markers: pressures and the mocap-fitted curvatures,
// no marker columns.
ArmLog without_markers(ArmLog log) {
  log.markers_per_plate = 0;
  for (ArmSample& s : log.samples) {
    s.markers_m.clear();
    s.marker_visible.clear();
  }
  return log;
}

void check_lidar_options_unset(const GenerateOptions& o) {
  if (o.labels != "label" || !o.timestamps || o.ply || o.nclt || o.figures) {
    throw UsageError(
        "--labels, --no-timestamps, --ply and --nclt apply to lidar scenarios, and --figures "
        "to lidar and sonar scenarios; " +
        o.scenario.string() + " is a softarm scenario");
  }
}

}  // namespace

std::string arm_sweep_file_name(std::size_t index, std::size_t count) {
  std::size_t digits = 1;
  for (std::size_t n = count > 0 ? count - 1 : 0; n >= 10; n /= 10) ++digits;
  const std::size_t width = std::max<std::size_t>(4, digits);
  std::string number = std::to_string(index);
  if (number.size() < width) number.insert(0, width - number.size(), '0');
  return "sweep_" + number + ".csv";
}

int generate_arm_dataset(const ScenarioFile& sc, const GenerateOptions& o) {
  check_lidar_options_unset(o);
  const scenario::Value& a = sc.resolved.at("softarm");
  const RandomStream root(sc.seed);
  const ArmLab lab = make_arm_lab(a, root);
  const std::vector<SweepSet> sets = {
      {kArmCalibrationDir, "recorded",
       static_cast<std::size_t>(a.at("classification").at("recorded_sweeps").as_int()), false},
      {kArmValidationDir, "validation",
       static_cast<std::size_t>(a.at("classification").at("validation_sweeps").as_int()), false},
      {kArmTrainingDir, "load-training",
       static_cast<std::size_t>(a.at("load_model").at("training_sweeps").as_int()), true}};
  // Unit u is sweep `index` of one set and configuration; units run set by set, configuration
  // by configuration.
  struct Unit {
    const SweepSet* set;
    const ArmConfiguration* configuration;
    std::size_t index;
  };
  std::vector<Unit> units;
  for (const SweepSet& s : sets) {
    for (const ArmConfiguration& c : lab.configurations) {
      for (std::size_t i = 0; i < s.count; ++i) units.push_back({&s, &c, i});
    }
  }
  spdlog::info("{}: {} sweeps of {} arm configuration(s), {} threads", sc.name, units.size(),
               lab.configurations.size(), lab.threads);
  const std::string resolved_yaml = scenario::to_yaml(sc.resolved);

  nlohmann::json configurations = nlohmann::json::array();
  for (const ArmConfiguration& c : lab.configurations) configurations.push_back(c.name);
  nlohmann::json sweeps;
  for (const SweepSet& s : sets) sweeps[s.folder] = s.count;
  DatasetPlan plan;
  plan.header = {{"scenario", sc.name},
                 {"scenario_sha256", sha256_hex(resolved_yaml)},
                 {"seed", sc.seed},
                 {"runner", "softarm"},
                 {"format", "arm logs (docs/arm-log.md)"},
                 {"configurations", configurations},
                 {"sweeps_per_configuration", sweeps},
                 {"marker_columns", o.markers},
                 {"libraries", library_versions()}};
  plan.units = units.size();
  plan.unit_name = "sweeps";
  // Sweeps are simulated a few at a time, in parallel within a batch.
  plan.batch = 2 * static_cast<std::size_t>(lab.threads);
  plan.write_common = [&](const std::filesystem::path& dir) {
    io::write_file_atomic(dir / "scenario.resolved.yaml", resolved_yaml);
    // The quasistatic model's input, measured on the simulated test stand as the runner does.
    const ActuatorCharacterisation table = sim::characterise_actuator(
        lab.spec(lab.configurations.front().name), sim::CharacterisationOptions{});
    io::write_actuator_table(dir / kArmCharacterisationFile, table);
    for (const SweepSet& s : sets) {
      for (const ArmConfiguration& c : lab.configurations) {
        std::filesystem::create_directories(dir / s.folder / c.name);
      }
    }
  };
  auto file_of = [](const Unit& u) {
    return std::string(u.set->folder) + "/" + u.configuration->name + "/" +
           arm_sweep_file_name(u.index, u.set->count);
  };
  plan.unit_paths = [&](std::size_t k) { return std::vector<std::string>{file_of(units[k])}; };
  plan.make_units = [&](const std::vector<std::size_t>& wanted, const std::filesystem::path& dir) {
    std::vector<std::map<std::string, std::uint64_t>> totals;
    // Runs of consecutive sweeps of one set and configuration are simulated together.
    for (std::size_t at = 0; at < wanted.size();) {
      std::size_t end = at + 1;
      while (end < wanted.size() && wanted[end] == wanted[end - 1] + 1 &&
             units[wanted[end]].set == units[wanted[at]].set &&
             units[wanted[end]].configuration == units[wanted[at]].configuration) {
        ++end;
      }
      const Unit& u = units[wanted[at]];
      const std::string& name = u.configuration->name;
      const std::vector<ArmLog> logs =
          u.set->training
              ? simulate_training_sweeps(lab, name, u.set->purpose, u.index, end - at,
                                         training_sweep_options(a.at("load_model")))
              : simulate_calibration_sweeps(lab, name, u.set->purpose, u.index, end - at);
      for (std::size_t i = 0; i < logs.size(); ++i) {
        io::write_arm_log(dir / file_of(units[wanted[at + i]]),
                          o.markers ? logs[i] : without_markers(logs[i]));
        totals.push_back({{"samples", logs[i].samples.size()}});
      }
      at = end;
    }
    return totals;
  };
  const GenerationResult r = generate_sharded(plan, o.out, o.shard);
  const std::uint64_t samples = r.totals.count("samples") ? r.totals.at("samples") : 0;
  std::cout << generation_summary(r, o.shard, "sweeps") << " (" << samples << " samples) of "
            << lab.configurations.size()
            << (lab.configurations.size() == 1 ? " configuration" : " configurations") << " into "
            << o.out.string() << "\n";
  return 0;
}

}  // namespace sb::tools
