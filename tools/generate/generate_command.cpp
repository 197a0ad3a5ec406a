#include "tools/generate/generate_command.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "tools/cli/progress.hpp"
#include "tools/generate/arm_dataset.hpp"
#include "tools/generate/dataset_writer.hpp"
#include "tools/generate/lidar_figures.hpp"
#include "tools/generate/manifest.hpp"
#include "tools/generate/partial_dir.hpp"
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

int generate_dataset(const GenerateOptions& o) {
  if (std::filesystem::exists(o.out)) {
    throw UsageError("--out " + o.out.string() +
                     " exists; statebench does not overwrite datasets: choose a new folder");
  }
  const ScenarioFile sc = load_scenario(o.scenario);
  if (sc.runner->name() == "softarm") return generate_arm_dataset(sc, o);
  if (sc.runner->name() == "sonar") return generate_sonar_dataset(sc, o);
  if (sc.runner->name() != "lidar") {
    throw UsageError(o.scenario.string() + " is a '" + sc.runner->name() +
                     "' scenario; generate takes lidar, softarm or sonar scenarios");
  }
  DatasetOptions d;
  d.labels = o.labels == "npy"    ? DatasetOptions::Labels::kNpy
             : o.labels == "none" ? DatasetOptions::Labels::kNone
                                  : DatasetOptions::Labels::kLabel;
  d.timestamps = o.timestamps;
  d.ply = o.ply;
  d.nclt = o.nclt;
  d.tr = default_velo_to_cam();

  PartialDir partial{o.out.string() + ".partial"};
  std::filesystem::remove_all(partial.path);
  std::filesystem::create_directories(partial.path);
  const RandomStream root(sc.seed);
  auto setup = make_lidar_setup(sc.resolved, root);
  spdlog::info("{}: {} sweeps of {} in a {}-triangle world", sc.name, setup->sweeps,
               setup->lidar->spec().model, setup->world.triangle_count());
  const std::string resolved_yaml = scenario::to_yaml(sc.resolved);
  io::write_file_atomic(partial.path / "scenario.resolved.yaml", resolved_yaml);

  DatasetWriter writer(partial.path, d);
  Progress progress("generate " + sc.name, setup->sweeps);
  std::size_t points = 0;
  for (std::size_t k = 0; k < setup->sweeps; ++k) {
    const Scan scan = simulate_sweep(*setup, k, root);
    writer.add(scan, setup->lidar_pose(scan.stamp_s));
    points += scan.cloud.size();
    if (o.figures) {
      io::write_file_atomic(partial.path / "figures" / (frame_name(k) + "_top_down.png"), [&] {
        const auto png = top_down_png(scan.cloud);
        return std::string(png.begin(), png.end());
      }());
      const auto png = range_image_png(scan.cloud, setup->lidar->spec().elevation_rad);
      io::write_file_atomic(partial.path / "figures" / (frame_name(k) + "_range.png"),
                            std::string(png.begin(), png.end()));
    }
    progress.update(k + 1);
  }
  progress.finish();
  writer.finish();

  nlohmann::json header = {{"scenario", sc.name},
                           {"scenario_sha256", sha256_hex(resolved_yaml)},
                           {"seed", sc.seed},
                           {"sensor", setup->lidar->spec().name},
                           {"sweeps", setup->sweeps},
                           {"points", points},
                           {"libraries", library_versions()}};
  const nlohmann::json manifest = make_manifest(partial.path, header);
  io::write_file_atomic(partial.path / "manifest.json", manifest.dump(2) + "\n");
  std::filesystem::rename(partial.path, o.out);
  partial.keep = true;
  std::cout << "generated " << setup->sweeps << " sweeps (" << points << " points) into "
            << o.out.string() << "\n";
  return 0;
}

}  // namespace sb::tools
