// The DAE's LibTorch network behind plain types (internal to estimators/lidar; LibTorch stays in
// dae_network.cpp). Images are float arrays, channel-major per image: for n images of size s,
// input holds n * 2 * s * s values (height plane, then occupancy plane), targets and weights
// n * s * s.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "estimators/learn/runtime.hpp"
#include "estimators/lidar/dae.hpp"

namespace sb::est {

class DaeNetwork {
 public:
  // Random weights from torch's default generator (seed it first: learn::seed_torch).
  explicit DaeNetwork(const DaeArchitecture& architecture);
  ~DaeNetwork();
  DaeNetwork(const DaeNetwork&) = delete;
  DaeNetwork& operator=(const DaeNetwork&) = delete;

  // Moves the weights (and every later batch) to `device`; call before start_training. Throws
  // std::runtime_error when the device cannot be used (learn::require_device).
  void to_device(learn::Device device);

  // Inference (logits, predict) in bfloat16 from now on, or in float32 again: a bfloat16 copy of
  // the current weights, made again by load() and to_device(). Training is always float32.
  void set_inference_bfloat16(bool on);

  // Logits of one image, size * size values (evaluation mode, no gradients).
  void logits(const float* input, int size, float* logits) const;
  // The logits of the listed pixels only (indices row * size + col, n of them), of the image
  // whose height plane holds heights[k] at pixels[k] and whose occupancy plane is 1 there, both
  // 0 everywhere else: a projection given by its occupied pixels. The same numbers as logits()
  // of that image, without building or reading the dense planes.
  void sparse_logits(const std::int32_t* pixels, const float* heights, std::size_t n, int size,
                     float* logits) const;
  // sparse_logits on the CPU runs a block network on oneDNN directly (dae_onednn.hpp), or, when
  // oneDNN cannot make that pass or after use_onednn(false), through LibTorch: the same logits
  // to rounding.
  void use_onednn(bool on);

  // Their sigmoid probabilities.
  void predict(const float* input, int size, float* probability) const;

  // Creates the Adam optimiser (L2 as weight decay on convolution kernels only).
  void start_training(double learning_rate);
  // One Adam step on n images; returns the masked mean binary cross-entropy (before the step).
  double train_batch(const float* input, const float* target, const float* weight, int n, int size);
  // Masked mean binary cross-entropy, evaluation mode.
  double loss(const float* input, const float* target, const float* weight, int n, int size) const;

  std::string save() const;             // weights as bytes
  void load(const std::string& bytes);  // throws std::runtime_error when they do not fit

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sb::est
