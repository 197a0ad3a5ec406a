// softarm.experiment: replay. Recorded arm logs driven into the lab's simulated arms by their own
// pressure readings or commands (sim::replay_log), and the curvature and readings the simulator
// then measures compared with the log's, sample by sample: the simulator's error on the rig that
// recorded them. Logs with the simulated arm's marker layout are compared marker by marker too.
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "core/error.hpp"
#include "core/io/arm_log.hpp"
#include "core/report/figure.hpp"
#include "core/report/format.hpp"
#include "estimators/softarm/controllers.hpp"
#include "sim/softarm/procedures.hpp"
#include "tools/softarm/arm_experiments.hpp"
#include "tools/softarm/arm_log_folders.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

void add_arm_replay_schema(scenario::Section& a) {
  scenario::Section& r =
      a.add_section("replay",
                    "replay: recorded arm logs driven into the simulated arms by their "
                    "pressure readings or their commands");
  r.add_path("logs", "",
             "a folder of arm logs, <configuration>/*.csv (docs/arm-log.md), each replayed on the "
             "lab's arm of its configuration");
  r.add_choice("drive", {"readings", "commands"}, "readings",
               "readings: each actuator's board-side pressure follows the log's reading (the arm "
               "alone is compared); commands: the lab's pressure loop drives the pump and valves "
               "to the log's commands at softarm.control.rate_hz (the board and the arm)");
  r.add_float("lead_s", 0.1, "s",
              "the arm is settled in a log's first readings and held in them this long before "
              "its first sample")
      .range(0.0, 60.0);
  r.add_choice("marker_frame", {"arm", "base-plate"}, "arm",
               "arm: the logs' markers are in the arm's frame (docs/arm-log.md); base-plate: each "
               "log's motion-capture frame is registered to the arm's from its base plate's "
               "markers and marker_up_axis, the mount taken as level");
  r.add_choice("marker_up_axis", {"x", "y", "z", "-x", "-y", "-z"}, "z",
               "the motion capture's upward axis, for marker_frame: base-plate (y on a rig that "
               "keeps its tracker's y-up default)");
  r.add_bool("write_logs", true,
             "write every replayed log to replay/<configuration>/ in the run folder");
}

namespace {

// Differences of one set of samples, replayed minus recorded curvature.
struct Residuals {
  std::size_t count = 0;
  double sum = 0.0, sum_sq = 0.0, max_abs = 0.0;

  void add(double d) {
    ++count;
    sum += d;
    sum_sq += d * d;
    max_abs = std::max(max_abs, std::abs(d));
  }
  void merge(const Residuals& o) {
    count += o.count;
    sum += o.sum;
    sum_sq += o.sum_sq;
    max_abs = std::max(max_abs, o.max_abs);
  }
  double rms() const {
    return count > 0 ? std::sqrt(sum_sq / static_cast<double>(count))
                     : std::numeric_limits<double>::quiet_NaN();
  }
  double bias() const {
    return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
  }
};

// Distances of the replayed markers from the recorded ones at the same times, in mm, in the arm's
// frame (the base plate at the origin, x along the unbent arm, z up: docs/arm-log.md). Only
// markers seen in both count; a distance is never negative, so a Residuals' bias is its mean.
struct MarkerDistances {
  Residuals markers;                 // every marker
  Residuals base_plate;              // the fixed base plate's markers: how well the frames agree
  std::vector<Residuals> end_plate;  // per segment, per sample: its end plate's mean distance

  explicit MarkerDistances(std::size_t segments) : end_plate(segments) {}
  void merge(const MarkerDistances& o) {
    markers.merge(o.markers);
    base_plate.merge(o.base_plate);
    for (std::size_t s = 0; s < end_plate.size(); ++s) end_plate[s].merge(o.end_plate[s]);
  }
  bool compared() const { return markers.count > 0; }
  const Residuals& tip() const { return end_plate.back(); }
};

// Whether a recorded log with markers can be compared one by one with the simulator's: the same
// number on each plate and in all. Empty when they can, else why not.
std::string marker_mismatch(const ArmLog& recorded, const ArmLog& replayed) {
  const std::size_t want = replayed.samples.front().markers_m.size();
  const std::size_t have = recorded.samples.front().markers_m.size();
  if (recorded.markers_per_plate != replayed.markers_per_plate || have != want) {
    return "the log has " + std::to_string(have) + " markers, " +
           std::to_string(recorded.markers_per_plate) + " a plate; the simulated arm " +
           std::to_string(want) + ", " + std::to_string(replayed.markers_per_plate) + " a plate";
  }
  return "";
}

// The mean position of the markers of plate p seen in the sample, or nothing.
std::optional<Eigen::Vector3d> plate_centre(const ArmSample& s, int markers_per_plate, int p) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int seen = 0;
  for (int k = p * markers_per_plate; k < (p + 1) * markers_per_plate; ++k) {
    if (s.marker_visible[static_cast<std::size_t>(k)]) {
      sum += s.markers_m[static_cast<std::size_t>(k)];
      ++seen;
    }
  }
  if (seen == 0) return std::nullopt;
  return sum / seen;
}

// A registered base plate whose markers' line leaves the level by more than this is warned about.
constexpr double kMaxBasePlateTiltDeg = 5.0;

// A rigid motion of a log's motion-capture frame into the arm's: p_arm = rotation p + shift.
struct MarkerFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  double base_plate_tilt_deg = 0.0;  // the base plate's marker line from the level

  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return rotation * p + shift; }
  double rotation_deg() const { return Eigen::AngleAxisd(rotation).angle() * 180.0 / M_PI; }
};

// One sample's marker distances into d, the recorded markers moved into the arm's frame by
// `frame` (the identity for logs in it).
void add_marker_distances(const ArmSample& replayed, const ArmSample& recorded,
                          int markers_per_plate, const MarkerFrame& frame, MarkerDistances& d) {
  const int plates = static_cast<int>(recorded.markers_m.size()) / markers_per_plate;
  const int per_segment = plates / static_cast<int>(d.end_plate.size());
  for (int p = 0; p < plates; ++p) {
    Residuals plate;
    for (int k = p * markers_per_plate; k < (p + 1) * markers_per_plate; ++k) {
      const auto m = static_cast<std::size_t>(k);
      if (!recorded.marker_visible[m] || !replayed.marker_visible[m]) continue;
      const double mm = 1e3 * (replayed.markers_m[m] - frame(recorded.markers_m[m])).norm();
      plate.add(mm);
      d.markers.add(mm);
      if (p == 0) d.base_plate.add(mm);
    }
    if (plate.count > 0 && (p + 1) % per_segment == 0) {
      d.end_plate[static_cast<std::size_t>(p / per_segment)].add(plate.bias());
    }
  }
}

Eigen::Vector3d axis_vector(const std::string& axis) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  v[axis.back() - 'x'] = axis.front() == '-' ? -1.0 : 1.0;
  return v;
}

// Registers a recorded log's motion-capture frame to the arm's from its base plate, which the
// mount holds fixed, and the tracker's upward axis `up`. The arm's z is `up`; its y is the line
// of the base plate's markers, in the direction their offsets across the bending plane grow on
// the simulated plate, levelled; x = y cross z. The base plate's markers' mean then lies on the
// simulated plate's. Each marker's position is its mean over the samples that saw it, in both
// logs. Nothing, with why in `why`, when the base plate's markers do not fix the frame.
std::optional<MarkerFrame> register_marker_frame(const ArmLog& recorded, const ArmLog& replayed,
                                                 const Eigen::Vector3d& up, std::string& why) {
  const int n = recorded.markers_per_plate;
  std::vector<Eigen::Vector3d> rec, sim;  // base-plate markers seen in both logs, their means
  for (int k = 0; k < n; ++k) {
    const auto m = static_cast<std::size_t>(k);
    Eigen::Vector3d r = Eigen::Vector3d::Zero(), s = Eigen::Vector3d::Zero();
    int nr = 0, ns = 0;
    for (std::size_t i = 0; i < recorded.samples.size(); ++i) {
      if (recorded.samples[i].marker_visible[m]) {
        r += recorded.samples[i].markers_m[m];
        ++nr;
      }
      if (replayed.samples[i].marker_visible[m]) {
        s += replayed.samples[i].markers_m[m];
        ++ns;
      }
    }
    if (nr > 0 && ns > 0) {
      rec.push_back(r / nr);
      sim.push_back(s / ns);
    }
  }
  if (rec.size() < 2) {
    why = "fewer than 2 of its base plate's markers were seen, so its frame is not registered";
    return std::nullopt;
  }
  Eigen::Vector3d rc = Eigen::Vector3d::Zero(), sc = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < rec.size(); ++k) {
    rc += rec[k] / static_cast<double>(rec.size());
    sc += sim[k] / static_cast<double>(sim.size());
  }
  // The least-squares direction of the recorded line, signed by the simulated offsets.
  Eigen::Vector3d line = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < rec.size(); ++k) line += (sim[k].y() - sc.y()) * (rec[k] - rc);
  if (line.norm() < 1e-9) {
    why = "its base plate's markers do not span a line, so its frame is not registered";
    return std::nullopt;
  }
  line.normalize();
  const Eigen::Vector3d level = line - line.dot(up) * up;
  if (level.norm() < 1e-3) {
    why =
        "its base plate's markers lie along the upward axis (replay.marker_up_axis), so its "
        "frame is not registered";
    return std::nullopt;
  }
  MarkerFrame f;
  const Eigen::Vector3d y = level.normalized();
  f.rotation.row(0) = y.cross(up);
  f.rotation.row(1) = y;
  f.rotation.row(2) = up;
  f.shift = sc - f.rotation * rc;
  f.base_plate_tilt_deg = std::asin(std::min(1.0, std::abs(line.dot(up)))) * 180.0 / M_PI;
  return f;
}

// In the commands drive every command must be a goal the pressure loop takes: within its safe
// range, one actuator of a segment at a time. Checked before anything is simulated; the error
// names the log's line (sample_lines; a log made in memory counts its header as line 1).
void check_commands(const ArmLog& log, const fs::path& file,
                    const est::softarm::PressureControlOptions& pressure) {
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    const std::vector<double>& c = log.samples[i].command_psi;
    const std::size_t line = i < log.sample_lines.size() ? log.sample_lines[i] : i + 2;
    for (std::size_t a = 0; a < c.size(); ++a) {
      if (!(c[a] == 0.0 ||
            (c[a] >= pressure.min_pressure_psi && c[a] <= pressure.max_pressure_psi))) {
        throw InputError::at_line(
            file.string(), line, 0,
            "command_psi_" + std::to_string(a) + " = " +
                report::format_number(c[a], report::NumberFormat::kGeneral, 6) +
                " psi is outside the valve range " +
                report::format_number(pressure.min_pressure_psi, report::NumberFormat::kGeneral,
                                      6) +
                " to " +
                report::format_number(pressure.max_pressure_psi, report::NumberFormat::kGeneral,
                                      6) +
                " psi; replay.drive: commands hands the commands to the pressure loop");
      }
    }
    for (std::size_t a = 0; a + 1 < c.size(); a += 2) {
      if (c[a] > 0.0 && c[a + 1] > 0.0) {
        throw InputError::at_line(
            file.string(), line, 0,
            "command_psi_" + std::to_string(a) + " and command_psi_" + std::to_string(a + 1) +
                " are both above 0 psi; only one actuator of a segment is pressurised at a time");
      }
    }
  }
}

}  // namespace

ArmLogFolders read_replay_logs(const ArmLab& lab, const scenario::Value& r) {
  const fs::path dir = r.at("logs").as_string();
  ArmLogFolders folders =
      read_arm_log_folders(dir, "<configuration>/*.csv arm logs (docs/arm-log.md)");
  std::vector<std::string> names;
  for (const auto& c : lab.configurations) names.push_back(c.name);
  listed_configurations(folders, dir, names);
  if (r.at("drive").as_string() == "commands") {
    for (std::size_t k = 0; k < folders.configurations.size(); ++k) {
      for (std::size_t i = 0; i < folders.logs[k].size(); ++i)
        check_commands(folders.logs[k][i], folders.files[k][i], lab.drive.pressure);
    }
  }
  return folders;
}

void run_replay_experiment(const ArmLab& lab, const scenario::Value& r, RunContext& ctx) {
  const fs::path dir = r.at("logs").as_string();
  const ArmLogFolders folders = read_replay_logs(lab, r);

  struct Job {
    std::size_t configuration, index;
  };
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < folders.configurations.size(); ++k) {
    for (std::size_t i = 0; i < folders.logs[k].size(); ++i) jobs.push_back({k, i});
  }
  const bool commands = r.at("drive").as_string() == "commands";
  spdlog::info("replaying {} arm logs from {} on the lab's arms, driven by their {}", jobs.size(),
               dir.string(), commands ? "commands" : "readings");
  const double lead = r.at("lead_s").as_double();
  std::vector<sim::LogReplay> replays(jobs.size());
  tbb::task_arena arena(lab.threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, jobs.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t j = range.begin(); j < range.end(); ++j) {
            const std::string& c = folders.configurations[jobs[j].configuration];
            const ArmLog& log = folders.logs[jobs[j].configuration][jobs[j].index];
            const auto arm = lab.simulator("replay", c, jobs[j].index);
            sim::ReplayOptions options;
            options.lead_s = lead;
            est::softarm::PressureLoop loop(lab.drive.pressure, lab.drive.pressure_loop);
            if (commands) {
              const double period = 1.0 / lab.drive.control_rate_hz;
              options.control_period_s = period;
              options.valves = [&log, &loop, period](const ArmSample& now, std::size_t latest) {
                return loop.step(log.samples[latest].command_psi, now, period);
              };
              arm->set_pump_speed(lab.drive.pump_speed);
            }
            replays[j] = sim::replay_log(*arm, log, options);
          }
        });
  });

  const bool write = r.at("write_logs").as_bool();
  nlohmann::json& m = ctx.metrics["replay"];
  m["drive"] = commands ? "commands" : "readings";
  Residuals all, all_psi;
  std::size_t clamped = 0;
  double max_clamp = 0.0;
  report::Table by_segment(
      "Replayed minus recorded curvature (1/m), per configuration and segment");
  report::Table by_actuator(
      "Replayed minus recorded pressure reading (psi), per configuration and actuator");
  for (report::Table* t : {&by_segment, &by_actuator}) {
    t->add_column("configuration", report::NumberFormat::kFixed, 0);
    t->add_column(t == &by_segment ? "segment" : "actuator", report::NumberFormat::kFixed, 0);
    t->add_column("samples", report::NumberFormat::kFixed, 0);
    t->add_column("rms", report::NumberFormat::kFixed, 4);
    t->add_column("mean (bias)", report::NumberFormat::kFixed, 4);
    t->add_column("max |difference|", report::NumberFormat::kFixed, 4);
  }
  report::Table by_log("Replayed logs");
  by_log.add_column("log", report::NumberFormat::kFixed, 0);
  by_log.add_column("samples", report::NumberFormat::kFixed, 0);
  by_log.add_column("duration (s)", report::NumberFormat::kFixed, 2);
  by_log.add_column("curvature rms (1/m)", report::NumberFormat::kFixed, 4);
  by_log.add_column("max |difference| (1/m)", report::NumberFormat::kFixed, 4);
  by_log.add_column("pressure rms (psi)", report::NumberFormat::kFixed, 4);
  by_log.add_column("tip mean (cm)", report::NumberFormat::kFixed, 2);
  report::Table by_markers(
      "Distance of the replayed markers from the recorded ones (mm), per configuration");
  for (const char* h : {"configuration", "logs", "markers compared"})
    by_markers.add_column(h, report::NumberFormat::kFixed, 0);
  for (const char* h :
       {"rms", "mean", "max", "base plate mean", "end plates' means, base to tip", "tip max"})
    by_markers.add_column(h, report::NumberFormat::kFixed, 2);
  std::size_t worst = 0, worst_tip = 0;
  double worst_rms = -1.0, worst_tip_mm = -1.0;
  std::size_t marker_logs = 0;
  std::vector<std::string> not_compared;  // "<log>: why"
  const bool register_frames = r.at("marker_frame").as_string() == "base-plate";
  const Eigen::Vector3d up = axis_vector(r.at("marker_up_axis").as_string());
  std::vector<std::optional<MarkerFrame>> frames(jobs.size());  // registered, per job
  std::vector<std::string> tilted;                              // "<log> (<deg>)"
  double max_shift_mm = 0.0, max_rotation_deg = 0.0, max_tilt_deg = 0.0;
  Residuals all_markers, all_base, all_tips;  // over every configuration, mm
  std::size_t j = 0;
  for (std::size_t k = 0; k < folders.configurations.size(); ++k) {
    const std::string& c = folders.configurations[k];
    const sim::ArmSpec& spec = lab.spec(c);
    std::vector<Residuals> per_segment(static_cast<std::size_t>(spec.segment_count()));
    std::vector<Residuals> per_actuator(static_cast<std::size_t>(spec.actuator_count()));
    MarkerDistances markers(per_segment.size());
    std::size_t configuration_marker_logs = 0;
    nlohmann::json per_log = nlohmann::json::array();
    for (std::size_t i = 0; i < folders.logs[k].size(); ++i, ++j) {
      const ArmLog& recorded = folders.logs[k][i];
      const ArmLog& replayed = replays[j].log;
      clamped += replays[j].clamped_readings;
      max_clamp = std::max(max_clamp, replays[j].max_clamp_psi);
      const fs::path file = folders.files[k][i];
      const std::string name = c + "/" + file.filename().string();
      const bool has_markers = recorded.markers_per_plate > 0;
      std::string mismatch = has_markers ? marker_mismatch(recorded, replayed) : "";
      if (has_markers && mismatch.empty() && register_frames) {
        frames[j] = register_marker_frame(recorded, replayed, up, mismatch);
      }
      if (!mismatch.empty()) not_compared.push_back(name + ": " + mismatch);
      const bool compare_markers = has_markers && mismatch.empty();
      const MarkerFrame frame = frames[j].value_or(MarkerFrame{});
      Residuals log_curvature, log_psi;
      MarkerDistances log_markers(per_segment.size());
      for (std::size_t n = 0; n < recorded.samples.size(); ++n) {
        const ArmSample& a = replayed.samples[n];
        const ArmSample& b = recorded.samples[n];
        for (std::size_t s = 0; s < per_segment.size(); ++s) {
          const double d = a.curvature_per_m[s] - b.curvature_per_m[s];
          per_segment[s].add(d);
          log_curvature.add(d);
        }
        for (std::size_t u = 0; u < per_actuator.size(); ++u) {
          const double d = a.pressure_psi[u] - b.pressure_psi[u];
          per_actuator[u].add(d);
          log_psi.add(d);
        }
        if (compare_markers) {
          add_marker_distances(a, b, recorded.markers_per_plate, frame, log_markers);
        }
      }
      all.merge(log_curvature);
      all_psi.merge(log_psi);
      const double duration = recorded.samples.back().stamp_s - recorded.samples.front().stamp_s;
      nlohmann::json entry = {{"log", name},
                              {"samples", recorded.samples.size()},
                              {"duration_s", duration},
                              {"curvature_rms_per_m", log_curvature.rms()},
                              {"curvature_max_abs_per_m", log_curvature.max_abs},
                              {"pressure_rms_psi", log_psi.rms()}};
      if (log_markers.compared()) {
        ++configuration_marker_logs;
        markers.merge(log_markers);
        entry["marker_distance_rms_mm"] = log_markers.markers.rms();
        entry["tip_distance_mean_cm"] = 0.1 * log_markers.tip().bias();
        entry["tip_distance_max_cm"] = 0.1 * log_markers.tip().max_abs;
        if (frames[j]) {
          const double shift_mm = 1e3 * frame.shift.norm(), turned = frame.rotation_deg();
          const double tilt = frame.base_plate_tilt_deg;
          entry["marker_frame"] = {
              {"shift_mm", shift_mm}, {"rotation_deg", turned}, {"base_plate_tilt_deg", tilt}};
          max_shift_mm = std::max(max_shift_mm, shift_mm);
          max_rotation_deg = std::max(max_rotation_deg, turned);
          max_tilt_deg = std::max(max_tilt_deg, tilt);
          if (tilt > kMaxBasePlateTiltDeg) {
            tilted.push_back(name + " (" +
                             report::format_number(tilt, report::NumberFormat::kFixed, 1) +
                             " deg)");
          }
        }
        if (log_markers.tip().bias() > worst_tip_mm) {
          worst_tip_mm = log_markers.tip().bias();
          worst_tip = j;
        }
      }
      per_log.push_back(entry);
      by_log.add_row({name, static_cast<double>(recorded.samples.size()), duration,
                      log_curvature.rms(), log_curvature.max_abs, log_psi.rms(),
                      log_markers.compared()
                          ? report::Cell(0.1 * log_markers.tip().bias())
                          : report::Cell(has_markers ? "not compared" : "no markers")});
      if (log_curvature.rms() > worst_rms) {
        worst_rms = log_curvature.rms();
        worst = j;
      }
      if (write) io::write_arm_log(ctx.dir / "replay" / c / file.filename(), replayed);
    }
    nlohmann::json& mc = m[c];
    // Per segment (curvature) or actuator (pressure): metrics "<part>_<i>.<quantity>_rms_<unit>",
    // _bias_ and _max_abs_, a table row each; returns their union.
    const auto record = [&](const std::vector<Residuals>& parts, const std::string& part,
                            const std::string& quantity, const std::string& unit,
                            report::Table& table) {
      Residuals total;
      for (std::size_t i = 0; i < parts.size(); ++i) {
        const Residuals& e = parts[i];
        total.merge(e);
        mc[part + "_" + std::to_string(i)] = {{quantity + "_rms_" + unit, e.rms()},
                                              {quantity + "_bias_" + unit, e.bias()},
                                              {quantity + "_max_abs_" + unit, e.max_abs}};
        table.add_row(
            {c, std::to_string(i), static_cast<double>(e.count), e.rms(), e.bias(), e.max_abs});
      }
      return total;
    };
    const Residuals curvature = record(per_segment, "segment", "curvature", "per_m", by_segment);
    const Residuals psi = record(per_actuator, "actuator", "pressure", "psi", by_actuator);
    if (configuration_marker_logs > 0) {
      marker_logs += configuration_marker_logs;
      all_markers.merge(markers.markers);
      all_base.merge(markers.base_plate);
      all_tips.merge(markers.tip());
      mc["markers"] = {{"logs", configuration_marker_logs},
                       {"compared", markers.markers.count},
                       {"distance_rms_mm", markers.markers.rms()},
                       {"distance_mean_mm", markers.markers.bias()},
                       {"distance_max_mm", markers.markers.max_abs},
                       {"base_plate_distance_mean_mm", markers.base_plate.bias()},
                       {"tip_distance_mean_cm", 0.1 * markers.tip().bias()},
                       {"tip_distance_max_cm", 0.1 * markers.tip().max_abs}};
      std::string ends;
      for (std::size_t s = 0; s < markers.end_plate.size(); ++s) {
        mc["segment_" + std::to_string(s)]["end_plate_distance_mean_mm"] =
            markers.end_plate[s].bias();
        mc["segment_" + std::to_string(s)]["end_plate_distance_max_mm"] =
            markers.end_plate[s].max_abs;
        ends += (s > 0 ? " / " : "") +
                report::format_number(markers.end_plate[s].bias(), report::NumberFormat::kFixed, 2);
      }
      by_markers.add_row({c, static_cast<double>(configuration_marker_logs),
                          static_cast<double>(markers.markers.count), markers.markers.rms(),
                          markers.markers.bias(), markers.markers.max_abs,
                          markers.base_plate.bias(), ends, markers.tip().max_abs});
      spdlog::info("{}: markers of {} logs compared, {:.2f} mm rms, the tip {:.2f} cm on average",
                   c, configuration_marker_logs, markers.markers.rms(), 0.1 * markers.tip().bias());
    }
    mc["logs"] = folders.logs[k].size();
    mc["curvature_rms_per_m"] = curvature.rms();
    mc["curvature_max_abs_per_m"] = curvature.max_abs;
    mc["pressure_rms_psi"] = psi.rms();
    mc["pressure_max_abs_psi"] = psi.max_abs;
    mc["per_log"] = per_log;
    spdlog::info(
        "{}: {} logs replayed, curvature rms {:.4f} 1/m (max {:.4f}), pressure rms {:.3f} "
        "psi",
        c, folders.logs[k].size(), curvature.rms(), curvature.max_abs, psi.rms());
  }
  m["logs"] = jobs.size();
  m["curvature_samples"] = all.count;
  m["curvature_rms_per_m"] = all.rms();
  m["curvature_max_abs_per_m"] = all.max_abs;
  m["pressure_rms_psi"] = all_psi.rms();
  m["pressure_max_abs_psi"] = all_psi.max_abs;
  m["clamped_readings"] = clamped;
  m["max_clamp_psi"] = max_clamp;
  m["marker_logs"] = marker_logs;
  m["marker_frame"] = register_frames ? "base-plate" : "arm";
  if (marker_logs > 0) {
    m["marker_distance_rms_mm"] = all_markers.rms();
    m["base_plate_distance_mean_mm"] = all_base.bias();
    m["tip_distance_mean_cm"] = 0.1 * all_tips.bias();
    m["tip_distance_max_cm"] = 0.1 * all_tips.max_abs;
  }
  ctx.tables.push_back(by_segment);
  ctx.tables.push_back(by_actuator);
  if (marker_logs > 0) ctx.tables.push_back(by_markers);
  ctx.tables.push_back(by_log);
  ctx.notes.push_back(
      "Every log was replayed on the lab's arm of its configuration (softarm.arm_seed " +
      std::to_string(lab.arm_seed) + ") from the arm settled in its first readings. " +
      (commands ? std::string("The lab's pressure loop drove the pump and valves to the log's "
                              "commands, so the board is compared as well as the arm. ")
                : std::string("Each actuator's board-side pressure followed the log's reading, "
                              "so the arm alone is compared, and the pressure differences are "
                              "the sensors' noise and offsets. ")) +
      "The simulator's motion capture measured the curvature at the log's times. Two recordings "
      "of one arm differ by their motion-capture noise too, so even a perfect model leaves a few "
      "hundredths of 1/m of rms.");
  if (!commands && max_clamp > 0.2) {
    ctx.notes.push_back(
        "Readings up to " + report::format_number(max_clamp, report::NumberFormat::kFixed, 2) +
        " psi outside the valve range were held at its end (" + std::to_string(clamped) +
        " readings): the rig's sensors may read with an offset.");
  }
  if (register_frames && marker_logs > 0) {
    m["marker_frame_max_shift_mm"] = max_shift_mm;
    m["marker_frame_max_rotation_deg"] = max_rotation_deg;
    m["base_plate_max_tilt_deg"] = max_tilt_deg;
  }
  if (marker_logs > 0) {
    const double sigma_mm = 1e3 * lab.spec(folders.configurations.front()).mocap.noise_sigma_m;
    // Two recordings with the simulator's noise differ per coordinate by N(0, 2 sigma^2); the
    // mean length of such a 3-D difference is sqrt(2) sigma sqrt(8 / pi).
    const double floor_mm = sigma_mm * std::sqrt(2.0) * std::sqrt(8.0 / M_PI);
    std::string note =
        "The markers of " + std::to_string(marker_logs) +
        (marker_logs == 1 ? " log were" : " logs were") +
        " compared one by one in the arm's frame (docs/arm-log.md), where seen in both" +
        (register_frames
             ? std::string(", each log's frame registered to the arm's from its base plate and "
                           "the tracker's upward axis (") +
                   r.at("marker_up_axis").as_string() + "): moved by up to " +
                   report::format_number(max_shift_mm, report::NumberFormat::kFixed, 1) +
                   " mm and turned by up to " +
                   report::format_number(max_rotation_deg, report::NumberFormat::kFixed, 1) + " deg"
             : std::string()) +
        ". The "
        "simulator's marker noise (" +
        report::format_number(sigma_mm, report::NumberFormat::kFixed, 2) +
        " mm a coordinate) alone puts two recordings of one arm " +
        report::format_number(floor_mm, report::NumberFormat::kFixed, 2) +
        " mm apart on average. The base plate, fixed at the origin, is " +
        report::format_number(all_base.bias(), report::NumberFormat::kFixed, 2) +
        " mm from the log's.";
    if (all_base.bias() > 5.0) {
      note +=
          " That is more than the noise: the log's markers may be in another frame, which "
          "adds to every distance.";
      if (!register_frames) {
        note += " replay.marker_frame: base-plate registers each log's frame from its base plate.";
      }
      spdlog::warn(
          "the recorded base plate is {:.1f} mm from the simulated one on average: are "
          "the logs' markers in the arm's frame (docs/arm-log.md)?{}",
          all_base.bias(),
          register_frames ? "" : " replay.marker_frame: base-plate registers them");
    }
    ctx.notes.push_back(note);
  }
  if (!tilted.empty()) {
    for (const std::string& t : tilted) {
      spdlog::warn(
          "the base plate of {} is tilted from the level of replay.marker_up_axis: is "
          "that the tracker's upward axis?",
          t);
    }
    ctx.notes.push_back(
        "The base plate's markers of " + std::to_string(tilted.size()) +
        (tilted.size() == 1 ? " log lie" : " logs lie") + " more than " +
        report::format_number(kMaxBasePlateTiltDeg, report::NumberFormat::kFixed, 0) +
        " deg from the level of the upward axis (" + r.at("marker_up_axis").as_string() +
        "): " + tilted.front() + (tilted.size() > 1 ? ", and others" : "") +
        ". Either the axis is not the tracker's upward one or the mount is not level; the "
        "registration levels the plate, so a tilted mount adds to every distance.");
  }
  if (!not_compared.empty()) {
    for (const std::string& n : not_compared) spdlog::warn("markers not compared, {}", n);
    ctx.notes.push_back("The markers of " + std::to_string(not_compared.size()) +
                        (not_compared.size() == 1 ? " log were" : " logs were") +
                        " not compared: " + not_compared.front() +
                        (not_compared.size() > 1 ? ", and others." : "."));
  }
  if (ctx.scenario.find_path("outputs.figures")->as_bool()) {
    const ArmLog& recorded = folders.logs[jobs[worst].configuration][jobs[worst].index];
    const ArmLog& replayed = replays[worst].log;
    std::vector<report::Series> series;
    for (int s = 0; s < recorded.segment_count; ++s) {
      report::Series rec{"segment " + std::to_string(s) + " recorded", {}, {}};
      report::Series sim{"segment " + std::to_string(s) + " replayed", {}, {}};
      for (std::size_t n = 0; n < recorded.samples.size(); ++n) {
        const double t = recorded.samples[n].stamp_s - recorded.samples.front().stamp_s;
        rec.x.push_back(t);
        rec.y.push_back(recorded.samples[n].curvature_per_m[static_cast<std::size_t>(s)]);
        sim.x.push_back(t);
        sim.y.push_back(replayed.samples[n].curvature_per_m[static_cast<std::size_t>(s)]);
      }
      series.push_back(std::move(rec));
      series.push_back(std::move(sim));
    }
    report::LinePlotOptions lo;
    lo.title = "Replay of " + folders.configurations[jobs[worst].configuration] + "/" +
               folders.files[jobs[worst].configuration][jobs[worst].index].filename().string();
    lo.x_label = "time [s]";
    lo.y_label = "curvature [1/m]";
    lo.line_width_px = 1;
    ctx.figures.push_back({"replay_curvature.png",
                           std::string("Curvature of each segment as the log recorded it and "
                                       "as the simulated arm measured it, driven by the log's ") +
                               (commands ? "commands" : "pressure readings") +
                               ", for the log with the largest rms difference.",
                           report::line_plot(series, lo)});
  }
  if (ctx.scenario.find_path("outputs.figures")->as_bool() && marker_logs > 0) {
    // The tip plate's path, seen from the side, of the log whose tip is farthest off.
    const ArmLog& recorded = folders.logs[jobs[worst_tip].configuration][jobs[worst_tip].index];
    const ArmLog& replayed = replays[worst_tip].log;
    const int mpp = recorded.markers_per_plate;
    const int tip_plate = static_cast<int>(recorded.samples.front().markers_m.size()) / mpp - 1;
    report::Series rec{"tip recorded", {}, {}};
    report::Series sim{"tip replayed", {}, {}};
    const MarkerFrame frame = frames[worst_tip].value_or(MarkerFrame{});
    for (std::size_t n = 0; n < recorded.samples.size(); ++n) {
      if (const auto p = plate_centre(recorded.samples[n], mpp, tip_plate)) {
        const Eigen::Vector3d q = frame(*p);
        rec.x.push_back(100.0 * q.x());
        rec.y.push_back(100.0 * q.z());
      }
      if (const auto p = plate_centre(replayed.samples[n], mpp, tip_plate)) {
        sim.x.push_back(100.0 * p->x());
        sim.y.push_back(100.0 * p->z());
      }
    }
    report::LinePlotOptions lo;
    lo.title =
        "Tip of " + folders.configurations[jobs[worst_tip].configuration] + "/" +
        folders.files[jobs[worst_tip].configuration][jobs[worst_tip].index].filename().string();
    lo.x_label = "x [cm]";
    lo.y_label = "z [cm]";
    lo.equal_aspect = true;
    lo.line_width_px = 1;
    ctx.figures.push_back({"replay_tip.png",
                           "The tip plate's path in the arm's bending plane (the mean of its "
                           "markers in view) as the log recorded it and as the simulated arm "
                           "followed it, for the log whose tip is farthest off on average.",
                           report::line_plot({rec, sim}, lo)});
  }
}

}  // namespace sb::tools
