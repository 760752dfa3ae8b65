#include "common/robust_statistics.h"

#include <algorithm>
#include <cmath>

namespace nanoteleop::common {

double MedianInPlace(std::span<double> values, EvenMedian even) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  const double upper = *middle;
  if (values.size() % 2 == 1 || even == EvenMedian::kUpperMiddle) return upper;
  return 0.5 * (*std::max_element(values.begin(), middle) + upper);
}

double Median(std::vector<double> values, EvenMedian even) { return MedianInPlace(values, even); }

double RobustSigma(std::vector<double> values, EvenMedian even) {
  const double centre = MedianInPlace(values, even);
  for (double& v : values) v = std::abs(v - centre);
  return kMadToSigma * MedianInPlace(values, even);
}

}  // namespace nanoteleop::common
