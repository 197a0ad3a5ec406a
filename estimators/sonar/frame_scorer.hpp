// Sonar frame scorers (dissertation chapter 5.2.1-5.2.2 and Experiment 1, section 5.3.3): a score
// in [0, 1] that a frame is informative, i.e. shows enough well-defined features of the target for
// an operator to click them. The proposer (issue 6) keeps frames scoring >= T_info.
//
// Every frame's polar image (SonarPing::intensity, rows = range bins near to far, cols = beams port
// to starboard, 0..255) is resized with area interpolation to a fixed ScorerInput and scaled to
// [0, 1] (non-finite values count as 0, values are clamped to [0, 255] first).
//
// Four kinds, as the seed compares them:
// - "atrous": conv3x3(1 -> c) ReLU, max-pool 2x2, then one dilated conv3x3(c -> c) ReLU per
//   dilation rate (default 2, 4, 8 on the pooled grid: 4, 8, 16 input pixels, so the second layer
//   already sees a 20-pixel neighbourhood and the last one about 120), global average and global
//   max pooling (2c values), dense d ReLU, dropout, dense 1, sigmoid. The pooled features carry no
//   position: the net scores the presence of extended structure anywhere in the frame.
// - "cnn2" (after Kim et al.): conv5x5(1 -> c) ReLU max-pool 4x4, conv5x5(c -> 2c) ReLU max-pool
//   4x4, flatten, dense d ReLU, dropout, dense 1, sigmoid.
// - "cnn3": conv5x5(1 -> c) ReLU max-pool 2x2, conv5x5(c -> 2c) ReLU max-pool 2x2, conv3x3(2c ->
// 2c)
//   ReLU max-pool 4x4, flatten, dense d ReLU, dropout, dense 1, sigmoid.
// - "dct-svm": the 2-D DCT-II (eq. 5.4-5.6) of the resized image, its low-frequency k x k block
//   without the DC term, standardised, into an RBF support vector machine (OpenCV); the decision
//   value is mapped to [0, 1] by a logistic fitted on the validation set (Platt scaling).
// With the default input (96 x 128) and c = 16, d = 32: atrous 8,209 trainable parameters (for any
// input size), cnn2 62,465, cnn3 71,713. Convolution kernels start He-uniform (torch's default
// scale left the atrous net at chance for many epochs), dense kernels Glorot-uniform.
//
// Training: binary cross-entropy with positives weighted by negatives / positives (class
// imbalance: the seed's data sets were 36-56 % informative), Adam, mini-batches, random port /
// starboard mirroring of training frames, early stopping on the validation loss (learn::fit).
// One FrameScorer serves one thread at a time (a forward pass sets the module's evaluation mode).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/types/sonar_ping.hpp"
#include "estimators/learn/fit.hpp"

namespace sb::est {

class ScorerNetwork;  // scorer_networks.hpp (LibTorch inside)
class DctSvm;         // dct_svm.hpp (OpenCV inside)

enum class ScorerKind { kAtrous, kCnn2, kCnn3, kDctSvm };

// "atrous", "cnn2", "cnn3" or "dct-svm".
std::string scorer_kind_name(ScorerKind kind);
// Parses one of the names above. Throws InputError naming `where`, the text and the valid names.
ScorerKind parse_scorer_kind(const std::string& text, const std::string& where);

// Size every frame is resized to. Both must be multiples of 16 in [16, 1024] (the CNNs pool by 16).
// 96 x 128 (two beams of a 256-beam, 120-degree sonar a column: 16 cm at 10 m) keeps a 1 m target
// about 6 columns wide and the atrous scorer near 2 ms per frame on 2 cores, resizing from 1000 x
// 256 included; 192 x 256 took about 3 ms (bench/sonar_scorer_bench.cpp).
struct ScorerInput {
  int rows = 96;   // range bins after resizing
  int cols = 128;  // beams after resizing
};

// Layer sizes of the networks (see the file comment); ignored by "dct-svm".
struct ScorerArchitecture {
  int channels = 16;                            // c: filters of the first convolution (in [1, 256])
  std::vector<int> dilation_rates = {2, 4, 8};  // atrous: one dilated layer each (in [1, 64])
  int dense_units = 32;                         // d: hidden dense units (in [1, 4096])
  double dropout = 0.3;                         // before the output layer, training only; [0, 1)
};

struct ScorerTrainOptions {
  ScorerInput input;
  ScorerArchitecture architecture;
  int epochs = 60;              // upper bound on passes over the training set (networks)
  int patience = 8;             // epochs without a better validation loss before stopping
  int batch_size = 16;          // frames per Adam step
  double learning_rate = 1e-3;  // Adam step size (> 0)
  double weight_decay = 1e-4;   // L2 on convolution and dense kernels (>= 0)
  // Weight positives by negatives / positives of the training set in the loss (and the SVM's C),
  // so a 30 %-informative set does not teach "never informative". false: weight 1.
  bool balance_classes = true;
  bool mirror_augment = true;  // mirror each training frame port/starboard with probability 1/2
  std::uint64_t seed = 1;      // weights, shuffling, dropout, mirroring
  int threads = 2;             // torch intra-op threads during training (inter-op: 1)
  // dct-svm
  int dct_block = 16;      // k: the k x k lowest DCT frequencies, DC excluded (k in [2, rows])
  double svm_c = 1.0;      // RBF-SVM regularisation C (> 0), unless svm_auto
  double svm_gamma = 0.0;  // RBF width; 0: 1 / feature count (features are standardised)
  bool svm_auto = false;   // choose C and gamma by OpenCV's trainAuto (k-fold grid search)
  int svm_folds = 5;       // folds of trainAuto (>= 2)
  std::string data_hash = "none";  // provenance of the training data, stored in the weights file
};

struct ScorerTrainSummary {
  int epochs_run = 0;                         // networks: epochs run; dct-svm: 1
  int best_epoch = 0;                         // the epoch whose weights were kept
  double best_validation_loss = 0.0;          // weighted binary cross-entropy of the kept model
  double validation_average_precision = 0.0;  // of the kept model, NaN with no positives
  double positive_weight = 1.0;               // weight of positives in the loss
  double seconds = 0.0;                       // wall-clock training time, not saved
  std::size_t train_frames = 0;
  std::size_t train_positives = 0;
  std::size_t validation_frames = 0;
};

class FrameScorer {
 public:
  // Trains a scorer of `kind` on labelled frames (labels 1 = informative, 0 = not) and keeps the
  // model with the best validation loss. Sets the torch threads and seeds torch. Throws InputError
  // when either set is empty, the training set lacks either class, a label is not 0 or 1, a frame
  // is null or has an empty image, or the label and frame counts differ; std::invalid_argument on
  // an option out of range. (`options` has no default argument: GCC 12 warns falsely,
  // -Wmaybe-uninitialized, on a defaulted temporary that holds a vector.)
  static FrameScorer train(ScorerKind kind, const std::vector<const SonarPing*>& train_frames,
                           const std::vector<int>& train_labels,
                           const std::vector<const SonarPing*>& validation_frames,
                           const std::vector<int>& validation_labels,
                           const ScorerTrainOptions& options,
                           const learn::FitProgressCallback& progress = {});

  // Reads a weights file written by save(). Throws InputError naming the file when it is missing,
  // not a frame-scorer file, or its model does not fit what its header describes.
  static FrameScorer load(const std::string& path);
  // As load(path), and throws InputError naming the file, what it holds and what was expected when
  // its kind or input size differ from these.
  static FrameScorer load(const std::string& path, ScorerKind expected_kind,
                          const ScorerInput& expected_input);
  // Writes the model and its header (kind, input size, architecture, training summary, data hash)
  // atomically. Throws InputError naming the file on a write failure.
  void save(const std::string& path) const;

  FrameScorer(FrameScorer&&) noexcept;
  FrameScorer& operator=(FrameScorer&&) noexcept;
  ~FrameScorer();

  // Informativeness in [0, 1] of one frame. Throws InputError when its image is empty.
  double score(const SonarPing& ping) const;
  // Scores of many frames, batched: the values of one at a time up to float rounding (a batch
  // takes other kernels). Throws InputError naming the index of a null or empty frame.
  std::vector<double> score(const std::vector<const SonarPing*>& pings) const;

  // The resized [0, 1] image the model sees (rows x cols, row-major).
  std::vector<float> input_image(const SonarPing& ping) const;

  ScorerKind kind() const { return kind_; }
  const ScorerInput& input() const { return input_; }
  const ScorerArchitecture& architecture() const { return architecture_; }
  // Trainable parameters of a network; for dct-svm the stored numbers (support vectors x features,
  // their coefficients, the offset and the two logistic parameters).
  std::int64_t parameter_count() const;
  const ScorerTrainSummary& summary() const { return summary_; }
  const std::string& data_hash() const { return data_hash_; }
  const std::string& source() const { return source_; }  // weights file ("" when trained here)

 private:
  FrameScorer();
  std::vector<double> score_images(const std::vector<float>& images, std::size_t n) const;

  ScorerKind kind_ = ScorerKind::kAtrous;
  ScorerInput input_;
  ScorerArchitecture architecture_;
  ScorerTrainSummary summary_;
  std::string data_hash_ = "none";
  std::string source_;
  std::unique_ptr<ScorerNetwork> net_;  // kAtrous, kCnn2, kCnn3
  std::unique_ptr<DctSvm> svm_;         // kDctSvm
};

}  // namespace sb::est
