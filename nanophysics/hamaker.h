#pragma once
/// Hamaker constants: combining rules, the Tabor–Winterton (Lifshitz) estimate, the adhesion energies consistent
/// with a Hamaker constant and a contact cutoff, and two inversions used in experiments (jump-in, gravity
/// crossover). These are configuration-time helpers on double: they validate their arguments and throw
/// common::ValidationError (never call them per tick).
///
/// Equations [docs/models.md §1, §2.1, §8]:
///   A12  ≈ √(A11·A22)                                         (Berthelot / geometric mixing; bodies in vacuum)
///   A132 ≈ (√A11 − √A33)(√A22 − √A33)                        (bodies 1, 2 across medium 3; sign-correct:
///                                                              negative, i.e. repulsive, when A33 lies between)
///   A131 ≈ (√A11 − √A33)² ≥ 0                                 (identical bodies across a medium)
///   Tabor–Winterton (Israelachvili eq. 13.16, identical media 1 across medium 3):
///     A ≈ (3/4)k_BT·((ε1−ε3)/(ε1+ε3))² + (3hν_e/(16√2))·(n1²−n3²)²/(n1²+n3²)^{3/2},  ν_e ≈ 3e15 1/s
///   work of adhesion W = A/(12π·D0²) (J/m²);  surface energy γ = W/2 = A/(24π·D0²) (J/m²)
///   jump-in gap of a sphere–plane vdW tip on a lever k: d_jtc = (AR/(3k))^{1/3}, deflection δ_jtc = −d_jtc/2,
///     hence A = 24·k·|δ_jtc|³/R (Das et al. 2007 method; V22)
///   gravity–vdW crossover radius of a sphere on a plane, AR/(6z0²) = (4/3)πR³ρg:  R = √(A/(8π·z0²·ρ·g)) (V19)
///
/// Units: A in J, D0/z0/R/d/δ in m, k in N/m, ρ in kg/m³, g in m/s², T in K, ν_e in 1/s, ε and n dimensionless.
/// Sign convention: a positive Hamaker constant means attraction (F < 0) in every force law of van_der_waals.h.
/// Validity: combining rules are approximate (±30 %; Tolias 2020 finds the geometric rule accurate for metals in
/// vacuum and water). Tabor–Winterton assumes a single UV absorption frequency, ε3 and n3 of the medium.
/// References: Israelachvili, Intermolecular and Surface Forces, 3rd ed., §13.3–13.6; Walstra (Berthelot form);
/// Das et al., Nanotechnology 18, 035501 (2007); docs/models.md §1, §2.1, §8, §11.

#include "common/physical_constants.h"

namespace nanoteleop::nanophysics {

/// A12 ≈ √(A11·A22), J. A11, A22 ≥ 0 (self-interaction constants across vacuum).
double CalcCombinedHamakerConstant(double a11, double a22);

/// A132 ≈ (√A11 − √A33)(√A22 − √A33), J (bodies 1 and 2 across medium 3). All inputs ≥ 0; the result may be < 0.
double CalcHamakerAcrossMedium(double a11, double a22, double a33);

/// A131 ≈ (√A11 − √A33)², J (two bodies of material 1 across medium 3). Always ≥ 0.
double CalcSymmetricHamakerAcrossMedium(double a11, double a33);

/// Inputs of the Tabor–Winterton estimate (Israelachvili eq. 13.16) for identical media 1 across medium 3.
struct TaborWintertonParams {
  double dielectric_constant_body = 2.0;    ///< ε1 (static), dimensionless (hydrocarbon ≈ 2)
  double dielectric_constant_medium = 1.0;  ///< ε3 (static), dimensionless (vacuum/air = 1)
  double refractive_index_body = 1.41;      ///< n1 (visible), dimensionless
  double refractive_index_medium = 1.0;     ///< n3 (visible), dimensionless
  double temperature = common::kRoomTemperature;  ///< T, K
  double absorption_frequency = 3e15;       ///< ν_e, main UV absorption frequency, 1/s

  /// Throws common::ValidationError with struct name "tabor_winterton".
  void ValidateOrThrow() const;
};

/// The Tabor–Winterton Hamaker constant A131, J. Validates `params`.
double CalcTaborWintertonHamaker(const TaborWintertonParams& params);

/// W = A/(12π·D0²), J/m² (two flat surfaces brought from ∞ to the cutoff D0). D0 default 0.165 nm.
double CalcWorkOfAdhesion(double hamaker_constant,
                          double contact_distance = common::kUniversalContactSeparation);

/// γ = A/(24π·D0²), J/m² (dispersive surface energy of a material whose self Hamaker constant is A).
double CalcSurfaceEnergyFromHamaker(double hamaker_constant,
                                    double contact_distance = common::kUniversalContactSeparation);

/// Jump-to-contact gap d_jtc = (AR/(3k))^{1/3}, m, of a sphere–plane vdW tip on a lever of stiffness k (A > 0).
double CalcJumpToContactGap(double hamaker_constant, double tip_radius, double lever_stiffness);

/// A = 24·k·|δ_jtc|³/R, J, from the cantilever deflection at jump-in (either sign of δ accepted).
double CalcHamakerFromJumpInDeflection(double lever_stiffness, double jump_in_deflection, double tip_radius);

/// R at which the sphere–plane vdW pull-off AR/(6z0²) equals the weight (4/3)πR³ρg: R = √(A/(8π·z0²·ρ·g)), m.
double CalcGravityVanDerWaalsCrossoverRadius(double hamaker_constant, double cutoff_distance, double density,
                                             double gravity = common::kStandardGravity);

}  // namespace nanoteleop::nanophysics
