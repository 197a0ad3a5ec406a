// The PCL baselines on a real KITTI HDL-64E pair (seq 07 scans 1 onto 0): statistical outlier
// removal with the seed's parameters and the voxel grid on a full scan, pcl-icp and pcl-gicp on
// the pair after a 0.2 m voxel grid, with their errors against ground truth as counters.
// Run: build/bench/statebench_pcl_bench --benchmark_min_time=1x (SOR takes seconds a call)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/io/kitti.hpp"
#include "core/metrics/pose_error.hpp"
#include "estimators/lidar/filters.hpp"
#include "estimators/lidar/pcl_registration.hpp"

namespace {

std::filesystem::path kitti_dir() {
  const char* env = std::getenv("STATEBENCH_SHARED_DIR");
  return std::filesystem::path(env ? env : STATEBENCH_SHARED_DIR) / "data" / "real" / "kitti_seq07";
}

sb::PointCloud scan(int index) {
  return sb::io::read_kitti_scan(kitti_dir() / ("000000000" + std::to_string(index) + ".bin"));
}

// T_01 (points of scan 1 into scan 0) from gt_relative_velo.txt.
sb::geom::Pose gt_01() {
  const auto path = kitti_dir() / "gt_relative_velo.txt";
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string i, j;
    double m[12];
    if (!(s >> i >> j) || i != "000000" || j != "000001") continue;
    for (double& v : m) s >> v;
    if (s) {
      sb::geom::Pose T = sb::geom::from_3x4(m);
      T.linear() = sb::geom::orthonormalize(T.linear());
      return T;
    }
  }
  throw std::runtime_error(path.string() + ": no line '000000 000001' with 12 numbers");
}

void BM_PclSorKittiScan(benchmark::State& state) {
  const sb::PointCloud cloud = scan(0);
  const sb::est::SorOptions options;  // mean_k 500, std_multiplier 0.25
  std::size_t kept = 0;
  for (auto _ : state) {
    const sb::est::FilterResult r = sb::est::statistical_outlier_removal(cloud, options);
    kept = r.cloud.size();
    benchmark::DoNotOptimize(r.cloud.xyz.data());
  }
  state.counters["points_in"] = static_cast<double>(cloud.size());
  state.counters["points_out"] = static_cast<double>(kept);
}
BENCHMARK(BM_PclSorKittiScan)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_VoxelGridKittiScan(benchmark::State& state) {
  const sb::PointCloud cloud = scan(0);
  sb::est::VoxelOptions options;
  options.leaf_m = static_cast<double>(state.range(0)) / 100.0;
  std::size_t kept = 0;
  for (auto _ : state) {
    const sb::est::FilterResult r = sb::est::voxel_grid(cloud, options);
    kept = r.cloud.size();
    benchmark::DoNotOptimize(r.cloud.xyz.data());
  }
  state.counters["points_in"] = static_cast<double>(cloud.size());
  state.counters["points_out"] = static_cast<double>(kept);
}
BENCHMARK(BM_VoxelGridKittiScan)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

void BM_PclRegistrationKittiPair(benchmark::State& state, const std::string& method) {
  sb::est::VoxelOptions voxel;
  voxel.leaf_m = 0.2;
  const sb::PointCloud target = sb::est::voxel_grid(scan(0), voxel).cloud;
  const sb::PointCloud source = sb::est::voxel_grid(scan(1), voxel).cloud;
  const sb::geom::Pose gt = gt_01();
  const sb::est::PclRegistrationOptions options;  // 1 m, 50 iterations, defaults
  sb::est::PclRegistrationResult r;
  for (auto _ : state) {
    r = sb::est::register_with_pcl(method, source, target, options);
    benchmark::DoNotOptimize(r.transform);
  }
  const sb::metrics::PoseError e = sb::metrics::pose_error(r.transform, gt);
  state.counters["err_t_cm"] = 100.0 * e.translation_m;
  state.counters["err_r_deg"] = e.rotation_deg;
  state.counters["iterations"] = r.iterations;
  state.counters["converged"] = r.converged ? 1.0 : 0.0;
  state.counters["points_src"] = static_cast<double>(source.size());
  state.counters["points_tgt"] = static_cast<double>(target.size());
}
BENCHMARK_CAPTURE(BM_PclRegistrationKittiPair, pcl_icp, std::string("pcl-icp"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PclRegistrationKittiPair, pcl_gicp, std::string("pcl-gicp"))
    ->Unit(benchmark::kMillisecond);

}  // namespace
