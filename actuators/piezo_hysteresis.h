#pragma once
/// Rate-independent hysteresis of piezo actuators: Bouc–Wen and Prandtl–Ishlinskii (PI), with the exact
/// inverse PI operator for feed-forward compensation [docs/models.md §6, V12, V14].
///
/// Bouc–Wen, classical piezo form, n = 1 [Low & Guo, IEEE T-Mech 1995; Rakotondrabe, IEEE T-ASE 8(2) 2011]:
///   x = d_p·u − h,       ḣ = A·d_p·u̇ − B·|u̇|·h − Γ·u̇·|h|
///   u  input voltage (V), x displacement (m), h hysteretic displacement (m), d_p piezo gain (m/V),
///   A dimensionless, B and Γ in 1/V.
///   ḣ is rate-independent: along a monotone input segment with s = sgn(u̇),
///   dh/du = A·d_p − (s·B + Γ·sgn h)·h, a linear ODE in u inside each sign region of h, solved here in closed
///   form (exponential in u) with the zero crossing of h located exactly. `UpdateBoucWen` is therefore exact
///   for an input that is piecewise linear (or merely monotone) between samples; no sub-stepping is needed.
///   Sign convention: h > 0 on the ascending branch, so the ascending branch lies below d_p·u; the steady loop
///   runs counter-clockwise in the (u, x) plane (descending branch above ascending).
///   Validity: d_p > 0, A >= 0, B + Γ > 0 and B − Γ >= 0 (bounded, dissipative loops; Ikhouane & Rodellar,
///   "Systems with Hysteresis", Wiley 2007, §2), quasi-static (dynamics are in piezo_dynamics.h).
///
/// Loop metrics, used by the tests and by V12/V14:
///   stroke      = max x − min x over one period of the periodic (steady) loop;
///   loop width  = max over u of [x_descending(u) − x_ascending(u)] of that loop, divided by the stroke.
///   (V14: A = 0.3, B = 0.02 1/V, Γ = 0.01 1/V, d_p = 0.1 µm/V, 0–100 V → 8.2 µm, 12.5 %.)
///
/// Prandtl–Ishlinskii (play operators) [Krasnosel'skii & Pokrovskii 1989; Kuhnen & Janocha 2001]:
///   y(t) = p0·u(t) + Σ_{i=1..n} p_i·F_{r_i}[u](t),
///   F_r[u](t) = max(u(t) − r, min(u(t) + r, F_r[u](t⁻)))       (play of half-width r >= 0)
///   thresholds 0 < r_1 < … < r_n (default r_i = (i/n)·max|u|), weights p_i; units: r in input units,
///   p0 and p_i in output/input units. State: the play outputs F_i (input units), 0 in the virgin state.
/// Exact inverse (the inverse of a PI operator is a PI operator; valid when every slope of the initial loading
/// curve P_i = p0 + Σ_{j<=i} p_j is > 0, with P_0 = p0):
///   r'_i = p0·r_i + Σ_{j<i} p_j·(r_i − r_j)   (= the initial loading curve φ at r_i, output units)
///   p'_0 = 1/p0,   p'_i = −p_i/(P_i·P_{i−1})   (input/output units)
///   and its play states follow from the forward ones as F'_i = P_i·F_i + Σ_{j>i} p_j·F_j
///   (derived from φ(u) − φ(r_i) on the loading curve; tested to round-off in piezo_hysteresis_test.cc).
/// Validity: rate-independent, symmetric (Masing) branches; the PI model reproduces a Bouc–Wen major loop to
/// the fit residual, not its minor loops exactly.

#include <array>
#include <span>

#include "actuators/piezo_status.h"

namespace nanoteleop::actuators {

// ----- Bouc–Wen -------------------------------------------------------------------------------------------------

/// Defaults: V14 (docs/models.md §6, §12 "Bouc–Wen 12.5 %").
struct BoucWenParams {
  double piezo_gain = 0.1e-6;  ///< d_p, m/V, > 0.
  double a = 0.3;              ///< A, dimensionless, >= 0.
  double b = 0.02;             ///< B, 1/V; B + Γ > 0.
  double gamma = 0.01;         ///< Γ, 1/V; B − Γ >= 0.

  /// Messages read "bouc_wen.b (-0.02 1/V) must be ...".
  void ValidateOrThrow() const;
};

/// Caller-owned state: the hysteretic displacement and the last input sample. Default: virgin at 0 V.
struct BoucWenState {
  double h = 0.0;      ///< m.
  double input = 0.0;  ///< u of the last update, V.
};

/// ḣ = A·d_p·u̇ − B·|u̇|·h − Γ·u̇·|h|, m/s, for h (m) and u̇ (V/s): the right-hand side for an ODE integrator.
double CalcBoucWenRate(const BoucWenParams& params, double h, double input_rate) noexcept;

/// x = d_p·u − h, m.
double CalcBoucWenOutput(const BoucWenParams& params, double h, double input) noexcept;

/// h after the input moves monotonically by Δu (V) from h: the exact solution of dh/du (see the header comment).
double AdvanceBoucWen(const BoucWenParams& params, double h, double input_increment) noexcept;

/// Moves the state to the new input sample u (V), exactly for a monotone input between samples, and writes
/// x = d_p·u − h (m) to `output` (may be null). Non-finite u: kNonFiniteInput, nothing written.
PiezoStatus UpdateBoucWen(const BoucWenParams& params, double input, BoucWenState* state,
                          double* output) noexcept;

// ----- Prandtl–Ishlinskii ---------------------------------------------------------------------------------------

inline constexpr int kMaxPlayOperators = 32;

/// y = p0·u + Σ p_i·F_{r_i}[u]. Units: see the header comment (input → output, e.g. V → m; the inverse m → V).
struct PrandtlIshlinskiiParams {
  double linear_weight = 1.0;                             ///< p0, output/input.
  int operator_count = 0;                                 ///< n, in [0, kMaxPlayOperators].
  std::array<double, kMaxPlayOperators> thresholds{};     ///< r_i, input units, 0 < r_1 < … < r_n.
  std::array<double, kMaxPlayOperators> weights{};        ///< p_i, output/input.

  /// Checks counts, finiteness and strictly increasing positive thresholds ("prandtl_ishlinskii.thresholds[2]
  /// (0.1) must be > thresholds[1] (0.2)").
  void ValidateOrThrow() const;
};

/// Play outputs F_i, input units; zero = virgin state (input 0, no history).
struct PrandtlIshlinskiiState {
  std::array<double, kMaxPlayOperators> play{};
};

/// One play operator step: max(u − r, min(u + r, previous)).
inline double UpdatePlayOperator(double threshold, double input, double previous) noexcept {
  const double upper = input + threshold;
  const double lower = input - threshold;
  const double clipped = previous < upper ? previous : upper;
  return clipped > lower ? clipped : lower;
}

/// Updates every play with the input sample u and writes y to `output` (may be null). Non-finite u:
/// kNonFiniteInput, nothing written.
PiezoStatus UpdatePrandtlIshlinskii(const PrandtlIshlinskiiParams& params, double input,
                                    PrandtlIshlinskiiState* state, double* output) noexcept;

/// y = p0·u + Σ p_i·F_i for the current play outputs (no update).
double CalcPrandtlIshlinskiiOutput(const PrandtlIshlinskiiParams& params, const PrandtlIshlinskiiState& state,
                                   double input) noexcept;

/// Initial loading curve φ(u) = p0·u + Σ p_i·max(u − r_i, 0), for u >= 0 from the virgin state.
double CalcPrandtlIshlinskiiLoadingCurve(const PrandtlIshlinskiiParams& params, double input) noexcept;

/// The exact inverse operator (header comment). Throws common::ValidationError unless p0 > 0 and every loading
/// slope P_i > 0.
PrandtlIshlinskiiParams CalcInversePrandtlIshlinskii(const PrandtlIshlinskiiParams& params);

/// Play states of the inverse operator that continue the forward operator's history: F'_i = P_i·F_i + Σ_{j>i} p_j·F_j.
PrandtlIshlinskiiState CalcInversePrandtlIshlinskiiState(const PrandtlIshlinskiiParams& forward,
                                                         const PrandtlIshlinskiiState& forward_state) noexcept;

struct PrandtlIshlinskiiFitOptions {
  int operator_count = 16;        ///< n, in [1, kMaxPlayOperators].
  double max_threshold = 0.0;     ///< r_n, input units; 0 → max|u| of the data.
  int first_fitted_sample = 0;    ///< Samples before this only drive the plays (warm-up, e.g. a first cycle).
};

struct PrandtlIshlinskiiFit {
  PrandtlIshlinskiiParams params;
  double rms_residual = 0.0;  ///< Output units, over the fitted samples.
  double max_residual = 0.0;  ///< Output units, over the fitted samples.
};

/// Fits p0 and p_i >= 0 (non-negative least squares, so every loading slope is > 0 and the fit is invertible
/// when p0 > 0) to sampled (input, output) data starting from the virgin play state, with thresholds
/// r_i = (i/n)·max_threshold. Setup-time: allocates; throws common::ValidationError on bad data/options or if
/// the fitted p0 is not > 0.
PrandtlIshlinskiiFit FitPrandtlIshlinskii(std::span<const double> input, std::span<const double> output,
                                          const PrandtlIshlinskiiFitOptions& options = {});

}  // namespace nanoteleop::actuators
