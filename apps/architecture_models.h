#pragma once
/// Scenario → two-port models of the four scaled bilateral controllers (teleop/analysis.h, models.md §9.3) and the
/// stability bounds evaluated on them (§9.4, §10.2). Shared by `nanoteleop analyze` (docs/analyze.md) and the
/// stability_map experiment (runner/stability_map.h).
///
/// Keys used: controller.architecture and its gains (controller.*), master.mass, master.damping, operator.mass,
/// operator.damping, operator.stiffness, loop.rate, controller.force_filter_cutoff, piezo.z.ideal,
/// piezo.z.natural_frequency, analysis.contact_load.
///
/// Environment (models.md §9.2): the hand feels the cantilever in series with the contact,
///     k_e = k_c·k_n/(k_c + k_n)  (N/m);  felt stiffness K = α_f·α_p·k_e (N/m at the hand),
/// with k_n = dF/dδ of interaction.contact.model at the operating load F = analysis.contact_load on the
/// load-stable branch (contact/contact_stiffness.h: Hertz and DMT 2E*a, JKR and Maugis–Dugdale the slope of their
/// load–indentation curves). The same load for every model: at zero load Hertz has no contact and no stiffness.
/// Bounds on K (N/m), T = 1/loop.rate (s):
///   Colgate–Schenkel: K < 2(b_m − |B|)/T, B = the architecture's rendered damping (V17);
///   coupled stability of scheme (a): −k_h < K < b/τ + b²/m + k_h·b·τ/m with m = m_h + m_m,
///     b = b_h + b_m + the architecture's loop damping, τ = τ_f + T (force filter lag + one tick) (V18).
/// The coupled bound is derived for scheme (a); for the other architectures it is evaluated with their loop damping,
/// as `analyze` reports it. Validity: linear, continuous-time models; saturation, friction and quantisation are not
/// in them.

#include "apps/slave_setup.h"
#include "config/scenario.h"
#include "teleop/analysis.h"

namespace nanoteleop::apps {

struct Architecture {
  teleop::HybridFunction h;
  teleop::PoleCondition poles = teleop::PoleCondition::kAssumed;
  double rendered_damping = 0.0;  ///< digital damping on the master, N·s/m (costs physical damping under C–S)
  double loop_damping = 0.0;      ///< damping the controller adds in the coupled (continuous) model, N·s/m
};

/// The two-port of the scenario's controller.architecture at scale factors α_p, α_f (one axis), with the force
/// filter lag τ_f and the slave position lag τ_p (s).
Architecture MakeArchitecture(const config::Scenario& scenario, double alpha_p, double alpha_f, double force_lag_s,
                              double position_lag_s);

/// τ_f = 1/(2π·controller.force_filter_cutoff), s.
double CalcForceLag(const config::Scenario& scenario);
/// τ_p = 1/(2π·piezo.z.natural_frequency), s; 0 for piezo.z.ideal.
double CalcPositionLag(const config::Scenario& scenario);

struct ContactEnvironment {
  double cantilever_stiffness = 0.0;  ///< k_c, N/m
  double contact_load = 0.0;          ///< F = analysis.contact_load, N
  double contact_radius = 0.0;        ///< a at F, m
  double contact_stiffness = 0.0;     ///< k_n = dF/dδ at F, N/m
  double stiffness = 0.0;             ///< k_e = k_c·k_n/(k_c + k_n), N/m
};
/// The environment of `slave` (built from `scenario`) at analysis.contact_load. Throws config::ScenarioError on
/// analysis.contact_load when the load is at or below the contact model's pull-off force.
ContactEnvironment CalcContactEnvironment(const config::Scenario& scenario, const SlaveSetup& slave);

struct StabilityBounds {
  double colgate_schenkel_max_stiffness = 0.0;  ///< 2(b_m − |B|)/T, N/m
  teleop::StiffnessInterval coupled{};          ///< open interval of felt stiffness, N/m
};
/// The two bounds of the file comment for `architecture` (built from the same scenario).
StabilityBounds CalcStabilityBounds(const config::Scenario& scenario, const Architecture& architecture);

}  // namespace nanoteleop::apps
