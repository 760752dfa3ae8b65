#pragma once
/// Fits of force–indentation (force–distance) curves: elastic modulus, contact point, adhesion (contact
/// models of models_indentation.h) and the Hamaker constant from the approach before jump-in
/// (docs/models.md §2.1, §8, V22).
///
/// Input convention (plain arrays, SI; the readers/preprocessing deliver them):
///   indentation_m[i]  provisional indentation ι (m), increasing into the sample: e.g. −(tip position) or
///                     (piezo displacement − deflection) measured from a provisional contact point. Points before
///                     contact have ι < c. Any monotone order or none; duplicates allowed.
///   force_N[i]        tip–sample force F (N, > 0 repulsive), e.g. k_c·deflection.
/// Model:  F_i = b + F_model(δ_i),  δ_i = ι_i − c,  F_model(δ ≤ 0) = 0 (except the adhesive branches of jkr and
///         maugis-dugdale, which continue to δ_d < 0).
///   c = contact_point (m, in the coordinate of indentation_m), b = baseline (force offset, N).
/// Free contact point and smoothness: the Hertz family is C¹ in c (F ∝ δ^{3/2} or δ², dF/dδ = 0 at δ = 0), so a
///   free contact point is an ordinary smooth least-squares parameter and no softplus smoothing is used. The
///   adhesive models are not (DMT jumps by −2πRW at δ = 0; JKR has dF/dδ → −∞ at δ_d): the kink is accepted —
///   fit them on the in-contact branch, or fix the contact point; the Gauss–Newton covariance then holds.
/// Poisson ratio: fixed, default 0.5 (incompressible; the usual AFM convention for cells, gels and tissue).
///   Users with stiff samples set it (e.g. 0.3). E is the sample's Young's modulus with a rigid indenter:
///   E* = E/(1 − ν²).
/// Noise: `noise_stddev` > 0 declares the force noise σ (N); else it is estimated from the residuals and the
///   covariance is scaled by the reduced χ² (fit_result.h).
/// Initial guess: baseline = median force of the 20 % most negative ι; contact point and modulus from a
///   straight-line fit of (F − b)^{1/n} against ι over the points above 10 % of the force rise (n = 3/2 for the
///   spherical models, 2 for cones and pyramids): (F − b)^{1/n} = κ^{1/n}·(ι − c); W from the minimum force
///   (pull-off: −(3/2)πRW for jkr, −2πRW for dmt and maugis-dugdale); λ = 1.
/// Solver: Levenberg–Marquardt, DENSE_NORMAL_CHOLESKY. The elastic models without a robust loss (the common case)
///   use one cost function with analytic derivatives (F = E*·φ(δ) is linear in E*; dφ/dδ = n·φ/δ for the power
///   laws, a Jet for the exact sphere) in which the points far before contact (more than 0.1 indentation depths
///   before the initial contact point) are lumped into two residuals with the same cost, gradient and JᵀJ as
///   theirs (exact while the contact point stays after them; otherwise the fit is repeated unlumped), so a long
///   approach costs little. With a robust loss (which acts per point) and for the adhesive models: autodiff
///   (Jets), and ceres::NumericDiffCostFunction (central differences) for maugis-dugdale, whose law in
///   contact/maugis_dugdale.h is double only. Residuals, N and χ² are always those of every point.
/// Refusals (common::ValidationError): non-finite input, size mismatch, fewer than `min_points` points or than
///   free parameters + 1, no contact (no point with δ > 0 at the initial contact point, or no force rise above
///   the baseline noise), bad options.

#include <span>

#include "identification/fit_options.h"
#include "identification/fit_result.h"
#include "identification/models_indentation.h"

namespace nanoteleop::identification {

struct IndentationFitOptions {
  IndentationModel model = IndentationModel::kHertzParaboloid;
  IndenterGeometry geometry{};
  double poisson_ratio = 0.5;  ///< ν of the sample, in (−1, 0.5], fixed.

  ParameterSetting youngs_modulus{};    ///< E, Pa (model bound: > 0).
  ParameterSetting contact_point{};     ///< c, m.
  ParameterSetting baseline{};          ///< b, N (free by default; Fixed(0) for a pre-levelled curve).
  ParameterSetting work_of_adhesion{};  ///< W, J/m² (dmt, jkr, maugis-dugdale; model bound > 0).
  ParameterSetting maugis_parameter{};  ///< λ (maugis-dugdale), bound [1e-3, 1e3], initial 1.

  LossOptions loss{};
  double noise_stddev = 0.0;  ///< σ of the force, N (0 = unknown).
  int min_points = 10;        ///< Refuse fewer points.
  int min_contact_points = 5; ///< Refuse fewer points with δ > 0 at the initial guess.
  SolverSettings solver{};
  /// False evaluates every point as its own residual (same fit to rounding; slower): for verification.
  bool lump_far_baseline = true;

  void ValidateOrThrow() const;
};

/// Fits `options.model`. Parameters in the result: youngs_modulus (Pa), contact_point (m), baseline (N), and
/// work_of_adhesion (J/m²) / maugis_parameter (1) for the adhesive models; derived: reduced_modulus (Pa).
FitResult FitIndentation(std::span<const double> indentation_m, std::span<const double> force_N,
                         const IndentationFitOptions& options);

// ----- van der Waals approach (Hamaker constant) ------------------------------------------------------------

/// `vdw-approach`: F_i = b + b1·(s_i − s_max) − A·R/(6·d_i²), d_i = s_i − s0 (sphere–plane Derjaguin,
/// nanophysics/van_der_waals.h), fitted to the attractive approach part *before* jump-in.
///   separation_m[i]  provisional tip–sample separation s (m), increasing away from the sample (every point must
///                    be out of contact: d > 0);  s0 = surface_offset (m), the true surface in that coordinate.
///   b  = baseline (N): the force offset of the deflection signal at the farthest point s_max.
///   b1 = baseline_slope (N/m): a tilt of that offset along s (virtual deflection); fixed at 0 by default.
/// The baseline belongs in the same fit as the vdW law: −AR/(6d²) has no zero-force region (at 20 nm it is still
/// 1/100 of its value at 2 nm), so a baseline taken from the far part of the approach alone absorbs part of the
/// tail and biases A low (a fixed b = 0 after such a removal was 30–40 % low on a 30 nm approach).
/// Noise model: without `lever_stiffness` the forces carry independent noise of one σ (residual = model − F). With
/// k_c = `lever_stiffness` the noise is the deflection signal's, as in an AFM curve where F = k_c·δ and the tip
/// position s = height + δ come from the same δ: a deflection error ε moves the point by (ε, k_c·ε), so the
/// residual carries (k_c − dF/ds)·ε, smaller near the jump-in where dF/ds → k_c. The residuals are then divided by
/// 1 − (dF/ds)/k_c (effective variance, linearised; floored at 0.1, the fold of the static branch), which makes
/// them k_c·ε everywhere: the fit weights the points by their real noise and the standard errors follow it (on
/// force-curve simulations the unweighted fit's σ was ~20 % too large). `residuals` are these weighted values (N).
/// Initial guess: b = median force of the 20 % largest s, b1 = 0, then (b − F)^{−1/2} = √(6/(AR))·(s − s0) on the
/// points beyond 10 % of the attraction. s0 is bounded above by min(s) − 1e-3·(max s − min s) so every gap
/// stays > 0.
/// Validity: non-retarded vdW (d ≲ 10 nm; beyond, the retarded force falls faster and A is an effective value),
/// R ≫ d, no electrostatic or capillary background, quasi-static points (the tip on its stable branch).
struct VdwApproachFitOptions {
  double tip_radius = 20e-9;            ///< R, m (> 0).
  ParameterSetting hamaker_constant{};  ///< A, J (model bound > 0).
  ParameterSetting surface_offset{};    ///< s0, m.
  ParameterSetting baseline{};          ///< b, N.
  ParameterSetting baseline_slope = ParameterSetting::Fixed(0.0);  ///< b1, N/m.
  LossOptions loss{};
  double noise_stddev = 0.0;            ///< N (0 = unknown).
  double lever_stiffness = 0.0;         ///< k_c, N/m (>= 0; 0 = force noise only, see Noise model).
  int min_points = 10;
  SolverSettings solver{};

  void ValidateOrThrow() const;
};

/// Parameters: hamaker_constant (J), surface_offset (m), baseline (N), baseline_slope (N/m).
FitResult FitVdwApproach(std::span<const double> separation_m, std::span<const double> force_N,
                         const VdwApproachFitOptions& options);

/// Hamaker constant from the jump-in deflection (docs/models.md §8, V22): A = 24·k·|δ_jtc|³/R, with the first-order
/// propagated standard error (σ_A/A)² = (3σ_δ/δ)² + (σ_k/k)² + (σ_R/R)². k (N/m) > 0, δ_jtc (m) ≠ 0 (either
/// sign), R (m) > 0, stderrs >= 0. Result model "vdw-jump-in", one parameter hamaker_constant (J); the inputs
/// appear as fixed parameters. Valid for a soft lever (d_jtc above the contact distance, no capillary neck).
FitResult EstimateHamakerFromJumpIn(double lever_stiffness, double jump_in_deflection, double tip_radius,
                                    double deflection_stderr, double stiffness_stderr = 0.0,
                                    double radius_stderr = 0.0);

}  // namespace nanoteleop::identification
