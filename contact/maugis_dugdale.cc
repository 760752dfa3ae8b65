#include "contact/maugis_dugdale.h"

#include <cmath>
#include <limits>

#include "common/physical_constants.h"

namespace nanoteleop::contact {
namespace {

using common::kPi;

// Parameter range of the marching searches in s = √(m²−1). s = 1e-8 is Ā ~ 1e8..1e12 (deep Hertz-like
// compression) and s = 1e8 is Ā ~ 1e-8 (the a → 0 end) for 1e-3 <= λ <= 1e3.
constexpr double kMinS = 1e-8;
constexpr double kMaxS = 1e8;
const double kMarchFactor = std::sqrt(10.0);

// P(s) = s + (s² − 1)·atan(s). For small s the two terms cancel to (4/3)s³; use the series
// Σ_{k>=1} (−1)^{k−1}·4k/((2k−1)(2k+1))·s^{2k+1} there.
double CalcP(double s, double theta) {
  if (s < 0.1) {
    const double s2 = s * s;
    double term = s * s2;
    double sum = 0.0;
    for (int k = 1; k <= 10; ++k) {
      const double coefficient = 4.0 * k / ((2.0 * k - 1.0) * (2.0 * k + 1.0));
      sum += (k % 2 == 1 ? coefficient : -coefficient) * term;
      term *= s2;
    }
    return sum;
  }
  return s + (s * s - 1.0) * theta;
}

// Full state at parameter s, with derivatives along the solution curve with respect to s.
struct CurvePoint {
  double s = 0.0;
  MaugisDugdalePoint point;
  double dload_ds = 0.0;
  double dindentation_ds = 0.0;
};

CurvePoint EvaluateAtS(double lambda, double s) {
  const double theta = std::atan(s);
  const double m = std::sqrt(1.0 + s * s);
  const double p = CalcP(s, theta);
  const double q = s * theta - s * s / (1.0 + m);  // s·atan(s) − m + 1
  // Third Maugis equation as a quadratic in Ā: (λP/2)Ā² + (4λ²Q/3)Ā − 1 = 0 (positive root, stable form).
  const double a2 = 0.5 * lambda * p;
  const double a1 = 4.0 * lambda * lambda * q / 3.0;
  const double A = 2.0 / (a1 + std::sqrt(a1 * a1 + 4.0 * a2));
  const double sf = s + (1.0 + s * s) * theta;  // √(m²−1) + m²·atan√(m²−1)
  const double load = A * A * A - lambda * A * A * sf;
  const double indentation = A * A - 4.0 / 3.0 * lambda * A * s;
  const double dp_ds = 2.0 * s * (theta + s / (1.0 + s * s));
  const double dq_ds = theta + s / (1.0 + s * s) - s / m;
  const double g_s = 0.5 * lambda * A * A * dp_ds + 4.0 * lambda * lambda * A / 3.0 * dq_ds;
  const double g_a = lambda * A * p + 4.0 * lambda * lambda / 3.0 * q;
  const double da_ds = -g_s / g_a;
  CurvePoint out;
  out.s = s;
  out.dload_ds = (3.0 * A * A - 2.0 * lambda * A * sf) * da_ds - lambda * A * A * (2.0 + 2.0 * s * theta);
  out.dindentation_ds = (2.0 * A - 4.0 / 3.0 * lambda * s) * da_ds - 4.0 / 3.0 * lambda * A;
  out.point.radius = A;
  out.point.zone_ratio = m;
  out.point.load = load;
  out.point.indentation = indentation;
  out.point.dload_dradius = out.dload_ds / da_ds;
  out.point.dindentation_dradius = out.dindentation_ds / da_ds;
  out.point.dload_dindentation = out.dload_ds / out.dindentation_ds;
  return out;
}

// The Ā → 0 end of the solution (s → ∞ with Ā·m → c̄0).
MaugisDugdalePoint ZeroRadiusLimit(double lambda) {
  const double b = 4.0 * lambda * lambda / 3.0 * (kPi / 2.0 - 1.0);
  const double a = kPi * lambda / 4.0;
  const double c0 = 2.0 / (b + std::sqrt(b * b + 4.0 * a));  // root of a·c² + b·c − 1 = 0
  MaugisDugdalePoint out;
  out.radius = 0.0;
  out.zone_ratio = std::numeric_limits<double>::infinity();
  out.load = -kPi / 2.0 * lambda * c0 * c0;
  out.indentation = -4.0 / 3.0 * lambda * c0;
  const MaugisDugdalePoint near = EvaluateAtS(lambda, kMaxS).point;  // slopes just above Ā = 0
  out.dload_dradius = near.dload_dradius;
  out.dindentation_dradius = near.dindentation_dradius;
  out.dload_dindentation = near.dload_dindentation;
  return out;
}

// Which quantity a branch search follows.
enum class Quantity { kLoad, kIndentation };

double ValueOf(const CurvePoint& c, Quantity q) { return q == Quantity::kLoad ? c.point.load : c.point.indentation; }
double SlopeOf(const CurvePoint& c, Quantity q) { return q == Quantity::kLoad ? c.dload_ds : c.dindentation_ds; }

// Minimum of the quantity between s_lo (slope < 0) and s_hi (slope >= 0): bisection in ln s on the slope sign.
CurvePoint BisectMinimum(double lambda, Quantity q, double s_lo, double s_hi) {
  double u_lo = std::log(s_lo);
  double u_hi = std::log(s_hi);
  for (int i = 0; i < 80 && u_hi - u_lo > 1e-15; ++i) {
    const double u = 0.5 * (u_lo + u_hi);
    if (SlopeOf(EvaluateAtS(lambda, std::exp(u)), q) < 0.0) {
      u_lo = u;
    } else {
      u_hi = u;
    }
  }
  return EvaluateAtS(lambda, std::exp(0.5 * (u_lo + u_hi)));
}

// Root of value(s) = target for s in [s_lo, s_hi] with value(s_lo) >= target > value(s_hi) (exactly one
// crossing): safeguarded Newton in u = ln s.
CurvePoint FindCrossing(double lambda, Quantity q, double target, double s_lo, double s_hi) {
  double u_lo = std::log(s_lo);
  double u_hi = std::log(s_hi);
  double u = 0.5 * (u_lo + u_hi);
  CurvePoint c = EvaluateAtS(lambda, std::exp(u));
  for (int i = 0; i < 200; ++i) {
    const double residual = ValueOf(c, q) - target;
    if (residual == 0.0) break;
    if (residual > 0.0) {
      u_lo = u;
    } else {
      u_hi = u;
    }
    const double slope_u = SlopeOf(c, q) * c.s;
    double next = u - residual / slope_u;
    if (!std::isfinite(next) || !(next > u_lo && next < u_hi)) next = 0.5 * (u_lo + u_hi);
    const bool converged = std::abs(next - u) < 1e-15 || u_hi - u_lo < 1e-15;
    u = next;
    c = EvaluateAtS(lambda, std::exp(u));
    if (converged) break;
  }
  return c;
}

struct MinimumSearch {
  CurvePoint minimum;
  bool at_zero_radius = false;  // no interior minimum: the infimum is the Ā → 0 end
};

// Marches s upward from kMinS until the slope of the quantity turns non-negative, then bisects.
MinimumSearch FindMinimum(double lambda, Quantity q) {
  double s_prev = kMinS;
  for (double s = kMinS * kMarchFactor; s <= kMaxS * 1.0001; s *= kMarchFactor) {
    const CurvePoint c = EvaluateAtS(lambda, s);
    if (SlopeOf(c, q) >= 0.0) return {BisectMinimum(lambda, q, s_prev, s), false};
    s_prev = s;
  }
  return {EvaluateAtS(lambda, kMaxS), true};
}

// Largest-Ā (smallest-s) solution of quantity = target; nullopt if the branch never reaches the target.
std::optional<MaugisDugdalePoint> SolveOnStableBranch(double lambda, Quantity q, double target) {
  double s_prev = kMinS;
  CurvePoint c_prev = EvaluateAtS(lambda, s_prev);
  while (ValueOf(c_prev, q) < target && s_prev > 1e-150) {  // deeper than the default start
    s_prev /= 1e3;
    c_prev = EvaluateAtS(lambda, s_prev);
  }
  if (ValueOf(c_prev, q) < target) return std::nullopt;
  for (double s = s_prev * kMarchFactor; s <= kMaxS * 1.0001; s *= kMarchFactor) {
    const CurvePoint c = EvaluateAtS(lambda, s);
    if (ValueOf(c, q) < target) return FindCrossing(lambda, q, target, s_prev, s).point;
    if (SlopeOf(c, q) >= 0.0) {
      // Passed the minimum (in (s_prev, s)) without crossing at the samples: check the minimum itself.
      const CurvePoint minimum = BisectMinimum(lambda, q, s_prev, s);
      if (ValueOf(minimum, q) > target) return std::nullopt;
      return FindCrossing(lambda, q, target, s_prev, minimum.s).point;
    }
    s_prev = s;
  }
  return std::nullopt;
}

}  // namespace

double MaugisPerTaborFactor() {
  static const double factor = 2.0 * 16.0 / (9.0 * std::sqrt(3.0)) * std::cbrt(9.0 / (16.0 * kPi));
  return factor;
}

double CalcTaborParameter(double reduced_modulus, double radius, double work_of_adhesion,
                          double equilibrium_separation) {
  const double z0 = equilibrium_separation;
  return std::cbrt(radius * work_of_adhesion * work_of_adhesion /
                   (reduced_modulus * reduced_modulus * z0 * z0 * z0));
}

double CalcMaugisParameter(double reduced_modulus, double radius, double work_of_adhesion,
                           double equilibrium_separation) {
  return MaugisPerTaborFactor() *
         CalcTaborParameter(reduced_modulus, radius, work_of_adhesion, equilibrium_separation);
}

AdhesionRegime ClassifyAdhesionRegime(double maugis_parameter) {
  if (maugis_parameter < 0.1) return AdhesionRegime::kDmt;
  if (maugis_parameter > 5.0) return AdhesionRegime::kJkr;
  return AdhesionRegime::kMaugisDugdale;
}

std::string_view AdhesionRegimeName(AdhesionRegime regime) noexcept {
  switch (regime) {
    case AdhesionRegime::kDmt:
      return "DMT";
    case AdhesionRegime::kMaugisDugdale:
      return "Maugis-Dugdale";
    case AdhesionRegime::kJkr:
      return "JKR";
  }
  return "unknown";
}

double CalcCosAlpha(double maugis_parameter) { return (1.0 - std::exp(-maugis_parameter / 0.924)) / 1.02; }

double CalcCosMaugisParameter(double alpha) { return -0.924 * std::log(1.0 - 1.02 * alpha); }

double CalcCosPullOffCoefficient(double maugis_parameter) {
  const double x = 4.04 * std::pow(maugis_parameter, 0.25);
  return 7.0 / 4.0 - 0.25 * (x - 1.0) / (x + 1.0);
}

double CalcCosContactRadius(double zero_load_radius, double alpha, double pull_off_force, double load) {
  const double ratio = 1.0 - load / pull_off_force;
  if (ratio < 0.0) return 0.0;
  return zero_load_radius * std::pow((alpha + std::sqrt(ratio)) / (1.0 + alpha), 2.0 / 3.0);
}

MaugisDugdalePoint SolveMaugisDugdaleAtRadius(double lambda, double radius) {
  // g(s) = (λĀ²/2)P(s) + (4λ²Ā/3)Q(s) − 1 rises strictly from g(0) = −1.
  const auto g = [&](double s) {
    const double theta = std::atan(s);
    const double m = std::sqrt(1.0 + s * s);
    const double value = 0.5 * lambda * radius * radius * CalcP(s, theta) +
                         4.0 * lambda * lambda * radius / 3.0 * (s * theta - s * s / (1.0 + m)) - 1.0;
    const double slope = 0.5 * lambda * radius * radius * 2.0 * s * (theta + s / (1.0 + s * s)) +
                         4.0 * lambda * lambda * radius / 3.0 * (theta + s / (1.0 + s * s) - s / m);
    return std::pair{value, slope};
  };
  double lo = 0.0;
  double hi = 1.0;
  while (g(hi).first < 0.0 && hi < 1e300) {
    lo = hi;
    hi *= 2.0;
  }
  double s = hi;
  for (int i = 0; i < 200; ++i) {
    const auto [value, slope] = g(s);
    if (value == 0.0) break;
    if (value < 0.0) {
      lo = s;
    } else {
      hi = s;
    }
    double next = s - value / slope;
    if (!std::isfinite(next) || !(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool converged = std::abs(next - s) <= 1e-15 * s || hi - lo <= 1e-15 * hi;
    s = next;
    if (converged) break;
  }
  return EvaluateAtS(lambda, s).point;
}

std::optional<MaugisDugdalePoint> SolveMaugisDugdaleAtIndentation(double maugis_parameter, double indentation) {
  return SolveOnStableBranch(maugis_parameter, Quantity::kIndentation, indentation);
}

std::optional<MaugisDugdalePoint> SolveMaugisDugdaleAtLoad(double maugis_parameter, double load) {
  return SolveOnStableBranch(maugis_parameter, Quantity::kLoad, load);
}

MaugisDugdaleCriticalPoints CalcMaugisDugdaleCriticalPoints(double lambda) {
  MaugisDugdaleCriticalPoints out;
  const MinimumSearch load_min = FindMinimum(lambda, Quantity::kLoad);
  out.load_pull_off = load_min.at_zero_radius ? ZeroRadiusLimit(lambda) : load_min.minimum.point;
  const MinimumSearch indentation_min = FindMinimum(lambda, Quantity::kIndentation);
  out.indentation_minimum_at_zero_radius = indentation_min.at_zero_radius;
  out.indentation_minimum =
      indentation_min.at_zero_radius ? ZeroRadiusLimit(lambda) : indentation_min.minimum.point;
  out.zero_load = SolveOnStableBranch(lambda, Quantity::kLoad, 0.0).value_or(MaugisDugdalePoint{});
  return out;
}

MaugisDugdaleScales CalcMaugisDugdaleScales(double reduced_modulus, double radius, double work_of_adhesion) {
  const double k = 4.0 / 3.0 * reduced_modulus;
  const double w = work_of_adhesion;
  MaugisDugdaleScales out;
  out.radius = std::cbrt(kPi * w * radius * radius / k);
  out.force = kPi * w * radius;
  out.indentation = std::cbrt(kPi * kPi * w * w * radius / (k * k));
  return out;
}

ContactSolution<double> CalcMaugisDugdaleContact(double reduced_modulus, double radius, double work_of_adhesion,
                                                 double equilibrium_separation, double indentation) {
  ContactSolution<double> out;
  const double lambda = CalcMaugisParameter(reduced_modulus, radius, work_of_adhesion, equilibrium_separation);
  const MaugisDugdaleScales scales = CalcMaugisDugdaleScales(reduced_modulus, radius, work_of_adhesion);
  const std::optional<MaugisDugdalePoint> p = SolveMaugisDugdaleAtIndentation(lambda, indentation / scales.indentation);
  if (!p) return out;
  out.in_contact = true;
  out.force = scales.force * p->load;
  out.contact_radius = scales.radius * p->radius;
  out.stiffness = scales.force / scales.indentation * p->dload_dindentation;
  return out;
}

double CalcMaugisDugdalePullOffForce(double reduced_modulus, double radius, double work_of_adhesion,
                                     double equilibrium_separation) {
  const double lambda = CalcMaugisParameter(reduced_modulus, radius, work_of_adhesion, equilibrium_separation);
  const MinimumSearch load_min = FindMinimum(lambda, Quantity::kLoad);
  const double load = load_min.at_zero_radius ? ZeroRadiusLimit(lambda).load : load_min.minimum.point.load;
  return kPi * work_of_adhesion * radius * load;
}

double CalcMaugisDugdaleMinimumIndentation(double reduced_modulus, double radius, double work_of_adhesion,
                                           double equilibrium_separation) {
  const double lambda = CalcMaugisParameter(reduced_modulus, radius, work_of_adhesion, equilibrium_separation);
  const MinimumSearch minimum = FindMinimum(lambda, Quantity::kIndentation);
  // At the Ā → 0 end the branch is closed at s = kMaxS (SolveOnStableBranch stops there).
  const double indentation = minimum.minimum.point.indentation;
  return CalcMaugisDugdaleScales(reduced_modulus, radius, work_of_adhesion).indentation * indentation;
}

double CalcMaugisDugdaleContactRadiusFromLoad(double reduced_modulus, double radius, double work_of_adhesion,
                                              double equilibrium_separation, double load) {
  const double lambda = CalcMaugisParameter(reduced_modulus, radius, work_of_adhesion, equilibrium_separation);
  const MaugisDugdaleScales scales = CalcMaugisDugdaleScales(reduced_modulus, radius, work_of_adhesion);
  const std::optional<MaugisDugdalePoint> p = SolveMaugisDugdaleAtLoad(lambda, load / scales.force);
  return p ? scales.radius * p->radius : 0.0;
}

}  // namespace nanoteleop::contact
