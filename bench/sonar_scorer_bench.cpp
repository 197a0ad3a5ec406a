// The sonar frame scorers: milliseconds per frame on 1 and 2 threads at the default input (96 x
// 128), from a 1000-bin x 256-beam ping (the simulator's size) through resizing to the score. The
// weights come from one short training on speckle frames: the timing does not depend on their
// values, except for dct-svm, whose cost grows with its support vectors (here up to the 48 training
// frames).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/random/stream.hpp"
#include "core/types/sonar_ping.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/sonar/frame_scorer.hpp"

namespace {

sb::SonarPing speckle_ping(sb::RandomStream& rng, bool bright_band) {
  sb::SonarPing p;
  p.intensity.resize(1000, 256);
  for (int b = 0; b < 256; ++b) p.bearings_rad.push_back(static_cast<float>(b - 128) * 0.008f);
  for (int r = 0; r < 1000; ++r) p.ranges_m.push_back(0.02f * static_cast<float>(r + 1));
  for (int r = 0; r < 1000; ++r) {
    for (int c = 0; c < 256; ++c) {
      const double level = bright_band && r > 400 && r < 420 ? 150.0 : 30.0;
      p.intensity(r, c) = static_cast<float>(
          std::min(255.0, level * std::sqrt(-2.0 * std::log(1.0 - rng.uniform()))));
    }
  }
  return p;
}

sb::est::FrameScorer trained(sb::est::ScorerKind kind, const sb::est::ScorerInput& input,
                             std::vector<sb::SonarPing>& pings) {
  sb::RandomStream rng(5);
  std::vector<int> labels;
  for (int i = 0; i < 64; ++i) {
    pings.push_back(speckle_ping(rng, i % 2 == 1));
    labels.push_back(i % 2);
  }
  std::vector<const sb::SonarPing*> train, validation;
  std::vector<int> train_labels, validation_labels;
  for (int i = 0; i < 64; ++i) {
    (i < 48 ? train : validation).push_back(&pings[static_cast<std::size_t>(i)]);
    (i < 48 ? train_labels : validation_labels).push_back(labels[static_cast<std::size_t>(i)]);
  }
  sb::est::ScorerTrainOptions o;
  o.input = input;
  o.epochs = 1;
  return sb::est::FrameScorer::train(kind, train, train_labels, validation, validation_labels, o);
}

void BM_Score(benchmark::State& state) {
  const auto kind = static_cast<sb::est::ScorerKind>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  sb::learn::set_threads(2, 1);
  std::vector<sb::SonarPing> pings;
  const sb::est::FrameScorer scorer = trained(kind, sb::est::ScorerInput{}, pings);
  sb::learn::set_threads(threads, 1);
  const sb::SonarPing& ping = pings[1];
  for (auto _ : state) benchmark::DoNotOptimize(scorer.score(ping));
  state.SetLabel(sb::est::scorer_kind_name(kind) + ", " + std::to_string(threads) + " thread(s), " +
                 std::to_string(scorer.parameter_count()) + " parameters");
}

}  // namespace

// Arguments: kind (ScorerKind), torch intra-op threads. On a machine shared with other jobs the
// 2-thread numbers suffer most (each parallel region waits for both cores); compare with 1 thread.
BENCHMARK(BM_Score)
    ->ArgsProduct({{static_cast<int>(sb::est::ScorerKind::kAtrous),
                    static_cast<int>(sb::est::ScorerKind::kCnn2),
                    static_cast<int>(sb::est::ScorerKind::kCnn3),
                    static_cast<int>(sb::est::ScorerKind::kDctSvm)},
                   {1, 2}})
    ->Unit(benchmark::kMillisecond);

// The atrous scorer at larger inputs (rows, cols), 2 threads: what the default 96 x 128 buys.
void BM_AtrousInputSize(benchmark::State& state) {
  sb::learn::set_threads(2, 1);
  std::vector<sb::SonarPing> pings;
  const sb::est::ScorerInput input{static_cast<int>(state.range(0)),
                                   static_cast<int>(state.range(1))};
  const sb::est::FrameScorer scorer = trained(sb::est::ScorerKind::kAtrous, input, pings);
  sb::learn::set_threads(2, 1);
  for (auto _ : state) benchmark::DoNotOptimize(scorer.score(pings[1]));
}

BENCHMARK(BM_AtrousInputSize)
    ->Args({96, 128})
    ->Args({192, 128})
    ->Args({192, 256})
    ->Args({384, 256})
    ->Unit(benchmark::kMillisecond);
