#include "tools/generate/generate_command.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "tools/generate/arm_dataset.hpp"
#include "tools/generate/dataset_writer.hpp"
#include "tools/generate/lidar_figures.hpp"
#include "tools/generate/manifest.hpp"
#include "tools/generate/sonar_dataset.hpp"
#include "tools/run/scenario_file.hpp"
#include "tools/runners/lidar_setup.hpp"

namespace sb::tools {

namespace {

std::string frame_name(std::size_t k) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06zu", k);
  return buf;
}

}  // namespace

std::string generation_summary(const GenerationResult& r, const ShardOptions& shard,
                               const std::string& unit_name) {
  std::string line;
  const std::size_t n = r.made + r.kept;
  if (r.untouched) {
    line = "verified " + std::to_string(n) + " " + unit_name + ": nothing to make";
  } else {
    line = "generated " + std::to_string(n) + " " + unit_name;
    if (shard.resume) {
      line += " (" + std::to_string(r.made) + " made, " + std::to_string(r.kept) + " kept)";
    }
  }
  if (shard.count > 1) {
    line += ", shard " + std::to_string(shard.index) + " of " + std::to_string(shard.count);
    if (r.last == r.first + 1) {
      line += " (unit " + std::to_string(r.first) + ")";
    } else if (r.last > r.first) {
      line += " (units " + std::to_string(r.first) + "-" + std::to_string(r.last - 1) + ")";
    }
  }
  return line;
}

int generate_dataset(const GenerateOptions& o) {
  check_output_folder(o.out, o.shard);
  const ScenarioFile sc = load_scenario(o.scenario, o.seed, o.sets);
  if (sc.runner->name() == "softarm") return generate_arm_dataset(sc, o);
  if (sc.runner->name() == "sonar") return generate_sonar_dataset(sc, o);
  if (sc.runner->name() != "lidar") {
    throw UsageError(o.scenario.string() + " is a '" + sc.runner->name() +
                     "' scenario; generate takes lidar, softarm or sonar scenarios");
  }
  if (o.markers) {
    throw UsageError("--markers applies to softarm scenarios; " + o.scenario.string() +
                     " is a lidar scenario");
  }
  DatasetOptions d;
  d.labels = o.labels == "npy"    ? DatasetOptions::Labels::kNpy
             : o.labels == "none" ? DatasetOptions::Labels::kNone
                                  : DatasetOptions::Labels::kLabel;
  d.timestamps = o.timestamps;
  d.ply = o.ply;
  d.nclt = o.nclt;
  d.tr = default_velo_to_cam();

  const RandomStream root(sc.seed);
  auto setup = make_lidar_setup(sc.resolved, root);
  spdlog::info("{}: {} sweeps of {} in a {}-triangle world", sc.name, setup->sweeps,
               setup->lidar->spec().model, setup->world.triangle_count());
  const std::string resolved_yaml = scenario::to_yaml(sc.resolved);

  DatasetPlan plan;
  plan.header = {{"scenario", sc.name},
                 {"scenario_sha256", sha256_hex(resolved_yaml)},
                 {"seed", sc.seed},
                 {"sensor", setup->lidar->spec().name},
                 {"sweeps", setup->sweeps},
                 {"libraries", library_versions()},
                 // What the output options make: --resume and merge refuse a dataset made with
                 // others instead of mixing both kinds of file.
                 {"outputs",
                  {{"labels", o.labels},
                   {"timestamps", o.timestamps},
                   {"ply", o.ply},
                   {"nclt", o.nclt},
                   {"figures", o.figures}}}};
  plan.units = setup->sweeps;
  plan.unit_name = "sweeps";
  plan.write_common = [&](const std::filesystem::path& dir) {
    io::write_file_atomic(dir / "scenario.resolved.yaml", resolved_yaml);
    std::vector<geom::Pose> poses;
    std::vector<double> stamps;
    for (std::size_t k = 0; k < setup->sweeps; ++k) {
      stamps.push_back(setup->sweep_start_s(k));
      poses.push_back(setup->lidar_pose(stamps.back()));
    }
    DatasetWriter(dir, d).write_sequence(poses, stamps);
  };
  plan.unit_paths = [&](std::size_t k) {
    std::vector<std::string> files =
        DatasetWriter(std::filesystem::path(), d).sweep_files(k, setup->sweep_start_s(k));
    if (o.figures) {
      files.push_back("figures/" + frame_name(k) + "_top_down.png");
      files.push_back("figures/" + frame_name(k) + "_range.png");
    }
    return files;
  };
  plan.make_units = [&](const std::vector<std::size_t>& units, const std::filesystem::path& dir) {
    std::vector<std::map<std::string, std::uint64_t>> totals;
    for (std::size_t k : units) {
      const Scan scan = simulate_sweep(*setup, k, root);
      DatasetWriter(dir, d).write_sweep(k, scan);
      if (o.figures) {
        const auto top = top_down_png(scan.cloud);
        io::write_file_atomic(dir / "figures" / (frame_name(k) + "_top_down.png"),
                              std::string(top.begin(), top.end()));
        const auto range = range_image_png(scan.cloud, setup->lidar->spec().elevation_rad);
        io::write_file_atomic(dir / "figures" / (frame_name(k) + "_range.png"),
                              std::string(range.begin(), range.end()));
      }
      totals.push_back({{"points", scan.cloud.size()}});
    }
    return totals;
  };
  const GenerationResult r = generate_sharded(plan, o.out, o.shard);
  const std::uint64_t points = r.totals.count("points") ? r.totals.at("points") : 0;
  std::cout << generation_summary(r, o.shard, "sweeps") << " (" << points << " points) into "
            << o.out.string() << "\n";
  return 0;
}

}  // namespace sb::tools
