#pragma once
/// Nanoscale friction laws [docs/models.md §4].
///
/// Bowden–Tabor, single asperity [Bowden & Tabor 1950; Carpick & Salmeron, Chem. Rev. 97, 1163 (1997)]:
///   F_f = τ·A_c = τ·π·a²           τ interfacial shear strength (Pa), a contact radius (m) from Hertz/DMT/JKR/MD.
/// Amontons–Derjaguin, multi-asperity [Derjaguin 1934]:
///   F_f = μ·(F_N + F_adh)          μ friction coefficient, F_N normal load (N, > 0 compressive),
///                                  F_adh adhesion magnitude (N, >= 0); 0 when F_N + F_adh <= 0 (no contact).
/// Prandtl–Tomlinson stick-slip [Prandtl 1928; Tomlinson 1929; Socoliuc et al. PRL 92, 134301 (2004)]:
///   U(x, X) = −U0·cos(2πx/a) + (k_eff/2)(x − X)²,  η = 4π²U0/(k_eff·a²), stick-slip when η > 1;
///   k_eff from 1/k_eff = 1/k_lat,cantilever + 1/k_tip + 1/(8G*a).
/// Sign: the returned friction forces are magnitudes (>= 0, N); the caller applies them against the sliding
/// velocity. Validity: Bowden–Tabor for a single asperity with constant τ (10 MPa humid … 1 GPa UHV);
/// Amontons–Derjaguin for multi-asperity or as a fallback (μ 0.1–0.6 for Si/SiO₂ in air).

#include "common/physical_constants.h"

namespace nanoteleop::contact {

struct BowdenTaborParams {
  double shear_strength = 100e6;  ///< τ, Pa (> 0). Default 100 MPa (ambient air, docs/models.md §12).
  /// Messages read "bowden_tabor.shear_strength (-100 MPa) must be > 0".
  void ValidateOrThrow() const;
};

struct AmontonsDerjaguinParams {
  double friction_coefficient = 0.3;  ///< μ, dimensionless (>= 0). Default 0.3 (docs/models.md §12).
  /// Messages read "amontons_derjaguin.friction_coefficient (-0.3) must be >= 0".
  void ValidateOrThrow() const;
};

struct PrandtlTomlinsonParams {
  double corrugation_amplitude = 0.3 * common::kElementaryCharge;  ///< U0, J (> 0). Default 0.3 eV.
  double lattice_constant = 0.3e-9;                      ///< a, m (> 0). Default 0.3 nm.
  double effective_lateral_stiffness = 1.0;              ///< k_eff, N/m (> 0).
  /// Messages read "prandtl_tomlinson.lattice_constant (-0.3 nm) must be > 0".
  void ValidateOrThrow() const;
};

/// Bowden–Tabor friction τ·π·a², N, for a contact radius a (m).
template <typename T>
T CalcBowdenTaborFriction(const BowdenTaborParams& params, const T& contact_radius) {
  return params.shear_strength * common::kPi * contact_radius * contact_radius;
}

/// Amontons–Derjaguin friction μ·(F_N + F_adh), N; 0 when F_N + F_adh <= 0.
/// `adhesion_force` is the magnitude of the adhesion (>= 0), e.g. −CalcPullOffForce(contact params).
template <typename T>
T CalcAmontonsDerjaguinFriction(const AmontonsDerjaguinParams& params, const T& normal_load,
                                const T& adhesion_force) {
  const T total = normal_load + adhesion_force;
  if (!(total > 0.0)) return T(0.0);
  return params.friction_coefficient * total;
}

/// Tomlinson parameter η = 4π²U0/(k_eff·a²), dimensionless.
double CalcTomlinsonParameter(const PrandtlTomlinsonParams& params);
/// True when η > 1 (the tip sticks and slips; η < 1 slides smoothly).
bool IsStickSlip(const PrandtlTomlinsonParams& params);
/// Series stiffness 1/k_eff = 1/k_cantilever + 1/k_tip + 1/k_contact, N/m (all inputs > 0, N/m).
double CalcSeriesLateralStiffness(double cantilever_lateral_stiffness, double tip_lateral_stiffness,
                                  double contact_lateral_stiffness);

}  // namespace nanoteleop::contact
