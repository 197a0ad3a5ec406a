// The sonar frame scorers on a small synthetic task: speckle frames where the informative ones show
// a target of 3-4 bright line segments (triangle, square, X, T at random place, size and angle) and
// the others only speckle with a few bright blobs of the same total brightness (so the mean
// intensity does not tell them apart).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/metrics/classification.hpp"
#include "core/random/stream.hpp"
#include "core/types/sonar_ping.hpp"
#include "estimators/sonar/frame_scorer.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::est {
namespace {

constexpr int kRangeBins = 96;
constexpr int kBeams = 128;

struct Segment {
  double r0, c0, r1, c1;
};

double distance_to(const Segment& s, double r, double c) {
  const double dr = s.r1 - s.r0, dc = s.c1 - s.c0;
  const double t = std::clamp(((r - s.r0) * dr + (c - s.c0) * dc) / (dr * dr + dc * dc), 0.0, 1.0);
  return std::hypot(r - (s.r0 + t * dr), c - (s.c0 + t * dc));
}

// The corners of a unit shape (0: triangle, 1: square, 2: X, 3: T) as segments, scaled, rotated
// and placed at (row, col).
std::vector<Segment> target(int shape, double row, double col, double size, double angle) {
  std::vector<std::array<double, 4>> unit;
  if (shape == 0) {
    unit = {{-0.5, -0.5, -0.5, 0.5}, {-0.5, 0.5, 0.5, 0.0}, {0.5, 0.0, -0.5, -0.5}};
  } else if (shape == 1) {
    unit = {{-0.5, -0.5, -0.5, 0.5},
            {-0.5, 0.5, 0.5, 0.5},
            {0.5, 0.5, 0.5, -0.5},
            {0.5, -0.5, -0.5, -0.5}};
  } else if (shape == 2) {
    unit = {{-0.5, -0.5, 0.5, 0.5}, {-0.5, 0.5, 0.5, -0.5}, {0.0, -0.5, 0.0, 0.5}};
  } else {
    unit = {{-0.5, -0.5, -0.5, 0.5}, {-0.5, 0.0, 0.5, 0.0}, {0.5, -0.25, 0.5, 0.25}};
  }
  const double ca = std::cos(angle), sa = std::sin(angle);
  std::vector<Segment> out;
  for (const auto& u : unit) {
    const auto place = [&](double r, double c, double& pr, double& pc) {
      pr = row + size * (ca * r - sa * c);
      pc = col + size * (sa * r + ca * c);
    };
    Segment s{};
    place(u[0], u[1], s.r0, s.c0);
    place(u[2], u[3], s.r1, s.c1);
    out.push_back(s);
  }
  return out;
}

SonarPing frame(bool informative, RandomStream& rng) {
  SonarPing p;
  p.intensity.resize(kRangeBins, kBeams);
  for (int b = 0; b < kBeams; ++b) p.bearings_rad.push_back(static_cast<float>(b - 64) * 0.01f);
  for (int r = 0; r < kRangeBins; ++r) p.ranges_m.push_back(1.0f + 0.05f * static_cast<float>(r));
  std::vector<Segment> segments =
      target(static_cast<int>(rng.uniform_index(4)), rng.uniform(30, 66), rng.uniform(35, 93),
             rng.uniform(26, 40), rng.uniform(0, 3.14159265358979));
  std::vector<std::array<double, 3>> blobs;  // row, col, radius
  int blob_count = static_cast<int>(rng.uniform_index(3));
  if (!informative) {
    segments.clear();  // blobs only, about as much echo as a target's lines
    blob_count += 5;
  }
  for (int i = 0; i < blob_count; ++i) {
    blobs.push_back({rng.uniform(10, 86), rng.uniform(10, 118), rng.uniform(3.0, 5.5)});
  }
  for (int r = 0; r < kRangeBins; ++r) {
    for (int c = 0; c < kBeams; ++c) {
      double echo = 0.0;
      for (const Segment& s : segments)
        echo = std::max(echo, std::exp(-std::pow(distance_to(s, r, c) / 1.3, 2)));
      for (const auto& b : blobs) {
        echo = std::max(echo,
                        std::exp(-(std::pow(r - b[0], 2) + std::pow(c - b[1], 2)) / (b[2] * b[2])));
      }
      // Rayleigh speckle on the background and on the echo.
      const double speckle = std::sqrt(-2.0 * std::log(1.0 - rng.uniform()));
      p.intensity(r, c) = static_cast<float>(std::min(255.0, (28.0 + 130.0 * echo) * speckle));
    }
  }
  return p;
}

struct Dataset {
  std::vector<SonarPing> pings;
  std::vector<int> labels;
  std::vector<const SonarPing*> pointers() const {
    std::vector<const SonarPing*> out;
    for (const auto& p : pings) out.push_back(&p);
    return out;
  }
};

Dataset make_set(int n, const std::string& name) {
  RandomStream rng = RandomStream(7).substream(name);
  Dataset d;
  for (int i = 0; i < n; ++i) {
    const int label = i % 2;
    d.pings.push_back(frame(label == 1, rng));
    d.labels.push_back(label);
  }
  return d;
}

struct Sets {
  Dataset train = make_set(64, "train");
  Dataset validation = make_set(32, "validation");
  Dataset test = make_set(64, "test");
};

const Sets& sets() {
  static const Sets s;
  return s;
}

ScorerTrainOptions fast_options(ScorerKind kind) {
  ScorerTrainOptions o;
  o.input = {48, 64};  // small for speed; the bench measures the default 96 x 128
  o.epochs = kind == ScorerKind::kAtrous ? 12 : 10;
  o.patience = 5;
  o.batch_size = 8;
  o.learning_rate = 3e-3;
  o.threads = 1;  // the test programs run beside each other: no waiting on a busy second core
  o.dct_block = 12;
  o.seed = 3;
  return o;
}

FrameScorer train(ScorerKind kind, const ScorerTrainOptions& o) {
  return FrameScorer::train(kind, sets().train.pointers(), sets().train.labels,
                            sets().validation.pointers(), sets().validation.labels, o);
}

// The classes' brightness alone: a scorer that reads only the mean intensity must not pass.
TEST(EstimatorsSonarScorer, MeanIntensityDoesNotSeparateTheSyntheticClasses) {
  std::vector<double> mean;
  for (const auto& p : sets().test.pings) mean.push_back(p.intensity.mean());
  const double ap = metrics::average_precision(mean, sets().test.labels);
  std::printf("mean-intensity AP %.3f\n", ap);
  EXPECT_LT(ap, 0.75);
}

class SonarScorerKinds : public ::testing::TestWithParam<ScorerKind> {};

// Held-out frames of the same task: each scorer must rank informative frames first. The task is
// easy for a human (shapes against blobs) and the mean intensity alone gives about 0.41. Over
// training seeds 1-6 the lowest AP was 0.997 (atrous), 0.971 (cnn2), 0.959 (cnn3) and 0.946
// (dct-svm, no seed): 0.9 leaves room and still fails a scorer that learnt nothing of shape.
TEST_P(SonarScorerKinds, RanksHeldOutInformativeFramesFirst) {
  const ScorerKind kind = GetParam();
  const FrameScorer s = train(kind, fast_options(kind));
  const std::vector<double> scores = s.score(sets().test.pointers());
  for (double v : scores) {
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, 1.0);
  }
  const double ap = metrics::average_precision(scores, sets().test.labels);
  std::printf("%-8s AP %.3f  parameters %lld  epochs %d (best %d)  %.2f s\n",
              scorer_kind_name(kind).c_str(), ap, static_cast<long long>(s.parameter_count()),
              s.summary().epochs_run, s.summary().best_epoch, s.summary().seconds);
  EXPECT_GE(ap, 0.9) << scorer_kind_name(kind);
  EXPECT_EQ(s.summary().train_frames, 64u);
  EXPECT_EQ(s.summary().train_positives, 32u);
  EXPECT_DOUBLE_EQ(s.summary().positive_weight, 1.0);

  // Round trip: the same scores from the file, one at a time and batched.
  const auto dir = sb::test::scratch_dir("sonar_scorer_" + scorer_kind_name(kind));
  const std::string path = (dir / "scorer.sbw").string();
  s.save(path);
  const FrameScorer back = FrameScorer::load(path, kind, {48, 64});
  EXPECT_EQ(back.kind(), kind);
  EXPECT_EQ(back.parameter_count(), s.parameter_count());
  EXPECT_EQ(back.summary().best_epoch, s.summary().best_epoch);
  const std::vector<double> again = back.score(sets().test.pointers());
  ASSERT_EQ(again.size(), scores.size());
  for (std::size_t i = 0; i < scores.size(); ++i) EXPECT_EQ(again[i], scores[i]) << i;
  // One frame alone takes other kernels than a batch: equal to float rounding, and bit for bit
  // between the trained and the loaded scorer.
  const double single = s.score(sets().test.pings[5]);
  EXPECT_NEAR(single, scores[5], 1e-5);
  EXPECT_EQ(back.score(sets().test.pings[5]), single);
}

INSTANTIATE_TEST_SUITE_P(EstimatorsSonarScorer, SonarScorerKinds,
                         ::testing::Values(ScorerKind::kAtrous, ScorerKind::kCnn2,
                                           ScorerKind::kCnn3, ScorerKind::kDctSvm),
                         [](const auto& info) {
                           std::string name = scorer_kind_name(info.param);
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

TEST(EstimatorsSonarScorer, SameSeedOneThreadGivesIdenticalScores) {
  ScorerTrainOptions o = fast_options(ScorerKind::kAtrous);
  o.epochs = 2;
  const auto pointers = sets().test.pointers();
  const std::vector<double> a = train(ScorerKind::kAtrous, o).score(pointers);
  const std::vector<double> b = train(ScorerKind::kAtrous, o).score(pointers);
  EXPECT_EQ(a, b);
  o.seed = 4;
  EXPECT_NE(train(ScorerKind::kAtrous, o).score(pointers), a);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(EstimatorsSonarScorer, LoadRejectsOtherKindsSizesAndFiles) {
  ScorerTrainOptions o = fast_options(ScorerKind::kCnn2);
  o.epochs = 1;
  const auto dir = sb::test::scratch_dir("sonar_scorer_errors");
  const std::string path = (dir / "cnn2.sbw").string();
  train(ScorerKind::kCnn2, o).save(path);

  std::string e = error_of([&] { FrameScorer::load(path, ScorerKind::kAtrous, {48, 64}); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("'cnn2' frame scorer; expected 'atrous'"), std::string::npos) << e;
  e = error_of([&] { FrameScorer::load(path, ScorerKind::kCnn2, {96, 128}); });
  EXPECT_NE(e.find("48 x 64 (rows x cols); expected 96 x 128"), std::string::npos) << e;

  // A header that claims another input size: the dense layer's weights no longer fit.
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string tampered_path = (dir / "tampered.sbw").string();
  std::string tampered = bytes;
  tampered.replace(tampered.find("input.rows=48"), 13, "input.rows=96");
  std::ofstream(tampered_path, std::ios::binary) << tampered;
  e = error_of([&] { FrameScorer::load(tampered_path); });
  EXPECT_NE(e.find(tampered_path), std::string::npos) << e;
  EXPECT_NE(e.find("tensors do not fit the cnn2 network of input 96 x 64"), std::string::npos) << e;

  // An input size the networks cannot take.
  tampered = bytes;
  tampered.replace(tampered.find("input.rows=48"), 13, "input.rows=50");
  std::ofstream(tampered_path, std::ios::binary) << tampered;
  e = error_of([&] { FrameScorer::load(tampered_path); });
  EXPECT_NE(e.find("multiples of 16"), std::string::npos) << e;

  // Not a scorer file at all.
  const std::string junk = (dir / "junk.sbw").string();
  std::ofstream(junk) << "P5 96 128 255\n";
  e = error_of([&] { FrameScorer::load(junk); });
  EXPECT_NE(e.find(junk), std::string::npos) << e;
  tampered = bytes;
  tampered.replace(tampered.find("format=statebench-sonar-frame-scorer-1"), 38,
                   "format=statebench-config-classifier-1");
  std::ofstream(tampered_path, std::ios::binary) << tampered;
  e = error_of([&] { FrameScorer::load(tampered_path); });
  EXPECT_NE(e.find("not a sonar frame-scorer weights file"), std::string::npos) << e;

  EXPECT_THROW(parse_scorer_kind("resnet", "scenario.yaml"), InputError);
  EXPECT_EQ(parse_scorer_kind("dct-svm", "x"), ScorerKind::kDctSvm);
}

TEST(EstimatorsSonarScorer, RejectsBadTrainingInput) {
  const auto& d = sets();
  const ScorerTrainOptions defaults;
  const auto frames = d.train.pointers();
  std::vector<int> labels = d.train.labels;
  labels[3] = 2;
  std::string e = error_of([&] {
    FrameScorer::train(ScorerKind::kDctSvm, frames, labels, d.validation.pointers(),
                       d.validation.labels, defaults);
  });
  EXPECT_NE(e.find("training label 3 is 2"), std::string::npos) << e;
  e = error_of([&] {
    FrameScorer::train(ScorerKind::kDctSvm, frames, std::vector<int>(frames.size(), 0),
                       d.validation.pointers(), d.validation.labels, defaults);
  });
  EXPECT_NE(e.find("needs both classes"), std::string::npos) << e;
  SonarPing empty;
  std::vector<const SonarPing*> with_empty = frames;
  with_empty[7] = &empty;
  e = error_of([&] {
    FrameScorer::train(ScorerKind::kDctSvm, with_empty, d.train.labels, d.validation.pointers(),
                       d.validation.labels, defaults);
  });
  EXPECT_NE(e.find("training frame 7 has an empty image"), std::string::npos) << e;
  ScorerTrainOptions o;
  o.input = {50, 64};
  EXPECT_THROW(FrameScorer::train(ScorerKind::kAtrous, frames, d.train.labels,
                                  d.validation.pointers(), d.validation.labels, o),
               std::invalid_argument);
}

}  // namespace
}  // namespace sb::est
