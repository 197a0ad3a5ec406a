#include "tools/generate/sonar_dataset.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/error.hpp"
#include "core/geometry/sonar_fan.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/sonar_image_log.hpp"
#include "core/report/canvas.hpp"
#include "core/report/format.hpp"
#include "tools/cli/progress.hpp"
#include "tools/generate/generation.hpp"
#include "tools/generate/manifest.hpp"
#include "tools/sonar/sonar_scoring.hpp"
#include "tools/sonar/sonar_setup.hpp"

namespace sb::tools {

namespace {

std::string numbered(const char* prefix, std::size_t k, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%s%0*zu", prefix, digits, k);
  return buf;
}

std::string features_csv(const std::vector<SonarFrame>& frames) {
  std::ostringstream out;
  out << "frame,feature,x_m,y_m,z_m,range_m,bearing_deg,elevation_deg,in_view,occluded,snr_db,"
         "visible\n";
  auto num = [](double v) { return report::format_number(v, report::NumberFormat::kGeneral, 9); };
  for (std::size_t k = 0; k < frames.size(); ++k) {
    for (const auto& f : frames[k].features) {
      out << k << ',' << f.feature << ',' << num(f.world_m.x()) << ',' << num(f.world_m.y()) << ','
          << num(f.world_m.z()) << ',' << num(f.range_m) << ',' << num(geom::rad2deg(f.bearing_rad))
          << ',' << num(geom::rad2deg(f.elevation_rad)) << ',' << int(f.in_view) << ','
          << int(f.occluded) << ',' << num(f.snr_db) << ',' << int(f.visible) << '\n';
    }
  }
  return out.str();
}

void write_pass(const SonarLab& lab, const scenario::Value& scorer,
                const std::filesystem::path& folder, const std::string& purpose, std::size_t i,
                double duration_s) {
  const LabelledFrames frames =
      simulate_labelled(lab, scorer_scene(lab, scorer, i), purpose, i, 1, duration_s);
  std::vector<SonarFrame> log(frames.pings.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    log[k].ping = frames.pings[k];
    log[k].labelled = true;
    log[k].informative = frames.labels[k] == 1;
  }
  io::write_sonar_image_log(folder, log);
}

void write_fans(const std::vector<SonarFrame>& frames, const std::filesystem::path& folder) {
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const geom::FanImage fan = geom::fan_image(frames[k].ping, 600);
    std::vector<float> v(fan.gray.begin(), fan.gray.end());
    report::Canvas canvas(fan.width, fan.height, report::Rgb{0, 0, 0});
    canvas.scalar_image(v.data(), fan.height, fan.width, 0, 255, report::Colormap::kGray,
                        report::Rgb{0, 0, 0}, 0, 0, fan.width, fan.height);
    const auto png = canvas.png();
    io::write_file_atomic(folder / (numbered("", k, 6) + ".png"),
                          std::string(png.begin(), png.end()));
  }
}

}  // namespace

int generate_sonar_dataset(const ScenarioFile& sc, const GenerateOptions& o) {
  if (o.labels != "label" || !o.timestamps || o.ply || o.nclt) {
    throw UsageError("--labels, --no-timestamps, --ply and --nclt apply to lidar scenarios; " +
                     o.scenario.string() + " is a sonar scenario");
  }
  if (o.markers) {
    throw UsageError("--markers applies to softarm scenarios; " + o.scenario.string() +
                     " is a sonar scenario");
  }
  const scenario::Value& s = sc.resolved.at("sonar");
  const SonarLab lab = make_sonar_lab(s, RandomStream(sc.seed));
  const std::string resolved_yaml = scenario::to_yaml(sc.resolved);
  const double duration = s.at("duration_s").as_double();
  const scenario::Value& c = s.at("scorer");
  const double pass_s = c.at("pass_duration_s").as_double();
  const auto train = static_cast<std::size_t>(c.at("passes").as_int());
  const auto val = static_cast<std::size_t>(c.at("validation_passes").as_int());

  // Unit 0 is the stream (with its fan images); then the training passes, then the validation
  // passes, each an image log of its own.
  DatasetPlan plan;
  plan.header = {{"scenario", sc.name},
                 {"scenario_sha256", sha256_hex(resolved_yaml)},
                 {"seed", sc.seed},
                 {"runner", "sonar"},
                 {"format", "sonar image logs (docs/sonar-logs.md)"},
                 {"sensor", lab.spec.name},
                 {"train_passes", train},
                 {"validation_passes", val},
                 {"libraries", library_versions()},
                 // --resume and merge refuse a dataset made with other output options.
                 {"outputs", {{"figures", o.figures}}}};
  plan.units = 1 + train + val;
  plan.unit_name = "passes";
  plan.write_common = [&](const std::filesystem::path& dir) {
    io::write_file_atomic(dir / "scenario.resolved.yaml", resolved_yaml);
  };
  auto pass_folder = [&](std::size_t u) {
    return u <= train
               ? std::string(kSonarTrainDir) + "/" + numbered("pass_", u - 1, 4)
               : std::string(kSonarValidationDir) + "/" + numbered("pass_", u - 1 - train, 4);
  };
  plan.unit_paths = [&](std::size_t u) {
    if (u > 0) return std::vector<std::string>{pass_folder(u)};
    std::vector<std::string> paths = {kSonarStreamDir};
    if (o.figures) paths.push_back("fan");
    return paths;
  };
  plan.make_units = [&](const std::vector<std::size_t>& units, const std::filesystem::path& dir) {
    std::vector<std::map<std::string, std::uint64_t>> totals;
    for (std::size_t u : units) {
      if (u > 0) {
        const bool training = u <= train;
        write_pass(lab, c, dir / pass_folder(u), training ? "scorer-train" : "scorer-validation",
                   training ? u - 1 : u - 1 - train, pass_s);
        totals.emplace_back();
        continue;
      }
      const auto n = static_cast<std::size_t>(std::floor(duration * lab.ping_rate_hz)) + 1;
      Progress progress("render " + sc.name + " stream", n);
      const SonarPass pass =
          simulate_pass(lab, lab.scene, lab.path, duration, lab.stream("stream", 0),
                        [&](std::size_t k) { progress.update(std::min(k, n)); });
      progress.finish();
      io::write_sonar_image_log(dir / kSonarStreamDir, pass.frames);
      io::write_file_atomic(dir / kSonarStreamDir / "features.csv", features_csv(pass.frames));
      if (o.figures) write_fans(pass.frames, dir / "fan");
      std::uint64_t informative = 0;
      for (const auto& f : pass.frames) informative += f.informative ? 1 : 0;
      totals.push_back(
          {{"stream_frames", pass.frames.size()}, {"stream_informative", informative}});
    }
    return totals;
  };
  const GenerationResult r = generate_sharded(plan, o.out, o.shard);
  const auto total = [&](const char* k) { return r.totals.count(k) ? r.totals.at(k) : 0; };
  if (o.shard.count == 1 && !o.shard.resume) {
    std::cout << "generated a " << total("stream_frames") << "-frame stream ("
              << total("stream_informative") << " informative) and " << train + val
              << " scorer passes into " << o.out.string() << "\n";
  } else {
    std::cout << generation_summary(r, o.shard, "units (the stream and the scorer passes)")
              << " into " << o.out.string() << "\n";
  }
  return 0;
}

}  // namespace sb::tools
