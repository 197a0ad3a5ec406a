// BVH build of the default campus world (issue 3: >= 200k triangles, build under 1 s).
//   build/bench/statebench_world_bench --benchmark_filter=Campus
#include <benchmark/benchmark.h>

#include "sim/world/procedural.hpp"

namespace {

void BM_CampusStaticBvhBuild(benchmark::State& state) {
  const sb::sim::WorldParams params;  // the default campus
  double triangles = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sb::sim::World world;
    sb::sim::build_world(params, world);
    triangles = static_cast<double>(world.triangle_count());
    state.ResumeTiming();
    world.prepare(0.0, 0.1);
    state.SetIterationTime(world.static_build_s());
  }
  state.counters["triangles"] = triangles;
}
BENCHMARK(BM_CampusStaticBvhBuild)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_CampusGenerate(benchmark::State& state) {
  const sb::sim::WorldParams params;
  for (auto _ : state) {
    sb::sim::World world;
    benchmark::DoNotOptimize(sb::sim::build_world(params, world).triangle_count);
  }
}
BENCHMARK(BM_CampusGenerate)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
