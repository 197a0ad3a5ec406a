// The DCT + SVM frame scorer (the seed's global-analysis baseline, dissertation eq. 5.4-5.6),
// internal to estimators/sonar; OpenCV stays in dct_svm.cpp.
//
// Features of an image: the magnitudes |B_pq| of its orthonormal 2-D DCT-II coefficients for the
// k x k lowest frequencies p, q < k, without the DC term B_00 (k^2 - 1 values, row-major in p). The
// magnitude keeps the frequency content and drops the sign, which mostly encodes where in the frame
// a structure lies; mirroring the beams only flips signs ((-1)^q), so the features are mirror
// invariant. The features are standardised with the training set's means and standard
// deviations, an RBF support vector machine (OpenCV, C-SVC) separates them, and a logistic of the
// decision value fitted on the validation set (Platt scaling, in the numerically careful form of
// Lin, Lin and Weng 2007) turns it into a probability.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "estimators/learn/checkpoint.hpp"

namespace sb::est {

struct DctSvmOptions {
  int block = 16;                // k (in [2, min(rows, cols)])
  double c = 1.0;                // C of the C-SVC (> 0); ignored with autotune
  double gamma = 0.0;            // RBF gamma (> 0); 0: 1 / feature count; ignored with autotune
  bool autotune = false;         // OpenCV trainAuto: k-fold grid search of C and gamma
  int folds = 5;                 // folds of trainAuto (>= 2)
  double positive_weight = 1.0;  // class weight of label 1 (label 0 weighs 1)
};

class DctSvm {
 public:
  DctSvm();
  ~DctSvm();
  DctSvm(const DctSvm&) = delete;
  DctSvm& operator=(const DctSvm&) = delete;

  // The k^2 - 1 features of a rows x cols row-major image (rows and cols even, k <= both).
  static std::vector<float> features(const float* image, int rows, int cols, int block);

  // Trains on n = labels.size() feature rows of (block^2 - 1) values each (labels 0 or 1, both
  // present). Throws std::invalid_argument on inconsistent sizes or options.
  void train(const std::vector<float>& features, const std::vector<int>& labels,
             const DctSvmOptions& options);
  // Fits the logistic P(informative | f) = 1 / (1 + exp(a f + b)) of decision values f on these
  // labelled feature rows (usually the validation set).
  void calibrate(const std::vector<float>& features, const std::vector<int>& labels);

  // Raw SVM decision value of one feature row (unstandardised features).
  double decision(const float* feature) const;
  // The calibrated probability in [0, 1].
  double probability(const float* feature) const;

  int block() const { return block_; }
  int feature_count() const { return block_ * block_ - 1; }
  double c() const { return c_; }
  double gamma() const { return gamma_; }
  int support_vectors() const;
  // Support vectors x features + their coefficients + offset + the two logistic parameters.
  std::int64_t stored_numbers() const;

  // Header entries ("dct.*", "svm.*", "platt.*") into meta; the SVM (OpenCV YAML) as the result.
  std::string save(std::map<std::string, std::string>& meta) const;
  // From a checkpoint written with save(). Throws InputError naming the checkpoint's file when an
  // entry is missing or malformed or the SVM does not read back or does not fit the features.
  void load(const learn::Checkpoint& checkpoint);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int block_ = 16;
  double c_ = 1.0;
  double gamma_ = 0.0;
  std::vector<float> mean_, scale_;  // standardisation: (f - mean) / scale
  double platt_a_ = -1.0, platt_b_ = 0.0;
};

}  // namespace sb::est
