// DAE inference on a 600 x 600 projection with 2 torch threads (issue 4 target: <= 50 ms on
// 2 cores): the seed's network (32/64 channels) against the light one (8/16, strided first stage),
// the fast one (16/32 on 4 x 4 blocks, also in bfloat16: BM_DaeFast600Bf16, and at width 8:
// BM_DaeFastWidthBf16/8), and the light one at other widths (BM_DaeWidth/4: 4/8 channels,
// /6: 6/12). BM_DaeVoxelFilter times the whole dae-voxel pre-processing, with its steps apart.
// Weights are random: the time of a forward pass does not depend on them.
//   build/bench/statebench_dae_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/random/stream.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/lidar/dae.hpp"

namespace {

// An HDL-32E-like scan: 32 rings of 1800 returns on flat ground and walls, 15 % uniform noise.
sb::PointCloud scan() {
  sb::RandomStream rng(1);
  sb::PointCloud c;
  for (int ring = 0; ring < 32; ++ring) {
    const double el = (-30.67 + ring * 1.33) * M_PI / 180.0;
    for (int k = 0; k < 1800; ++k) {
      const double az = 2 * M_PI * k / 1800;
      double r = el < 0 ? 1.8 / std::tan(-el) : 40.0;
      r = std::min(r, 20.0 + 30.0 * std::abs(std::sin(3 * az)));
      c.push_back(Eigen::Vector3d(r * std::cos(az) * std::cos(el), r * std::sin(az) * std::cos(el),
                                  r * std::sin(el))
                      .cast<float>());
    }
  }
  const std::size_t n = c.size();
  for (std::size_t i = 0; i < n * 15 / 100; ++i) {
    c.push_back(Eigen::Vector3d(rng.uniform(-70, 70), rng.uniform(-70, 70), rng.uniform(-2, 2))
                    .cast<float>());
  }
  return c;
}

// Times body(filter) on a 2-thread untrained network of `arch`, after one warm-up call (oneDNN
// picks and caches its kernels on the first), with the network's own share as a counter.
template <class Body>
void time_filter(benchmark::State& state, const sb::est::DaeArchitecture& arch,
                 sb::est::DaePrecision precision, Body body) {
  sb::learn::set_threads(2, 1);
  sb::est::DaeFilter filter = sb::est::DaeFilter::untrained(arch, {});
  filter.set_precision(precision);
  body(filter);
  double network_s = 0;
  for (auto _ : state) {
    body(filter);
    network_s += filter.last_inference_s();
  }
  state.counters["network_ms"] = 1e3 * network_s / static_cast<double>(state.iterations());
}

void run(benchmark::State& state, const sb::est::DaeArchitecture& arch,
         sb::est::DaePrecision precision = sb::est::DaePrecision::float32) {
  const sb::est::TopDownProjection projection = sb::est::project_top_down(scan(), {});
  time_filter(state, arch, precision,
              [&](const sb::est::DaeFilter& f) { benchmark::DoNotOptimize(f.mask(projection)); });
}

void BM_DaeSeed600(benchmark::State& state) { run(state, sb::est::DaeArchitecture::seed()); }
void BM_DaeLight600(benchmark::State& state) { run(state, sb::est::DaeArchitecture::light()); }
void BM_DaeFast600(benchmark::State& state) { run(state, sb::est::DaeArchitecture::fast()); }
void BM_DaeFast600Bf16(benchmark::State& state) {
  run(state, sb::est::DaeArchitecture::fast(), sb::est::DaePrecision::bfloat16);
}

sb::est::DaeArchitecture fast_width(int width) {
  sb::est::DaeArchitecture a = sb::est::DaeArchitecture::fast();
  a.width = width;
  return a;
}

// The fast network at another width (BM_DaeFastWidthBf16/8: 8/16 channels, the network of
// models/weights/dae_campus4_fast8.pt), in bfloat16.
void BM_DaeFastWidthBf16(benchmark::State& state) {
  run(state, fast_width(static_cast<int>(state.range(0))), sb::est::DaePrecision::bfloat16);
}

void BM_DaeWidth(benchmark::State& state) {
  sb::est::DaeArchitecture a = sb::est::DaeArchitecture::light();
  a.width = static_cast<int>(state.range(0));
  run(state, a);
}

// The whole pre-processing of one scan as the odometry runner's dae-voxel does it: projection,
// network, mask and voxel means of the kept pixels' points.
void BM_DaeVoxelFilter(benchmark::State& state, const sb::est::DaeArchitecture& arch,
                       sb::est::DaePrecision precision) {
  const sb::PointCloud cloud = scan();
  time_filter(state, arch, precision, [&](const sb::est::DaeFilter& f) {
    benchmark::DoNotOptimize(f.filter(cloud, sb::est::DaeMode::voxel));
  });
  state.counters["points"] = static_cast<double>(cloud.size());
  // The steps apart, outside the timed loop: projection, mask (network included), voxel means.
  sb::learn::set_threads(2, 1);
  sb::est::DaeFilter filter = sb::est::DaeFilter::untrained(arch, {});
  filter.set_precision(precision);
  using clock = std::chrono::steady_clock;
  double project_s = 0, mask_s = 0, voxel_s = 0;
  const int repeats = 20;
  for (int r = 0; r <= repeats; ++r) {
    const auto t0 = clock::now();
    const sb::est::TopDownProjection projection = sb::est::project_top_down(cloud, {});
    const auto t1 = clock::now();
    const std::vector<std::uint8_t> keep = filter.mask(projection);
    const auto t2 = clock::now();
    benchmark::DoNotOptimize(sb::est::pixel_centroids(cloud, projection, keep, 0.25, 1));
    const auto t3 = clock::now();
    if (r == 0) continue;  // warm-up
    project_s += std::chrono::duration<double>(t1 - t0).count();
    mask_s += std::chrono::duration<double>(t2 - t1).count();
    voxel_s += std::chrono::duration<double>(t3 - t2).count();
  }
  state.counters["project_ms"] = 1e3 * project_s / repeats;
  state.counters["mask_ms"] = 1e3 * mask_s / repeats;
  state.counters["voxel_ms"] = 1e3 * voxel_s / repeats;
}

BENCHMARK(BM_DaeSeed600)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DaeLight600)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DaeFast600)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DaeFast600Bf16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DaeFastWidthBf16)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DaeWidth)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_DaeVoxelFilter, light, sb::est::DaeArchitecture::light(),
                  sb::est::DaePrecision::float32)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_DaeVoxelFilter, fast, sb::est::DaeArchitecture::fast(),
                  sb::est::DaePrecision::float32)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_DaeVoxelFilter, fast_bf16, sb::est::DaeArchitecture::fast(),
                  sb::est::DaePrecision::bfloat16)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_DaeVoxelFilter, fast8_bf16, fast_width(8), sb::est::DaePrecision::bfloat16)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
