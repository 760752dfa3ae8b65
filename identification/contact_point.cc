#include "identification/contact_point.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "common/robust_statistics.h"
#include "common/validation.h"

namespace nanoteleop::identification {
namespace {

constexpr common::NameTable<ContactMethod, 4> kContactMethodNames = {{
    {ContactMethod::kBaselineDeviation, "baseline-deviation"},
    {ContactMethod::kThreshold, "threshold"},
    {ContactMethod::kPiecewiseFit, "piecewise-fit"},
    {ContactMethod::kGradient, "gradient"},
}};

std::string SourceOr(std::string_view source) { return source.empty() ? std::string("<curve>") : std::string(source); }

// (x)^p for x >= 0 with fast paths for the common exponents.
inline double PowerLaw(double x, double p) {
  if (p == 1.5) return x * std::sqrt(x);
  if (p == 1.0) return x;
  if (p == 2.0) return x * x;
  return std::pow(x, p);
}

// Least-squares fit of F = c + A·max(0, z_c − z)^p over samples [begin, end) for a fixed z_c.
// `prefix_min_z[i]` = min(z[begin..i]); samples before the first z < z_c are pure baseline and use the prefix
// sums of F and F² (prefix arrays indexed from `begin`).
struct TwoRegionFitter {
  const std::vector<double>& z;
  const std::vector<double>& f;
  std::size_t begin;
  std::size_t end;
  double p;
  std::vector<double> prefix_min_z;  // over [begin, end)
  std::vector<double> prefix_f;      // size end-begin+1
  std::vector<double> prefix_ff;

  TwoRegionFitter(const std::vector<double>& z_in, const std::vector<double>& f_in, std::size_t b, std::size_t e,
                  double exponent)
      : z(z_in), f(f_in), begin(b), end(e), p(exponent) {
    const std::size_t n = end - begin;
    prefix_min_z.resize(n);
    prefix_f.assign(n + 1, 0.0);
    prefix_ff.assign(n + 1, 0.0);
    // Running values in locals (same sums, same order): reading back the previous prefix entry would chain
    // every step through a store and a load.
    double running = std::numeric_limits<double>::infinity();
    double sum_f = 0.0;
    double sum_ff = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double zi = z[begin + i];
      const double fi = f[begin + i];
      running = zi < running ? zi : running;
      prefix_min_z[i] = running;
      sum_f += fi;
      sum_ff += fi * fi;
      prefix_f[i + 1] = sum_f;
      prefix_ff[i + 1] = sum_ff;
    }
  }

  struct Result {
    double ssr;
    double c;
    double a;
    double sst;
  };

  Result Fit(double z_c) const {
    const std::size_t n = end - begin;
    // First local index whose running minimum drops below z_c (prefix_min_z is non-increasing).
    const auto it = std::lower_bound(prefix_min_z.begin(), prefix_min_z.end(), z_c,
                                     [](double value, double bound) { return value >= bound; });
    const auto split = static_cast<std::size_t>(it - prefix_min_z.begin());
    double sn = static_cast<double>(n);
    double sf = prefix_f[n];
    double sff = prefix_ff[n];
    double su = 0.0;
    double suu = 0.0;
    double suf = 0.0;
    for (std::size_t i = begin + split; i < end; ++i) {
      const double d = z_c - z[i];
      if (d <= 0.0) continue;
      const double u = PowerLaw(d, p);
      su += u;
      suu += u * u;
      suf += u * f[i];
    }
    const double sst = sff - sf * sf / sn;
    const double det = sn * suu - su * su;
    if (!(det > 0.0)) return {sst, sf / sn, 0.0, sst};
    const double a = (sn * suf - su * sf) / det;
    if (!(a > 0.0)) return {sst, sf / sn, 0.0, sst};
    const double c = (sf - a * su) / sn;
    const double ssr = std::max(0.0, sff - c * sf - a * suf);
    return {ssr, c, a, sst};
  }
};

// Best z_c among the tip positions of candidate samples [cand_begin, cand_end), coarse-to-fine, refined by a
// parabola through the best sample and its neighbours.
double MinimiseSplit(const TwoRegionFitter& fitter, std::size_t cand_begin, std::size_t cand_end,
                     std::size_t* best_index) {
  const std::vector<double>& z = fitter.z;
  const std::size_t count = cand_end - cand_begin;
  const auto stride = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(static_cast<double>(count))));
  std::size_t best = cand_begin;
  double best_ssr = std::numeric_limits<double>::infinity();
  for (std::size_t i = cand_begin; i < cand_end; i += stride) {
    const double ssr = fitter.Fit(z[i]).ssr;
    if (ssr < best_ssr) best_ssr = ssr, best = i;
  }
  const std::size_t lo = best > cand_begin + stride ? best - stride : cand_begin;
  const std::size_t hi = std::min(cand_end, best + stride + 1);
  for (std::size_t i = lo; i < hi; ++i) {
    const double ssr = fitter.Fit(z[i]).ssr;
    if (ssr < best_ssr) best_ssr = ssr, best = i;
  }
  *best_index = best;
  // Sub-sample refinement on z between the neighbouring samples.
  if (best == cand_begin || best + 1 >= cand_end) return z[best];
  const double z0 = z[best - 1];
  const double z1 = z[best];
  const double z2 = z[best + 1];
  const double s0 = fitter.Fit(z0).ssr;
  const double s2 = fitter.Fit(z2).ssr;
  const double denominator = (z0 - z1) * (z0 - z2) * (z1 - z2);
  if (!(std::abs(denominator) > 0.0)) return z1;
  const double a = (z2 * (best_ssr - s0) + z1 * (s0 - s2) + z0 * (s2 - best_ssr)) / denominator;
  const double b = (z2 * z2 * (s0 - best_ssr) + z1 * z1 * (s2 - s0) + z0 * z0 * (best_ssr - s2)) / denominator;
  if (!(a > 0.0)) return z1;
  const double vertex = -b / (2.0 * a);
  const double lower = std::min(z0, z2);
  const double upper = std::max(z0, z2);
  if (!(vertex > lower && vertex < upper)) return z1;
  return fitter.Fit(vertex).ssr <= best_ssr ? vertex : z1;
}

// Last index i (scanning back from the end) with value[i] <= level; npos if none.
std::size_t LastAtOrBelow(const std::vector<double>& value, double level) {
  for (std::size_t i = value.size(); i-- > 0;) {
    if (value[i] <= level) return i;
  }
  return std::string::npos;
}

}  // namespace

std::string_view ContactMethodName(ContactMethod method) noexcept {
  return common::NameOf(kContactMethodNames, method);
}

ContactMethod ParseContactMethod(std::string_view name) {
  return common::ParseName(kContactMethodNames, "contact_point.method", name);
}

void ContactPointOptions::ValidateOrThrow() const {
  const common::Validator v("ContactPointOptions");
  v.Positive("noise_multiple", noise_multiple, "");
  v.InClosedRange("exponent", exponent, "", 1.0, 3.0);
  if (method == ContactMethod::kThreshold) {
    v.Require(threshold_N.has_value(), "threshold", 0.0, "N", "given for the threshold method");
    v.Positive("threshold", *threshold_N, "N");
  }
}

ContactPoint CalcContactPoint(const AfmSegment& approach, double noise_N, const ContactPointOptions& options,
                              std::string_view source_view) {
  options.ValidateOrThrow();
  const std::string source = SourceOr(source_view);
  const std::vector<double>& z = approach.tip_position_m;
  const std::vector<double>& f = approach.force_N;
  const std::size_t n = f.size();
  if (n < 10 || z.size() != n) {
    ThrowAfmDataError(source, "approach has " + std::to_string(n) +
                                  " points; contact-point estimation needs at least 10 with tip position and force");
  }
  if (!(noise_N >= 0.0) || !std::isfinite(noise_N)) {
    ThrowAfmDataError(source, "force noise " + std::to_string(noise_N) + " N is not a finite value >= 0");
  }
  const double k_sigma = options.noise_multiple * noise_N;
  const std::size_t tail = std::max<std::size_t>(3, n / 100);
  const double f_end = common::Median(std::vector<double>(f.end() - static_cast<std::ptrdiff_t>(tail), f.end()));
  if (!(f_end > k_sigma) || !(f_end > 0.0)) {
    ThrowAfmDataError(source, "no contact: the force never rises above the baseline noise (end of approach " +
                                  common::FormatQuantity(f_end, "N") + " vs " +
                                  common::FormatQuantity(options.noise_multiple, "") + " σ = " +
                                  common::FormatQuantity(k_sigma, "N") +
                                  "); the approach did not reach the sample");
  }
  const auto starts_in_contact = [&]() {
    ThrowAfmDataError(source, "the approach starts in contact (the force is above the baseline noise from the "
                              "first sample); record a longer approach");
  };

  ContactPoint result;
  result.method = options.method;
  result.noise_N = noise_N;
  result.contrast = noise_N > 0.0 ? f_end / noise_N : std::numeric_limits<double>::infinity();
  double z_c = 0.0;
  std::size_t index = 0;
  switch (options.method) {
    case ContactMethod::kThreshold: {
      const std::size_t j = LastAtOrBelow(f, *options.threshold_N);
      if (j == std::string::npos) starts_in_contact();
      if (j + 1 >= n) {
        ThrowAfmDataError(source, "no contact: the force does not stay above the threshold " +
                                      common::FormatQuantity(*options.threshold_N, "N") +
                                      " at the end of the approach; lower the threshold");
      }
      // Interpolate the crossing between samples j and j+1.
      const double t = (*options.threshold_N - f[j]) / (f[j + 1] - f[j]);
      z_c = z[j] + std::clamp(t, 0.0, 1.0) * (z[j + 1] - z[j]);
      index = t < 0.5 ? j : j + 1;
      break;
    }
    case ContactMethod::kBaselineDeviation: {
      const std::size_t j = LastAtOrBelow(f, k_sigma);
      if (j == std::string::npos || j == 0) starts_in_contact();
      // Contact side: up to where F first reaches max(3·kσ, 0.2·F_end) after j.
      const double f_hi = std::min(f_end, std::max(3.0 * k_sigma, 0.2 * f_end));
      std::size_t j1 = j + 1;
      while (j1 < n && f[j1] < f_hi) ++j1;
      j1 = std::min(n, j1 + 1);
      const std::size_t span = j1 - j;
      const std::size_t lead = 2 * span + 10;
      const std::size_t j0 = j > lead ? j - lead : 0;
      // Baseline side of the fit data: as many samples again before the first candidate.
      const std::size_t data_begin = j0 > lead ? j0 - lead : 0;
      const TwoRegionFitter fitter(z, f, data_begin, j1, options.exponent);
      z_c = MinimiseSplit(fitter, j0, j + 1, &index);
      break;
    }
    case ContactMethod::kPiecewiseFit: {
      const TwoRegionFitter fitter(z, f, 0, n, options.exponent);
      z_c = MinimiseSplit(fitter, 0, n, &index);
      break;
    }
    case ContactMethod::kGradient: {
      const std::size_t w = options.gradient_half_window > 0 ? options.gradient_half_window
                                                              : std::max<std::size_t>(3, n / 200);
      if (2 * w + 1 > n / 2) {
        ThrowAfmDataError(source, "gradient window of " + std::to_string(2 * w + 1) + " samples is too wide for " +
                                      std::to_string(n) + " points; lower gradient_half_window");
      }
      // Least-squares slope over each window from prefix sums of the centred coordinates (O(n)).
      const double z_ref = z[n / 2];
      double f_ref = 0.0;
      for (const double v : f) f_ref += v;
      f_ref /= static_cast<double>(n);
      std::vector<double> sz(n + 1, 0.0), sf(n + 1, 0.0), szz(n + 1, 0.0), szf(n + 1, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        const double zi = z[i] - z_ref;
        const double fi = f[i] - f_ref;
        sz[i + 1] = sz[i] + zi;
        sf[i + 1] = sf[i] + fi;
        szz[i + 1] = szz[i] + zi * zi;
        szf[i + 1] = szf[i] + zi * fi;
      }
      std::vector<double> g(n, 0.0);
      const double m = static_cast<double>(2 * w + 1);
      for (std::size_t i = w; i + w < n; ++i) {
        const std::size_t a = i - w;
        const std::size_t b = i + w + 1;
        const double mz = sz[b] - sz[a];
        const double mf = sf[b] - sf[a];
        const double vzz = (szz[b] - szz[a]) - mz * mz / m;
        const double vzf = (szf[b] - szf[a]) - mz * mf / m;
        g[i] = vzz > 0.0 ? -vzf / vzz : 0.0;
      }
      for (std::size_t i = 0; i < w; ++i) g[i] = g[w];
      for (std::size_t i = n - w; i < n; ++i) g[i] = g[n - w - 1];
      std::vector<double> far(g.begin() + static_cast<std::ptrdiff_t>(w),
                              g.begin() + static_cast<std::ptrdiff_t>(n / 2));
      const double g_median = common::Median(far);
      const double g_sigma = common::RobustSigma(std::move(far));
      for (double& v : g) v -= g_median;
      const std::size_t j = LastAtOrBelow(g, options.noise_multiple * g_sigma);
      if (j == std::string::npos || j == 0) starts_in_contact();
      if (j + 1 >= n) {
        ThrowAfmDataError(source, "no contact: the force gradient does not rise above its noise at the end of the "
                                  "approach");
      }
      index = j;
      z_c = z[j];
      break;
    }
  }
  result.index = index;
  result.tip_position_m = z_c;
  result.height_m = approach.height_m()[index];
  result.force_N = f[index];
  const TwoRegionFitter quality_fitter(z, f, 0, n, options.exponent);
  const TwoRegionFitter::Result fit = quality_fitter.Fit(z_c);
  result.quality = fit.sst > 0.0 ? 1.0 - fit.ssr / fit.sst : 0.0;
  return result;
}

ContactPoint CalcContactPoint(const PreprocessedCurve& curve, const ContactPointOptions& options) {
  return CalcContactPoint(curve.approach(), curve.baseline.noise_N, options, curve.curve.SourceName());
}

}  // namespace nanoteleop::identification
