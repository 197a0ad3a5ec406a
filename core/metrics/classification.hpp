// Classification metrics: the confusion matrix of K-class labels with accuracy and per-class
// precision, recall and F1 (arm configuration classifiers), and the precision-recall curve and
// average precision of binary scores (sonar frame scorers).
#pragma once

#include <cstddef>
#include <vector>

namespace sb::metrics {

// Counts of (truth, predicted) label pairs for classes 0..num_classes-1.
struct ConfusionMatrix {
  int num_classes = 0;
  // Row-major, rows = truth, columns = predicted: counts[truth * num_classes + predicted].
  std::vector<std::size_t> counts;

  // Samples of class `truth` predicted as `predicted`. Throws std::invalid_argument when either
  // is outside [0, num_classes).
  std::size_t at(int truth, int predicted) const;
  // Number of samples.
  std::size_t total() const;
};

// Confusion matrix of truth[i] against predicted[i]. Throws std::invalid_argument when the sizes
// differ, num_classes < 1, or a label is outside [0, num_classes) (naming the label, its index and
// which list it is in).
ConfusionMatrix confusion_matrix(const std::vector<int>& truth, const std::vector<int>& predicted,
                                 int num_classes);

// Fraction of samples on the diagonal, in [0, 1]; NaN when the matrix is empty.
double accuracy(const ConfusionMatrix& matrix);

// Scores of one class c, from TP = at(c, c), FP = column sum - TP, FN = row sum - TP.
//
// 0/0 handling: a ratio with a zero denominator is NaN, never 0, so an undefined score cannot
// pass a gate or lower a mean unnoticed (scikit-learn's zero_division=np.nan):
//   precision = TP / (TP + FP): NaN when the class is never predicted;
//   recall    = TP / (TP + FN): NaN when the class never occurs in the truth;
//   f1        = 2 TP / (2 TP + FP + FN) (the harmonic mean of the two where both exist): NaN only
//               when the class neither occurs nor is predicted; 0 when it occurs but is never
//               predicted, since every sample of it was missed.
struct ClassScores {
  std::size_t support = 0;    // TP + FN: samples of the class in the truth
  std::size_t predicted = 0;  // TP + FP: samples predicted as the class
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
};

// Scores of every class, indexed by class.
std::vector<ClassScores> class_scores(const ConfusionMatrix& matrix);

// Precision-recall curve of binary scores: point n is the classifier "positive when score >=
// thresholds[n]", with thresholds the distinct scores in descending order. Samples with equal
// scores enter together (one point per distinct score), so the curve does not depend on the
// order of tied samples.
struct PrecisionRecallCurve {
  std::vector<double> thresholds;
  std::vector<double> precision;  // TP_n / (TP_n + FP_n), in [0, 1]
  std::vector<double> recall;     // TP_n / positives, non-decreasing; NaN when positives is 0
  std::size_t positives = 0;
  std::size_t negatives = 0;
};

// Curve of `scores` (higher = more likely positive) against `truth` (1 = positive, 0 =
// negative). Throws std::invalid_argument when the sizes differ, a score is not finite or a truth
// value is not 0 or 1 (naming the index).
PrecisionRecallCurve precision_recall_curve(const std::vector<double>& scores,
                                            const std::vector<int>& truth);

// Average precision, the step-wise sum AP = sum_n (R_n - R_{n-1}) P_n with R_0 = 0 (the
// scikit-learn average_precision_score definition; no interpolation). In [0, 1]; NaN when there
// are no positives.
double average_precision(const PrecisionRecallCurve& curve);
double average_precision(const std::vector<double>& scores, const std::vector<int>& truth);

// Trapezoidal area under the curve over recall, starting from (recall 0, precision 1) as
// scikit-learn's auc(recall, precision) on precision_recall_curve does. Linear interpolation
// between PR points is optimistic (Davis and Goadrich, ICML 2006): prefer average_precision;
// this is for comparison with papers that report it. NaN when there are no positives.
double pr_area_trapezoid(const PrecisionRecallCurve& curve);

}  // namespace sb::metrics
