// The learned parts of the soft-arm estimators: calibration-sweep features, Algorithm 1's
// stitching, the configuration classifiers (LSTM and dense) and the learned load model.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/random/stream.hpp"
#include "core/types/arm_configuration.hpp"
#include "estimators/learn/checkpoint.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/softarm/arm_networks.hpp"
#include "estimators/softarm/config_classifier.hpp"
#include "estimators/softarm/load_model.hpp"
#include "estimators/softarm/sweep_augment.hpp"
#include "estimators/softarm/sweep_features.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::est {
namespace {

const std::vector<std::string> kConfigurations = {"80-65-50", "80-65-35", "80-50-35"};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A calibration sweep of a synthetic arm: the base lift actuator ramps 0 -> 12 psi over 3 s and
// back to 0 over 3 s; κ follows u through a class-specific gain and a lag
// (hysteresis), with per-sweep gain spread and per-sample noise. Sample count and rate vary.
ArmLog synthetic_sweep(int configuration, RandomStream& rng) {
  const double gain[3] = {0.32, 0.24, 0.17};  // 1/m per psi
  const double g = gain[configuration] * rng.uniform(0.94, 1.06);
  const int n = 80 + static_cast<int>(rng.uniform_index(60));
  const double duration_s = 6.0 * rng.uniform(0.95, 1.05);
  ArmLog log;
  log.configuration = kConfigurations[static_cast<std::size_t>(configuration)];
  log.segment_count = 3;
  double kappa = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = duration_s * i / (n - 1);
    const double half = duration_s / 2;
    const double u = 12.0 * (t < half ? t / half : (duration_s - t) / half);
    kappa += 0.35 * (g * u - kappa);
    ArmSample s;
    s.stamp_s = t;
    s.configuration = log.configuration;
    s.pressure_psi = {u + rng.normal(0, 0.05), 0, 0, 0, 0, 0};
    s.curvature_per_m = {kappa + rng.normal(0, 0.04), 0, 0};
    s.command_psi = {u < 11.9 ? 12.0 : 0.0, 0, 0, 0, 0, 0};
    log.samples.push_back(s);
  }
  return log;
}

LabelledSweeps synthetic_set(int per_class, RandomStream& rng) {
  LabelledSweeps set;
  for (int k = 0; k < per_class; ++k) {
    for (int c = 0; c < 3; ++c) {
      set.sweeps.push_back(sweep_features(synthetic_sweep(c, rng)));
      set.labels.push_back(c);
    }
  }
  return set;
}

// --- sweep features --------------------------------------------------------------------------

TEST(SoftarmLearnFeatures, ResamplesLinearlyOverTimeAndNormalises) {
  ArmLog log;
  const std::vector<double> stamps = {1.0, 1.5, 1.6, 3.0, 4.0, 5.0};  // uneven sampling
  for (double t : stamps) {
    ArmSample s;
    s.stamp_s = t;
    s.pressure_psi = {3.0 * (t - 1.0), 0.0};  // u and κ linear in t: resampling is exact
    s.curvature_per_m = {-0.5 * (t - 1.0)};
    log.samples.push_back(s);
  }
  const SweepSequence seq = sweep_features(log);
  ASSERT_EQ(seq.steps, 100);
  ASSERT_EQ(seq.values.size(), 200u);
  for (int k = 0; k < 100; ++k) {
    const double t = 4.0 * k / 99.0;  // time since the first sample
    EXPECT_NEAR(seq.pressure(k), 3.0 * t / 12.0, 1e-6) << k;
    EXPECT_NEAR(seq.curvature(k), -0.5 * t / est::SweepFeatureOptions{}.curvature_scale_per_m, 1e-6)
        << k;
  }
  EXPECT_FLOAT_EQ(seq.pressure(99), 1.0f);  // 12 psi at the end
}

TEST(SoftarmLearnFeatures, RejectsBadSweepsNamingTheSample) {
  ArmLog log;
  for (int i = 0; i < 4; ++i) {
    ArmSample s;
    s.stamp_s = i;
    s.pressure_psi = {1.0 * i};
    s.curvature_per_m = {0.1 * i};
    log.samples.push_back(s);
  }
  ArmLog back = log;
  back.samples[2].stamp_s = 0.5;
  try {
    sweep_features(back, {}, "sweep.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.csv: sample 2"), std::string::npos) << e.what();
  }
  ArmLog no_curvature = log;
  no_curvature.samples[3].curvature_per_m.clear();
  EXPECT_THROW(sweep_features(no_curvature), InputError);
  ArmLog nan = log;
  nan.samples[1].pressure_psi[0] = std::nan("");
  EXPECT_THROW(sweep_features(nan), InputError);
  ArmLog one = log;
  one.samples.resize(1);
  EXPECT_THROW(sweep_features(one), InputError);
  // Finite, but beyond what a float input holds.
  ArmLog huge = log;
  huge.samples[3].pressure_psi[0] = 1e300;
  try {
    sweep_features(huge, {}, "huge.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too large for the network's inputs"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("huge.csv: sample"), std::string::npos) << e.what();
  }
}

// --- Algorithm 1 -----------------------------------------------------------------------------

TEST(SoftarmLearnAugment, StitchesSlicesOf20To40PercentReproducibly) {
  std::vector<SweepSequence> recorded;
  for (int r = 0; r < 4; ++r) {  // sweep r holds the value 100 r + step: a slice names its source
    SweepSequence s;
    s.steps = 100;
    for (int k = 0; k < 100; ++k) {
      s.values.push_back(static_cast<float>(100 * r + k));
      s.values.push_back(static_cast<float>(-(100 * r + k)));
    }
    recorded.push_back(s);
  }
  RandomStream rng(7);
  int slices = 0, cut = 0;
  std::vector<int> lengths_seen(101, 0);
  for (int n = 0; n < 200; ++n) {
    const StitchedSweep st = stitch_sweep(recorded, rng);
    ASSERT_EQ(st.sequence.steps, 100);
    ASSERT_EQ(st.sequence.values.size(), 200u);
    ASSERT_EQ(st.slice_start.front(), 0);
    for (std::size_t i = 0; i < st.slice_start.size(); ++i) {
      const int begin = st.slice_start[i];
      const int end = i + 1 < st.slice_start.size() ? st.slice_start[i + 1] : 100;
      const int length = end - begin;
      const bool last = i + 1 == st.slice_start.size();
      if (!last || (length == 20 || length == 30 || length == 40)) {
        EXPECT_TRUE(length == 20 || length == 30 || length == 40) << length;
        ++lengths_seen[static_cast<std::size_t>(length)];
      } else {
        EXPECT_LT(length, 40);  // cut short at 100 %
        ++cut;
      }
      // Every step of the slice comes, unchanged, from the same step of its source sweep.
      for (int k = begin; k < end; ++k) {
        const float expected = static_cast<float>(100 * st.slice_source[i] + k);
        EXPECT_EQ(st.sequence.pressure(k), expected);
        EXPECT_EQ(st.sequence.curvature(k), -expected);
      }
      ++slices;
    }
  }
  EXPECT_GT(lengths_seen[20], 0);
  EXPECT_GT(lengths_seen[30], 0);
  EXPECT_GT(lengths_seen[40], 0);
  EXPECT_GT(cut, 0);
  EXPECT_GT(slices, 600);  // at least 3 slices a sweep (40 % at most)

  RandomStream a(11), b(11), c(12);
  const auto first = augment_sweeps(recorded, 5, a);
  const auto second = augment_sweeps(recorded, 5, b);
  const auto other = augment_sweeps(recorded, 5, c);
  ASSERT_EQ(first.size(), 5u);
  bool differs = false;
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].values, second[i].values);
    differs = differs || first[i].values != other[i].values;
  }
  EXPECT_TRUE(differs);
  EXPECT_THROW(stitch_sweep({}, a), InputError);
  recorded[1].steps = 50;
  EXPECT_THROW(stitch_sweep(recorded, a), std::invalid_argument);
}

// --- classifiers -----------------------------------------------------------------------------

TEST(SoftarmLearnClassifier, ParameterCountsMatchTheSeed) {
  const ConfigClassifier lstm(ConfigClassifierArchitecture::lstm(), kConfigurations);
  const ConfigClassifier fc(ConfigClassifierArchitecture::fc(), kConfigurations);
  EXPECT_EQ(lstm.parameter_count(), 11373u);  // dissertation Experiment 1
  EXPECT_EQ(fc.parameter_count(), 250883u);
  const LoadModel load(80, {"65-50", "65-35", "50-35"});
  EXPECT_EQ(load.parameter_count(), 4u * 128 + 128 + 128 * 32 + 32 + 32 + 1);
  EXPECT_THROW(ConfigClassifier(ConfigClassifierArchitecture::lstm(), {"80-65-50"}),
               std::invalid_argument);
  EXPECT_THROW(ConfigClassifier(ConfigClassifierArchitecture::lstm(), {"a", "a"}),
               std::invalid_argument);
}

// The LSTM's hand-written backpropagation through time against autograd on the same recursion,
// with the cell clip off, tight (0.3) and at 1, on the seed's 30 units as well.
TEST(SoftarmLearnClassifier, FusedLstmGradientsMatchAutograd) {
  EXPECT_LT(relu_lstm_gradient_difference(3, 17, 2, 5, 0.0, 1), 1e-5);
  EXPECT_LT(relu_lstm_gradient_difference(4, 25, 3, 6, 0.3, 2), 1e-5);
  EXPECT_LT(relu_lstm_gradient_difference(2, 40, 30, 30, 1.0, 3), 1e-5);
}

// A few seconds of training reach >= 95 % validation accuracy. Over network seeds 1-10 with these
// settings 9 runs reached 100 % and one (seed 2) collapsed to dead ReLU units at 40 %.
TEST(SoftarmLearnClassifier, LstmSeparatesSyntheticConfigurationsAndReloadsBitExact) {
  learn::set_threads(2, 1);
  RandomStream rng(3);
  // 10 recorded sweeps per class, stitched into 20 training sweeps per class (Algorithm 1).
  LabelledSweeps train;
  for (int c = 0; c < 3; ++c) {
    std::vector<SweepSequence> recorded;
    for (int k = 0; k < 10; ++k) recorded.push_back(sweep_features(synthetic_sweep(c, rng)));
    RandomStream stitch = rng.substream("stitch" + std::to_string(c));
    for (SweepSequence& s : augment_sweeps(recorded, 20, stitch)) {
      train.sweeps.push_back(std::move(s));
      train.labels.push_back(c);
    }
  }
  const LabelledSweeps validation = synthetic_set(10, rng);
  ConfigClassifier net(ConfigClassifierArchitecture::lstm(), kConfigurations, {}, 5);
  ConfigTrainOptions o;
  o.epochs = 15;
  o.patience = 5;
  o.batch_size = 6;
  o.learning_rate = 1e-3;
  o.data_hash = "synthetic-3";
  int epoch_reports = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const ConfigTrainResult r = net.train(train, validation, o, [&](const learn::FitProgress& p) {
    epoch_reports += p.epoch_done ? 1 : 0;
  });
  const double train_s = seconds_since(t0);
  EXPECT_GE(r.validation_accuracy, 0.95) << "best epoch " << r.best_epoch << " of " << r.epochs_run;
  EXPECT_EQ(epoch_reports, r.epochs_run);
  EXPECT_EQ(r.fit.train_loss.size(), static_cast<std::size_t>(r.epochs_run));
  EXPECT_LT(r.fit.best_validation_loss, r.fit.validation_loss.front());
  EXPECT_DOUBLE_EQ(net.accuracy(validation), r.validation_accuracy);
  std::printf("lstm: %d epochs (best %d) in %.2f s, validation accuracy %.3f, loss %.4f\n",
              r.epochs_run, r.best_epoch, train_s, r.validation_accuracy,
              r.fit.best_validation_loss);

  const auto dir = test::scratch_dir("softarm_classifier");
  const std::string path = (dir / "lstm.pt").string();
  net.save(path);
  const ConfigClassifier back = ConfigClassifier::load(path);
  EXPECT_EQ(back.class_names(), kConfigurations);
  EXPECT_EQ(back.data_hash(), "synthetic-3");
  EXPECT_EQ(back.architecture().kind, ClassifierKind::lstm);
  EXPECT_EQ(back.features().steps, 100);
  EXPECT_EQ(back.parameter_count(), 11373u);
  const auto p1 = net.predict(validation.sweeps);
  const auto p2 = back.predict(validation.sweeps);
  for (std::size_t i = 0; i < p1.size(); ++i) {
    EXPECT_EQ(p1[i].probabilities, p2[i].probabilities);  // bit-exact
    EXPECT_EQ(p1[i].configuration, p2[i].configuration);
  }
  const learn::Checkpoint ck = learn::read_checkpoint(path);
  EXPECT_EQ(ck.get("kind"), "lstm");
  EXPECT_EQ(ck.get("classes"), "80-65-50,80-65-35,80-50-35");
  EXPECT_EQ(ck.get("train.epochs_run"), std::to_string(r.epochs_run));
  // The raw-log path: a fresh sweep of the 80-50-35 arm.
  const ConfigPrediction p = back.predict(synthetic_sweep(2, rng));
  EXPECT_EQ(p.configuration, "80-50-35");
  EXPECT_EQ(back.class_index("80-65-35"), 1);
  // Probabilities that are not numbers name no class: the batch's sweep is named instead.
  std::vector<SweepSequence> broken = {validation.sweeps[0], validation.sweeps[1]};
  broken[1].values[10] = std::nanf("");
  try {
    back.predict(broken);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": the class probabilities of sweep 1 are not "
                                                "finite"),
              std::string::npos)
        << e.what();
  }
  try {
    back.class_index("80-65");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'80-65'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("80-50-35"), std::string::npos) << e.what();
  }
}

TEST(SoftarmLearnClassifier, DenseNetworkTrainsAndRejectsForeignFiles) {
  learn::set_threads(2, 1);
  RandomStream rng(4);
  const LabelledSweeps train = synthetic_set(16, rng);
  const LabelledSweeps validation = synthetic_set(6, rng);
  ConfigClassifier net(ConfigClassifierArchitecture::fc(), kConfigurations, {}, 2);
  ConfigTrainOptions o;
  o.epochs = 30;
  o.patience = 5;
  o.batch_size = 16;
  o.learning_rate = 1e-3;
  const auto t0 = std::chrono::steady_clock::now();
  const ConfigTrainResult r = net.train(train, validation, o);
  std::printf("fc: %d epochs (best %d) in %.2f s, validation accuracy %.3f\n", r.epochs_run,
              r.best_epoch, seconds_since(t0), r.validation_accuracy);
  EXPECT_GE(r.validation_accuracy, 0.9);

  const auto dir = test::scratch_dir("softarm_fc");
  const std::string path = (dir / "fc.pt").string();
  net.save(path);
  const ConfigClassifier back = ConfigClassifier::load(path);
  EXPECT_EQ(back.architecture().kind, ClassifierKind::fc);
  EXPECT_EQ(back.architecture().fc_units, (std::vector<int>{512, 256, 64}));
  EXPECT_EQ(back.predict(validation.sweeps[0]).probabilities,
            net.predict(validation.sweeps[0]).probabilities);

  // A load-model file is not a classifier; a header that no longer fits its tensors is caught.
  const std::string load_path = (dir / "load.pt").string();
  LoadModel(50, {"none", "35"}).save(load_path);
  try {
    ConfigClassifier::load(load_path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("load.pt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("statebench-load-model-1"), std::string::npos);
  }
  learn::Checkpoint ck = learn::read_checkpoint(path);
  ck.meta["arch.fc_units"] = "512,128,64";
  learn::write_checkpoint(dir / "edited.pt", ck);
  try {
    ConfigClassifier::load((dir / "edited.pt").string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos) << e.what();
  }
  SweepSequence short_sweep;
  short_sweep.steps = 50;
  short_sweep.values.assign(100, 0.0f);
  EXPECT_THROW(back.predict(short_sweep), std::invalid_argument);
}

// --- load model ------------------------------------------------------------------------------

// ΔP of a synthetic loaded segment: saturating in κ, different per load state (psi).
double synthetic_delta_psi(int state, double kappa) {
  const double a[3] = {2.5, 1.6, 0.9}, b[3] = {0.20, 0.35, 0.10};
  return a[state] * (1.0 - std::exp(-kappa / 1.5)) + b[state] * kappa;
}

std::vector<LoadSample> synthetic_load_samples(const std::vector<std::string>& states, int count,
                                               RandomStream& rng, double noise_psi) {
  std::vector<LoadSample> out;
  for (int i = 0; i < count; ++i) {
    const int s = static_cast<int>(rng.uniform_index(states.size()));
    const double kappa = rng.uniform(0.0, 6.0);
    LoadSample x;
    x.load_state = states[static_cast<std::size_t>(s)];
    x.curvature_per_m = kappa;
    x.delta_psi = synthetic_delta_psi(s, kappa) + rng.normal(0.0, noise_psi);
    out.push_back(x);
  }
  return out;
}

TEST(SoftarmLearnLoadModel, LearnsNonlinearLoadPerStateAndReloadsBitExact) {
  learn::set_threads(2, 1);
  const std::vector<ArmConfiguration> configurations = {
      parse_arm_configuration("80-65-50", "test"), parse_arm_configuration("80-65-35", "test"),
      parse_arm_configuration("80-50-35", "test")};
  const std::vector<std::string> states = load_states_for_width(configurations, 80);
  ASSERT_EQ(states, (std::vector<std::string>{"65-50", "65-35", "50-35"}));
  EXPECT_EQ(load_states_for_width(configurations, 50), (std::vector<std::string>{"none", "35"}));

  RandomStream rng(9);
  const auto train = synthetic_load_samples(states, 600, rng, 0.03);
  const auto validation = synthetic_load_samples(states, 150, rng, 0.03);
  LoadModel model(80, states, {}, {}, 3);
  LoadModelTrainOptions o;
  o.epochs = 80;
  o.patience = 10;
  o.batch_size = 32;
  o.learning_rate = 3e-3;
  o.data_hash = "synthetic-load";
  const auto t0 = std::chrono::steady_clock::now();
  const LoadModelTrainResult r = model.train(train, validation, o);
  const double train_s = seconds_since(t0);
  // RMS against the noise-free truth on a grid, per load state.
  double worst_rms = 0.0;
  for (int s = 0; s < 3; ++s) {
    std::vector<double> kappa;
    for (int i = 0; i <= 60; ++i) kappa.push_back(0.1 * i);
    const std::vector<double> p = model.predict_psi(states[static_cast<std::size_t>(s)], kappa);
    double sum = 0.0;
    for (std::size_t i = 0; i < kappa.size(); ++i) {
      const double e = p[i] - synthetic_delta_psi(s, kappa[i]);
      sum += e * e;
    }
    worst_rms = std::max(worst_rms, std::sqrt(sum / kappa.size()));
  }
  std::printf(
      "load model: %d epochs (best %d) in %.2f s, validation RMS %.4f psi, truth RMS %.4f "
      "psi (worst state)\n",
      r.epochs_run, r.best_epoch, train_s, r.validation_rms_psi, worst_rms);
  EXPECT_LT(worst_rms, 0.1);  // ΔP spans 0 to 4.5 psi
  EXPECT_LT(r.validation_rms_psi, 0.1);
  EXPECT_NEAR(model.rms_error_psi(validation), r.validation_rms_psi, 1e-12);

  const auto dir = test::scratch_dir("softarm_load");
  const std::string path = (dir / "load80.pt").string();
  model.save(path);
  const LoadModel back = LoadModel::load(path);
  EXPECT_EQ(back.width_mm(), 80);
  EXPECT_EQ(back.load_states(), states);
  EXPECT_EQ(back.data_hash(), "synthetic-load");
  EXPECT_EQ(back.architecture().hidden, (std::vector<int>{128, 32}));
  for (double kappa : {0.0, 0.37, 2.0, 5.5}) {
    EXPECT_EQ(back.predict_psi("65-35", kappa), model.predict_psi("65-35", kappa));  // bit-exact
  }
  try {
    back.predict_psi("65", 1.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'65'"), std::string::npos) << m;
    EXPECT_NE(m.find("65-50, 65-35, 50-35"), std::string::npos) << m;
  }
  std::vector<LoadSample> bad = train;
  bad[5].load_state = "50";
  EXPECT_THROW(model.train(bad, validation, o), InputError);
}

// ΔP of a synthetic 50 mm segment that depends on the pose: the tip's curvature (load state
// "35") and the tilt of its base (psi).
double synthetic_posed_delta_psi(const LoadSample& x) {
  const auto& beyond = x.pose.distal_curvature_per_m;
  return 1.2 * (1.0 - std::exp(-x.curvature_per_m / 1.5)) + 0.4 * (beyond.empty() ? 0 : beyond[0]) -
         0.3 * x.pose.proximal_curvature_per_m;
}

std::vector<LoadSample> synthetic_posed_samples(int count, RandomStream& rng) {
  std::vector<LoadSample> out;
  for (int i = 0; i < count; ++i) {
    LoadSample x;
    x.load_state = i % 2 == 0 ? "none" : "35";
    x.curvature_per_m = rng.uniform(0.0, 6.0);
    x.pose.proximal_curvature_per_m = rng.uniform(-1.0, 5.0);
    if (x.load_state == "35") x.pose.distal_curvature_per_m = {rng.uniform(-1.0, 4.0)};
    x.delta_psi = synthetic_posed_delta_psi(x) + rng.normal(0.0, 0.03);
    out.push_back(x);
  }
  return out;
}

TEST(SoftarmLearnLoadModel, APosedNetworkLearnsWhatTheOtherSegmentsPoseAdds) {
  learn::set_threads(2, 1);
  RandomStream rng(31);
  const auto train = synthetic_posed_samples(600, rng);
  const auto validation = synthetic_posed_samples(150, rng);
  LoadModelTrainOptions o;
  o.epochs = 80;
  o.patience = 10;
  o.learning_rate = 3e-3;
  LoadModelArchitecture posed_arch;
  posed_arch.inputs = LoadModelInputs::kLoadStateAndPose;
  LoadModel posed(50, {"none", "35"}, posed_arch, {}, 5), seed(50, {"none", "35"}, {}, {}, 5);
  EXPECT_EQ(posed.distal_inputs(), 1);
  EXPECT_EQ(seed.distal_inputs(), 0);
  // Two more inputs (the proximal sum and one distal curvature) into the 128-unit layer.
  EXPECT_EQ(posed.parameter_count(), seed.parameter_count() + 2 * 128);
  const double posed_rms = posed.train(train, validation, o).validation_rms_psi;
  o.epochs = 20;  // enough to level out: it cannot see the pose
  const double seed_rms = seed.train(train, validation, o).validation_rms_psi;
  std::printf("pose-dependent load: posed network %.3f psi, (load state, kappa) %.3f psi\n",
              posed_rms, seed_rms);
  // The pose terms span about 3.5 psi; (load state, kappa) can only average over them.
  EXPECT_LT(posed_rms, 0.1);
  EXPECT_GT(seed_rms, 0.4);

  const auto dir = test::scratch_dir("softarm_posed_load");
  const std::string path = (dir / "posed50.pt").string();
  posed.save(path);
  const LoadModel back = LoadModel::load(path);
  EXPECT_EQ(back.architecture().inputs, LoadModelInputs::kLoadStateAndPose);
  const std::vector<LoadSample> queries(validation.begin(), validation.begin() + 20);
  EXPECT_EQ(back.predict_psi(queries), posed.predict_psi(queries));  // bit-exact
  // More distal curvatures than the longest load state names: an error, not a silent cut.
  std::vector<LoadSample> bad = {validation[1]};
  bad[0].pose.distal_curvature_per_m = {1.0, 2.0};
  try {
    back.predict_psi(bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 distal curvatures; the network reads at most 1"),
              std::string::npos)
        << e.what();
  }
  bad[0].pose.distal_curvature_per_m = {NAN};
  EXPECT_THROW(back.predict_psi(bad), InputError);

  // A file without the inputs key (written before they existed) reads the load state alone; an
  // unknown value is refused with the file's name.
  const std::string seed_path = (dir / "seed50.pt").string();
  seed.save(seed_path);
  learn::Checkpoint ck = learn::read_checkpoint(seed_path);
  ASSERT_EQ(ck.meta.at("arch.inputs"), "load-state");
  ck.meta.erase("arch.inputs");
  const std::string old_path = (dir / "old50.pt").string();
  learn::write_checkpoint(old_path, ck);
  const LoadModel old = LoadModel::load(old_path);
  EXPECT_EQ(old.architecture().inputs, LoadModelInputs::kLoadState);
  EXPECT_EQ(old.predict_psi("35", 2.0), seed.predict_psi("35", 2.0));
  ck.meta["arch.inputs"] = "pose-only";
  const std::string odd_path = (dir / "odd50.pt").string();
  learn::write_checkpoint(odd_path, ck);
  try {
    LoadModel::load(odd_path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(odd_path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'pose-only'"), std::string::npos) << e.what();
  }
}

TEST(SoftarmLearnLoadModel, SameSeedSameWeights) {
  learn::set_threads(2, 1);
  RandomStream rng(21);
  const std::vector<std::string> states = {"50", "35"};
  const auto train = synthetic_load_samples(states, 120, rng, 0.03);
  const auto validation = synthetic_load_samples(states, 40, rng, 0.03);
  LoadModelTrainOptions o;
  o.epochs = 5;
  o.seed = 4;
  LoadModel a(65, states, {}, {}, 8), b(65, states, {}, {}, 8);
  a.train(train, validation, o);
  b.train(train, validation, o);
  for (double kappa : {0.5, 3.0}) EXPECT_EQ(a.predict_psi("35", kappa), b.predict_psi("35", kappa));
}

}  // namespace
}  // namespace sb::est
