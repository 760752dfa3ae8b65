#include "common/robust_statistics.h"

#include <gtest/gtest.h>

#include <vector>

namespace nanoteleop::common {
namespace {

// Every expected value is a sum, halving or one product of exactly representable values, so equality is exact.

TEST(RobustStatisticsTest, MedianOfOddCountIsTheMiddleValue) {
  EXPECT_EQ(Median({5.0, 1.0, 4.0, 2.0, 3.0}), 3.0);
  EXPECT_EQ(Median({5.0, 1.0, 4.0, 2.0, 3.0}, EvenMedian::kUpperMiddle), 3.0);
  EXPECT_EQ(Median({-7.5}), -7.5);
}

TEST(RobustStatisticsTest, MedianOfEvenCountAveragesOrTakesTheUpperMiddle) {
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}, EvenMedian::kUpperMiddle), 3.0);
  EXPECT_EQ(Median({1.0, 1.0, 8.0, 8.0}), 4.5);
}

TEST(RobustStatisticsTest, EmptyInputGivesZero) {
  EXPECT_EQ(Median({}), 0.0);
  EXPECT_EQ(RobustSigma({}), 0.0);
}

TEST(RobustStatisticsTest, MedianInPlaceReordersButKeepsTheValues) {
  std::vector<double> values{9.0, 2.0, 7.0, 4.0, 5.0, 1.0};
  EXPECT_EQ(MedianInPlace(values), 4.5);
  double sum = 0.0;
  for (double v : values) sum += v;
  EXPECT_EQ(sum, 28.0);
}

TEST(RobustStatisticsTest, RobustSigmaIsScaledMedianAbsoluteDeviation) {
  // {1, 2, 3, 4, 100}: median 3, |x − 3| = {2, 1, 0, 1, 97}, their median 1 — the outlier does not matter.
  EXPECT_EQ(RobustSigma({1.0, 2.0, 3.0, 4.0, 100.0}), 1.4826);
  // {1, 2, 4, 8}: median 3, deviations {2, 1, 1, 5}, median 1.5; upper medians: 4, deviations {3, 2, 0, 4} → 3.
  EXPECT_EQ(RobustSigma({1.0, 2.0, 4.0, 8.0}), 1.4826 * 1.5);
  EXPECT_EQ(RobustSigma({1.0, 2.0, 4.0, 8.0}, EvenMedian::kUpperMiddle), 1.4826 * 3.0);
  EXPECT_EQ(RobustSigma({2.0, 2.0, 2.0}), 0.0);
}

}  // namespace
}  // namespace nanoteleop::common
