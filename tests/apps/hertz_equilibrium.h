#pragma once
// The quasi-static Hertz lever–sample equilibrium of the simulated force curves of tests/apps/: a lever of
// stiffness k whose base is at height h < 0 below the contact (tip position 0 at first touch) presses a paraboloid
// F = K·δ^{3/2} into the sample until k·(−h − δ) = K·δ^{3/2}; solved for δ ∈ (0, −h) by bisection to machine
// precision (an algorithm independent of the fits it checks).
#include <cmath>

namespace nanoteleop::testing {

/// Indentation δ (m) of the equilibrium above for base height `height_m` (m; <= 0 gives 0), K (N/m^{3/2}), k (N/m).
inline double HertzEquilibriumIndentation(double height_m, double hertz_coefficient, double stiffness) {
  if (!(height_m < 0.0)) return 0.0;
  double lo = 0.0, hi = -height_m;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hertz_coefficient * std::pow(mid, 1.5) - stiffness * (-height_m - mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace nanoteleop::testing
