// Benchmarks of the sonar mapping back end: one ASFM solve with 5 frames and 6 landmarks (issue 6
// target <= 10 ms; the seed's factor graph took 77.1 ms), the "every frame" solve over a 400-frame
// orbit, and the frame proposer and association baseline over a 400-frame stream.
#include <benchmark/benchmark.h>

#include <cmath>

#include "estimators/sonar/asfm.hpp"
#include "estimators/sonar/association.hpp"
#include "estimators/sonar/proposer.hpp"
#include "tests/estimators/sonar_asfm_scene.hpp"

namespace {

using namespace sb;

// An ROV arc of `frames` poses over 45 deg of an orbit at 4 m, rising 1 m, looking at a 1.0 x
// 0.6 x 0.4 m box; clicks with 1 cm / 0.2 deg noise, navigation drifting by the given amount a
// step (1 cm / 0.2 deg for 5 frames seconds apart; 20 Hz frames drift 20x less a step).
test::AsfmScene scene_of(int frames, double arc_deg, double drift_m, double drift_deg) {
  test::AsfmSceneOptions o;
  o.frames = frames;
  o.arc_rad = geom::deg2rad(arc_deg);
  o.heave_m = 1.0;
  o.nav_step_sigma_m = drift_m;
  o.nav_step_sigma_rad = geom::deg2rad(drift_deg);
  o.range_sigma_m = 0.01;
  o.bearing_sigma_rad = geom::deg2rad(0.2);
  RandomStream rng(1);
  return test::make_asfm_scene(o, rng);
}

est::AsfmOptions solver_options(double drift_m, double drift_deg) {
  est::AsfmOptions o;
  o.range_sigma_m = 0.01;
  o.bearing_sigma_rad = geom::deg2rad(0.2);
  o.odometry_sigma_m = drift_m;
  o.odometry_sigma_rad = geom::deg2rad(drift_deg);
  return o;
}

// One solve of `frames` frames over an arc of arc_deg with the given navigation drift per step.
void solve_scene(benchmark::State& state, int frames, double arc_deg, double drift_m,
                 double drift_deg) {
  const test::AsfmScene scene = scene_of(frames, arc_deg, drift_m, drift_deg);
  const est::AsfmOptions options = solver_options(drift_m, drift_deg);
  est::AsfmResult r;
  for (auto _ : state) {
    r = est::solve_asfm(scene.frames, options);
    benchmark::DoNotOptimize(r.final_cost);
  }
  state.counters["iterations"] = r.iterations;
  state.counters["rms_aligned_cm"] =
      100.0 * est::landmark_error(r.landmarks, scene.landmarks).rms_aligned_m;
}

void BM_AsfmSolve5Frames6Landmarks(benchmark::State& state) {
  solve_scene(state, 5, 45.0, 0.01, 0.2);
}
BENCHMARK(BM_AsfmSolve5Frames6Landmarks)->Unit(benchmark::kMillisecond);

// The "every frame" baseline's problem size: 400 frames (20 s at 20 Hz) over a 90 deg arc.
void BM_AsfmSolve400Frames6Landmarks(benchmark::State& state) {
  solve_scene(state, 400, 90.0, 0.0005, 0.01);
}
BENCHMARK(BM_AsfmSolve400Frames6Landmarks)->Unit(benchmark::kMillisecond);

// 400 frames at 20 Hz; scores from a scorer that is sure about 40% of the frames, in runs.
std::vector<double> stream_scores(std::size_t n) {
  RandomStream rng(2);
  std::vector<double> scores(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool informative = std::sin(0.05 * static_cast<double>(i)) > 0.3;
    scores[i] = informative ? 0.98 + 0.02 * rng.uniform() : 0.9 * rng.uniform();
  }
  return scores;
}

void BM_ProposerStream400(benchmark::State& state) {
  const std::size_t n = 400;
  std::vector<double> stamps(n);
  for (std::size_t i = 0; i < n; ++i) stamps[i] = 0.05 * static_cast<double>(i);
  const std::vector<double> scores = stream_scores(n);
  est::ProposalRun run;
  for (auto _ : state) {
    run = est::run_proposer(stamps, scores, {}, [](std::size_t) { return 2.63; });
    benchmark::DoNotOptimize(run.finished_at_s);
  }
  state.counters["proposed"] = static_cast<double>(run.proposed.size());
  state.counters["finished_at_s"] = run.finished_at_s;
}
BENCHMARK(BM_ProposerStream400)->Unit(benchmark::kMicrosecond);

void BM_AssociationBaseline400(benchmark::State& state) {
  const test::AsfmScene scene = scene_of(400, 90.0, 0.0005, 0.01);
  const est::AsfmOptions options = solver_options(0.0005, 0.01);
  est::AssociationOptions association;
  association.frames_needed = 5;
  std::uint64_t seed = 1;
  std::size_t proposed = 0;
  double rms_m = 0.0;
  for (auto _ : state) {
    RandomStream rng(seed++);
    const est::AssociationRun run = est::run_association_baseline(
        scene.frames.size(), [&](std::size_t i) { return scene.frames[i]; }, association, rng);
    proposed = run.proposed.size();
    const est::AsfmResult r = est::solve_asfm(run.kept_frames, options);
    rms_m = est::landmark_error(r.landmarks, scene.landmarks).rms_aligned_m;
  }
  state.counters["proposed"] = static_cast<double>(proposed);
  state.counters["rms_aligned_cm"] = 100.0 * rms_m;
}
BENCHMARK(BM_AssociationBaseline400)->Unit(benchmark::kMillisecond);

}  // namespace
