#include "estimators/learn/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/random/stream.hpp"

namespace sb::learn {

namespace {

void check(const FitOptions& o, std::size_t samples, const FitCallbacks& c) {
  if (o.epochs < 1 || o.patience < 1 || o.batch_size < 1 || !(o.min_delta >= 0)) {
    throw std::invalid_argument("fit: epochs " + std::to_string(o.epochs) + ", patience " +
                                std::to_string(o.patience) + " and batch size " +
                                std::to_string(o.batch_size) + " must be >= 1 and min_delta >= 0");
  }
  if (samples == 0) throw std::invalid_argument("fit: no training samples");
  if (!c.train_batch || !c.validation_loss || !c.keep_best || !c.restore_best) {
    throw std::invalid_argument("fit: every callback must be set");
  }
}

// Fisher-Yates on the seeded stream (std::shuffle is not specified bit for bit).
void shuffle(std::vector<std::size_t>& v, RandomStream& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.uniform_index(i)]);
}

}  // namespace

FitResult fit(std::size_t train_samples, const FitOptions& options, const FitCallbacks& callbacks,
              const FitProgressCallback& progress) {
  check(options, train_samples, callbacks);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  RandomStream rng = RandomStream(options.seed).substream("fit/shuffle");
  std::vector<std::size_t> order(train_samples);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::size_t batch_size = static_cast<std::size_t>(options.batch_size);
  const int batches = static_cast<int>((train_samples + batch_size - 1) / batch_size);

  FitResult result;
  result.best_validation_loss = std::numeric_limits<double>::infinity();
  int since_best = 0;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    shuffle(order, rng);
    FitProgress p;
    p.epoch = epoch;
    p.epochs = options.epochs;
    p.batches = batches;
    p.validation_loss = result.validation_loss.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                       : result.best_validation_loss;
    double loss_sum = 0.0;
    std::vector<std::size_t> batch;
    for (int b = 0; b < batches; ++b) {
      const std::size_t first = static_cast<std::size_t>(b) * batch_size;
      const std::size_t last = std::min(first + batch_size, train_samples);
      batch.assign(order.begin() + static_cast<std::ptrdiff_t>(first),
                   order.begin() + static_cast<std::ptrdiff_t>(last));
      loss_sum += callbacks.train_batch(batch);
      p.batch = b + 1;
      p.train_loss = loss_sum / p.batch;
      p.elapsed_s = elapsed();
      if (progress) progress(p);
    }
    const double val = callbacks.validation_loss();
    result.train_loss.push_back(p.train_loss);
    result.validation_loss.push_back(val);
    p.improved = val < result.best_validation_loss - options.min_delta;
    if (p.improved) {
      result.best_validation_loss = val;
      result.best_epoch = epoch;
      callbacks.keep_best();
      since_best = 0;
    } else {
      ++since_best;
    }
    p.validation_loss = val;
    p.epoch_done = true;
    p.elapsed_s = elapsed();
    if (progress) progress(p);
    if (since_best >= options.patience && epoch < options.epochs) {
      result.stopped_early = true;
      break;
    }
  }
  if (result.best_epoch == 0) {
    // Every validation loss was NaN: keep the last weights but say so through best_epoch = 0.
    result.best_validation_loss = std::numeric_limits<double>::quiet_NaN();
  } else {
    callbacks.restore_best();
  }
  result.seconds = elapsed();
  return result;
}

}  // namespace sb::learn
