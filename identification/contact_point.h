#pragma once
/// Contact-point estimators for the approach segment of a baseline-corrected force curve (preprocess.h).
/// Axis: the tip position z (upward, m); force F (N, > 0 repulsive, baseline ≈ 0 with noise σ). The contact
/// point is the tip position z_c where the repulsive contact force starts; indentation δ_i = z_c − z.
///
/// Methods (each returns z_c, the nearest sample index and a quality figure):
///  * kBaselineDeviation (default, robust): the last sample (from the surface backwards) whose force is within
///    k·σ of the baseline, i.e. where the force leaves the noise band for good; refined by the local two-region
///    fit (below) over the window from well before that point up to where F first reaches max(3·k·σ,
///    0.2·F_end). Assumes a baseline-corrected force with white-ish noise σ and a force that rises
///    monotonically after contact. The unrefined crossing is late by δ_t = (k·σ/A)^(1/p) for F = A·δ^p; the
///    refinement removes that bias.
///  * kThreshold: the last sample at which F crosses `threshold_N` upward (the curve stays above it to the end).
///    Assumes nothing about the contact law; late by δ_t = (F_threshold/A)^(1/p) — a deliberate, reproducible
///    operating point (as instrument software uses), not an unbiased estimate.
///  * kPiecewiseFit: minimises the residual sum of squares of the two-region model
///        F(z) = c                      for z ≥ z_c   (baseline)
///        F(z) = c + A·(z_c − z)^p      for z < z_c   (power law; p = 1.5 Hertz sphere, 2 cone, 1 linear)
///    over z_c (c, A by linear least squares for each z_c; z_c searched over the samples coarse-to-fine and
///    refined between samples by a parabola through the three best residuals). Assumes the contact law's
///    exponent p is right and the whole approach is used; the most accurate, and the slowest (O(n·√n)).
///  * kGradient: the least-squares slope g = −dF/dz over a moving window of 2w+1 samples; z_c is the last
///    sample where g is within k·σ_g of its baseline median (σ_g the robust spread of g over the far half of
///    the approach). Assumes the contact stiffness jumps at contact (stiff or linear contacts); for
///    F = A·δ^p with p > 1 the gradient grows as p·A·δ^(p−1), so the estimate is late by
///    δ_g = (k·σ_g/(p·A))^(1/(p−1)), less up to w samples of window lead.
///
/// Quality (every method): R² (coefficient of determination) of the two-region model with the method's z_c
/// held fixed (c, A least squares) over the approach: 1 = the data are exactly baseline + power law, values
/// well below ~0.9 flag a poor contact point or a wrong contact law. `contrast` = F_end/σ is the
/// signal-to-noise of the contact region.
///
/// Refusal (all methods): no contact — the median force of the last 1 % of the approach (at least 3 samples)
/// does not exceed k·σ (the approach did not reach the sample), or the curve starts in contact.

#include <cstddef>
#include <optional>
#include <string_view>

#include "identification/afm_curve.h"
#include "identification/preprocess.h"

namespace nanoteleop::identification {

enum class ContactMethod { kBaselineDeviation, kThreshold, kPiecewiseFit, kGradient };

/// "baseline-deviation", "threshold", "piecewise-fit", "gradient".
std::string_view ContactMethodName(ContactMethod method) noexcept;
/// Inverse of ContactMethodName; throws common::ValidationError listing the names.
ContactMethod ParseContactMethod(std::string_view name);

struct ContactPointOptions {
  ContactMethod method = ContactMethod::kBaselineDeviation;
  double noise_multiple = 5.0;       ///< k in k·σ (baseline deviation, gradient, no-contact test); > 0
  std::optional<double> threshold_N; ///< kThreshold: force level, N (> 0); required for that method
  double exponent = 1.5;             ///< p of the contact model (refinement, piecewise fit, quality); in [1, 3]
  std::size_t gradient_half_window = 0;  ///< w for kGradient; 0 = auto, max(3, n/200)

  void ValidateOrThrow() const;
};

struct ContactPoint {
  ContactMethod method = ContactMethod::kBaselineDeviation;
  std::size_t index = 0;        ///< approach sample nearest to the contact point
  double tip_position_m = 0.0;  ///< z_c, m (may lie between samples)
  double height_m = 0.0;        ///< base height at `index`, m
  double force_N = 0.0;         ///< corrected force at `index`, N
  double quality = 0.0;         ///< R² of baseline + A·(z_c − z)^p at this z_c (see file comment)
  double contrast = 0.0;        ///< F_end / σ
  double noise_N = 0.0;         ///< σ used
};

/// Estimates the contact point of a baseline-corrected `approach` with force noise `noise_N` (σ, N; from
/// Baseline::noise_N). Throws AfmDataError ("<source>: no contact: ...") when the force never leaves the noise.
ContactPoint CalcContactPoint(const AfmSegment& approach, double noise_N, const ContactPointOptions& options = {},
                              std::string_view source = "");

/// Same on a preprocessed curve (its approach and baseline noise).
ContactPoint CalcContactPoint(const PreprocessedCurve& curve, const ContactPointOptions& options = {});

}  // namespace nanoteleop::identification
