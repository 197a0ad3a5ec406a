// DaeFilter on its own: wrong weights files, bad clouds, modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/io/kitti.hpp"
#include "core/random/stream.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/lidar/dae.hpp"
#include "estimators/lidar/dae_network.hpp"
#include "tests/estimators/dae_synthetic.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::est {
namespace {

using test::tiny_options;

DaeFilter tiny_filter() {
  return DaeFilter::untrained(tiny_options().architecture, tiny_options().projection, 3);
}

template <typename F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(EstimatorsDaeFilter, WeightsForAnotherProjectionSizeAreAnInputErrorNamingTheFile) {
  const std::string path = (sb::test::scratch_dir("dae_filter_proj") / "tiny.pt").string();
  tiny_filter().save(path);
  ProjectionParams full;  // 600 x 600
  const std::string message = input_error_of([&] { DaeFilter::load(path, full); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("64x64"), std::string::npos) << message;
  EXPECT_NE(message.find("600x600"), std::string::npos) << message;
  // The loaded filter also refuses a projection of another size.
  const DaeFilter f = DaeFilter::load(path);
  const TopDownProjection other = project_top_down(test::synthetic_scan(1), full);
  const std::string mask_message = input_error_of([&] { f.mask(other); });
  EXPECT_NE(mask_message.find(path), std::string::npos) << mask_message;
}

TEST(EstimatorsDaeFilter, CorruptOrForeignFilesAreInputErrorsNamingTheFile) {
  const auto dir = sb::test::scratch_dir("dae_filter_bad");
  const std::string good = (dir / "good.pt").string();
  tiny_filter().save(good);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string truncated = (dir / "truncated.pt").string();
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  const std::string foreign = (dir / "foreign.pt").string();
  std::ofstream(foreign, std::ios::binary) << "PK\x03\x04 not ours";
  const std::string wrong_width = (dir / "wrong_width.pt").string();
  {
    std::string w = bytes;
    const std::size_t at = w.find("arch.width=4");
    ASSERT_NE(at, std::string::npos);
    w.replace(at, 12, "arch.width=5");
    std::ofstream(wrong_width, std::ios::binary) << w;
  }
  for (const std::string& path : {truncated, foreign, wrong_width, (dir / "missing.pt").string()}) {
    const std::string message = input_error_of([&] { DaeFilter::load(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
}

TEST(EstimatorsDaeFilter, EmptyCloudGivesEmptyOutput) {
  const DaeFilter f = tiny_filter();
  EXPECT_TRUE(f.filter(PointCloud{}).empty());
  EXPECT_TRUE(f.filter(PointCloud{}, DaeMode::points).empty());
  PointCloud far;  // every point outside the projection
  far.push_back(Eigen::Vector3f(100, 0, 0));
  EXPECT_TRUE(f.filter(far).empty());
}

TEST(EstimatorsDaeFilter, NonFinitePointsAreDropped) {
  DaeFilter f = tiny_filter();
  f.set_threshold(1e-6);  // keep every occupied pixel: the output is the projection itself
  const PointCloud clean = test::synthetic_scan(2);
  PointCloud dirty = clean;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  dirty.push_back(Eigen::Vector3f(nan, 1, 0));
  dirty.push_back(Eigen::Vector3f(1, inf, 0));
  dirty.push_back(Eigen::Vector3f(1, 1, nan));
  const PointCloud a = f.filter(clean), b = f.filter(dirty);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.xyz[i], b.xyz[i]);
  const PointCloud p = f.filter(dirty, DaeMode::points);
  for (const auto& q : p.xyz) EXPECT_TRUE(q.allFinite());
  EXPECT_EQ(p.size(), clean.size());  // every in-range finite point kept at this threshold
}

TEST(EstimatorsDaeFilter, ProjectionModeShrinksAndPointsModeKeepsRawPoints) {
  const DaeFilter f = tiny_filter();
  const PointCloud scan = test::synthetic_scan(4);
  const TopDownProjection proj = project_top_down(scan, f.projection());
  const std::vector<std::uint8_t> keep = f.mask(proj);
  std::size_t kept_pixels = 0, kept_points = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    EXPECT_TRUE(keep[i] == 0 || proj.count[i] > 0);  // the mask is only ever set on occupied pixels
    kept_pixels += keep[i];
    kept_points += keep[i] ? proj.count[i] : 0;
  }
  EXPECT_EQ(f.filter(scan).size(), kept_pixels);
  EXPECT_EQ(f.filter(scan, DaeMode::points).size(), kept_points);
  EXPECT_GT(f.last_inference_s(), 0.0);
  // Centroid mode: one point a kept pixel, each inside its own pixel and off the pixel centre.
  const PointCloud centroids = f.filter(scan, DaeMode::centroid);
  ASSERT_EQ(centroids.size(), kept_pixels);
  std::size_t off_centre = 0;
  for (const auto& q : centroids.xyz) {
    int row, col;
    ASSERT_TRUE(projection_pixel(f.projection(), q.x(), q.y(), row, col));
    EXPECT_TRUE(keep[static_cast<std::size_t>(row) * proj.size + col]);
    const double cx = (col + 0.5) * f.projection().cell_m - f.projection().range_m;
    off_centre += std::abs(q.x() - cx) > 1e-3;
  }
  EXPECT_GT(off_centre, centroids.size() / 2);
  // Voxel mode: more points than pixels where walls rise through several 25 cm voxels.
  const PointCloud voxels = f.filter(scan, DaeMode::voxel);
  EXPECT_GT(voxels.size(), kept_pixels) << kept_pixels;
  EXPECT_LT(voxels.size(), kept_points);
  // 2 x 2-pixel voxels: the same means as pixel_centroids with squares, fewer points.
  DaeFilter coarse = tiny_filter();
  EXPECT_EQ(coarse.voxel_cells(), 1);
  coarse.set_voxel_cells(2);
  const PointCloud big = coarse.filter(scan, DaeMode::voxel);
  EXPECT_LT(big.size(), voxels.size());
  const PointCloud expected = pixel_centroids(scan, proj, keep, 2 * f.projection().cell_m, 2);
  ASSERT_EQ(big.size(), expected.size());
  for (std::size_t i = 0; i < big.size(); ++i) EXPECT_EQ(big.xyz[i], expected.xyz[i]);
  EXPECT_THROW(coarse.set_voxel_cells(0), std::invalid_argument);
  EXPECT_THROW(coarse.set_voxel_cells(9), std::invalid_argument);
}

TEST(EstimatorsDaeFilter, LightArchitectureRunsOnItsProjection) {
  DaeTrainOptions o = tiny_options();
  const DaeFilter f = DaeFilter::untrained(DaeArchitecture{4, 2, 0.1, 0.01}, o.projection, 1);
  const TopDownProjection proj = project_top_down(test::synthetic_scan(5), o.projection);
  EXPECT_EQ(f.probability(proj).size(), proj.height.size());
  // 60 is not a multiple of 8 (4 x stride 2): a clear error, not a crash.
  ProjectionParams odd = o.projection;
  odd.range_m = 7.5;
  EXPECT_THROW(DaeFilter::untrained(DaeArchitecture{4, 2, 0.1, 0.01}, odd, 1), InputError);
}

TEST(EstimatorsDaeFilter, BlockArchitectureChecksItsProjectionAndItsName) {
  const DaeTrainOptions o = tiny_options();  // 64 x 64
  const DaeFilter f = DaeFilter::untrained(DaeArchitecture::fast(), o.projection, 1);
  const TopDownProjection proj = project_top_down(test::synthetic_scan(5), o.projection);
  const std::vector<float> p = f.probability(proj);
  ASSERT_EQ(p.size(), proj.height.size());
  std::size_t nonzero_on_empty = 0;
  for (std::size_t i = 0; i < p.size(); ++i) nonzero_on_empty += proj.count[i] == 0 && p[i] != 0;
  EXPECT_EQ(nonzero_on_empty, 0u);
  // 64 is a multiple of 4 but not of 3; 64 / 16 = 4 blocks a side is too few.
  DaeArchitecture three = DaeArchitecture::fast();
  three.block = 3;
  EXPECT_NE(input_error_of([&] {
              DaeFilter::untrained(three, o.projection, 1);
            }).find("not a multiple of the block 3"),
            std::string::npos);
  DaeArchitecture sixteen = DaeArchitecture::fast();
  sixteen.block = 16;
  EXPECT_THROW(DaeFilter::untrained(sixteen, o.projection, 1), InputError);
  DaeArchitecture strided = DaeArchitecture::fast();
  strided.stem_stride = 2;
  EXPECT_NE(input_error_of([&] {
              DaeFilter::untrained(strided, o.projection, 1);
            }).find("needs stem stride 1"),
            std::string::npos);
  EXPECT_EQ(DaeArchitecture::named("fast").block, 4);
  EXPECT_EQ(DaeArchitecture::named("light").stem_stride, 2);
  EXPECT_EQ(DaeArchitecture::named("seed").width, 32);
  EXPECT_THROW(DaeArchitecture::named("huge"), std::invalid_argument);
}

// bfloat16 inference of the shipped fast network against float32 on a real scan: the masks
// agree on nearly every occupied pixel, and switching back gives float32's mask bit for bit.
TEST(EstimatorsDaeFilter, Bfloat16InferenceKeepsTheFloat32Mask) {
  DaeFilter f = DaeFilter::load(
      (sb::test::source_dir() / "models/weights/dae_campus4_fast.pt").string(), ProjectionParams{});
  EXPECT_EQ(parse_dae_precision("bfloat16"), DaePrecision::bfloat16);
  EXPECT_THROW(parse_dae_precision("float16"), std::invalid_argument);
  // A real HDL-64E scan (KITTI 07, frame 0) with the seed's 15 % uniform noise points.
  PointCloud scan =
      io::read_kitti_scan(sb::test::real_data_dir() / "kitti_seq07" / "0000000000.bin");
  RandomStream rng(3);
  const std::size_t n = scan.size();
  for (std::size_t i = 0; i < n * 15 / 100; ++i) {
    scan.push_back(Eigen::Vector3d(rng.uniform(-75, 75), rng.uniform(-75, 75), rng.uniform(-3, 3))
                       .cast<float>());
  }
  const TopDownProjection proj = project_top_down(scan, f.projection());
  const std::vector<std::uint8_t> full = f.mask(proj);
  // mask() runs the network on the occupied pixels only; probability() on the dense planes.
  const std::vector<float> p = f.probability(proj);
  std::size_t dense_differ = 0;
  for (std::size_t i = 0; i < full.size(); ++i) dense_differ += full[i] != (p[i] > f.threshold());
  EXPECT_EQ(dense_differ, 0u);
  f.set_precision(DaePrecision::bfloat16);
  EXPECT_EQ(f.precision(), DaePrecision::bfloat16);
  const std::vector<std::uint8_t> half = f.mask(proj);
  std::size_t occupied = 0, differ = 0, kept = 0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    if (proj.count[i] == 0) continue;
    ++occupied;
    kept += full[i];
    differ += full[i] != half[i];
  }
  ASSERT_GT(occupied, 20000u);
  EXPECT_GT(kept, occupied / 4);  // the mask keeps something and drops something
  EXPECT_LT(kept, occupied);
  EXPECT_LE(static_cast<double>(differ), 0.01 * static_cast<double>(occupied)) << differ;
  f.set_precision(DaePrecision::float32);
  EXPECT_EQ(f.mask(proj), full);
}

// On the CPU a block network's logits are folded and unfolded by hand (DaeNetwork::logits);
// training goes through pixel_unshuffle and pixel_shuffle (DaeNetwork::loss). The masked binary
// cross-entropy of the hand-folded logits must be the loss torch computes the other way.
TEST(EstimatorsDaeFilter, HandFoldedLogitsAreThoseOfTheTrainingPath) {
  learn::seed_torch(4);
  const DaeNetwork net(DaeArchitecture::fast());
  const int size = 64;
  const std::size_t pixels = static_cast<std::size_t>(size) * size;
  RandomStream rng(9);
  std::vector<float> input(2 * pixels), target(pixels), weight(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    const bool occupied = rng.uniform(0, 1) < 0.4;
    input[i] = occupied ? static_cast<float>(rng.uniform(-1, 1)) : 0.0f;
    input[pixels + i] = occupied ? 1.0f : 0.0f;
    target[i] = rng.uniform(0, 1) < 0.5 ? 1.0f : 0.0f;
    weight[i] = occupied ? 1.0f : 0.0f;
  }
  std::vector<float> logits(pixels);
  net.logits(input.data(), size, logits.data());
  const auto masked_bce = [&](const std::vector<float>& l) {
    double sum = 0, wsum = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
      const double x = l[i];
      sum += weight[i] * (std::max(x, 0.0) - x * target[i] + std::log1p(std::exp(-std::abs(x))));
      wsum += weight[i];
    }
    return sum / wsum;
  };
  const double ours = masked_bce(logits);
  const double torch_loss = net.loss(input.data(), target.data(), weight.data(), 1, size);
  EXPECT_NEAR(ours, torch_loss, 1e-5 * torch_loss);
  // Not a constant output: the comparison would hold for any permutation of a constant.
  const auto [lo, hi] = std::minmax_element(logits.begin(), logits.end());
  EXPECT_GT(*hi - *lo, 1e-3f);
  // A permuted unfold would give another loss: swap two blocks' logits and compare again.
  std::swap_ranges(logits.begin(), logits.begin() + 4, logits.begin() + 4 * size);
  EXPECT_GT(std::abs(masked_bce(logits) - ours), 1e-5 * torch_loss);
}

// On the CPU sparse_logits runs a block network on oneDNN directly (DaeOnednnPass) and logits()
// through LibTorch: the same logits, in float32 to rounding (measured 6e-8 of their spread; a
// plain halving in the uneven upsampling gives 7e-5) and in bfloat16 to a few bfloat16 steps
// (measured: identical), on an image whose folded side (38 -> 19 -> 9) takes the uneven pooling
// and upsampling.
// The pass keeps its buffers between calls, so a call must not see the previous one's input,
// and a training step must reach it.
TEST(EstimatorsDaeFilter, OnednnPassGivesLibTorchsLogits) {
  learn::seed_torch(6);
  DaeNetwork net(DaeArchitecture::fast());
  const int size = 152;
  const std::size_t pixels = static_cast<std::size_t>(size) * size;
  const auto image = [&](std::uint64_t seed, std::vector<std::int32_t>& occupied,
                         std::vector<float>& heights) {
    RandomStream rng(seed);
    std::vector<float> input(2 * pixels, 0.0f);
    occupied.clear();
    heights.clear();
    for (std::size_t i = 0; i < pixels; ++i) {
      if (rng.uniform(0, 1) >= 0.3) continue;
      occupied.push_back(static_cast<std::int32_t>(i));
      heights.push_back(static_cast<float>(rng.uniform(-1, 1)));
      input[i] = heights.back();
      input[pixels + i] = 1.0f;
    }
    return input;
  };
  std::vector<std::int32_t> occ_a, occ_b;
  std::vector<float> h_a, h_b;
  const std::vector<float> in_a = image(1, occ_a, h_a), in_b = image(2, occ_b, h_b);
  // Largest difference between the sparse and the dense logits at the occupied pixels, and the
  // spread of the dense ones.
  const auto compare = [&](const std::vector<float>& in, const std::vector<std::int32_t>& occ,
                           const std::vector<float>& h, double& spread) {
    std::vector<float> dense(pixels), sparse(occ.size());
    net.logits(in.data(), size, dense.data());
    net.sparse_logits(occ.data(), h.data(), occ.size(), size, sparse.data());
    double worst = 0, lo = 1e30, hi = -1e30;
    for (std::size_t k = 0; k < occ.size(); ++k) {
      const double d = dense[static_cast<std::size_t>(occ[k])];
      worst = std::max(worst, std::abs(d - sparse[k]));
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    spread = hi - lo;
    return worst;
  };
  double spread = 0, worst = compare(in_a, occ_a, h_a, spread);
  EXPECT_LT(worst, 1e-5 * spread);
  EXPECT_GT(spread, 1e-3);
  std::vector<float> first(occ_a.size()), again(occ_a.size());
  net.sparse_logits(occ_a.data(), h_a.data(), occ_a.size(), size, first.data());
  worst = compare(in_b, occ_b, h_b, spread);
  EXPECT_LT(worst, 1e-5 * spread);
  net.sparse_logits(occ_a.data(), h_a.data(), occ_a.size(), size, again.data());
  EXPECT_EQ(first, again);
  net.set_inference_bfloat16(true);
  worst = compare(in_a, occ_a, h_a, spread);
  EXPECT_LT(worst, 0.01 * spread);
  // LibTorch's own sparse pass (where oneDNN cannot make one) is the dense one, bit for bit.
  net.use_onednn(false);
  EXPECT_EQ(compare(in_a, occ_a, h_a, spread), 0.0);
  net.set_inference_bfloat16(false);
  EXPECT_EQ(compare(in_b, occ_b, h_b, spread), 0.0);
  net.use_onednn(true);
  // After an Adam step the pass must use the new weights.
  net.start_training(1e-3);
  std::vector<float> target(pixels), weight(pixels, 1.0f);
  for (std::size_t i = 0; i < pixels; ++i) target[i] = in_b[pixels + i];
  net.train_batch(in_a.data(), target.data(), weight.data(), 1, size);
  net.sparse_logits(occ_a.data(), h_a.data(), occ_a.size(), size, again.data());
  EXPECT_NE(first, again);
  worst = compare(in_a, occ_a, h_a, spread);
  EXPECT_LT(worst, 1e-5 * spread);
  EXPECT_GT(spread, 1e-3);
}

TEST(EstimatorsDaeFilter, ShippedDefaultModelLoadsForTheDefaultProjection) {
  const std::string path = (sb::test::source_dir() / "models/weights/dae_small.pt").string();
  const DaeFilter f = DaeFilter::load(path, ProjectionParams{});
  EXPECT_EQ(f.architecture().width, 8);
  EXPECT_EQ(f.architecture().stem_stride, 2);
  EXPECT_EQ(f.architecture().block, 1);  // a file written before the block option
  EXPECT_EQ(f.projection().size(), 600);
  EXPECT_EQ(f.data_manifest_hash().size(), 16u);
  // The fast network of the seed experiments, on the four campus sessions' data.
  const DaeFilter fast = DaeFilter::load(
      (sb::test::source_dir() / "models/weights/dae_campus4_fast.pt").string(), ProjectionParams{});
  EXPECT_EQ(fast.architecture().block, 4);
  EXPECT_EQ(fast.architecture().width, 16);
  EXPECT_EQ(fast.data_manifest_hash(), "be60e07441c4c753");
}

}  // namespace
}  // namespace sb::est
