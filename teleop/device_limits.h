#pragma once
/// Published limits of an impedance-type haptic master, as device SDKs report them (maximum force, stiffness and
/// damping that can be rendered at the servo rate, workspace, encoder resolution), plus the bounds that the
/// literature derives from the device's physics.
///
/// Bounds (docs/models.md §9.4, §10.2):
///   sampled-data passivity (Colgate & Schenkel 1997 [L]):  b > K·T/2 + |B|   ⇔  K < 2·(b − |B|)/T
///   with encoder quantisation Δ and Coulomb friction f_c (Abbott & Okamura 2005 [L]):  K ≤ min(2b/T, 2f_c/Δ)
///   b: physical device damping (N·s/m), K, B: rendered stiffness (N/m) and damping (N·s/m), T: loop period (s).
/// Defaults: the docs/models.md §12 master (3 N peak, 0.9 N continuous, 1 kHz) with Phantom-Omni-class values for the
/// rest [L, approximate, §9.2]: ~1 N/mm usable stiffness, 0.055 mm resolution, 160 × 120 × 70 mm workspace;
/// max damping = the §12 physical damping b_m = 0.5 N·s/m (the largest |B| for which K → 0 stays passive).
/// Frame: workspace box of p_MH in the master base frame M (m). Units: SI per field.

#include "scaling/workspace_box.h"

namespace nanoteleop::teleop {

struct HapticDeviceLimits {
  double peak_force = 3.0;            ///< N, short-duration maximum (> 0).
  double continuous_force = 0.9;      ///< N, sustained maximum (> 0, ≤ peak_force).
  double max_stiffness = 1000.0;      ///< N/m, renderable at `loop_rate` (> 0).
  double max_damping = 0.5;           ///< N·s/m, renderable at `loop_rate` (≥ 0).
  double loop_rate = 1000.0;          ///< Hz, servo rate (> 0).
  double encoder_resolution = 55e-6;  ///< m, Cartesian resolution at the handle (> 0).
  scaling::WorkspaceBox workspace{};  ///< m, limits of p_MH in M.

  double time_step() const { return 1.0 / loop_rate; }

  /// Messages read "haptic_device_limits.continuous_force (5 N) must be <= peak_force (3 N)".
  void ValidateOrThrow() const;
};

/// Colgate–Schenkel bound 2·(b − |B|)/T (N/m), ≤ 0 when |B| ≥ b (nothing stiff is passive). noexcept.
double CalcPassiveStiffnessBound(double device_damping, double time_step, double rendered_damping) noexcept;

/// Abbott–Okamura bound min(2b/T, 2f_c/Δ) (N/m); f_c = 0 gives 2b/T (friction term ignored). noexcept.
double CalcQuantizedPassiveStiffnessBound(double device_damping, double time_step, double coulomb_friction,
                                          double encoder_resolution) noexcept;

}  // namespace nanoteleop::teleop
