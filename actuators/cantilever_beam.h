#pragma once
/// Rectangular AFM cantilever as an Euler–Bernoulli clamped–free beam, and its thermal noise [docs/models.md §7].
///
/// Geometry: length L, width w, thickness t (m); Young's modulus E (Pa), Poisson ratio ν, density ρ (kg/m³);
/// tip height above the beam's lower face (m); tip mass M (kg, at the free end, point mass).
///   normal spring constant      k   = E·w·t³/(4L³)                               N/m  (end load)
///   flexural modes              f_n = (β_nL)²/(2π)·(t/L²)·√(E/(12ρ))               Hz
///                               clamped–free with tip mass ratio r = M/(ρLwt):
///                               1 + cos x·cosh x + r·x·(cos x·sinh x − sin x·cosh x) = 0,  x = β_nL
///                               (r = 0: 1.8751, 4.6941, 7.8548, 10.9955, …; then f_1 = 0.1615·(t/L²)·√(E/ρ))
///   effective mass              m*  = k/ω_1² (= 3/(β_1L)⁴·m_c = 0.2427·m_c for the plain beam). With a tip
///                               mass from the exact frequency equation: m* ≈ 0.2427·m_c + 0.9707·M for
///                               M ≪ m_c (not + M: static and modal tip stiffness differ by 12/(β_1L)⁴),
///                               and m* → M + (33/140)·m_c for M ≫ m_c
///   torsional stiffness         k_φ = G·w·t³/(3L),  G = E/(2(1 + ν))              N·m/rad  (valid w ≫ t)
///   lateral force constant      k_lat = k_φ/h²,  h = tip_height + t/2             N/m  (at the tip apex)
///   in-plane bending            k_y = E·t·w³/(4L³)                                N/m
/// Thermal [Hutter & Bechhoefer, RSI 64, 1868 (1993); Butt & Jaschke, Nanotechnology 6, 1 (1995)]:
///   rms deflection √(k_BT/k), rms force √(k_BT·k); calibration k = χ·k_BT/⟨z²⟩ with χ = 1 (true end deflection,
///   all modes), 0.971 (first mode only), 0.817 (first mode, optical-beam-deflection signal statically
///   calibrated); low-frequency force-noise density S_F^{1/2} = √(4k_BT·k/(ω0·Q)) (N/√Hz).
/// Sign: deflection δ = z_tip − z_base (docs/conventions.md); stiffnesses are positive.
/// Validity: slender beam (L ≫ w ≫ t), small deflection, tip at the free end, no rotary inertia of the tip.

namespace nanoteleop::actuators {

struct CantileverBeamParams {
  double length = 450e-6;      ///< L, m (> 0).
  double width = 50e-6;        ///< w, m (> 0).
  double thickness = 2e-6;     ///< t, m (> 0).
  double youngs_modulus = 169e9;  ///< E, Pa (> 0). Si ⟨110⟩.
  double poisson_ratio = 0.3;  ///< ν, in (−1, 0.5]. 0.3 gives G = 65 GPa, the reference scenario (docs/models.md §12).
  double density = 2330.0;     ///< ρ, kg/m³ (> 0).
  double tip_height = 15e-6;   ///< m (>= 0), apex to the beam's lower face.
  double tip_mass = 0.0;       ///< M, kg (>= 0).

  /// Messages read "cantilever.length (-450 µm) must be > 0".
  void ValidateOrThrow() const;
};

/// Beam mass m_c = ρ·L·w·t, kg.
double CalcBeamMass(const CantileverBeamParams& params);
/// Normal spring constant k = E·w·t³/(4L³), N/m.
double CalcNormalSpringConstant(const CantileverBeamParams& params);
/// Shear modulus G = E/(2(1 + ν)), Pa.
double CalcShearModulus(const CantileverBeamParams& params);

/// x = β_nL of flexural mode `mode` (1-based, <= 50) of a clamped–free beam with tip mass ratio r = M/m_c >= 0.
double CalcFlexuralEigenvalue(int mode, double tip_mass_ratio = 0.0);
/// Frequency of flexural mode `mode` (1-based), Hz, including the tip mass.
double CalcFlexuralModeFrequency(const CantileverBeamParams& params, int mode);
/// f_1, Hz (= 0.1615·(t/L²)·√(E/ρ) without tip mass).
double CalcFirstResonanceFrequency(const CantileverBeamParams& params);
/// m* = k/ω_1², kg: the mass of the point-mass model that reproduces k and f_1.
double CalcEffectiveMass(const CantileverBeamParams& params);

/// k_φ = G·w·t³/(3L), N·m/rad.
double CalcTorsionalStiffness(const CantileverBeamParams& params);
/// k_lat = k_φ/h², h = tip_height + t/2, N/m.
double CalcLateralSpringConstant(const CantileverBeamParams& params);
/// k_y = E·t·w³/(4L³), N/m.
double CalcInPlaneSpringConstant(const CantileverBeamParams& params);

/// χ of the thermal calibration k = χ·k_BT/⟨z²⟩.
inline constexpr double kAllModesEquipartitionFactor = 1.0;
inline constexpr double kFirstModeEquipartitionFactor = 0.971;
inline constexpr double kObdFirstModeEquipartitionFactor = 0.817;

/// √(k_BT/k), m, for k (N/m) and temperature (K).
double CalcThermalRmsDeflection(double spring_constant, double temperature);
/// √(k_BT·k), N.
double CalcThermalRmsForce(double spring_constant, double temperature);
/// √(4k_BT·k/(ω0·Q)), N/√Hz, with ω0 = 2π·resonance_frequency (Hz) and quality factor Q.
double CalcThermalForceNoiseDensity(double spring_constant, double resonance_frequency, double quality_factor,
                                    double temperature);
/// k = χ·k_BT/⟨z²⟩, N/m, from a measured mean-square deflection (m²) and the factor χ of the method.
double CalcThermalSpringConstant(double mean_square_deflection, double temperature, double equipartition_factor);

}  // namespace nanoteleop::actuators
