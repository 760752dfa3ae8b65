#pragma once
/// The parameters of one session (session/session.h), SI, validated once by Session's constructor
/// (`SessionParams::ValidateOrThrow`, common::ValidationError naming the field): the loop, the operator's intention,
/// the master side (session/master_side.h), the scaling, the controller and passivity layer, the link and the slave
/// side (session/slave_side.h).

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "actuators/cantilever_sensor.h"
#include "actuators/piezo_dynamics.h"
#include "common/random.h"
#include "contact/particle_pushing.h"
#include "scaling/scaling_map.h"
#include "simulation/slave_model.h"
#include "teleop/controller.h"
#include "teleop/human_operator.h"
#include "teleop/intention.h"
#include "teleop/link_emulator.h"
#include "teleop/link_watchdog.h"
#include "teleop/local_force_model.h"
#include "teleop/master_control.h"
#include "teleop/master_device.h"
#include "teleop/master_safety.h"
#include "teleop/passivity.h"
#include "teleop/thermal_force_limit.h"
#include "teleop/transport.h"
#include "teleop/slave_safety.h"
#include "teleop/two_port_passivity.h"
#include "teleop/virtual_fixture.h"
#include "teleop/wave_variables.h"

namespace nanoteleop::session {

enum class LateralStageModel { kIdeal, kSecondOrder };

/// A time interval [open_s, close_s) during which the clutch is open (indexing: the slave holds).
struct ClutchInterval {
  double open_s = 0.0;   ///< s
  double close_s = 0.0;  ///< s, > open_s
};

struct MasterSideParams {
  /// The simulated device: HapticDevice3Params (the default: m, b, F_c, F_max, encoder, workspace = end stops) or
  /// PhantomDeviceParams. Not used by a session given its device (Session's second constructor).
  teleop::SimulatedMasterDeviceParams device{};
  teleop::HumanOperatorParams human{};    ///< §12 operator (m_a 0.1 kg, b_a 2 N·s/m, k_a 300 N/m)
  bool lump_arm_mass = true;              ///< integrate m_m + m_a and apply F_h without the arm inertia
  /// The warm-motor force limit of the simulated device (teleop/thermal_force_limit.h); nullopt = none.
  std::optional<teleop::ThermalForceLimitParams> thermal_limit;
  bool handle_force_sensor = false;       ///< MasterMeasurement::has_handle_force (four-channel C3)
  /// How the device renders the force to be felt (teleop/master_control.h, docs/models.md §10.1): open-loop
  /// impedance (f_A = f_D, the default), closed-loop impedance or admittance; the closed-loop modes need
  /// handle_force_sensor. sample_period_s is the session's loop period (overridden).
  teleop::MasterControlParams control{};
  std::vector<ClutchInterval> clutch;     ///< sorted, non-overlapping
  /// Path-guidance virtual fixture in S, rendered while engaged and added after the passivity controller.
  bool path_fixture_enabled = false;
  teleop::PathGuidanceFixture path_fixture{};
  /// Replay input: the operator's drive force of every tick (N, in M) as a previous run logged it
  /// (SessionSample::f_operator_drive). Empty = the operator model produces it. When given, the operator model is
  /// bypassed: tick n applies entry n to the device (F_h = drive − m_a·a_MH when the arm mass is lumped, as the
  /// model computes it), so a replay with the same scenario reproduces the logged run bit for bit. The session
  /// then lasts at most this many ticks.
  std::vector<Eigen::Vector3d> recorded_operator_drive_force;
};

/// The optional lateral particle plant of the slave side (contact/particle_pushing.h).
struct ParticlePlantParams {
  bool enabled = false;
  contact::ParticlePushingParams model{};                  ///< validated when enabled
  Eigen::Vector2d initial_p_PS = Eigen::Vector2d::Zero();  ///< particle centre at t = 0, m (S, sample plane)
};

/// The force-driven stage of session/slave_side.h (the slave-side law of docs/models.md §9.3(b)–(d)): the piezo
/// stage under force control, with the cantilever deflection as its force sensor, realises the admittance
/// Z_s = m_s·s + b_s driven by the slave actuator force F_sa = f_ff + K_s·(p_ref − p_ST) + B_s·(v_ref − v_ST) plus
/// the sensed tip force; the servo C_s = B_s + K_s/s runs on the slave at its sub-step rate on the reference and
/// feed-forward the master sends (an impedance command). Used iff `enabled` (the assembly sets it, and the gains,
/// for the laws that command the slave's force: position_position, four_channel, virtual_coupling); off, the stage
/// is a position source and nothing below is read.
struct ForceControlParams {
  bool enabled = false;
  double damping = 1e-3;         ///< b_s, N·s/m, > 0
  double bandwidth_hz = 1000.0;  ///< f_s = b_s/(2π·m_s), Hz, > 0 (the stage's mechanical corner)
  double max_force = 1e-6;       ///< per-axis clamp of F_sa, N, > 0
  Eigen::Vector3d servo_stiffness = Eigen::Vector3d::Constant(2.0);   ///< K_s, N/m, > 0
  Eigen::Vector3d servo_damping = Eigen::Vector3d::Constant(2e-5);    ///< B_s, N·s/m, >= 0
  /// f_o of the stage's disturbance observer (session/slave_side.h step 2b), Hz, >= 0; 0 = off (four_channel with
  /// acceleration_estimate = observer sets it).
  double observer_bandwidth_hz = 0.0;
};

struct SlaveSideParams {
  simulation::SlaveModelKind model = simulation::SlaveModelKind::kQuasiStatic;
  simulation::SlaveParams slave{};                 ///< tip–sample, cantilever, Z piezo (dynamic model)
  simulation::DynamicSlaveOptions dynamic_options{};
  int substeps = 1;                                ///< N slave sub-steps per control tick, in [1, 1000]
  LateralStageModel lateral_stage = LateralStageModel::kSecondOrder;
  actuators::SecondOrderParams lateral_dynamics{500.0, 0.7};  ///< X, Y closed-loop stage (§12)
  double surface_z_S = 0.0;                        ///< m, sample surface height in S
  bool use_force_sensor = true;                    ///< false: ideal k_c·δ read-out
  actuators::CantileverSensorParams sensor{};      ///< normal_spring_constant should equal k_c (calibration)
  bool sensor_noise = false;                       ///< false: noiseless transfer (σ ignored)
  ParticlePlantParams particle{};                  ///< lateral particle plant (default off)
  ForceControlParams force_control{};              ///< force-driven stage (default off: position source)
};

/// The local force model option (docs/models.md §10.7; teleop/local_force_model.h), used iff
/// SessionParams::force_feedback = kLocalModel: the slave side refits the model every tick from its sensed force and
/// stage position and publishes it every loop_rate_hz/rate_hz ticks; the master side renders it every tick.
struct LocalModelParams {
  double rate_hz = 0.0;              ///< publication rate, Hz; 0 = the loop rate; else in (0, loop_rate_hz], dividing it
  double time_constant_s = 20e-3;    ///< τ of the fit's exponential forgetting, s, > 0
  double min_position_spread_m = 1e-11;  ///< spread of p below which an axis holds G, m, > 0
};

/// The safety logic of docs/safety.md: a link watchdog on each side (teleop/link_watchdog.h), the master's safety
/// gate (teleop/master_safety.h) and the slave's safe hold (teleop/slave_safety.h). Off by default, and then nothing
/// below is read and the session computes exactly what it computes without it.
struct SafetyParams {
  bool enabled = false;
  int watchdog_periods = 10;          ///< N of both watchdogs, >= 1; the peer's period is 1/loop_rate_hz
  double retract_distance = 200e-9;   ///< D of the slave's retraction, m, > 0
  double retract_speed = 1e-6;        ///< v_r of its ramp, m/s, > 0
  double rejoin_force = 0.05;         ///< |f| threshold at the handle while rejoining, N, > 0
  double rejoin_quiet_time = 0.2;     ///< how long |f| must stay below it, s, >= 0
  /// Times (s, ascending, >= 0) at which the scripted operator presses re-enable: the master tick whose start is at
  /// or after each time presses once (MasterSide::RequestReEnable does the same from outside).
  std::vector<double> re_enable_at;
  /// Times (s, ascending, >= 0) at which the scripted operator presses the emergency stop: the master tick whose
  /// start is at or after each time presses once (MasterSide::EmergencyStop does the same from outside; a live
  /// session records its operator's presses here, so `replay` repeats them).
  std::vector<double> emergency_stop_at;
  /// The id both sides of this process stamp on their messages (MasterCommand/SlaveFeedback::incarnation); a
  /// process that starts again must draw another, so its peer's watchdog sees the restart.
  std::uint64_t incarnation = 1;
};

/// Everything of one session, SI. Validated by Session's constructor (ValidateOrThrow).
struct SessionParams {
  double loop_rate_hz = 1000.0;  ///< control loop rate, Hz, in (0, 10 kHz]
  double duration_s = 0.0;       ///< s, >= 0; 0: the intention script's duration
  std::uint64_t seed = 1;        ///< the one scenario seed

  /// Where the operator wants the handle (m, in M). Its start is the initial handle position.
  teleop::IntentionScript intention{Eigen::Vector3d::Zero()};
  MasterSideParams master{};

  /// α_p, α_f, master and slave workspaces, force shaping. The controller's and the passivity controller's scale
  /// factors, the anchor offset and their sample periods are set from here and from loop_rate_hz.
  scaling::ScalingMapParams scaling{};
  /// Initial slave stage position p_ST (m, in S) onto which the initial handle position is anchored.
  Eigen::Vector3d initial_p_ST{0.0, 0.0, 5e-9};

  teleop::ControllerConfig controller{};  ///< kind + per-law params (§12: force-reflecting, b_v)
  /// The passivity layer (docs/models.md §10.6): observer only (the default), the one-port PC, the two-port TDPA
  /// on the delayed channel or scaled wave variables (force_reflecting only). The one-port observer always runs.
  teleop::PassivityMethod passivity_method = teleop::PassivityMethod::kObserver;
  teleop::PassivityParams passivity{};    ///< max_damping, min_velocity of one_port and two_port (scales/ΔT overridden)
  double passivity_tolerance_J = 1e-6;    ///< ε of "passive = min E_obs ≥ −ε", J (>= 0)
  /// Wave impedance b of kWaveVariables, N·s/m at master scale (> 0).
  double wave_impedance = 1.0;
  /// What the controller reads as the tip force (session/master_side.h step 4): the received measurement (the
  /// default) or the slave's local force model at the commanded position (docs/models.md §10.7).
  teleop::ForceFeedbackSource force_feedback = teleop::ForceFeedbackSource::kMeasured;
  LocalModelParams local_model{};         ///< read iff force_feedback = kLocalModel

  /// The link emulator per direction (teleop/link_emulator.h, docs/models.md §10.5): delay, jitter, loss, bursts,
  /// reordering, duplicates, outages, in the session's simulated time. The defaults are a perfect link. The seeds
  /// of `link` are ignored: each direction draws from MakeSessionStream(link_seed or else seed, "transport.command"
  /// / "transport.feedback").
  teleop::LinkParams link{};
  /// The seed of the link's delivery schedule; nullopt = `seed` (so link_seed = seed changes nothing).
  std::optional<std::uint64_t> link_seed;
  SlaveSideParams slave{};
  SafetyParams safety{};  ///< docs/safety.md (default off)

  void ValidateOrThrow() const;
};

/// The watchdog of either side with `params.safety` on: the loop period and safety.watchdog_periods.
teleop::LinkWatchdogParams MakeSessionWatchdogParams(const SessionParams& params);
/// The master's safety gate: the loop period, safety.rejoin_force and safety.rejoin_quiet_time.
teleop::MasterSafetyParams MakeSessionMasterSafetyParams(const SessionParams& params);
/// The slave's safe hold: the loop period, safety.retract_distance and safety.retract_speed.
teleop::SlaveSafetyParams MakeSessionSlaveSafetyParams(const SessionParams& params);

/// The passivity layer the master side runs: `params.passivity` with the session's scale factors, the loop period as
/// ΔT and its controller on iff `params.passivity_method` is kOnePort.
teleop::PassivityParams MakeSessionPassivityParams(const SessionParams& params);

/// The two-port passivity controller of both sides (kTwoPort): the session's scale factors, the loop period as ΔT
/// and max_damping, min_velocity of `params.passivity`.
teleop::TwoPortPassivityParams MakeSessionTwoPortParams(const SessionParams& params);
/// The estimator the slave side runs with the local model on: update period 1/loop_rate_hz, `params.local_model`'s
/// forgetting and spread, and the gradient bound of the lever in series with the sensed force (teleop/
/// local_force_model.h "Bound"): z the cantilever's k_c (slave.slave.cantilever.stiffness), N/m; x and y 0, an
/// offset only — the lateral tip force is not sensed through a lever here (x not at all, y's torsion reads no
/// friction model, the particle's push reaction is sent ideally), so no series stiffness bounds its gradient.
teleop::LocalForceModelParams MakeSessionLocalModelParams(const SessionParams& params);

/// Slave ticks per published local model: loop_rate_hz/local_model.rate_hz (1 for rate_hz = 0), rounded.
int LocalModelPublishDivider(const SessionParams& params) noexcept;

/// The wave variables of both sides (kWaveVariables): the session's scale factors and `params.wave_impedance`.
teleop::WaveVariableParams MakeSessionWaveParams(const SessionParams& params);

/// The seeded substream generator of a named noise source: RandomGenerator(seed).Split(StreamId(name)).
common::RandomGenerator MakeSessionStream(std::uint64_t seed, std::string_view name) noexcept;

}  // namespace nanoteleop::session
