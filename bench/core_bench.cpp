// Throughput of the core readers and metrics on real data: a KITTI HDL-64E scan and the sequence
// 07 ground truth. Run: build/bench/statebench_core_bench
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "core/io/kitti.hpp"
#include "core/metrics/kitti_drift.hpp"
#include "core/metrics/trajectory_error.hpp"

namespace {

std::filesystem::path real_data() {
  if (const char* env = std::getenv("STATEBENCH_SHARED_DIR")) {
    return std::filesystem::path(env) / "data" / "real";
  }
  return std::filesystem::path(STATEBENCH_SHARED_DIR) / "data" / "real";
}

void BM_ReadKittiScan(benchmark::State& state) {
  const auto path = real_data() / "kitti_seq07" / "0000000000.bin";
  std::size_t points = 0;
  for (auto _ : state) {
    const sb::PointCloud cloud = sb::io::read_kitti_scan(path);
    points = cloud.size();
    benchmark::DoNotOptimize(cloud.xyz.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
}
BENCHMARK(BM_ReadKittiScan)->Unit(benchmark::kMillisecond);

void BM_KittiDriftSequence07(benchmark::State& state) {
  const sb::Trajectory gt = sb::io::read_kitti_trajectory(real_data() / "kitti_poses" / "07.txt");
  for (auto _ : state) {
    benchmark::DoNotOptimize(sb::metrics::kitti_drift(gt, gt).translation_pct);
  }
}
BENCHMARK(BM_KittiDriftSequence07)->Unit(benchmark::kMillisecond);

void BM_AteSe3Sequence07(benchmark::State& state) {
  const sb::Trajectory gt = sb::io::read_kitti_trajectory(real_data() / "kitti_poses" / "07.txt");
  for (auto _ : state) {
    benchmark::DoNotOptimize(sb::metrics::absolute_trajectory_error(gt, gt).rmse_m);
  }
}
BENCHMARK(BM_AteSe3Sequence07)->Unit(benchmark::kMillisecond);

}  // namespace
