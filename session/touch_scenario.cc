#include "session/touch_scenario.h"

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

  const double z_start = 0.030;            // handle, m
  const double z_tip_start = 5e-9;         // stage Z above the surface, m
  p.initial_p_ST = Eigen::Vector3d(0.0, 0.0, z_tip_start);
  const double alpha_p_z = p.scaling.scale_factors.slave_meters_per_master_meter.z();
  const double k_felt = p.scaling.scale_factors.ImpedanceScale().z() * p.slave.slave.cantilever.stiffness;
  const double z_surface = z_start - z_tip_start / alpha_p_z;  // handle z where the stage reaches the surface

  const double x = o.lateral_offset_m;
  teleop::IntentionScript script(Eigen::Vector3d(0.0, 0.0, z_start));
  script.Hold(0.2);
  script.Approach(Eigen::Vector3d(x, 0.0, z_surface + 2e-3), 0.8);
  script.Press(Eigen::Vector3d(x, 0.0, z_surface), o.press_force_N, k_felt, 1.5);
  script.Hold(o.press_hold_s);
  script.Retract(Eigen::Vector3d(x, 0.0, 0.030), 1.0);
  double t = script.duration();
  for (int i = 0; i < o.retract_strokes; ++i) {
    const double open = t;
    script.Approach(Eigen::Vector3d(x, 0.0, -0.030), 1.0);
    script.Hold(0.3);
    const double close = script.duration();
    p.master.clutch.push_back(ClutchInterval{open, close});
    script.Retract(Eigen::Vector3d(x, 0.0, 0.030), o.stroke_duration_s);
    script.Hold(0.2);
    t = script.duration();
  }
  p.intention = script;

  p.controller.kind = teleop::ControllerKind::kForceReflecting;
  p.controller.force_reflecting.virtual_damping = Eigen::Vector3d::Constant(0.5);
  return p;
}

}  // namespace nanoteleop::session
