#pragma once
/// Thermal (Brownian) noise of the cantilever's first mode as a damped harmonic oscillator [docs/models.md §7, §8].
///
/// Model (point-mass cantilever, docs/models.md §8):   m·ẍ + (m·ω0/Q)·ẋ + k·x = F_th(t) + F(t)
///   m = k/ω0² (effective mass), ω0 = 2π·f0, F_th white with one-sided PSD (fluctuation–dissipation)
///       S_F = 4·k_B·T·(m·ω0/Q) = 4·k_B·T·k/(ω0·Q)           N²/Hz
///   displacement PSD (one-sided, continuous time)
///       S_x(f) = S_F / (k²·[(1 − (f/f0)²)² + (f/(f0·Q))²])    m²/Hz,   ∫0^∞ S_x df = k_B·T/k (equipartition)
///   low-frequency force noise density √S_F = √(4k_BT·k/(ω0·Q)) (docs/models.md §7: 20 fN/√Hz for k = 0.1 N/m,
///   f0 = 13 kHz, Q = 50; computed by cantilever_beam.h's CalcThermalForceNoiseDensity).
///
/// Two ways to put it in a simulation:
///  1. Exact discrete-time (Ornstein–Uhlenbeck) update of the state y = (x, ẋ) over a fixed step h, with F held
///     constant over the step (zero-order hold):
///         y_{n+1} = Φ·(y_n − y_F) + y_F + L·(ξ1, ξ2),   y_F = (F/k, 0),   ξ_i ~ N(0, 1) independent,
///     Φ = e^{A·h}, A = [[0, 1], [−ω0², −ω0/Q]], and Σ = L·Lᵀ = ∫0^h e^{As}·diag(0, q)·e^{Aᵀs} ds the exact
///     covariance of the noise increment, q = S_F/(2m²) (two-sided acceleration noise intensity). Σ satisfies
///     P∞ = Φ·P∞·Φᵀ + Σ with P∞ = diag(k_BT/k, k_BT/m), so the chain's stationary ⟨x²⟩ is k_BT/k exactly for any h
///     (no discretisation error). Σ is computed without cancellation: a power series on h/2^N, then N doublings
///     Σ(2τ) = Σ(τ) + Φ(τ)·Σ(τ)·Φ(τ)ᵀ, Φ(2τ) = Φ(τ)² (all terms positive semi-definite).
///  2. For a CVODE-integrated plant that needs a force input: a white force sequence held per sample of period h,
///         F_n ~ N(0, σ_F²),   σ_F² = S_F/(2h)   (one-sided PSD S_F up to the Nyquist frequency 1/(2h), times the
///     zero-order-hold sinc² roll-off), so the plant sees the right force noise density at f ≪ 1/h.
///
/// Sign: x is the deflection δ = z_tip − z_base relative to the force-free rest position (docs/conventions.md);
/// F > 0 pushes the tip up (away from the sample). Units: SI (m, m/s, N, s, Hz, K).
/// Validity: first flexural mode only (the all-modes ⟨δ²⟩ differs by χ = 0.971, cantilever_beam.h); linear
/// oscillator; Q > 0 (under-, critically and over-damped all handled); white thermal force (no colored
/// hydrodynamic damping). Reference: Hutter & Bechhoefer, RSI 64, 1868 (1993); Gillespie, Phys. Rev. E 54, 2084
/// (1996) (exact OU updates); docs/models.md §7.
///
/// Models constant, state outside: the params and discretisations are immutable after construction; the caller
/// owns `ThermalOscillatorState` and the `common::RandomGenerator` (a substream, e.g. `Split(StreamId("thermal"))`).

#include <Eigen/Core>

#include "common/physical_constants.h"
#include "common/random.h"

namespace nanoteleop::actuators {

struct ThermalNoiseParams {
  double spring_constant = 0.2;         ///< k, N/m (> 0). Contact lever of docs/models.md §12.
  double resonance_frequency = 13e3;    ///< f0, Hz (> 0).
  double quality_factor = 50.0;         ///< Q (> 0), dimensionless; 50 in air, ~2 in liquid.
  double temperature = common::kRoomTemperature;  ///< T, K (> 0).

  /// Messages read "thermal_noise.spring_constant (-0.2 N/m) must be > 0".
  void ValidateOrThrow() const;
};

/// ω0 = 2π·f0, rad/s.
double CalcAngularResonanceFrequency(const ThermalNoiseParams& params);
/// m = k/ω0², kg.
double CalcOscillatorMass(const ThermalNoiseParams& params);
/// Viscous damping coefficient c = m·ω0/Q, N·s/m.
double CalcDampingCoefficient(const ThermalNoiseParams& params);
/// ⟨x²⟩ = k_BT/k, m².
double CalcThermalDisplacementVariance(const ThermalNoiseParams& params);
/// ⟨ẋ²⟩ = k_BT/m, m²/s².
double CalcThermalVelocityVariance(const ThermalNoiseParams& params);
/// Amplitude decay (ring-down) time 2Q/ω0 = Q/(π·f0), s: the correlation time of x, used to size runs.
double CalcThermalCorrelationTime(const ThermalNoiseParams& params);
/// One-sided thermal force PSD S_F = 4k_BT·k/(ω0·Q), N²/Hz.
double CalcThermalForcePsd(const ThermalNoiseParams& params);
/// √S_F, N/√Hz (via cantilever_beam.h's CalcThermalForceNoiseDensity).
double CalcThermalForceNoiseDensity(const ThermalNoiseParams& params);
/// One-sided displacement PSD S_x(f) at frequency f >= 0 (Hz), m²/Hz. S_x(0) = S_F/k², S_x(f0) = Q²·S_F/k².
double CalcThermalDisplacementPsd(const ThermalNoiseParams& params, double frequency);

/// Exact discrete-time model of the oscillator over one step (see the file comment).
struct ThermalOscillatorDiscretization {
  double time_step = 0.0;         ///< h, s.
  double spring_constant = 0.0;   ///< k, N/m (for the held-force equilibrium F/k).
  Eigen::Matrix2d transition;     ///< Φ = e^{Ah}: [[-, s], [1/s, -]] in (m, m/s) coordinates.
  Eigen::Matrix2d noise_covariance;  ///< Σ: [[m², m²/s], [m²/s, m²/s²]].
  Eigen::Matrix2d noise_cholesky;    ///< L, lower triangular, Σ = L·Lᵀ.
};

/// Builds Φ, Σ and L for step `time_step` (s, > 0, finite). Validates params; throws common::ValidationError
/// ("thermal_noise.time_step (0 s) must be > 0"). Not per tick: call once per step size.
ThermalOscillatorDiscretization DiscretizeThermalOscillator(const ThermalNoiseParams& params, double time_step);

/// State of the oscillator: deflection x (m) and its rate ẋ (m/s). Owned by the caller.
struct ThermalOscillatorState {
  double position = 0.0;  ///< x, m.
  double velocity = 0.0;  ///< ẋ, m/s.
};

/// A state drawn from the equilibrium (Boltzmann) distribution: x ~ N(0, k_BT/k), ẋ ~ N(0, k_BT/m). Two normals.
ThermalOscillatorState DrawEquilibriumThermalState(const ThermalNoiseParams& params, common::RandomGenerator& rng);

/// One exact step with thermal noise and the external force `held_force` (N, constant over the step).
/// Draws exactly two normals from `rng`. No allocation.
void AdvanceThermalOscillator(const ThermalOscillatorDiscretization& model, double held_force,
                              ThermalOscillatorState& state, common::RandomGenerator& rng) noexcept;

/// One exact step without thermal noise (deterministic part only), force held constant over the step.
void AdvanceDampedOscillator(const ThermalOscillatorDiscretization& model, double held_force,
                             ThermalOscillatorState& state) noexcept;

/// Band-limited white thermal force, one value per sample held for `sample_period` (see the file comment).
struct ThermalForceSequence {
  double sample_period = 0.0;  ///< h, s.
  double stddev = 0.0;         ///< σ_F = √(S_F/(2h)), N.
};

/// σ_F for `sample_period` (s, > 0). Validates; throws common::ValidationError.
ThermalForceSequence MakeThermalForceSequence(const ThermalNoiseParams& params, double sample_period);

/// Next force sample F_n = σ_F·ξ, N. One normal from `rng`.
inline double DrawThermalForce(const ThermalForceSequence& sequence, common::RandomGenerator& rng) noexcept {
  return sequence.stddev * rng.Normal();
}

}  // namespace nanoteleop::actuators
