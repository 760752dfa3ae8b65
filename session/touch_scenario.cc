#include "session/touch_scenario.h"

#include <utility>

#include "common/validation.h"

namespace nanoteleop::session {

contact::TipSampleContactParams MakeReferenceTipSample(bool capillary) {
  contact::TipSampleContactParams p;
  p.interaction.van_der_waals.hamaker_constant = 6.5e-20;
  p.interaction.SetTipRadius(20e-9);
  p.interaction.SetContactDistance(0.165e-9);
  p.interaction.capillary_enabled = capillary;
  p.contact.model = contact::ContactModel::kHertz;  // F_vdW(a0) + Hertz = DMT-M
  p.contact.reduced_modulus = 52e9;
  p.contact.effective_radius = 20e-9;
  return p;
}

void TouchScriptParams::ValidateOrThrow() const {
  const common::Validator v("touch_script");
  v.Positive("initial_stage_height", initial_stage_height, "m");
  v.Positive("position_scale_z", position_scale_z, "");
  v.Positive("felt_stiffness", felt_stiffness, "N/m");
  v.Positive("press_force", press_force, "N");
  v.Positive("press_hold", press_hold, "s");
  v.Finite("lateral_offset", lateral_offset, "m");
  v.Require(retract_strokes >= 0, "retract_strokes", retract_strokes, "", ">= 0");
  v.Positive("stroke_duration", stroke_duration, "s");
}

TouchScript MakeTouchScript(const TouchScriptParams& params) {
  params.ValidateOrThrow();
  constexpr double kStart_m = 0.030;            // handle z of the anchor and of every stroke's end
  constexpr double kStrokeBottom_m = -0.030;    // handle z where a stroke starts (clutch open)
  constexpr double kApproachAbove_m = 2e-3;     // handle height above the surface where the press starts
  const double z_surface = kStart_m - params.initial_stage_height / params.position_scale_z;
  const double x = params.lateral_offset;
  TouchScript touch;
  teleop::IntentionScript& script = touch.intention;
  script = teleop::IntentionScript(Eigen::Vector3d(0.0, 0.0, kStart_m));
  script.Hold(0.2);
  script.Approach(Eigen::Vector3d(x, 0.0, z_surface + kApproachAbove_m), 0.8);
  script.Press(Eigen::Vector3d(x, 0.0, z_surface), params.press_force, params.felt_stiffness, 1.5);
  script.Hold(params.press_hold);
  script.Retract(Eigen::Vector3d(x, 0.0, kStart_m), 1.0);
  for (int i = 0; i < params.retract_strokes; ++i) {
    const double open = script.duration();
    script.Approach(Eigen::Vector3d(x, 0.0, kStrokeBottom_m), 1.0);
    script.Hold(0.3);
    touch.clutch.push_back(ClutchInterval{open, script.duration()});
    script.Retract(Eigen::Vector3d(x, 0.0, kStart_m), params.stroke_duration);
    script.Hold(0.2);
  }
  return touch;
}

SessionParams MakeTouchSessionParams(const TouchScenarioOptions& o) {
  SessionParams p;
  p.loop_rate_hz = o.loop_rate_hz;
  p.seed = o.seed;
  p.scaling.scale_factors = o.scale_factors;

  // Slave (docs/models.md §12): contact lever 0.2 N/m, 13 kHz, Q 50; Z stage 2 kHz (dynamic model), XY 500 Hz
  // second order.
  p.slave.model = o.slave_model;
  p.slave.slave.tip_sample = MakeReferenceTipSample(o.capillary);
  p.slave.slave.cantilever.stiffness = o.cantilever_stiffness;
  p.slave.slave.cantilever.resonance_frequency = 13e3;
  p.slave.slave.cantilever.quality_factor = 50.0;
  p.slave.sensor.normal_spring_constant = o.cantilever_stiffness;

  TouchScriptParams script;
  script.initial_stage_height = p.initial_p_ST.z();
  script.position_scale_z = p.scaling.scale_factors.slave_meters_per_master_meter.z();
  script.felt_stiffness = p.scaling.scale_factors.ImpedanceScale().z() * p.slave.slave.cantilever.stiffness;
  script.press_force = o.press_force_N;
  script.press_hold = o.press_hold_s;
  script.lateral_offset = o.lateral_offset_m;
  script.retract_strokes = o.retract_strokes;
  script.stroke_duration = o.stroke_duration_s;
  TouchScript touch = MakeTouchScript(script);
  p.intention = std::move(touch.intention);
  p.master.clutch = std::move(touch.clutch);

  p.controller.kind = teleop::ControllerKind::kForceReflecting;
  p.controller.force_reflecting.virtual_damping = Eigen::Vector3d::Constant(0.5);
  return p;
}

}  // namespace nanoteleop::session
