#pragma once
/// Static (quasi-static, linear) geometry of piezo actuators: multilayer stacks and tube scanners
/// [docs/models.md §6; linear constitutive law S = s^E·T + d·E, D = d·T + ε^T·E, IEEE Std 176].
///
/// Stack (n layers in series mechanically, in parallel electrically, field along the poling axis 3):
///   free stroke                 ΔL0 = n·d33·V                                   m
///   stiffness                   k_p = E_p·A/L                                   N/m
///   blocked force               F_b = k_p·ΔL0                                   N
///   stroke against a spring     ΔL  = ΔL0·k_p/(k_p + k_s)                       m   (spring k_s in series, preload-free)
///   extension under a load      ΔL  = ΔL0 − F/k_p                               m   (constant force F, F > 0 compresses;
///                               the stroke relative to the loaded 0 V length stays ΔL0)
/// Tube scanner [C. J. Chen, Appl. Phys. Lett. 60, 132 (1992)], outer electrode split in four quadrants, ±V on
/// opposite quadrants for the lateral motion, V on the whole outer electrode for the axial one:
///   lateral deflection          Δx = 2√2·|d31|·V·L²/(π·D·h)                     m
///   axial extension             ΔL = |d31|·V·L/h                                m
/// Sign convention: d31 of PZT is negative (the tube wall shortens along its axis when the field is along the
/// poling direction). The tube formulas use |d31| and define the positive x and axial directions as the ones the
/// tube moves in for V > 0; a negative V gives the opposite motion. d33 > 0: a stack lengthens for V > 0.
/// Validity: small signal, linear piezoelectricity (field well below the depolarisation field, ~< 1 kV/mm),
/// quasi-static (far below the first resonance), thin-walled tube h ≪ D, no hysteresis or creep
/// (those are in piezo_hysteresis.h and piezo_creep.h). Material constants: manufacturers' data, ±10–20 %.

#include <array>
#include <string_view>

namespace nanoteleop::actuators {

/// Piezoelectric charge constants of one ceramic, in m/V (= C/N).
struct PiezoCeramic {
  std::string_view name;
  double d33;  ///< m/V, > 0.
  double d31;  ///< m/V, < 0 for PZT.
};

/// The ceramics of docs/models.md §6 (Navy types; manufacturers' typical values).
inline constexpr PiezoCeramic kPzt5H{"PZT-5H", 593e-12, -274e-12};
inline constexpr PiezoCeramic kPzt5A{"PZT-5A", 374e-12, -171e-12};
inline constexpr PiezoCeramic kPzt4{"PZT-4", 289e-12, -123e-12};
inline constexpr std::array<PiezoCeramic, 3> kPiezoCeramics{kPzt5H, kPzt5A, kPzt4};

/// Multilayer stack. Defaults [R] are an illustrative 10 × 10 mm², 10 mm long PZT-5H stack of 100 layers
/// (0.1 mm each); E_p ≈ 1/s33^E of PZT-5H (≈ 50 GPa, short-circuit compliance).
struct PiezoStackParams {
  int layer_count = 100;         ///< n, >= 1.
  double d33 = kPzt5H.d33;       ///< m/V, > 0.
  double youngs_modulus = 50e9;  ///< E_p, Pa, > 0.
  double area = 1e-4;            ///< A, m² (cross-section), > 0.
  double length = 10e-3;         ///< L, m (active length), > 0.

  /// Messages read "piezo_stack.layer_count (0) must be >= 1".
  void ValidateOrThrow() const;
};

/// ΔL0 = n·d33·V, m, for voltage V (V).
double CalcStackFreeStroke(const PiezoStackParams& params, double voltage);
/// k_p = E_p·A/L, N/m.
double CalcStackStiffness(const PiezoStackParams& params);
/// F_b = k_p·ΔL0, N: the force that holds the stack at its 0 V length at voltage V.
double CalcStackBlockedForce(const PiezoStackParams& params, double voltage);
/// ΔL0·k_p/(k_p + k_s), m, against an external spring k_s >= 0 (N/m).
double CalcStackStrokeAgainstSpring(const PiezoStackParams& params, double voltage, double spring_stiffness);
/// ΔL0 − F/k_p, m: extension from the unloaded 0 V length under a constant compressive force F (N, > 0 pushes).
double CalcStackExtensionUnderLoad(const PiezoStackParams& params, double voltage, double compressive_force);

/// Tube scanner. Defaults: the docs/models.md §6 example, PZT-5H, L = 25.4 mm (1"), D = 6.35 mm (1/4"),
/// h = 0.508 mm (0.020").
struct PiezoTubeParams {
  double length = 25.4e-3;          ///< L, m, > 0.
  double diameter = 6.35e-3;        ///< D, m, > 0 (mean diameter of the wall).
  double wall_thickness = 0.508e-3; ///< h, m, in (0, D/2).
  double d31 = kPzt5H.d31;          ///< m/V, != 0 (the sign is ignored, see the header comment).

  /// Messages read "piezo_tube.wall_thickness (4 mm) must be < diameter/2 (3.175 mm)".
  void ValidateOrThrow() const;
};

/// Δx = 2√2·|d31|·V·L²/(π·D·h), m, for ±V (V) on opposite quadrants.
double CalcTubeLateralDeflection(const PiezoTubeParams& params, double voltage);
/// ΔL = |d31|·V·L/h, m.
double CalcTubeAxialExtension(const PiezoTubeParams& params, double voltage);

}  // namespace nanoteleop::actuators
