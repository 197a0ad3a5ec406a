// The training loop shared by statebench's networks: epochs of seeded-shuffled mini-batches, a
// validation loss after each epoch, early stopping on it, and the best epoch's weights restored.
//
// The loop knows nothing of tensors: the network supplies one optimiser step on a batch of sample
// indices, the validation loss, and a way to keep and restore its best state. That keeps LibTorch
// out of this file and out of every header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace sb::learn {

struct FitOptions {
  int epochs = 50;         // upper bound on passes over the training set (>= 1)
  int patience = 5;        // stop after this many epochs without a better validation loss (>= 1)
  double min_delta = 0.0;  // an epoch "improves" when it beats the best loss by more than this
  int batch_size = 4;      // samples per optimiser step (>= 1; the last batch may be smaller)
  std::uint64_t seed = 1;  // shuffling order of each epoch (RandomStream substream "fit/shuffle")
};

// Reported after every batch and once more at the end of each epoch (epoch_done = true).
struct FitProgress {
  int epoch = 0;                 // 1-based
  int epochs = 0;                // FitOptions::epochs
  int batch = 0;                 // batches done in this epoch
  int batches = 0;               // batches per epoch
  double train_loss = 0.0;       // mean over the batches done so far in this epoch
  double validation_loss = 0.0;  // this epoch's, when epoch_done; else the best so far (or NaN)
  bool epoch_done = false;
  bool improved = false;   // when epoch_done: this epoch became the best
  double elapsed_s = 0.0;  // since fit() started
};
using FitProgressCallback = std::function<void(const FitProgress&)>;

struct FitCallbacks {
  // One optimiser step on these training samples; returns the batch's mean loss.
  std::function<double(const std::vector<std::size_t>& batch)> train_batch;
  // Loss on the validation set (no weight update, evaluation mode).
  std::function<double()> validation_loss;
  // Keep the current weights as the best so far / put the kept weights back.
  std::function<void()> keep_best;
  std::function<void()> restore_best;
};

struct FitResult {
  std::vector<double> train_loss;       // per epoch run
  std::vector<double> validation_loss;  // per epoch run
  int best_epoch = 0;                   // 1-based; its weights are the ones left in the network
  double best_validation_loss = 0.0;
  bool stopped_early = false;
  double seconds = 0.0;
};

// Runs the loop over training samples 0..train_samples-1. Throws std::invalid_argument on bad
// options, no samples or a missing callback.
FitResult fit(std::size_t train_samples, const FitOptions& options, const FitCallbacks& callbacks,
              const FitProgressCallback& progress = {});

}  // namespace sb::learn
