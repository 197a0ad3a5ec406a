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
#include "tools/generate/manifest.hpp"
#include "tools/generate/partial_dir.hpp"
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

void write_passes(const SonarLab& lab, const scenario::Value& scorer,
                  const std::filesystem::path& folder, const std::string& purpose,
                  std::size_t passes, double duration_s) {
  for (std::size_t i = 0; i < passes; ++i) {
    const LabelledFrames frames =
        simulate_labelled(lab, scorer_scene(lab, scorer, i), purpose, i, 1, duration_s);
    std::vector<SonarFrame> log(frames.pings.size());
    for (std::size_t k = 0; k < log.size(); ++k) {
      log[k].ping = frames.pings[k];
      log[k].labelled = true;
      log[k].informative = frames.labels[k] == 1;
    }
    io::write_sonar_image_log(folder / numbered("pass_", i, 4), log);
  }
}

}  // namespace

int generate_sonar_dataset(const ScenarioFile& sc, const GenerateOptions& o) {
  if (o.labels != "label" || !o.timestamps || o.ply || o.nclt) {
    throw UsageError("--labels, --no-timestamps, --ply and --nclt apply to lidar scenarios; " +
                     o.scenario.string() + " is a sonar scenario");
  }
  const scenario::Value& s = sc.resolved.at("sonar");
  const SonarLab lab = make_sonar_lab(s, RandomStream(sc.seed));
  PartialDir partial{o.out.string() + ".partial"};
  std::filesystem::remove_all(partial.path);
  std::filesystem::create_directories(partial.path);
  const std::string resolved_yaml = scenario::to_yaml(sc.resolved);
  io::write_file_atomic(partial.path / "scenario.resolved.yaml", resolved_yaml);

  const double duration = s.at("duration_s").as_double();
  const auto n = static_cast<std::size_t>(std::floor(duration * lab.ping_rate_hz)) + 1;
  Progress progress("render " + sc.name + " stream", n);
  const SonarPass pass = simulate_pass(lab, lab.scene, lab.path, duration, lab.stream("stream", 0),
                                       [&](std::size_t k) { progress.update(std::min(k, n)); });
  progress.finish();
  io::write_sonar_image_log(partial.path / kSonarStreamDir, pass.frames);
  io::write_file_atomic(partial.path / kSonarStreamDir / "features.csv", features_csv(pass.frames));
  if (o.figures) {
    for (std::size_t k = 0; k < pass.frames.size(); ++k) {
      const geom::FanImage fan = geom::fan_image(pass.frames[k].ping, 600);
      std::vector<float> v(fan.gray.begin(), fan.gray.end());
      report::Canvas canvas(fan.width, fan.height, report::Rgb{0, 0, 0});
      canvas.scalar_image(v.data(), fan.height, fan.width, 0, 255, report::Colormap::kGray,
                          report::Rgb{0, 0, 0}, 0, 0, fan.width, fan.height);
      const auto png = canvas.png();
      io::write_file_atomic(partial.path / "fan" / (numbered("", k, 6) + ".png"),
                            std::string(png.begin(), png.end()));
    }
  }
  const scenario::Value& c = s.at("scorer");
  const double pass_s = c.at("pass_duration_s").as_double();
  const auto train = static_cast<std::size_t>(c.at("passes").as_int());
  const auto val = static_cast<std::size_t>(c.at("validation_passes").as_int());
  write_passes(lab, c, partial.path / kSonarTrainDir, "scorer-train", train, pass_s);
  write_passes(lab, c, partial.path / kSonarValidationDir, "scorer-validation", val, pass_s);

  std::size_t informative = 0;
  for (const auto& f : pass.frames) informative += f.informative ? 1 : 0;
  const nlohmann::json header = {{"scenario", sc.name},
                                 {"scenario_sha256", sha256_hex(resolved_yaml)},
                                 {"seed", sc.seed},
                                 {"runner", "sonar"},
                                 {"format", "sonar image logs (docs/sonar-logs.md)"},
                                 {"sensor", lab.spec.name},
                                 {"stream_frames", pass.frames.size()},
                                 {"stream_informative", informative},
                                 {"train_passes", train},
                                 {"validation_passes", val},
                                 {"libraries", library_versions()}};
  const nlohmann::json manifest = make_manifest(partial.path, header);
  io::write_file_atomic(partial.path / "manifest.json", manifest.dump(2) + "\n");
  std::filesystem::rename(partial.path, o.out);
  partial.keep = true;
  std::cout << "generated a " << pass.frames.size() << "-frame stream (" << informative
            << " informative) and " << train + val << " scorer passes into " << o.out.string()
            << "\n";
  return 0;
}

}  // namespace sb::tools
