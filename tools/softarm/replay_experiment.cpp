// softarm.experiment: replay. Recorded arm logs driven into the lab's simulated arms by their own
// pressure readings (sim::replay_pressures), and the curvature the simulator then measures
// compared with the log's, sample by sample: the simulator's error on the rig that recorded them.
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/io/arm_log.hpp"
#include "core/report/figure.hpp"
#include "core/report/format.hpp"
#include "sim/softarm/procedures.hpp"
#include "tools/softarm/arm_experiments.hpp"
#include "tools/softarm/arm_log_folders.hpp"

namespace sb::tools {

namespace fs = std::filesystem;

void add_arm_replay_schema(scenario::Section& a) {
  scenario::Section& r =
      a.add_section("replay",
                    "replay: recorded arm logs driven into the simulated arms by their "
                    "pressure readings");
  r.add_path("logs", "",
             "a folder of arm logs, <configuration>/*.csv (docs/arm-log.md), each replayed on the "
             "lab's arm of its configuration");
  r.add_float("lead_s", 0.1, "s",
              "the arm is settled in a log's first readings and held in them this long before "
              "its first sample")
      .range(0.0, 60.0);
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
  double rms() const {
    return count > 0 ? std::sqrt(sum_sq / static_cast<double>(count))
                     : std::numeric_limits<double>::quiet_NaN();
  }
  double bias() const {
    return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace

void run_replay_experiment(const ArmLab& lab, const scenario::Value& r, RunContext& ctx) {
  const fs::path dir = r.at("logs").as_string();
  const ArmLogFolders folders =
      read_arm_log_folders(dir, "<configuration>/*.csv arm logs (docs/arm-log.md)");
  std::vector<std::string> names;
  for (const auto& c : lab.configurations) names.push_back(c.name);
  listed_configurations(folders, dir, names);

  struct Job {
    std::size_t configuration, index;
  };
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < folders.configurations.size(); ++k) {
    for (std::size_t i = 0; i < folders.logs[k].size(); ++i) jobs.push_back({k, i});
  }
  spdlog::info("replaying {} arm logs from {} on the lab's arms", jobs.size(), dir.string());
  sim::ReplayOptions options;
  options.lead_s = r.at("lead_s").as_double();
  std::vector<sim::PressureReplay> replays(jobs.size());
  tbb::task_arena arena(lab.threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, jobs.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t j = range.begin(); j < range.end(); ++j) {
                          const std::string& c = folders.configurations[jobs[j].configuration];
                          const auto arm = lab.simulator("replay", c, jobs[j].index);
                          replays[j] = sim::replay_pressures(
                              *arm, folders.logs[jobs[j].configuration][jobs[j].index], options);
                        }
                      });
  });

  const bool write = r.at("write_logs").as_bool();
  nlohmann::json& m = ctx.metrics["replay"];
  Residuals all;
  std::size_t clamped = 0;
  double max_clamp = 0.0;
  report::Table by_segment(
      "Replayed minus recorded curvature (1/m), per configuration and segment");
  by_segment.add_column("configuration", report::NumberFormat::kFixed, 0);
  by_segment.add_column("segment", report::NumberFormat::kFixed, 0);
  by_segment.add_column("samples", report::NumberFormat::kFixed, 0);
  by_segment.add_column("rms", report::NumberFormat::kFixed, 4);
  by_segment.add_column("mean (bias)", report::NumberFormat::kFixed, 4);
  by_segment.add_column("max |difference|", report::NumberFormat::kFixed, 4);
  report::Table by_log("Replayed logs");
  by_log.add_column("log", report::NumberFormat::kFixed, 0);
  by_log.add_column("samples", report::NumberFormat::kFixed, 0);
  by_log.add_column("duration (s)", report::NumberFormat::kFixed, 2);
  by_log.add_column("curvature rms (1/m)", report::NumberFormat::kFixed, 4);
  by_log.add_column("max |difference| (1/m)", report::NumberFormat::kFixed, 4);
  std::size_t worst = 0;
  double worst_rms = -1.0;
  std::size_t j = 0;
  for (std::size_t k = 0; k < folders.configurations.size(); ++k) {
    const std::string& c = folders.configurations[k];
    const int segments = lab.spec(c).segment_count();
    std::vector<Residuals> per_segment(static_cast<std::size_t>(segments));
    nlohmann::json per_log = nlohmann::json::array();
    for (std::size_t i = 0; i < folders.logs[k].size(); ++i, ++j) {
      const ArmLog& recorded = folders.logs[k][i];
      const ArmLog& replayed = replays[j].log;
      clamped += replays[j].clamped_readings;
      max_clamp = std::max(max_clamp, replays[j].max_clamp_psi);
      Residuals log_residuals;
      for (std::size_t n = 0; n < recorded.samples.size(); ++n) {
        for (std::size_t s = 0; s < per_segment.size(); ++s) {
          const double d =
              replayed.samples[n].curvature_per_m[s] - recorded.samples[n].curvature_per_m[s];
          per_segment[s].add(d);
          log_residuals.add(d);
          all.add(d);
        }
      }
      const fs::path file = folders.files[k][i];
      const std::string name = c + "/" + file.filename().string();
      const double duration = recorded.samples.back().stamp_s - recorded.samples.front().stamp_s;
      per_log.push_back({{"log", name},
                         {"samples", recorded.samples.size()},
                         {"duration_s", duration},
                         {"curvature_rms_per_m", log_residuals.rms()},
                         {"curvature_max_abs_per_m", log_residuals.max_abs}});
      by_log.add_row({name, static_cast<double>(recorded.samples.size()), duration,
                      log_residuals.rms(), log_residuals.max_abs});
      if (log_residuals.rms() > worst_rms) {
        worst_rms = log_residuals.rms();
        worst = j;
      }
      if (write) io::write_arm_log(ctx.dir / "replay" / c / file.filename(), replayed);
    }
    nlohmann::json& mc = m[c];
    Residuals configuration;
    for (std::size_t s = 0; s < per_segment.size(); ++s) {
      const Residuals& e = per_segment[s];
      configuration.count += e.count;
      configuration.sum += e.sum;
      configuration.sum_sq += e.sum_sq;
      configuration.max_abs = std::max(configuration.max_abs, e.max_abs);
      mc["segment_" + std::to_string(s)] = {{"curvature_rms_per_m", e.rms()},
                                            {"curvature_bias_per_m", e.bias()},
                                            {"curvature_max_abs_per_m", e.max_abs}};
      by_segment.add_row(
          {c, std::to_string(s), static_cast<double>(e.count), e.rms(), e.bias(), e.max_abs});
    }
    mc["logs"] = folders.logs[k].size();
    mc["curvature_rms_per_m"] = configuration.rms();
    mc["curvature_max_abs_per_m"] = configuration.max_abs;
    mc["per_log"] = per_log;
    spdlog::info("{}: {} logs replayed, curvature rms {:.4f} 1/m (max {:.4f})", c,
                 folders.logs[k].size(), configuration.rms(), configuration.max_abs);
  }
  m["logs"] = jobs.size();
  m["curvature_samples"] = all.count;
  m["curvature_rms_per_m"] = all.rms();
  m["curvature_max_abs_per_m"] = all.max_abs;
  m["clamped_readings"] = clamped;
  m["max_clamp_psi"] = max_clamp;
  ctx.tables.push_back(by_segment);
  ctx.tables.push_back(by_log);
  ctx.notes.push_back(
      "Every log was replayed on the lab's arm of its configuration (softarm.arm_seed " +
      std::to_string(lab.arm_seed) +
      "): each actuator's board-side pressure followed the log's reading, and the simulator's "
      "motion capture measured the curvature at the log's times. Two recordings of one arm differ "
      "by their motion-capture noise too, so even a perfect model leaves a few hundredths of 1/m "
      "of rms.");
  if (max_clamp > 0.2) {
    ctx.notes.push_back(
        "Readings up to " + report::format_number(max_clamp, report::NumberFormat::kFixed, 2) +
        " psi outside the valve range were held at its end (" + std::to_string(clamped) +
        " readings): the rig's sensors may read with an offset.");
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
                           "Curvature of each segment as the log recorded it and as the simulated "
                           "arm measured it under the log's pressure readings, for the log with "
                           "the largest rms difference.",
                           report::line_plot(series, lo)});
  }
}

}  // namespace sb::tools
