#include "tools/softarm/arm_setup.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.hpp"
#include "sim/softarm/procedures.hpp"
#include "tools/runners/lidar_setup.hpp"

namespace sb::tools {

void add_arm_lab_schema(scenario::Section& a) {
  a.add_string_list("configurations", {"80-65-50", "80-65-35", "80-50-35"}, {},
                    "arm configurations (segment widths in mm, base first), as in models/arms")
      .distinct_names();
  a.add_int("threads", 2, "threads that simulate arms in parallel").range(1, 256);
  a.add_int("arm_seed", 1,
            "which arms the lab has built: the seed of their manufacturing variation, apart from "
            "the scenario's seed (the shipped networks were trained on the arms of seed 1)")
      .range(0, 1e18);
  scenario::Section& s = a.add_section("simulation", "the simulated arms (sim/softarm)");
  s.add_float("physics_dt_s", 1e-3, "s", "MuJoCo step").range(1e-5, 1e-2);
  s.add_int("links_per_segment", 10, "rigid links per segment").range(2, 100);
  s.add_float("mocap_rate_hz", 120.0, "hz", "motion-capture frame rate").range(1.0, 10000.0);
  s.add_bool("manufacturing_variation", true,
             "every arm is a freshly built one (stiffness, areas, rest curvature drawn)");
  s.add_bool("sensor_noise", true, "pressure and marker noise");
  s.add_bool("marker_dropouts", true, "occasional marker dropouts");
  s.add_bool("hinge_friction", true, "dry friction at the hinges");
  scenario::Section& w = a.add_section(
      "calibration_sweep",
      "how the lab records its calibration sweeps (sim::calibration_sweep); the defaults run every "
      "sweep alike, differing only by sensor noise");
  w.add_float("pump_speed_min", 1.0, "",
              "each sweep's pump speed is drawn uniformly from [pump_speed_min, 1], as a board's "
              "PWM and supply differ from sweep to sweep; 1: every sweep at full speed")
      .range(0.05, 1.0);
  w.add_float("lead_jitter_s", 0.0, "s",
              "each sweep waits 0.2 s plus a time drawn uniformly from [0, lead_jitter_s] "
              "before it inflates, as an operator's timing differs")
      .range(0.0, 10.0);
  scenario::Section& c = a.add_section("control", "the on/off valve loops (estimators/softarm)");
  c.add_float("rate_hz", 100.0, "hz", "valve decisions per second").range(1.0, 10000.0);
  c.add_float("duration_s", 4.0, "s", "time given to reach a goal").range(0.01, 600.0);
  c.add_float("pressure_deadband_psi", 0.1, "psi", "hold band of pressure control")
      .range(1e-4, 5.0);
  c.add_choice("pressure_loop", {"settling", "direct"}, "settling",
               "how the pressure loop decides: settling (a valve is held, never reversed, when "
               "the reading crosses the band, and acts again once the reading has settled) or "
               "direct (inflate, vent or hold on each sample's reading alone)");
  c.add_float("settle_psi_per_s", 2.0, "",
              "the settling loop holds an actuator while its reading moves faster than this, "
              "psi a second")
      .range(1e-3, 1000.0);
  c.add_choice("curvature_loop", {"cascade", "direct"}, "cascade",
               "how curvature control closes its loop: cascade (a PI law on the curvature error "
               "sets the pressure loop's goal) or direct (on/off valves on the curvature error)");
  c.add_float("cascade_gain_psi_per_m_s", 6.0, "",
              "the cascade's integral gain: psi a second per 1/m of curvature error")
      .range(1e-3, 1000.0);
  c.add_float("cascade_proportional_psi_per_m", 3.0, "per_m",
              "the cascade's proportional gain: psi per 1/m of curvature error")
      .range(0.0, 1000.0);
  c.add_float("curvature_deadband_per_m", 0.05, "per_m", "hold band of the direct loop")
      .range(1e-4, 5.0);
  c.add_float("pump_speed", 1.0, "", "pump speed during a drive, fraction of full speed")
      .range(0.05, 1.0);
  c.add_int("curvature_filter_ticks", 1,
            "curvature control feeds back the mean of the last this many ticks' mocap curvatures")
      .range(1, 1000);
}

const sim::ArmSpec& ArmLab::spec(const std::string& configuration) const {
  const auto it = specs.find(configuration);
  if (it == specs.end()) throw InputError("no arm spec loaded for configuration " + configuration);
  return it->second;
}

RandomStream ArmLab::stream(const std::string& purpose, const std::string& configuration,
                            std::size_t index) const {
  return root.substream("softarm/" + purpose + "/" + configuration + "/" + std::to_string(index));
}

std::unique_ptr<sim::ArmSimulator> ArmLab::simulator(const std::string& purpose,
                                                     const std::string& configuration,
                                                     std::size_t index) const {
  const auto it = arms.find(configuration);
  if (it == arms.end()) throw InputError("no arm built for configuration " + configuration);
  return std::make_unique<sim::ArmSimulator>(it->second, sim,
                                             stream(purpose, configuration, index));
}

namespace {

// One set of built segments and one set of sensors for every configuration, as in a lab that
// stages its arms from interchangeable segments: draw_instance draws each segment from the
// width's own substream, so the 80 mm base is the same object in all three arms.
void build_arms(ArmLab& lab) {
  const RandomStream built(lab.arm_seed);
  lab.arms.clear();
  for (const auto& cfg : lab.configurations) {
    const sim::ArmSpec& spec = lab.specs.at(cfg.name);
    const sim::ArmInstance instance =
        lab.sim.manufacturing_variation
            ? sim::draw_instance(spec, lab.sim.links_per_segment, built.substream("softarm/arm"))
            : sim::nominal_instance(spec, lab.sim.links_per_segment);
    lab.arms.emplace(cfg.name, std::make_shared<const sim::ArmModel>(spec, lab.sim, instance));
  }
}

}  // namespace

ArmLab make_arm_lab(const scenario::Value& a, const RandomStream& root) {
  ArmLab lab;
  lab.models_dir = models_dir();
  lab.root = root;
  lab.threads = static_cast<int>(a.at("threads").as_int());
  for (const auto& item : a.at("configurations").items()) {
    const std::string where = item.origin().file + ":" + std::to_string(item.origin().line);
    lab.configurations.push_back(parse_arm_configuration(item.text(), where));
    lab.specs.emplace(item.text(), sim::load_arm_spec(lab.models_dir, item.text(), where));
  }
  if (lab.configurations.empty()) {
    const auto& o = a.at("configurations").origin();
    throw InputError::at_line(o.file, o.line, o.column, "softarm.configurations is empty");
  }
  const scenario::Value& s = a.at("simulation");
  lab.sim.physics_dt_s = s.at("physics_dt_s").as_double();
  lab.sim.links_per_segment = static_cast<int>(s.at("links_per_segment").as_int());
  lab.sim.mocap_rate_hz = s.at("mocap_rate_hz").as_double();
  lab.sim.manufacturing_variation = s.at("manufacturing_variation").as_bool();
  lab.sim.sensor_noise = s.at("sensor_noise").as_bool();
  lab.sim.marker_dropouts = s.at("marker_dropouts").as_bool();
  lab.sim.hinge_friction = s.at("hinge_friction").as_bool();
  const scenario::Value& w = a.at("calibration_sweep");
  lab.sweep_pump_speed_min = w.at("pump_speed_min").as_double();
  lab.sweep_lead_jitter_s = w.at("lead_jitter_s").as_double();
  const scenario::Value& c = a.at("control");
  lab.drive.control_rate_hz = c.at("rate_hz").as_double();
  lab.drive.duration_s = c.at("duration_s").as_double();
  lab.drive.pressure.deadband_psi = c.at("pressure_deadband_psi").as_double();
  lab.drive.curvature.deadband_per_m = c.at("curvature_deadband_per_m").as_double();
  lab.drive.pressure_loop.settling = c.at("pressure_loop").as_string() == "settling";
  lab.drive.pressure_loop.settle_psi_per_s = c.at("settle_psi_per_s").as_double();
  {
    const scenario::Value& loop = c.at("curvature_loop");
    lab.drive.curvature_loop = parse_curvature_loop(
        loop.as_string(), loop.origin().file + ":" + std::to_string(loop.origin().line));
  }
  lab.drive.cascade.gain_psi_per_m_s = c.at("cascade_gain_psi_per_m_s").as_double();
  lab.drive.cascade.proportional_psi_per_m = c.at("cascade_proportional_psi_per_m").as_double();
  lab.drive.curvature_filter_ticks = static_cast<int>(c.at("curvature_filter_ticks").as_int());
  lab.drive.pump_speed = c.at("pump_speed").as_double();
  sim::check_arm_sim_options(lab.sim);
  lab.arm_seed = static_cast<std::uint64_t>(a.at("arm_seed").as_int());
  build_arms(lab);
  return lab;
}

ArmLab with_arm_seed(const ArmLab& lab, std::uint64_t arm_seed) {
  ArmLab other = lab;
  other.arm_seed = arm_seed;
  build_arms(other);
  return other;
}

namespace {

template <typename Record>
std::vector<ArmLog> simulate(const ArmLab& lab, const std::string& configuration,
                             const std::string& purpose, std::size_t first, std::size_t count,
                             const Record& record) {
  std::vector<ArmLog> logs(count);
  tbb::task_arena arena(lab.threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i < r.end(); ++i) {
                          const RandomStream stream = lab.stream(purpose, configuration, first + i);
                          const auto arm = lab.simulator(purpose, configuration, first + i);
                          logs[i] = record(*arm, stream);
                        }
                      });
  });
  return logs;
}

}  // namespace

std::vector<ArmLog> simulate_calibration_sweeps(const ArmLab& lab, const std::string& configuration,
                                                const std::string& purpose, std::size_t first,
                                                std::size_t count) {
  sim::SweepBatchOptions batch;
  batch.pump_speed_min = lab.sweep_pump_speed_min;
  batch.lead_jitter_s = lab.sweep_lead_jitter_s;
  const bool varied = batch.pump_speed_min < 1.0 || batch.lead_jitter_s > 0.0;
  return simulate(lab, configuration, purpose, first, count,
                  [&batch, varied](sim::ArmSimulator& arm, const RandomStream& stream) {
                    // The draws take a stream of their own, so the sensors' noise is the same as
                    // without them.
                    RandomStream draws = stream.substream("calibration_sweep");
                    const sim::SweepOptions o =
                        varied ? sim::draw_sweep_options(batch, draws) : sim::SweepOptions{};
                    return sim::calibration_sweep(arm, o);
                  });
}

sim::TrainingSweepOptions training_sweep_options(const scenario::Value& load_model) {
  sim::TrainingSweepOptions o;
  o.others_max_psi = load_model.at("training_others_max_psi").as_double();
  return o;
}

std::vector<ArmLog> simulate_training_sweeps(const ArmLab& lab, const std::string& configuration,
                                             const std::string& purpose, std::size_t first,
                                             std::size_t count,
                                             const sim::TrainingSweepOptions& options) {
  return simulate(lab, configuration, purpose, first, count,
                  [&options](sim::ArmSimulator& arm, const RandomStream& stream) {
                    RandomStream rng = stream.substream("training_sweep");
                    return sim::training_sweep(arm, options, rng);
                  });
}

}  // namespace sb::tools
