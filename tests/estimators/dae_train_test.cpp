// Training the tiny DAE on synthetic scans: it learns, it is deterministic, its file round-trips.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/types/point_label.hpp"
#include "estimators/lidar/dae.hpp"
#include "tests/estimators/dae_synthetic.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::est {
namespace {

using test::synthetic_scans;
using test::tiny_options;

struct Split {
  TopDownProjection noisy, clean;
};

Split noisy_and_clean(const PointCloud& scan, const DaeTrainOptions& o, std::size_t index) {
  const PointCloud noisy = dae_noisy_cloud(scan, o, index);
  PointCloud clean;
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    if (!label_is_noise(noisy.label[i])) clean.push_back(noisy.xyz[i]);
  }
  return {project_top_down(noisy, o.projection), project_top_down(clean, o.projection)};
}

// One trained tiny network shared by the tests of this file (training takes a few seconds).
struct Trained {
  DaeTrainOptions options = tiny_options();
  std::vector<PointCloud> scans = synthetic_scans(20, 1);
  std::string path = (sb::test::scratch_dir("dae_train") / "tiny.pt").string();
  DaeTrainResult result = train_dae_on_clouds(scans, options, path);
};

const Trained& trained() {
  static const Trained t;
  return t;
}

TEST(EstimatorsDaeTrain, NoisePointsAreFifteenPercentInsideTheFieldOfView) {
  const DaeTrainOptions o = tiny_options();
  const PointCloud scan = test::synthetic_scan(3);
  const PointCloud noisy = dae_noisy_cloud(scan, o, 0);
  std::size_t noise = 0;
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    if (!label_is_noise(noisy.label[i])) continue;
    ++noise;
    const auto& p = noisy.xyz[i];
    EXPECT_LE(std::hypot(p.x(), p.y()), 7.6);
    EXPECT_GE(p.z(), -1.5f);
    EXPECT_LE(p.z(), 1.2f);
  }
  EXPECT_EQ(noisy.size(), scan.size() + noise);
  EXPECT_NEAR(static_cast<double>(noise) / scan.size(), 0.15, 1e-3);
}

TEST(EstimatorsDaeTrain, LowersValidationLossAndKeepsCleanPixels) {
  const Trained& t = trained();
  const auto& val = t.result.fit.validation_loss;
  ASSERT_GE(val.size(), 2u);
  std::printf("validation loss first %.4f best %.4f (epoch %d of %zu), %.1f s\n", val.front(),
              t.result.fit.best_validation_loss, t.result.fit.best_epoch, val.size(),
              t.result.fit.seconds);
  const DaeMaskQuality& q = t.result.validation_quality;
  std::printf("clean %zu noise %zu: recall %.3f precision %.3f noise removed %.3f\n",
              q.clean_pixels, q.noise_pixels, q.recall(), q.precision(), q.noise_removed());
  EXPECT_LT(t.result.fit.best_validation_loss, 0.8 * val.front());
  EXPECT_EQ(t.result.train_scans, 16u);
  EXPECT_EQ(t.result.validation_scans, 4u);
  const double base_precision =
      static_cast<double>(q.clean_pixels) / static_cast<double>(q.clean_pixels + q.noise_pixels);
  EXPECT_GT(q.recall(), 0.9);
  // Measured: recall 0.95, precision 0.83 (0.66 keeping everything), 61 % of noise pixels removed.
  EXPECT_GT(q.noise_removed(), 0.4);
  EXPECT_GT(q.precision(), base_precision + 0.1);
}

TEST(EstimatorsDaeTrain, SameSeedGivesTheSameLossSequence) {
  DaeTrainOptions o = tiny_options();
  o.epochs = 3;
  const auto scans = synthetic_scans(6, 2);
  const auto dir = sb::test::scratch_dir("dae_determinism");
  const DaeTrainResult a = train_dae_on_clouds(scans, o, (dir / "a.pt").string());
  const DaeTrainResult b = train_dae_on_clouds(scans, o, (dir / "b.pt").string());
  EXPECT_EQ(a.fit.train_loss, b.fit.train_loss);
  EXPECT_EQ(a.fit.validation_loss, b.fit.validation_loss);
  o.seed += 1;
  const DaeTrainResult c = train_dae_on_clouds(scans, o, (dir / "c.pt").string());
  EXPECT_NE(a.fit.train_loss, c.fit.train_loss);
}

TEST(EstimatorsDaeTrain, DatasetFolderErrorsNameTheFolder) {
  DaeTrainOptions o = tiny_options();
  const auto dir = sb::test::scratch_dir("dae_no_data");
  o.data_dirs = {dir.string()};
  try {
    train_dae(o, (dir / "w.pt").string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(train_dae_on_clouds(synthetic_scans(1, 3), o, (dir / "w.pt").string()),
               InputError);  // one scan: nothing to validate on
}

TEST(EstimatorsDaeTrain, SavedWeightsAreTheBestEpochAndReloadIdentically) {
  const Trained& t = trained();
  const DaeFilter a = DaeFilter::load(t.path, t.options.projection);
  const DaeFilter b = DaeFilter::load(t.path);
  EXPECT_EQ(a.data_manifest_hash(), "none");
  // The loaded network reproduces the quality measured at the end of training, pixel for pixel.
  DaeMaskQuality sum;
  for (std::size_t i = 16; i < 20; ++i) {
    const Split s = noisy_and_clean(t.scans[i], t.options, i);
    const std::vector<float> pa = a.probability(s.noisy), pb = b.probability(s.noisy);
    ASSERT_EQ(pa, pb);
    const DaeMaskQuality q = dae_mask_quality(a.mask(s.noisy), s.noisy, s.clean);
    sum.clean_pixels += q.clean_pixels;
    sum.noise_pixels += q.noise_pixels;
    sum.clean_kept += q.clean_kept;
    sum.noise_kept += q.noise_kept;
  }
  EXPECT_EQ(sum.clean_pixels, t.result.validation_quality.clean_pixels);
  EXPECT_EQ(sum.noise_pixels, t.result.validation_quality.noise_pixels);
  EXPECT_EQ(sum.clean_kept, t.result.validation_quality.clean_kept);
  EXPECT_EQ(sum.noise_kept, t.result.validation_quality.noise_kept);
  // save -> load gives the same bytes and the same outputs.
  const std::string again = (sb::test::scratch_dir("dae_resave") / "again.pt").string();
  a.save(again);
  const DaeFilter c = DaeFilter::load(again);
  const Split s = noisy_and_clean(t.scans[17], t.options, 17);
  EXPECT_EQ(a.probability(s.noisy), c.probability(s.noisy));
}

// The block network (pixel_unshuffle into 4 x 4 blocks, DaeArchitecture::fast's layout) learns
// the same task as the light one, and its file keeps the block.
TEST(EstimatorsDaeTrain, BlockNetworkLearnsAndItsFileKeepsTheBlock) {
  DaeTrainOptions o = tiny_options();
  o.architecture = DaeArchitecture::fast();
  o.architecture.width = 4;
  const auto scans = synthetic_scans(20, 1);
  const std::string path = (sb::test::scratch_dir("dae_train_block") / "block.pt").string();
  const DaeTrainResult r = train_dae_on_clouds(scans, o, path);
  const DaeMaskQuality& q = r.validation_quality;
  std::printf(
      "block 4: validation loss first %.4f best %.4f; recall %.3f precision %.3f noise "
      "removed %.3f\n",
      r.fit.validation_loss.front(), r.fit.best_validation_loss, q.recall(), q.precision(),
      q.noise_removed());
  const double base_precision =
      static_cast<double>(q.clean_pixels) / static_cast<double>(q.clean_pixels + q.noise_pixels);
  EXPECT_LT(r.fit.best_validation_loss, 0.8 * r.fit.validation_loss.front());
  EXPECT_GT(q.recall(), 0.9);
  EXPECT_GT(q.noise_removed(), 0.4);
  EXPECT_GT(q.precision(), base_precision + 0.1);
  const DaeFilter f = DaeFilter::load(path, o.projection);
  EXPECT_EQ(f.architecture().block, 4);
  EXPECT_EQ(f.architecture().width, 4);
  const Split s = noisy_and_clean(scans[18], o, 18);
  const std::vector<float> p = f.probability(s.noisy);
  ASSERT_EQ(p.size(), s.noisy.height.size());
  // The network's 4 x 4 blocks are unfolded pixel by pixel: pixels of one block differ.
  std::size_t differing = 0;
  for (int row = 0; row + 1 < s.noisy.size; row += 4) {
    for (int col = 0; col + 1 < s.noisy.size; col += 4) {
      const std::size_t i = static_cast<std::size_t>(row) * s.noisy.size + col;
      differing += s.noisy.count[i] > 0 && s.noisy.count[i + 1] > 0 && p[i] != p[i + 1];
    }
  }
  EXPECT_GT(differing, 10u);
}

}  // namespace
}  // namespace sb::est
