// Full HDL-64E S2 sweeps with every effect on, in the default campus world (> 400k triangles),
// against bare Embree (World::intersect_bare, rtcIntersect1) and the
// World's packet path on the same rays, all on 2 threads.
//
//   build/bench/statebench_lidar_bench --benchmark_counters_tabular=true
//
// rays_per_s counts beams (firings x lasers, 133k a sweep); real_time_factor = simulated seconds
// per wall second. The targets of issue 3: >= 13 M rays/s (10x real time) and at least half the
// bare-Embree throughput.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "core/runtime/allocator.hpp"
#include "sim/lidar/sweep.hpp"
#include "sim/world/procedural.hpp"

namespace {

using sb::geom::Pose;
using sb::sim::World;

constexpr int kThreads = 2;
constexpr double kSpeed_mps = 10.0;

Pose at(double x, double y, double z, double yaw = 0.0) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

// The default procedural campus (sim/world/procedural): > 400k triangles, walking pedestrians.
World& scene() {
  static World world = [] {
    sb::keep_large_allocations();  // as the statebench CLI does
    World w(sb::sim::WorldOptions{kThreads});
    sb::sim::build_world(sb::sim::WorldParams{}, w);
    w.prepare(0.0, 10.0);
    return w;
  }();
  return world;
}

// Along the campus path loop (its east side runs along x = 60 m).
Pose platform(double t) { return at(60.0, -30.0 + kSpeed_mps * t, 1.73, 1.5707963 + 0.05 * t); }

sb::sim::LidarSimulator simulator(int divergence_samples) {
  sb::sim::LidarSimOptions o;  // rolling shutter, noise, quantisation, drop: on by default
  o.spurious_return_rate = 1e-3;
  o.training_noise = true;
  o.beam_divergence_samples = divergence_samples;
  o.threads = kThreads;
  const std::filesystem::path models = std::filesystem::path(STATEBENCH_SOURCE_DIR) / "models";
  return sb::sim::LidarSimulator(
      sb::sim::load_lidar_spec(sb::sim::find_lidar_spec("hdl64e_s2", models)), Pose::Identity(), o);
}

void report(benchmark::State& state, double beams_per_iteration, double rays_per_iteration,
            double sweep_s) {
  const auto n = static_cast<double>(state.iterations());
  state.counters["rays_per_s"] =
      benchmark::Counter(beams_per_iteration * n, benchmark::Counter::kIsRate);
  state.counters["cast_rays_per_s"] =
      benchmark::Counter(rays_per_iteration * n, benchmark::Counter::kIsRate);
  if (sweep_s > 0) {
    state.counters["real_time_factor"] =
        benchmark::Counter(sweep_s * n, benchmark::Counter::kIsRate);
  }
}

void BM_Hdl64Sweep(benchmark::State& state) {
  const World& world = scene();
  const auto sim = simulator(static_cast<int>(state.range(0)));
  const sb::RandomStream root(1);
  std::uint64_t i = 0;
  std::size_t points = 0;
  for (auto _ : state) {
    const sb::Scan scan = sim.sweep(world, platform, 0.5, root.substream("sweep"), i++);
    points = scan.cloud.size();
    benchmark::DoNotOptimize(scan.cloud.xyz.data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["triangles"] = static_cast<double>(world.triangle_count());
  state.counters["bvh_build_s"] = world.static_build_s();
  report(state, static_cast<double>(sim.beam_count()),
         static_cast<double>(sim.beam_count()) * static_cast<double>(state.range(0)),
         sim.sweep_duration_s());
}
BENCHMARK(BM_Hdl64Sweep)
    ->Arg(1)
    ->Arg(3)
    ->ArgName("divergence_samples")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

struct Rays {
  std::vector<Eigen::Vector3f> origins, directions;
  std::vector<double> times;
};

const Rays& sweep_rays() {
  static const Rays rays = [] {
    Rays r;
    simulator(1).sweep_rays(platform, 0.5, &r.origins, &r.directions, &r.times);
    return r;
  }();
  return rays;
}

// The same rays with rtcIntersect1 and nothing else, split over 2 threads.
void BM_BareEmbree(benchmark::State& state) {
  const World& world = scene();
  const Rays& r = sweep_rays();
  tbb::task_arena arena(kThreads);
  std::atomic<std::size_t> hits{0};
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, r.origins.size(), 1024),
                        [&](const tbb::blocked_range<std::size_t>& b) {
                          hits += world.intersect_bare(r.origins.data() + b.begin(),
                                                       r.directions.data() + b.begin(), b.size(),
                                                       120.0f);
                        });
    });
  }
  benchmark::DoNotOptimize(hits.load());
  report(state, static_cast<double>(r.origins.size()), static_cast<double>(r.origins.size()), 0.0);
}
BENCHMARK(BM_BareEmbree)->UseRealTime()->Unit(benchmark::kMillisecond);

// The same rays through World::intersect (16-wide coherent packets, hit bookkeeping), 2 threads.
void BM_WorldPackets(benchmark::State& state) {
  const World& world = scene();
  const Rays& r = sweep_rays();
  tbb::task_arena arena(kThreads);
  std::vector<sb::sim::RayHit> hits(r.origins.size());
  for (auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, r.origins.size(), 1024),
                        [&](const tbb::blocked_range<std::size_t>& b) {
                          world.intersect(r.origins.data() + b.begin(),
                                          r.directions.data() + b.begin(),
                                          r.times.data() + b.begin(), b.size(), 0.05f, 120.0f,
                                          hits.data() + b.begin());
                        });
    });
    benchmark::DoNotOptimize(hits.data());
  }
  report(state, static_cast<double>(r.origins.size()), static_cast<double>(r.origins.size()), 0.0);
}
BENCHMARK(BM_WorldPackets)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
