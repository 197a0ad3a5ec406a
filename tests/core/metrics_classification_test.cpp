#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/metrics/classification.hpp"

namespace sb::metrics {
namespace {

// Ten samples of three classes (index: truth -> predicted):
//   0: 0->0  1: 0->0  2: 0->1  3: 1->1  4: 1->1  5: 1->0  6: 2->2  7: 2->2  8: 2->0  9: 2->2
// Rows truth, columns predicted:
//   [2 1 0]
//   [1 2 0]
//   [1 0 3]
// Diagonal 7 of 10: accuracy 0.7.
// Class 0: TP 2, column 4, row 3 -> P = 1/2, R = 2/3, F1 = 2*2 / (2*2 + 2 + 1) = 4/7.
// Class 1: TP 2, column 3, row 3 -> P = 2/3, R = 2/3, F1 = 4 / (4 + 1 + 1) = 2/3.
// Class 2: TP 3, column 3, row 4 -> P = 1, R = 3/4, F1 = 6 / (6 + 0 + 1) = 6/7.
const std::vector<int> kTruth = {0, 0, 0, 1, 1, 1, 2, 2, 2, 2};
const std::vector<int> kPredicted = {0, 0, 1, 1, 1, 0, 2, 2, 0, 2};

TEST(MetricsClassification, ConfusionMatrixOfThreeClasses) {
  const ConfusionMatrix m = confusion_matrix(kTruth, kPredicted, 3);
  const std::size_t expected[3][3] = {{2, 1, 0}, {1, 2, 0}, {1, 0, 3}};
  for (int t = 0; t < 3; ++t) {
    for (int p = 0; p < 3; ++p) EXPECT_EQ(m.at(t, p), expected[t][p]) << t << "," << p;
  }
  EXPECT_EQ(m.total(), 10u);
  EXPECT_DOUBLE_EQ(accuracy(m), 0.7);
}

TEST(MetricsClassification, PrecisionRecallF1ByHand) {
  const std::vector<ClassScores> s = class_scores(confusion_matrix(kTruth, kPredicted, 3));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].support, 3u);
  EXPECT_EQ(s[0].predicted, 4u);
  EXPECT_DOUBLE_EQ(s[0].precision, 0.5);
  EXPECT_DOUBLE_EQ(s[0].recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s[0].f1, 4.0 / 7.0);
  EXPECT_DOUBLE_EQ(s[1].precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s[1].recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s[1].f1, 2.0 / 3.0);
  EXPECT_EQ(s[2].support, 4u);
  EXPECT_DOUBLE_EQ(s[2].precision, 1.0);
  EXPECT_DOUBLE_EQ(s[2].recall, 0.75);
  EXPECT_DOUBLE_EQ(s[2].f1, 6.0 / 7.0);
  // F1 is the harmonic mean of P and R where both exist.
  for (const auto& c : s) {
    EXPECT_NEAR(c.f1, 2.0 * c.precision * c.recall / (c.precision + c.recall), 1e-15);
  }
}

TEST(MetricsClassification, UndefinedRatiosAreNaN) {
  // truth {0, 1, 2, 2}, predicted {0, 1, 1, 1}, four classes.
  // Class 2 occurs twice and is never predicted: precision 0/0 = NaN, recall 0/2 = 0,
  //   F1 = 0 / (0 + 0 + 2) = 0.
  // Class 1: TP 1, FP 2, FN 0: P = 1/3, R = 1, F1 = 2 / (2 + 2) = 0.5.
  // Class 3 neither occurs nor is predicted: precision, recall and F1 are all NaN.
  const std::vector<ClassScores> s = class_scores(confusion_matrix({0, 1, 2, 2}, {0, 1, 1, 1}, 4));
  EXPECT_TRUE(std::isnan(s[2].precision));
  EXPECT_EQ(s[2].recall, 0.0);
  EXPECT_EQ(s[2].f1, 0.0);
  EXPECT_DOUBLE_EQ(s[1].precision, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s[1].recall, 1.0);
  EXPECT_DOUBLE_EQ(s[1].f1, 0.5);
  EXPECT_TRUE(std::isnan(s[3].precision));
  EXPECT_TRUE(std::isnan(s[3].recall));
  EXPECT_TRUE(std::isnan(s[3].f1));
  EXPECT_TRUE(std::isnan(accuracy(confusion_matrix({}, {}, 2))));
}

TEST(MetricsClassification, RejectsLabelOutOfRangeNamingIt) {
  try {
    confusion_matrix({0, 1}, {0, 3}, 3);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("predicted label 3 at index 1"), std::string::npos) << what;
    EXPECT_NE(what.find("[0, 3)"), std::string::npos) << what;
  }
  EXPECT_THROW(confusion_matrix({-1}, {0}, 3), std::invalid_argument);
  EXPECT_THROW(confusion_matrix({0, 1}, {0}, 3), std::invalid_argument);
  EXPECT_THROW(confusion_matrix({0}, {0}, 0), std::invalid_argument);
  EXPECT_THROW(confusion_matrix({0}, {0}, 2).at(0, 2), std::invalid_argument);
}

TEST(MetricsClassification, PrecisionRecallCurveAndAveragePrecision) {
  // Scores 0.9, 0.8, 0.7, 0.6 with truth 1, 0, 1, 0 (two positives):
  //   >= 0.9: TP 1 FP 0 -> P 1,   R 0.5
  //   >= 0.8: TP 1 FP 1 -> P 1/2, R 0.5
  //   >= 0.7: TP 2 FP 1 -> P 2/3, R 1
  //   >= 0.6: TP 2 FP 2 -> P 1/2, R 1
  // AP = 0.5 * 1 + 0 * 1/2 + 0.5 * 2/3 + 0 * 1/2 = 5/6 = 0.8333...
  const std::vector<double> scores = {0.9, 0.8, 0.7, 0.6};
  const std::vector<int> truth = {1, 0, 1, 0};
  const PrecisionRecallCurve c = precision_recall_curve(scores, truth);
  EXPECT_EQ(c.positives, 2u);
  EXPECT_EQ(c.negatives, 2u);
  ASSERT_EQ(c.thresholds.size(), 4u);
  const double p[] = {1.0, 0.5, 2.0 / 3.0, 0.5}, r[] = {0.5, 0.5, 1.0, 1.0};
  for (std::size_t n = 0; n < 4; ++n) {
    EXPECT_DOUBLE_EQ(c.thresholds[n], scores[n]);
    EXPECT_DOUBLE_EQ(c.precision[n], p[n]);
    EXPECT_DOUBLE_EQ(c.recall[n], r[n]);
  }
  EXPECT_NEAR(average_precision(c), 5.0 / 6.0, 1e-15);
  // The input order does not matter.
  EXPECT_NEAR(average_precision({0.6, 0.9, 0.7, 0.8}, {0, 1, 1, 0}), 5.0 / 6.0, 1e-15);
  // Trapezoids from (R 0, P 1): 0.5 * (1 + 1) / 2 + 0 + 0.5 * (1/2 + 2/3) / 2 + 0 = 1/2 + 7/24
  // = 19/24.
  EXPECT_NEAR(pr_area_trapezoid(c), 19.0 / 24.0, 1e-15);
}

TEST(MetricsClassification, TiedScoresEnterTogether) {
  // Scores 0.9, 0.5, 0.5, 0.5 with truth 0, 1, 1, 0. Grouped: >= 0.9: TP 0 FP 1 (P 0, R 0);
  // >= 0.5: TP 2 FP 2 (P 1/2, R 1). AP = 1 * 1/2 = 0.5.
  // Taken one by one the tie would give 7/12 (positives first: 1/2 * 1/2 + 1/2 * 2/3) or 5/12
  // (negative first: 1/2 * 1/3 + 1/2 * 1/2), depending on the order of the input.
  const PrecisionRecallCurve c = precision_recall_curve({0.9, 0.5, 0.5, 0.5}, {0, 1, 1, 0});
  ASSERT_EQ(c.thresholds.size(), 2u);
  EXPECT_DOUBLE_EQ(c.precision[0], 0.0);
  EXPECT_DOUBLE_EQ(c.recall[0], 0.0);
  EXPECT_DOUBLE_EQ(c.precision[1], 0.5);
  EXPECT_DOUBLE_EQ(c.recall[1], 1.0);
  EXPECT_DOUBLE_EQ(average_precision(c), 0.5);
  EXPECT_DOUBLE_EQ(average_precision({0.5, 0.5, 0.9, 0.5}, {0, 1, 0, 1}), 0.5);
  EXPECT_DOUBLE_EQ(average_precision({0.5, 0.9, 0.5, 0.5}, {1, 0, 1, 0}), 0.5);
}

TEST(MetricsClassification, AveragePrecisionEdgeCases) {
  // A perfect ranking has AP 1; no positives leaves recall and AP undefined.
  EXPECT_DOUBLE_EQ(average_precision({0.9, 0.8, 0.1}, {1, 1, 0}), 1.0);
  EXPECT_TRUE(std::isnan(average_precision({0.9, 0.8}, {0, 0})));
  EXPECT_TRUE(std::isnan(pr_area_trapezoid(precision_recall_curve({0.9}, {0}))));
  EXPECT_THROW(precision_recall_curve({0.9, 0.8}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(precision_recall_curve({0.9, std::nan("")}, {1, 0}), std::invalid_argument);
  EXPECT_THROW(precision_recall_curve({0.9}, {1, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace sb::metrics
