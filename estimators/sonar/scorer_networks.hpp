// The sonar frame scorers' LibTorch networks behind plain types (internal to estimators/sonar;
// LibTorch stays in scorer_networks.cpp). A batch of n frames is n * rows * cols floats,
// frame-major, each frame row-major (range bins near to far, then beams port to starboard), values
// in [0, 1]. Outputs are logits: the informativeness is sigmoid(logit).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "estimators/sonar/frame_scorer.hpp"

namespace sb::est {

class ScorerNetwork {
 public:
  // Random weights from torch's default generator (seed it first: learn::seed_torch). `kind` is
  // one of the networks (kAtrous, kCnn2, kCnn3); rows and cols as checked by FrameScorer.
  ScorerNetwork(ScorerKind kind, const ScorerArchitecture& architecture, int rows, int cols);
  ~ScorerNetwork();
  ScorerNetwork(const ScorerNetwork&) = delete;
  ScorerNetwork& operator=(const ScorerNetwork&) = delete;

  // Logits of n frames into out (n values), evaluation mode, no gradients.
  void logits(const float* input, int n, float* out) const;

  // Creates the Adam optimiser; weight_decay is an L2 penalty on kernels only (not on biases).
  void start_training(double learning_rate, double weight_decay);
  // One Adam step on n frames with 0/1 targets; positives weigh positive_weight in the binary
  // cross-entropy. Returns the batch's weighted mean loss (before the step).
  double train_batch(const float* input, const float* target, int n, double positive_weight);
  // The same loss in evaluation mode.
  double loss(const float* input, const float* target, int n, double positive_weight) const;

  std::int64_t parameter_count() const;  // trainable parameters
  std::string save() const;              // weights as bytes
  void load(const std::string& bytes);   // throws std::runtime_error when they do not fit

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sb::est
