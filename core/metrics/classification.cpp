#include "core/metrics/classification.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sb::metrics {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(std::size_t numerator, std::size_t denominator) {
  if (denominator == 0) return kNaN;
  return static_cast<double>(numerator) / static_cast<double>(denominator);
}

void check_label(int label, int num_classes, const char* list, std::size_t index) {
  if (label < 0 || label >= num_classes) {
    throw std::invalid_argument(std::string(list) + " label " + std::to_string(label) +
                                " at index " + std::to_string(index) + " is outside [0, " +
                                std::to_string(num_classes) + ")");
  }
}

}  // namespace

std::size_t ConfusionMatrix::at(int truth, int predicted) const {
  for (const int label : {truth, predicted}) {
    if (label < 0 || label >= num_classes) {
      throw std::invalid_argument("ConfusionMatrix::at: label " + std::to_string(label) +
                                  " is outside [0, " + std::to_string(num_classes) + ")");
    }
  }
  return counts[static_cast<std::size_t>(truth) * static_cast<std::size_t>(num_classes) +
                static_cast<std::size_t>(predicted)];
}

std::size_t ConfusionMatrix::total() const {
  return std::accumulate(counts.begin(), counts.end(), std::size_t{0});
}

ConfusionMatrix confusion_matrix(const std::vector<int>& truth, const std::vector<int>& predicted,
                                 int num_classes) {
  if (num_classes < 1) {
    throw std::invalid_argument("confusion_matrix: num_classes = " + std::to_string(num_classes) +
                                "; expected at least 1");
  }
  if (truth.size() != predicted.size()) {
    throw std::invalid_argument("confusion_matrix: " + std::to_string(truth.size()) +
                                " truth labels but " + std::to_string(predicted.size()) +
                                " predicted labels; expected one prediction per sample");
  }
  ConfusionMatrix m;
  m.num_classes = num_classes;
  const std::size_t k = static_cast<std::size_t>(num_classes);
  m.counts.assign(k * k, 0);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    check_label(truth[i], num_classes, "confusion_matrix: truth", i);
    check_label(predicted[i], num_classes, "confusion_matrix: predicted", i);
    ++m.counts[static_cast<std::size_t>(truth[i]) * k + static_cast<std::size_t>(predicted[i])];
  }
  return m;
}

double accuracy(const ConfusionMatrix& matrix) {
  const std::size_t k = static_cast<std::size_t>(matrix.num_classes);
  std::size_t diagonal = 0;
  for (std::size_t c = 0; c < k; ++c) diagonal += matrix.counts[c * k + c];
  return ratio(diagonal, matrix.total());
}

std::vector<ClassScores> class_scores(const ConfusionMatrix& matrix) {
  const std::size_t k = static_cast<std::size_t>(matrix.num_classes);
  std::vector<ClassScores> scores(k);
  for (std::size_t c = 0; c < k; ++c) {
    std::size_t row = 0, column = 0;
    for (std::size_t o = 0; o < k; ++o) {
      row += matrix.counts[c * k + o];
      column += matrix.counts[o * k + c];
    }
    const std::size_t tp = matrix.counts[c * k + c];
    const std::size_t fp = column - tp;
    const std::size_t fn = row - tp;
    ClassScores& s = scores[c];
    s.support = row;
    s.predicted = column;
    s.precision = ratio(tp, column);
    s.recall = ratio(tp, row);
    s.f1 = ratio(2 * tp, 2 * tp + fp + fn);
  }
  return scores;
}

PrecisionRecallCurve precision_recall_curve(const std::vector<double>& scores,
                                            const std::vector<int>& truth) {
  if (scores.size() != truth.size()) {
    throw std::invalid_argument("precision_recall_curve: " + std::to_string(scores.size()) +
                                " scores but " + std::to_string(truth.size()) +
                                " truth values; expected one each");
  }
  PrecisionRecallCurve curve;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (!std::isfinite(scores[i])) {
      throw std::invalid_argument("precision_recall_curve: score " + std::to_string(i) + " is " +
                                  std::to_string(scores[i]) + "; expected a finite number");
    }
    if (truth[i] != 0 && truth[i] != 1) {
      throw std::invalid_argument("precision_recall_curve: truth value " + std::to_string(i) +
                                  " is " + std::to_string(truth[i]) + "; expected 0 or 1");
    }
    if (truth[i] == 1) {
      ++curve.positives;
    } else {
      ++curve.negatives;
    }
  }

  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });

  std::size_t tp = 0, fp = 0;
  for (std::size_t k = 0; k < order.size();) {
    // The whole group of samples tied at this score crosses the threshold at once.
    const double threshold = scores[order[k]];
    for (; k < order.size() && scores[order[k]] == threshold; ++k) {
      if (truth[order[k]] == 1) {
        ++tp;
      } else {
        ++fp;
      }
    }
    curve.thresholds.push_back(threshold);
    curve.precision.push_back(ratio(tp, tp + fp));
    curve.recall.push_back(ratio(tp, curve.positives));
  }
  return curve;
}

double average_precision(const PrecisionRecallCurve& curve) {
  if (curve.positives == 0) return kNaN;
  double ap = 0.0;
  double previous_recall = 0.0;
  for (std::size_t n = 0; n < curve.recall.size(); ++n) {
    ap += (curve.recall[n] - previous_recall) * curve.precision[n];
    previous_recall = curve.recall[n];
  }
  return ap;
}

double average_precision(const std::vector<double>& scores, const std::vector<int>& truth) {
  return average_precision(precision_recall_curve(scores, truth));
}

double pr_area_trapezoid(const PrecisionRecallCurve& curve) {
  if (curve.positives == 0) return kNaN;
  double area = 0.0;
  double r0 = 0.0, p0 = 1.0;
  for (std::size_t n = 0; n < curve.recall.size(); ++n) {
    area += (curve.recall[n] - r0) * 0.5 * (curve.precision[n] + p0);
    r0 = curve.recall[n];
    p0 = curve.precision[n];
  }
  return area;
}

}  // namespace sb::metrics
