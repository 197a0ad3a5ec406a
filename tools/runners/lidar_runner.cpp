#include "tools/runners/lidar_runner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "core/error.hpp"
#include "core/io/kitti.hpp"
#include "core/metrics/summary.hpp"
#include "core/report/figure.hpp"
#include "core/types/point_label.hpp"
#include "tools/eval/scan_stats.hpp"
#include "tools/generate/lidar_figures.hpp"
#include "tools/generate/manifest.hpp"
#include "tools/runners/lidar_setup.hpp"

namespace sb::tools {

namespace {

std::string cloud_bytes(const PointCloud& c) {
  std::string out;
  const auto put = [&out](const void* p, std::size_t n) {
    out.append(static_cast<const char*>(p), n);
  };
  put(c.xyz.data(), c.xyz.size() * sizeof(Eigen::Vector3f));
  put(c.intensity.data(), c.intensity.size() * sizeof(float));
  put(c.time_s.data(), c.time_s.size() * sizeof(float));
  put(c.ring.data(), c.ring.size() * sizeof(std::uint16_t));
  put(c.label.data(), c.label.size() * sizeof(std::int32_t));
  return out;
}

std::size_t non_noise(const PointCloud& c) {
  std::size_t n = 0;
  for (auto l : c.label) n += label_is_noise(l) ? 0 : 1;
  return n;
}

std::vector<PointCloud> read_kitti_folder(const std::filesystem::path& dir, std::size_t most) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".bin") files.push_back(e.path());
  }
  if (files.empty()) throw InputError::in_file(dir.string(), "holds no KITTI .bin scans");
  std::sort(files.begin(), files.end());
  if (files.size() > most) files.resize(most);
  std::vector<PointCloud> scans;
  for (const auto& f : files) scans.push_back(io::read_kitti_scan(f));
  return scans;
}

report::Series hist_series(const std::string& name, const std::vector<double>& h, double lo,
                           double bin) {
  report::Series s{name, {}, {}};
  for (std::size_t i = 0; i < h.size(); ++i) {
    s.x.push_back(lo + bin * (static_cast<double>(i) + 0.5));
    s.y.push_back(h[i]);
  }
  return s;
}

}  // namespace

void LidarRunner::add_schema(scenario::Section& top) const {
  add_lidar_sections(top);
  scenario::Section& m = top.add_section("lidar_eval", "what the lidar runner measures");
  m.add_bool("rerun", true, "simulate the first sweep again on one thread and compare bytes");
  m.add_path("compare_kitti_dir", "", "a folder of real KITTI .bin scans to compare with");
  m.add_int("compare_scans", 5, "real scans read from that folder at most").range(1, 1000);
}

void LidarRunner::check(const scenario::Value& resolved) const { check_lidar_sections(resolved); }

void LidarRunner::run(RunContext& ctx) const {
  const scenario::Value& eval = ctx.scenario.at("lidar_eval");
  auto setup = make_lidar_setup(ctx.scenario, ctx.rng);
  spdlog::info("world: {} objects, {} triangles; platform: {} poses; sensor {} ({} lasers)",
               setup->world.object_count(), setup->world.triangle_count(),
               setup->platform.ground_truth.size(), setup->lidar->spec().name,
               setup->lidar->spec().laser_count());

  std::vector<PointCloud> clouds;
  std::vector<double> points, noise_fraction;
  std::size_t total_beams = 0;
  double cast_s = 0.0;
  for (std::size_t k = 0; k < setup->sweeps; ++k) {
    const auto t = std::chrono::steady_clock::now();
    Scan scan = simulate_sweep(*setup, k, ctx.rng);
    cast_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    total_beams += setup->lidar->beam_count();
    points.push_back(static_cast<double>(scan.cloud.size()));
    noise_fraction.push_back(scan.cloud.empty() ? 0.0
                                                : 1.0 - static_cast<double>(non_noise(scan.cloud)) /
                                                            static_cast<double>(scan.cloud.size()));
    clouds.push_back(std::move(scan.cloud));
  }
  const metrics::Summary pts = metrics::summarize(points);
  nlohmann::json& m = ctx.metrics;
  m["sweeps"] = setup->sweeps;
  m["world"] = {{"triangles", setup->world.triangle_count()},
                {"objects", setup->world.object_count()},
                {"bvh_build_s", setup->world.static_build_s()}};
  m["points_per_scan"] = {{"mean", pts.mean}, {"min", pts.min}, {"max", pts.max}};
  m["noise_fraction"] = metrics::summarize(noise_fraction).mean;
  m["beams_per_scan"] = setup->lidar->beam_count();
  m["rays_per_s"] = cast_s > 0 ? static_cast<double>(total_beams) / cast_s : 0.0;
  m["realtime_factor"] =
      cast_s > 0 ? setup->sweep_s * static_cast<double>(setup->sweeps) / cast_s : 0.0;

  // Drop rate: the first sweep once more without ray drop; what it adds is what drop removed.
  {
    sim::LidarSimOptions no_drop = setup->lidar->options();
    no_drop.ray_drop = false;
    no_drop.training_noise = false;
    no_drop.spurious_return_rate = 0.0;
    sim::LidarSimulator lidar(setup->lidar->spec(), setup->lidar->mount(), no_drop);
    const double t0 = setup->sweep_start_s(0);
    setup->world.prepare(t0, t0 + setup->sweep_s, 2);
    const Scan all = lidar.sweep(
        setup->world, [&](double t) { return setup->platform_pose(t); }, t0,
        ctx.rng.substream("lidar/sweep").substream("0"), 0);
    const double kept = static_cast<double>(non_noise(clouds[0]));
    m["drop_rate"] = all.cloud.empty() ? 0.0 : 1.0 - kept / static_cast<double>(all.cloud.size());
    m["hit_fraction"] =
        static_cast<double>(all.cloud.size()) / static_cast<double>(setup->lidar->beam_count());
  }
  if (eval.at("rerun").as_bool()) {
    auto again = make_lidar_setup(ctx.scenario, ctx.rng, 1);
    const Scan s = simulate_sweep(*again, 0, ctx.rng);
    m["rerun_identical"] = cloud_bytes(s.cloud) == cloud_bytes(clouds[0]) ? 1 : 0;
    m["rerun_sha256"] = sha256_hex(cloud_bytes(s.cloud));
  }

  report::Table t("LIDAR scans");
  t.add_column("metric", report::NumberFormat::kFixed, 0)
      .add_column("value", report::NumberFormat::kGeneral, 6);
  t.add_row({std::string("sweeps"), static_cast<double>(setup->sweeps)});
  t.add_row({std::string("points per scan (mean)"), pts.mean});
  t.add_row({std::string("noise fraction"), m["noise_fraction"].get<double>()});
  t.add_row({std::string("drop rate"), m["drop_rate"].get<double>()});
  t.add_row({std::string("rays per second"), m["rays_per_s"].get<double>()});
  t.add_row({std::string("real-time factor"), m["realtime_factor"].get<double>()});
  t.add_row({std::string("world triangles"), static_cast<double>(setup->world.triangle_count())});

  const ScanStats sim_stats = scan_stats(clouds);
  const std::string kitti_dir = eval.at("compare_kitti_dir").as_string();
  if (!kitti_dir.empty()) {
    const ScanStats real = scan_stats(
        read_kitti_folder(kitti_dir, static_cast<std::size_t>(eval.at("compare_scans").as_int())));
    m["realism"] = {
        {"real_points_per_scan", real.points_per_scan},
        {"points_ratio", sim_stats.points_per_scan / real.points_per_scan},
        {"elevation_hist_distance",
         histogram_distance(sim_stats.elevation_hist, real.elevation_hist)},
        {"range_hist_distance", histogram_distance(sim_stats.range_hist, real.range_hist)},
        {"real_ground_fraction", real.ground_fraction},
        {"sim_ground_fraction", sim_stats.ground_fraction},
        {"real_mean_range_m", real.mean_range_m},
        {"sim_mean_range_m", sim_stats.mean_range_m}};
    report::Table r("Simulated against real KITTI scans");
    r.add_column("quantity", report::NumberFormat::kFixed, 0)
        .add_column("simulated", report::NumberFormat::kGeneral, 5)
        .add_column("real", report::NumberFormat::kGeneral, 5);
    r.add_row({std::string("points per scan"), sim_stats.points_per_scan, real.points_per_scan});
    r.add_row({std::string("ground fraction"), sim_stats.ground_fraction, real.ground_fraction});
    r.add_row({std::string("mean range [m]"), sim_stats.mean_range_m, real.mean_range_m});
    ctx.tables.push_back(r);
    if (ctx.scenario.find_path("outputs.figures")->as_bool()) {
      const ScanStatsOptions so;
      report::LinePlotOptions lo;
      lo.title = "Elevation angles of the returns";
      lo.x_label = "elevation [deg]";
      lo.y_label = "fraction of points";
      ctx.figures.push_back(
          {"elevation_hist.png", "Histogram of elevation angles: the ring structure.",
           report::line_plot({hist_series("simulated", sim_stats.elevation_hist,
                                          so.elevation_min_deg, so.elevation_bin_deg),
                              hist_series("real KITTI", real.elevation_hist, so.elevation_min_deg,
                                          so.elevation_bin_deg)},
                             lo)});
      lo.title = "Ranges of the returns";
      lo.x_label = "range [m]";
      ctx.figures.push_back(
          {"range_hist.png", "Histogram of ranges.",
           report::line_plot({hist_series("simulated", sim_stats.range_hist, 0.0, so.range_bin_m),
                              hist_series("real KITTI", real.range_hist, 0.0, so.range_bin_m)},
                             lo)});
    }
  }
  ctx.tables.insert(ctx.tables.begin(), t);
  if (ctx.scenario.find_path("outputs.figures")->as_bool()) {
    ctx.figures.push_back({"top_down.png",
                           "Top-down projection of the first sweep (the DAE input).",
                           top_down_png(clouds[0])});
    ctx.figures.push_back({"range_image.png", "Range image of the first sweep.",
                           range_image_png(clouds[0], setup->lidar->spec().elevation_rad)});
  }
}

}  // namespace sb::tools
