#pragma once
/// Median and the robust noise scale σ = 1.4826·MAD (median absolute deviation from the median), the estimators
/// the identification and calibration code use for noise levels, baselines and sample spacings.

#include <span>
#include <vector>

namespace nanoteleop::common {

/// MAD → σ for Gaussian noise: 1/Φ⁻¹(3/4) (Rousseeuw & Croux 1993, "Alternatives to the median absolute
/// deviation"), to the four digits every caller has used.
inline constexpr double kMadToSigma = 1.4826;

/// What the median of an even number of values is.
enum class EvenMedian {
  kMeanOfMiddle,  ///< the mean of the two middle values (the textbook median)
  kUpperMiddle,   ///< the upper of the two middle values (element n/2 in sorted order), no averaging
};

/// Median of `values`, reordering them (no allocation). 0 for no values.
double MedianInPlace(std::span<double> values, EvenMedian even = EvenMedian::kMeanOfMiddle);

/// Median of `values`. 0 for no values.
double Median(std::vector<double> values, EvenMedian even = EvenMedian::kMeanOfMiddle);

/// kMadToSigma · median(|x − median(x)|), both medians of the same kind. 0 for no values.
double RobustSigma(std::vector<double> values, EvenMedian even = EvenMedian::kMeanOfMiddle);

}  // namespace nanoteleop::common
