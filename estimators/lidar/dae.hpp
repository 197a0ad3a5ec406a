// Denoising-autoencoder pre-processing of LIDAR scans (dissertation chapter 3): the scan is
// projected top-down (projection.hpp), a convolutional autoencoder scores every pixel, and the
// pixels it keeps are re-projected to 3D (mode `projection`: one point a pixel, which cleans and
// shrinks the cloud), replaced by the mean of their points (mode `centroid`), or select the raw
// points that fell in them (mode `points`).
//
// The network (DaeArchitecture) follows the seed work: encoder conv3-w, conv3-w, maxpool-2,
// conv3-2w, conv3-2w, maxpool-2, conv3-2w, conv3-2w; the mirrored decoder with nearest upsampling;
// ReLU; dropout and L2 on every convolution; a sigmoid output trained with per-pixel binary
// cross-entropy. w = 32 is the seed's network; a lighter variant (w = 8 with a stride-2 first
// convolution) is what meets the 50 ms budget on 2 CPU cores.
//
// Inputs are two channels per pixel: the normalised mean height and the occupancy (1 where a point
// fell). The seed feeds the height alone; occupancy tells an empty pixel from a point at sensor
// height. Training pairs: the noisy scan (the dataset's noise-labelled points, or 15 % uniform
// noise points added inside the sensor's field of view) is the input, the occupancy of the clean
// points the target. The loss counts only pixels occupied in the input: the mask is read nowhere
// else.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/types/point_cloud.hpp"
#include "estimators/learn/fit.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/lidar/projection.hpp"

namespace sb::est {

class DaeNetwork;  // dae_network.hpp (LibTorch inside)

struct DaeArchitecture {
  int width = 32;  // channels of the first stage; the deeper stages use 2 * width (seed: 32)
  // 1: the seed's full-resolution first stage. 2: the first convolution has stride 2 and the
  // decoder output is upsampled and joined with the input for a last 3x3 convolution (about 4x
  // fewer operations). With block 1 the projection size must be divisible by 4 * stem_stride.
  int stem_stride = 1;
  double dropout = 0.1;  // dropout probability after every convolution, training only (seed: 10 %)
  double l2 = 0.01;      // Keras-style L2 factor on convolution kernels: loss += l2 * sum(w^2)
  // 1: the network sees the projection pixel by pixel. b > 1 (with stem_stride 1): the input is
  // folded into b x b blocks (pixel_unshuffle: 2 b^2 channels at size / b), the encoder-decoder
  // runs on the blocks, and a last 3x3 convolution over its output beside the folded input gives
  // b^2 logits a block, unfolded by pixel_shuffle. At b = 4 every stage moves 16x fewer pixels.
  // The projection size must be a multiple of b, with size / b >= 8.
  int block = 1;

  // The seed's network (32/64 channels) and the light one (8/16 channels, strided first stage).
  static DaeArchitecture seed() { return {}; }
  // The light one keeps 10 % dropout but L2 0.001: at 0.01 a 4-channel version stayed near a
  // constant output in our sweeps (tests/estimators/dae_train_test.cpp setting).
  static DaeArchitecture light() { return {8, 2, 0.1, 0.001}; }
  // The fast one: 16/32 channels on 4 x 4 blocks (150 x 150 for the default projection); its
  // pass takes 0.6-0.75 of the light one's on 2 CPU cores (bench/dae_bench.cpp). Our design.
  static DaeArchitecture fast() { return {16, 1, 0.1, 0.001, 4}; }
  // "seed", "light" or "fast" (the names of the CLI's --network); throws std::invalid_argument.
  static DaeArchitecture named(const std::string& name);
};

// Arithmetic of the network's forward pass in filter(), mask() and probability(). bfloat16 keeps
// float32's range with an 8-bit mantissa. On CPUs with AVX512-BF16 (or AMX) oneDNN's
// convolutions take about two thirds of the float32 time, and the mask changes on about one
// occupied pixel in ten thousand (docs/odometry.md). Elsewhere it still runs, on emulated or
// generic kernels slower than float32. Training is float32.
enum class DaePrecision { float32, bfloat16 };
// "float32" or "bfloat16"; throws std::invalid_argument naming both otherwise.
DaePrecision parse_dae_precision(const std::string& name);

enum class DaeMode {
  projection,  // one point per kept pixel at its centre and mean height (cleans and shrinks)
  points,      // the raw points whose pixel is kept (all attributes kept)
  // One point per kept pixel at the mean x, y, z of its points: cleans and shrinks as
  // `projection` does, without moving the points onto the pixel grid (a departure from the seed,
  // whose inversion puts x and y on the 25 cm grid of the sensor frame).
  centroid,
  // The mean of each voxel of the kept pixels' points: the DAE's mask with a voxel grid's
  // shrinking, so that walls keep their height and their normals (our variant). The voxels are
  // voxel_cells() x voxel_cells() pixels wide and as high (default 1: one pixel, cell_m high).
  voxel,
};

// How well a keep mask separates clean from noise pixels, over the pixels occupied in the input.
struct DaeMaskQuality {
  std::size_t clean_pixels = 0;  // occupied by at least one clean point
  std::size_t noise_pixels = 0;  // occupied by noise points only
  std::size_t clean_kept = 0;
  std::size_t noise_kept = 0;
  double recall() const;         // clean_kept / clean_pixels (1 when there are none)
  double precision() const;      // clean_kept / (clean_kept + noise_kept) (1 when nothing is kept)
  double noise_removed() const;  // 1 - noise_kept / noise_pixels (1 when there are none)
};

// keep (one byte a pixel of noisy) against the clean scan's projection (same parameters).
DaeMaskQuality dae_mask_quality(const std::vector<std::uint8_t>& keep,
                                const TopDownProjection& noisy, const TopDownProjection& clean);

class DaeFilter {
 public:
  // Reads a weights file written by train_dae. Throws InputError naming the file when it is
  // missing, not a DAE weights file, or does not match the network its header describes.
  static DaeFilter load(const std::string& path);
  // As load(path), and throws InputError naming the file when it was made for a projection other
  // than `expected` (range, cell or z range).
  static DaeFilter load(const std::string& path, const ProjectionParams& expected);
  // A network with random weights (benchmarks, tests): torch's generator is seeded with seed.
  static DaeFilter untrained(const DaeArchitecture& architecture,
                             const ProjectionParams& projection, std::uint64_t seed = 1);

  // Writes the weights and the header (architecture, projection, threshold, data hash) atomically.
  // Throws InputError naming the file when it cannot be written.
  void save(const std::string& path) const;

  DaeFilter(DaeFilter&&) noexcept;
  DaeFilter& operator=(DaeFilter&&) noexcept;
  ~DaeFilter();

  // Non-finite points are dropped before projecting (documented filtering, not an error); an empty
  // cloud (or one with no point inside the projection) gives an empty cloud without running the
  // network. In `points` mode the output keeps the input's order and attributes.
  PointCloud filter(const PointCloud& cloud, DaeMode mode = DaeMode::projection) const;

  // One byte a pixel (row-major, projection.size^2): 1 where the pixel is occupied and the
  // network's probability exceeds threshold(). Throws InputError naming the weights file when the
  // projection's parameters are not the ones the network was trained for.
  std::vector<std::uint8_t> mask(const TopDownProjection& projection) const;
  // Per-pixel probability that the pixel holds a clean point (0 for empty pixels).
  std::vector<float> probability(const TopDownProjection& projection) const;

  // Runs the network on `device` from now on (default cpu). Throws InputError saying why when the
  // device cannot be used here (no CUDA build of LibTorch, or no GPU).
  void set_device(learn::Device device);
  void set_precision(DaePrecision precision);  // default float32
  // Edge of the `voxel` mode's voxels in pixels, 1 to 8 (default 1); throws
  // std::invalid_argument outside.
  void set_voxel_cells(int cells);
  int voxel_cells() const { return voxel_cells_; }
  DaePrecision precision() const { return precision_; }
  double threshold() const { return threshold_; }
  void set_threshold(double threshold);  // in (0, 1); default 0.5
  const ProjectionParams& projection() const { return projection_; }
  const DaeArchitecture& architecture() const { return architecture_; }
  const std::string& source() const { return source_; }  // weights file ("" when untrained)
  const std::string& data_manifest_hash() const { return data_hash_; }
  // Wall time of the last network forward pass in mask()/probability()/filter(), with the
  // folding into its input and out of its output, seconds.
  double last_inference_s() const { return last_inference_s_; }

 private:
  DaeFilter();
  // Throws the InputError mask() describes for a projection the network was not made for.
  void check_projection(const TopDownProjection& projection) const;
  // The network's logits for the projection (checked as mask() says), timed.
  std::vector<float> logits(const TopDownProjection& projection) const;

  std::unique_ptr<DaeNetwork> net_;
  DaeArchitecture architecture_;
  ProjectionParams projection_;
  double threshold_ = 0.5;
  DaePrecision precision_ = DaePrecision::float32;
  int voxel_cells_ = 1;
  std::string source_;
  std::string data_hash_;
  mutable double last_inference_s_ = 0.0;
};

enum class DaeNoiseSource {
  automatic,  // the dataset's noise labels when a scan has any, else uniform noise points
  labels,     // noise-labelled points only (a scan without labels is an InputError)
  uniform,    // drop labelled noise, then add noise_fraction uniform points in the field of view
};

struct DaeTrainOptions {
  // KITTI-layout folders (velodyne/NNNNNN.bin, optional labels/NNNNNN.label, manifest.json), as
  // written by `statebench generate`. Ignored by train_dae_on_clouds.
  std::vector<std::string> data_dirs;
  ProjectionParams projection;                              // default 600 x 600 at 25 cm
  DaeArchitecture architecture = DaeArchitecture::light();  // light: trains in minutes on CPU
  int epochs = 15;                   // upper bound (the seed: 250 with early stopping)
  int patience = 3;                  // early stopping: epochs without a better validation loss
  int batch_size = 1;                // projections per Adam step
  double learning_rate = 3e-3;       // Adam step size
  std::uint64_t seed = 1;            // noise points, shuffling, weight init and dropout
  int threads = 2;                   // torch intra-op threads (inter-op: 1)
  double validation_fraction = 0.2;  // last fraction of each folder (of the list) held out
  int max_scans = 0;                 // > 0: use this many scans, evenly spaced over each folder
  double noise_fraction = 0.15;      // uniform noise points per clean point (seed: 15 %)
  DaeNoiseSource noise = DaeNoiseSource::automatic;
  double threshold = 0.5;  // keep threshold stored in the weights file
  // Only the first this fraction of each folder's scans (in name order) is used, before
  // max_scans; the seed protocol trains on the first 0.8 of each session and registers pairs
  // from the rest. In (0, 1].
  double first_fraction = 1.0;
  learn::Device device = learn::Device::kCpu;  // cuda: a CUDA build of LibTorch and a GPU
};

struct DaeTrainResult {
  learn::FitResult fit;  // losses per epoch, best epoch, early stop
  std::size_t train_scans = 0;
  std::size_t validation_scans = 0;
  DaeMaskQuality validation_quality;  // of the saved network on the validation scans
  double inference_s = 0.0;           // mean forward time on the validation scans
  std::string data_manifest_hash;     // FNV-1a 64 (hex) of the folders' manifest.json files
  std::string out_path;
};

using DaeProgressCallback = learn::FitProgressCallback;

// Trains on the folders of options.data_dirs and writes the weights (atomically) to out_path.
// Throws InputError naming the folder or file for a missing folder, no scans, a label file that
// does not match its scan, or too few scans to hold out a validation set (needs >= 2).
DaeTrainResult train_dae(const DaeTrainOptions& options, const std::string& out_path,
                         const DaeProgressCallback& progress = {});

// As train_dae on clouds in memory (tests). Clouds with noise-labelled points use them as noise
// (DaeNoiseSource::automatic). The last validation_fraction of the list is held out.
DaeTrainResult train_dae_on_clouds(const std::vector<PointCloud>& clouds,
                                   const DaeTrainOptions& options, const std::string& out_path,
                                   const DaeProgressCallback& progress = {});

// The training pair of one scan: the input cloud (clean points plus noise, noise labelled
// kNoiseClass) for the given options. Deterministic in (cloud, options.seed, scan_index).
PointCloud dae_noisy_cloud(const PointCloud& cloud, const DaeTrainOptions& options,
                           std::size_t scan_index);

}  // namespace sb::est
