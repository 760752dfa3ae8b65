#include "session/force_transparency.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace nanoteleop::session {
namespace {

// A 200-tick ramp and sine on z, a sine on y, nothing on x: every tolerance is 1e-12 (a few ulps × 200 terms).
ForceTransparencyAccumulator Accumulate(double scale, double offset_N) {
  ForceTransparencyAccumulator accumulator;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d x(0.0, std::sin(0.1 * k), 0.01 * k + 0.3 * std::sin(0.05 * k));
    accumulator.Add(x, scale * x + Eigen::Vector3d::Constant(offset_N));
  }
  return accumulator;
}

TEST(ForceTransparencyTest, IdealTeleoperatorGivesGainOneAndNoError) {
  const ForceTransparencyAccumulator accumulator = Accumulate(1.0, 0.0);
  EXPECT_EQ(accumulator.count(), 200u);
  const auto result = accumulator.Result();
  for (int axis : {1, 2}) {
    EXPECT_NEAR(result[axis].gain, 1.0, 1e-12);
    EXPECT_NEAR(result[axis].normalized_rms_error, 0.0, 1e-12);
    EXPECT_NEAR(result[axis].correlation, 1.0, 1e-12);
  }
}

TEST(ForceTransparencyTest, WrongForceScaleGivesItsRatio) {
  // y = c·x: g = c, e = |c − 1|, r = 1 (the file comment's closed forms).
  for (double c : {0.5, 2.0}) {
    const auto result = Accumulate(c, 0.0).Result();
    EXPECT_NEAR(result[2].gain, c, 1e-12);
    EXPECT_NEAR(result[2].normalized_rms_error, std::abs(c - 1.0), 1e-12);
    EXPECT_NEAR(result[2].correlation, 1.0, 1e-12);
  }
  // A reversed force (y = −x) is perfectly anti-correlated.
  EXPECT_NEAR(Accumulate(-1.0, 0.0).Result()[2].correlation, -1.0, 1e-12);
}

TEST(ForceTransparencyTest, OffsetMovesGainButNotCorrelation) {
  // y = x + b: g = 1 + b·Σx/Σx², e = |b|·√(N/Σx²), r = 1. Computed here by a plain second pass.
  constexpr double b = 0.2;
  double sum_x = 0.0, sum_xx = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double x = 0.01 * k + 0.3 * std::sin(0.05 * k);
    sum_x += x;
    sum_xx += x * x;
  }
  const auto result = Accumulate(1.0, b).Result();
  EXPECT_NEAR(result[2].gain, 1.0 + b * sum_x / sum_xx, 1e-12);
  EXPECT_NEAR(result[2].normalized_rms_error, b * std::sqrt(200.0 / sum_xx), 1e-12);
  EXPECT_NEAR(result[2].correlation, 1.0, 1e-12);
}

TEST(ForceTransparencyTest, CorrelationKeepsItsDigitsOnALargeMean) {
  // x = 1e8 + sin, y = x + cos: the naive Σxy − N·x̄ȳ would lose all 16 digits; Welford keeps r to 1e-8
  // (condition ~ mean²/variance = 1e16 × ε for the plain form, ~ε·N for the centred one).
  ForceTransparencyAccumulator accumulator;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double dx = std::sin(0.01 * k), dy = dx + 0.5 * std::cos(0.037 * k);
    accumulator.Add(Eigen::Vector3d(0.0, 0.0, 1e8 + dx), Eigen::Vector3d(0.0, 0.0, 1e8 + dy));
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  // Reference from the deviations about the exact mean 1e8 + mean(d): recentre the sums.
  double mx = 0.0, my = 0.0;
  for (int k = 0; k < 1000; ++k) {
    mx += std::sin(0.01 * k) / 1000.0;
    my += (std::sin(0.01 * k) + 0.5 * std::cos(0.037 * k)) / 1000.0;
  }
  const double r = (sxy - 1000.0 * mx * my) / std::sqrt((sxx - 1000.0 * mx * mx) * (syy - 1000.0 * my * my));
  EXPECT_NEAR(accumulator.Result()[2].correlation, r, 1e-8);
}

TEST(ForceTransparencyTest, UndefinedValuesAreNaN) {
  const auto none = ForceTransparencyAccumulator().Result();
  EXPECT_TRUE(std::isnan(none[2].gain));
  EXPECT_TRUE(std::isnan(none[2].normalized_rms_error));
  EXPECT_TRUE(std::isnan(none[2].correlation));
  // No scaled force on x: gain and error undefined; a constant felt force has no correlation.
  const auto result = Accumulate(1.0, 0.0).Result();
  EXPECT_TRUE(std::isnan(result[0].gain));
  EXPECT_TRUE(std::isnan(result[0].normalized_rms_error));
  EXPECT_TRUE(std::isnan(result[0].correlation));
}

}  // namespace
}  // namespace nanoteleop::session
