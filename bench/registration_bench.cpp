// The ICP family on a real KITTI pair (sequence 07, scans 1 onto 0, HDL-64E, ~122k points each)
// and on a simulated HDL-32E pair (campus session 1, sweeps 251 onto 250 of its held-out end:
// ~52k returns, and ~60k with the 15 % noise points the seed experiments add), presets of
// estimators/lidar/registration, 2 threads. Each iteration is one whole register_clouds call:
// target k-d tree, target normals, source voxels and the Gauss-Newton loop. Counters: error
// against ground truth (cm, deg), iterations, source points after voxels.
//
//   build/bench/statebench_registration_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "core/io/kitti.hpp"
#include "core/metrics/pose_error.hpp"
#include "core/types/point_label.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/lidar/dae.hpp"
#include "estimators/lidar/registration/kdtree.hpp"
#include "estimators/lidar/registration/registration.hpp"
#include "tools/run/scenario_file.hpp"
#include "tools/runners/lidar_setup.hpp"

namespace {

const std::filesystem::path kSeq07 =
    std::filesystem::path(STATEBENCH_SHARED_DIR) / "data" / "real" / "kitti_seq07";

struct KittiPair {
  sb::PointCloud target, source;  // scans 0 and 1
  sb::geom::Pose truth;           // p_0 = T_01 p_1
};

const KittiPair& kitti_pair() {
  static const KittiPair pair = [] {
    KittiPair p;
    p.target = sb::io::read_kitti_scan(kSeq07 / "0000000000.bin");
    p.source = sb::io::read_kitti_scan(kSeq07 / "0000000001.bin");
    std::ifstream in(kSeq07 / "gt_relative_velo.txt");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream s(line);
      int i = 0, j = 0;
      double m[12];
      s >> i >> j;
      for (double& v : m) s >> v;
      if (i == 0 && j == 1) p.truth = sb::geom::Pose(sb::geom::from_3x4(m));
    }
    return p;
  }();
  return pair;
}

// Simulated once per process (a few seconds): the sweeps are those `statebench generate` writes.
sb::PointCloud without_noise(const sb::PointCloud& c) {
  sb::PointCloud out;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!sb::label_is_noise(c.label[i])) {
      out.push_back(c.xyz[i], c.intensity[i], c.time_s[i], c.ring[i], c.label[i]);
    }
  }
  return out;
}

const KittiPair& hdl32e_pair(bool noise) {
  static const KittiPair noisy = [] {
    const sb::tools::ScenarioFile session = sb::tools::load_scenario(
        std::filesystem::path(STATEBENCH_SOURCE_DIR) / "scenarios/lidar/campus_session_1.yaml");
    const sb::RandomStream root(session.seed);
    auto setup = sb::tools::make_lidar_setup(session.resolved, root);
    KittiPair p;
    p.target = sb::tools::simulate_sweep(*setup, 250, root).cloud;
    p.source = sb::tools::simulate_sweep(*setup, 251, root).cloud;
    p.truth = sb::geom::between(setup->lidar_pose(setup->sweep_start_s(250)),
                                setup->lidar_pose(setup->sweep_start_s(251)));
    return p;
  }();
  static const KittiPair clean = [] {
    KittiPair p = noisy;
    p.target = without_noise(noisy.target);
    p.source = without_noise(noisy.source);
    return p;
  }();
  return noise ? noisy : clean;
}

void register_pair(benchmark::State& state, const KittiPair& p, const std::string& method) {
  const sb::est::RegistrationOptions o = sb::est::registration_preset(method);
  sb::est::RegistrationResult r;
  for (auto _ : state) {
    r = sb::est::register_clouds(p.source, p.target, o);
    benchmark::DoNotOptimize(r.transform);
  }
  const sb::metrics::PoseError e = sb::metrics::pose_error(r.transform, p.truth);
  state.counters["err_cm"] = 100.0 * e.translation_m;
  state.counters["err_deg"] = e.rotation_deg;
  state.counters["iterations"] = r.iterations;
  state.counters["source_pts"] = static_cast<double>(r.source_points);
}

void BM_Register(benchmark::State& state, const std::string& method) {
  register_pair(state, kitti_pair(), method);
}

void BM_RegisterHdl32e(benchmark::State& state, const std::string& method) {
  register_pair(state, hdl32e_pair(false), method);
}

void BM_RegisterHdl32eNoisy(benchmark::State& state, const std::string& method) {
  register_pair(state, hdl32e_pair(true), method);
}

// One pair of the seed protocol (issue 4: DAE + IRLS-ICP >= 5x faster than IRLS-ICP), the whole
// pair timed as the odometry runner times it: IRLS-ICP on the raw noisy clouds (no voxels, as in
// scenarios/lidar/seed_validation.yaml), against the shipped fast DAE's dae-voxel pre-processing
// of both scans followed by IRLS-ICP on what it keeps, in float32 and in bfloat16; and the
// configuration of scenarios/lidar/seed_validation_fast8.yaml (the width-8 network, bfloat16,
// 0.5 m voxels). Counters: the pre-processing of both scans and the registration, in ms.
struct SeedPairDae {
  bool dae = false;
  sb::est::DaePrecision precision = sb::est::DaePrecision::float32;
  const char* weights = "dae_campus4_fast.pt";
  int voxel_cells = 1;
};

void BM_SeedPair(benchmark::State& state, const SeedPairDae& d) {
  const KittiPair& p = hdl32e_pair(true);
  sb::learn::set_threads(2, 1);
  std::optional<sb::est::DaeFilter> filter;
  const bool dae = d.dae;
  if (dae) {
    filter = sb::est::DaeFilter::load(std::filesystem::path(STATEBENCH_SOURCE_DIR) /
                                      "models/weights" / d.weights);
    filter->set_precision(d.precision);
    filter->set_voxel_cells(d.voxel_cells);
    benchmark::DoNotOptimize(filter->filter(p.target, sb::est::DaeMode::voxel));  // warm-up
  }
  sb::est::RegistrationOptions o = sb::est::registration_preset("irls-icp");
  o.source_voxel_m = 0;
  sb::est::RegistrationResult r;
  double pre_s = 0, reg_s = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    if (dae) {
      const sb::PointCloud target = filter->filter(p.target, sb::est::DaeMode::voxel);
      const sb::PointCloud source = filter->filter(p.source, sb::est::DaeMode::voxel);
      pre_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      r = sb::est::register_clouds(source, target, o);
    } else {
      r = sb::est::register_clouds(p.source, p.target, o);
    }
    reg_s += r.time_s;
    benchmark::DoNotOptimize(r.transform);
  }
  const double n = static_cast<double>(state.iterations());
  const sb::metrics::PoseError e = sb::metrics::pose_error(r.transform, p.truth);
  state.counters["pre_ms"] = 1e3 * pre_s / n;
  state.counters["reg_ms"] = 1e3 * reg_s / n;
  state.counters["err_cm"] = 100.0 * e.translation_m;
  state.counters["err_deg"] = e.rotation_deg;
  state.counters["iterations"] = r.iterations;
}

// The part of every call that does not depend on the method: the target k-d tree.
void BM_TargetTree(benchmark::State& state) {
  const KittiPair& p = kitti_pair();
  for (auto _ : state) {
    sb::est::KdTree tree(p.target);
    benchmark::DoNotOptimize(tree.size());
  }
}

BENCHMARK_CAPTURE(BM_Register, plane_icp, std::string("plane-icp"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Register, irls_icp, std::string("irls-icp"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Register, point_icp, std::string("point-icp"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Register, gicp, std::string("gicp"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TargetTree)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SeedPair, irls_icp, SeedPairDae{})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_SeedPair, dae_voxel_irls_icp, SeedPairDae{true})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_SeedPair, dae_voxel_irls_icp_bf16,
                  SeedPairDae{true, sb::est::DaePrecision::bfloat16})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_SeedPair, dae_voxel2_irls_icp_fast8_bf16,
                  SeedPairDae{true, sb::est::DaePrecision::bfloat16, "dae_campus4_fast8.pt", 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RegisterHdl32e, plane_icp, std::string("plane-icp"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RegisterHdl32e, irls_icp, std::string("irls-icp"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RegisterHdl32eNoisy, plane_icp, std::string("plane-icp"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RegisterHdl32eNoisy, irls_icp, std::string("irls-icp"))
    ->Unit(benchmark::kMillisecond);

}  // namespace
