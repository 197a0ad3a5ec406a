#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/metrics/summary.hpp"

namespace sb::metrics {
namespace {

TEST(MetricsSummary, OneToFour) {
  // {1, 2, 3, 4}: mean 2.5; squared deviations 2.25 + 0.25 + 0.25 + 2.25 = 5, sample variance
  // 5 / 3, std sqrt(5/3) = 1.2909944487358056; median (2 + 3) / 2 = 2.5; rmse sqrt(30 / 4).
  const Summary s = summarize({1, 2, 3, 4});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, 1.2909944487358056, 1e-15);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_NEAR(s.rmse, std::sqrt(7.5), 1e-15);
}

TEST(MetricsSummary, OddCountAndOrder) {
  // Unsorted {3, -1, 2}: median 2, min -1, max 3, mean 4/3, rmse sqrt(14 / 3).
  const Summary s = summarize({3, -1, 2});
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.min, -1.0);
  EXPECT_DOUBLE_EQ(s.max, 3.0);
  EXPECT_NEAR(s.mean, 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(s.rmse, std::sqrt(14.0 / 3.0), 1e-15);
}

TEST(MetricsSummary, SingleValueHasNoSampleStd) {
  const Summary s = summarize({-2.0});
  EXPECT_EQ(s.count, 1u);
  EXPECT_DOUBLE_EQ(s.mean, -2.0);
  EXPECT_DOUBLE_EQ(s.median, -2.0);
  EXPECT_DOUBLE_EQ(s.rmse, 2.0);
  EXPECT_TRUE(std::isnan(s.std));
}

TEST(MetricsSummary, EmptyIsAllNaN) {
  const Summary s = summarize({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.std));
  EXPECT_TRUE(std::isnan(s.min));
  EXPECT_TRUE(std::isnan(s.max));
  EXPECT_TRUE(std::isnan(s.median));
  EXPECT_TRUE(std::isnan(s.rmse));
}

TEST(MetricsSummary, ConstantValuesHaveZeroStd) {
  // A large mean and no spread: the two-pass variance is exactly 0, where E[x^2] - E[x]^2 would
  // cancel to an error of the order of one ulp of 1e16 (2).
  const Summary s = summarize({1e8 + 0.5, 1e8 + 0.5, 1e8 + 0.5});
  EXPECT_EQ(s.std, 0.0);
}

TEST(MetricsSummary, RejectsNonFiniteNamingIndex) {
  try {
    summarize({1.0, std::numeric_limits<double>::quiet_NaN()});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("value 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(summarize({std::numeric_limits<double>::infinity()}), std::invalid_argument);
}

TEST(MetricsSummary, FormatMeanStdMax) {
  EXPECT_EQ(format_mean_std_max(summarize({1, 2, 3, 4})), "2.500 \u00b1 1.291 (4.000)");
  EXPECT_EQ(format_mean_std_max(summarize({1, 2, 3, 4}), 1), "2.5 \u00b1 1.3 (4.0)");
  EXPECT_EQ(format_mean_std_max(summarize({})), "n/a");
  EXPECT_EQ(format_mean_std_max(summarize({0.25}), 2), "0.25 \u00b1 nan (0.25)");
}

}  // namespace
}  // namespace sb::metrics
