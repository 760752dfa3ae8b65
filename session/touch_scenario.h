#pragma once
/// The reference teleoperated touch (docs/models.md §12 defaults): approach – press – retract with clutch indexing.
///
/// Why indexing: with α_p = 1e-6 in z (1 mm at the hand = 1 nm at the tip) and the soft contact lever
/// (k_c = 0.2 N/m), a pull-off of ~25 nN needs a cantilever deflection of −125 nm, i.e. ~135 nm of retraction
/// from a light press — 135 mm at the hand, twice the ±35 mm z workspace of an Omni-class master. The operator
/// therefore retracts in strokes: clutch open (the slave holds, force feedback off), move the handle back down,
/// clutch closed, retract again (scaling/scaling_map.h re-anchors the offset so the slave continues without a
/// jump).
///
/// Script (handle z in M; the sample surface at slave z = 0 is at handle z = z_start − Z_start/α_p):
///   hold 0.2 s at p_MH = (0, 0, 30 mm) ↔ p_ST = (0, 0, 5 nm) (the anchor);
///   approach to (x_lateral, 0, surface + 2 mm) in 0.8 s (x_lateral = 3 mm ↔ 30 nm lateral: exercises the XY stage);
///   press to the felt force F_press (default 0.2 N) with the felt stiffness α_f·α_p·k_c (= 20 N/m) in 1.5 s,
///   (the tip jumps into contact on the way: the snap), hold 0.5 s;
///   retract to z = +30 mm in 1 s; then `retract_strokes` times: clutch open, down to −30 mm (1 s), hold 0.3 s,
///   clutch closed, retract to +30 mm (`stroke_duration_s`), hold 0.2 s. The pull-off happens during the strokes.
/// Everything else is the §12 default: force-reflecting servo with b_v = 0.5 N·s/m, HapticDevice3 (0.1 kg,
/// 0.5 N·s/m, 3 N peak by norm), operator (0.1 kg, 2 N·s/m, 300 N/m), α_p = (1e-5, 1e-5, 1e-6), α_f = 1e8,
/// DMT-M Si/SiO₂ (A = 6.5e-20 J, R = 20 nm, E* = 52 GPa, a0 = 0.165 nm) + capillary at RH 40 %, 1 kHz, quasi-static
/// slave, 16-bit optical-lever sensor (noise off unless asked).
///
/// The script alone is MakeTouchScript (its inputs explicit): the teleoperation experiment builds it from scenario
/// keys (assembly/teleoperation_setup.h); MakeTouchSessionParams, with its own defaults, serves the tests and
/// benchmarks of this module.

#include <vector>

#include "session/session.h"

namespace nanoteleop::session {

/// The inputs of the touch script (see the file comment), SI. The layout constants (start at handle z = 30 mm,
/// strokes between ±30 mm, approach to 2 mm above the surface, the hold and ramp durations) are the script's own.
struct TouchScriptParams {
  double initial_stage_height = 0.0;  ///< m, stage Z above the surface at the anchor (SessionParams::initial_p_ST.z)
  double position_scale_z = 0.0;      ///< α_p along z, slave m per master m
  double felt_stiffness = 0.0;        ///< α_f·α_p·k_c along z, N/m at the hand (the press target's slope)
  double press_force = 0.0;           ///< felt press force at the hand, N
  double press_hold = 0.0;            ///< hold after the press, s
  double lateral_offset = 0.0;        ///< handle x travel of the approach, m
  int retract_strokes = 0;            ///< clutch-indexed retraction strokes from −30 mm to +30 mm
  double stroke_duration = 0.0;       ///< duration of one stroke's retraction, s

  void ValidateOrThrow() const;
};

/// The operator's intention and the clutch intervals of its strokes.
struct TouchScript {
  teleop::IntentionScript intention{Eigen::Vector3d::Zero()};
  std::vector<ClutchInterval> clutch;
};

/// The touch script of `params` (validated here; throws common::ValidationError naming the field).
TouchScript MakeTouchScript(const TouchScriptParams& params);

struct TouchScenarioOptions {
  double loop_rate_hz = 1000.0;
  simulation::SlaveModelKind slave_model = simulation::SlaveModelKind::kQuasiStatic;
  double press_force_N = 0.2;         ///< felt press force at the hand, N
  double press_hold_s = 0.5;          ///< hold after the press, s
  double cantilever_stiffness = 0.2;  ///< k_c, N/m (the sensor is calibrated with the same value)
  double lateral_offset_m = 3e-3;     ///< handle x travel of the approach, m
  int retract_strokes = 3;            ///< clutch-indexed retraction strokes of 60 mm
  double stroke_duration_s = 2.5;     ///< s
  bool capillary = true;              ///< capillary neck (RH 40 %) on
  std::uint64_t seed = 1;
  /// α_p and α_f (§12: α_p = (1e-5, 1e-5, 1e-6), α_f = 1e8). The script is laid out in handle coordinates from
  /// them: the surface is at handle z = 30 mm − 5 nm/α_p,z and the press target uses the felt stiffness α_f·α_p·k_c.
  scaling::ScaleFactors scale_factors{};
};

/// DMT-M tip–sample params of §12 (F_vdW saturated at a0 + Hertz), with or without the capillary term.
contact::TipSampleContactParams MakeReferenceTipSample(bool capillary);

/// The full session (see the file comment).
SessionParams MakeTouchSessionParams(const TouchScenarioOptions& options = {});

}  // namespace nanoteleop::session
