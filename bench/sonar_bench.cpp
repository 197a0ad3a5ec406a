// The forward-looking sonar renderer: frames per second for a Gemini 720i-class ping (256 beams x
// 1000 range bins) in a pool-like scene, with multipath on and off, on 2 threads (issue 6
// "Targets: Speed": >= 20 frames/s, aim 100). The scene is built here from sim/world/shapes: a
// tiled floor, four walls, a mirror-like water surface, an X of pipes, a standing pipe and a
// block.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/random/stream.hpp"
#include "sim/sonar/sonar_renderer.hpp"
#include "sim/sonar/sonar_spec.hpp"
#include "sim/world/shapes.hpp"
#include "sim/world/world.hpp"

namespace {

using sb::sim::Material;
using sb::sim::ObjectClass;
using sb::sim::ObjectInfo;

ObjectInfo info(const char* name, float reflectivity, float specular) {
  return ObjectInfo{name, ObjectClass::kWall, Material{reflectivity, specular}};
}

// A 20 m x 10 m pool, 3 m of water, targets 5-8 m in front of the sonar.
const sb::sim::World& pool() {
  static const sb::sim::World world = [] {
    sb::sim::World w;
    const auto id = sb::geom::Pose::Identity();
    w.add_static(sb::sim::box_at({0, 0, -0.25f}, {20, 10, 0.5f}), id, info("floor", 0.6f, 0.4f));
    w.add_static(sb::sim::box_at({10.25f, 0, 1.75f}, {0.5f, 10, 3.5f}), id,
                 info("wall", 0.7f, 0.3f));
    w.add_static(sb::sim::box_at({-10.25f, 0, 1.75f}, {0.5f, 10, 3.5f}), id,
                 info("wall", 0.7f, 0.3f));
    w.add_static(sb::sim::box_at({0, 5.25f, 1.75f}, {20, 0.5f, 3.5f}), id,
                 info("wall", 0.7f, 0.3f));
    w.add_static(sb::sim::box_at({0, -5.25f, 1.75f}, {20, 0.5f, 3.5f}), id,
                 info("wall", 0.7f, 0.3f));
    w.add_static(sb::sim::box_at({0, 0, 3.005f}, {21, 11, 0.01f}), id, info("surface", 0.0f, 1.0f));
    const sb::sim::Mesh pipe = sb::sim::cylinder(0.05f, 2.0f, 16);
    for (double yaw : {0.7854, -0.7854}) {
      sb::geom::Pose p = sb::geom::Pose::Identity();
      p.translation() = Eigen::Vector3d(1.0, 0.0, 0.1);
      p.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(sb::geom::kPi / 2, Eigen::Vector3d::UnitY()))
                       .toRotationMatrix();
      p.translation() -= p.linear() * Eigen::Vector3d(0, 0, 1.0);  // centre the pipe
      w.add_static(pipe, p, info("pipe", 0.8f, 0.2f));
    }
    sb::geom::Pose post = sb::geom::Pose::Identity();
    post.translation() = Eigen::Vector3d(3.0, 2.0, 0.0);
    w.add_static(sb::sim::cylinder(0.1f, 1.5f, 24), post, info("post", 0.8f, 0.2f));
    w.add_static(sb::sim::box_at({2.5f, -2.0f, 0.2f}, {0.4f, 0.2f, 0.4f}), id,
                 info("block", 0.9f, 0.1f));
    w.prepare(0.0, 1.0);
    return w;
  }();
  return world;
}

sb::sim::SonarSpec gemini() {
  sb::sim::SonarSpec spec;  // the header defaults are a Gemini 720i at 30 m, 256 x 1000
  spec.name = "gemini_720i";
  spec.max_range_m = 20.0;
  return spec;
}

void BM_SonarPing(benchmark::State& state) {
  sb::sim::SonarRenderOptions options;
  options.multipath = state.range(0) != 0;
  options.threads = static_cast<int>(state.range(1));
  const sb::sim::SonarRenderer renderer(pool(), gemini(), options);
  const sb::geom::Pose pose = sb::sim::sonar_pose({-5.0, 0.0, 1.5}, 0.0, 0.1745);
  const sb::RandomStream rng(7);
  std::uint64_t index = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.render(pose, 0.5, index++, rng));
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SonarPing)
    ->ArgNames({"multipath", "threads"})
    ->Args({1, 2})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The ray casting and echo accumulation alone (no TVG, noise, speckle or log compression).
void BM_SonarEchoOnly(benchmark::State& state) {
  sb::sim::SonarRenderOptions options;
  options.threads = 2;
  const sb::sim::SonarRenderer renderer(pool(), gemini(), options);
  const sb::geom::Pose pose = sb::sim::sonar_pose({-5.0, 0.0, 1.5}, 0.0, 0.1745);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.echo(pose, 0.5));
}
BENCHMARK(BM_SonarEchoOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
