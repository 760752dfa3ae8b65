#pragma once
/// Point-mass (single-mode) dynamics of an AFM cantilever: a vertical (flexural) mode and a lateral (torsional)
/// mode, each a damped harmonic oscillator driven by its base and by the tip force [docs/models.md §8].
///
/// Equations (per mode, SI):
///   m*·z̈ + c·(ż − ε·ż_base) + k·(z − z_base) = F_tip           vertical mode (z = tip position)
///   m_l·ẍ + c_l·(ẋ − ε·ẋ_base) + k_l·(x − x_base) = F_lateral    lateral mode (x = tip apex lateral position)
///   m* = k/ω0²,  c = m*·ω0/Q,  ω0 = 2π·f0    (the effective mass reproduces k and f0; docs/models.md §7)
/// ε = 0 (default, `DampingReference::kAbsolute`: air damping acts on the absolute tip velocity, pyDAMPF's
/// ÿ = −ω0²y − (ω0/Q)ẏ + F/m) or ε = 1 (`kRelativeToBase`: internal damping of the deflection rate; then a base
/// moving at constant speed leaves no velocity-proportional deflection offset c·v/k).
/// Sign: deflection δ = z − z_base (docs/conventions.md), F_tip < 0 pulls the tip toward the sample; positions
/// are measured upward from the sample surface, so with the sample at 0 the tip position z is the gap.
/// Lateral mode from beam geometry: k_l = k_φ/h² (actuators/cantilever_beam.h) and the first torsional frequency
/// of a thin clamped–free strip f_l = (t/(2Lw))·√(G/ρ) (Saint-Venant torsion J = wt³/3, polar inertia of the
/// cross-section ρ·w³t/12; no tip inertia), e.g. 235 kHz for the 450 × 50 × 2 µm Si lever.
/// Validity: one mode per direction (f ≪ second flexural mode), small deflections, linear damping.
/// Reference: pyDAMPF `derivs()`; Garcia & Perez, Surf. Sci. Rep. 47, 197 (2002); docs/models.md §7–§8.

#include "actuators/cantilever_beam.h"

namespace nanoteleop::actuators {

enum class DampingReference {
  kAbsolute,        ///< c·ż (air damping; default)
  kRelativeToBase,  ///< c·(ż − ż_base)
};

/// Plain aggregate, SI. Defaults: the reference contact lever of docs/models.md §12 (0.2 N/m, 13 kHz, Q = 50 in air);
/// the lateral defaults are the 450 × 50 × 2 µm beam's torsional values rounded (k_l ≈ 75 N/m, 235 kHz); Q_l = 100
/// is an assumption (docs/models.md §12 gives no torsional Q).
struct CantileverDynamicsParams {
  double stiffness = 0.2;              ///< k, N/m (> 0)
  double resonance_frequency = 13e3;   ///< f0, Hz (> 0)
  double quality_factor = 50.0;        ///< Q (> 0)
  double lateral_stiffness = 75.0;     ///< k_l, N/m (> 0)
  double lateral_resonance_frequency = 235e3;  ///< f_l, Hz (> 0)
  double lateral_quality_factor = 100.0;       ///< Q_l (> 0)
  DampingReference damping_reference = DampingReference::kAbsolute;

  /// Messages read "cantilever_dynamics.stiffness (-0.2 N/m) must be > 0".
  void ValidateOrThrow() const;
};

/// k and f0 from the beam (CalcNormalSpringConstant, CalcFirstResonanceFrequency), k_l from CalcLateralSpringConstant,
/// f_l from the thin-strip torsion formula of the header comment; Q and Q_l are the caller's (they depend on the
/// medium, not the geometry). Validates `beam`.
CantileverDynamicsParams MakeCantileverDynamicsParams(const CantileverBeamParams& beam, double quality_factor,
                                                      double lateral_quality_factor);
/// f_l = (t/(2Lw))·√(G/ρ), Hz: first torsional mode of a thin clamped–free strip (w ≫ t), no tip inertia.
double CalcFirstTorsionalFrequency(const CantileverBeamParams& beam);

/// State of both modes, SI: tip position z (m, upward from the sample surface = gap for a flat sample at 0),
/// its velocity (m/s), the lateral apex position x (m) and velocity (m/s).
struct CantileverState {
  double position = 0.0;
  double velocity = 0.0;
  double lateral_position = 0.0;
  double lateral_velocity = 0.0;
};

/// Base motion and tip forces, SI.
struct CantileverInputs {
  double base_position = 0.0;          ///< z_base, m (the piezo position Z)
  double base_velocity = 0.0;          ///< ż_base, m/s
  double lateral_base_position = 0.0;  ///< x_base, m
  double lateral_base_velocity = 0.0;  ///< ẋ_base, m/s
  double tip_force = 0.0;              ///< F_tip, N (< 0 attractive)
  double lateral_force = 0.0;          ///< F_lateral, N (friction, later)
};

/// d/dt of CantileverState.
struct CantileverDerivatives {
  double position = 0.0;
  double velocity = 0.0;  ///< acceleration, m/s²
  double lateral_position = 0.0;
  double lateral_velocity = 0.0;
};

enum class CantileverDynamicsStatus {
  kOk,
  kNonFinite,  ///< a state or input was NaN/inf; the derivatives are then NaN
};

/// The constant, validated model with the derived mass and damping of each mode.
class CantileverDynamics {
 public:
  /// Validates `params` (throws common::ValidationError).
  explicit CantileverDynamics(const CantileverDynamicsParams& params);

  const CantileverDynamicsParams& params() const { return params_; }
  double stiffness() const { return params_.stiffness; }              ///< k, N/m
  double angular_frequency() const { return omega_; }                 ///< ω0, rad/s
  double effective_mass() const { return mass_; }                     ///< m* = k/ω0², kg
  double damping() const { return damping_; }                         ///< c = m*ω0/Q, N·s/m
  double lateral_stiffness() const { return params_.lateral_stiffness; }
  double lateral_angular_frequency() const { return lateral_omega_; }
  double lateral_effective_mass() const { return lateral_mass_; }
  double lateral_damping() const { return lateral_damping_; }
  /// 1 for DampingReference::kRelativeToBase, 0 for kAbsolute (the ε of the header comment).
  double base_damping_fraction() const { return base_damping_fraction_; }

  /// The time derivatives of both modes. Never throws or allocates.
  CantileverDynamicsStatus CalcTimeDerivatives(const CantileverState& state, const CantileverInputs& inputs,
                                               CantileverDerivatives* derivatives) const noexcept {
    const double dz = state.velocity - base_damping_fraction_ * inputs.base_velocity;
    const double dx = state.lateral_velocity - base_damping_fraction_ * inputs.lateral_base_velocity;
    derivatives->position = state.velocity;
    derivatives->velocity =
        (inputs.tip_force - damping_ * dz - params_.stiffness * (state.position - inputs.base_position)) / mass_;
    derivatives->lateral_position = state.lateral_velocity;
    derivatives->lateral_velocity = (inputs.lateral_force - lateral_damping_ * dx -
                                     params_.lateral_stiffness * (state.lateral_position - inputs.lateral_base_position)) /
                                    lateral_mass_;
    const double sum = derivatives->velocity + derivatives->lateral_velocity + derivatives->position +
                       derivatives->lateral_position;
    return sum - sum == 0.0 ? CantileverDynamicsStatus::kOk : CantileverDynamicsStatus::kNonFinite;
  }

  /// Mechanical energy of both modes, J: ½m*ż² + ½k(z − z_base)² + ½m_l·ẋ² + ½k_l(x − x_base)² (kinetic energy in
  /// the laboratory frame; the tip–sample potential is not included).
  double CalcEnergy(const CantileverState& state, const CantileverInputs& inputs) const noexcept;
  /// Static deflection F/k of the vertical mode, m.
  double CalcStaticDeflection(double tip_force) const noexcept { return tip_force / params_.stiffness; }

 private:
  CantileverDynamicsParams params_;
  double omega_ = 0.0;
  double mass_ = 0.0;
  double damping_ = 0.0;
  double lateral_omega_ = 0.0;
  double lateral_mass_ = 0.0;
  double lateral_damping_ = 0.0;
  double base_damping_fraction_ = 0.0;
};

/// Position (m) and velocity (m/s) of a damped oscillator.
struct OscillatorResponse {
  double position = 0.0;
  double velocity = 0.0;
};

/// Closed-form response of ẍ + 2ζω·ẋ + ω²·(x − u) = 0 for a constant input u (the step level; u = 0 gives the
/// free response) from x(0) = x0, ẋ(0) = v0, at time t ≥ 0:
///   x(t) = u + e^{−ζωt}[(x0 − u)·C(t) + (v0 + ζω(x0 − u))·S(t)],   ẋ(t) = e^{−ζωt}[v0·C(t) − (ω²(x0 − u) + ζω·v0)·S(t)]
/// with C = cos ω_d t, S = sin(ω_d t)/ω_d (ζ < 1, ω_d = ω√(1 − ζ²)); C = 1, S = t (ζ = 1);
/// C = cosh γt, S = sinh(γt)/γ (ζ > 1, γ = ω√(ζ² − 1), evaluated as exponentials without overflow).
/// For the cantilever: ω = ω0, ζ = 1/(2Q), u = z_base + F/k. `natural_frequency` in rad/s (> 0), ζ ≥ 0.
OscillatorResponse CalcDampedOscillatorResponse(double natural_frequency, double damping_ratio, double x0, double v0,
                                                double step_level, double t);

}  // namespace nanoteleop::actuators
