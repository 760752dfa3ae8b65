#pragma once
/// The master side of the session (session/session.h): operator, master device, scaling map, bilateral controller,
/// passivity layer and optional virtual fixture, and the master's end of the transport seam. It talks to the slave
/// only through `teleop::MasterSideTransport` (MasterCommand out, SlaveFeedback in) and to the device only through
/// `teleop::MasterDevice` (teleop/master_device.h), so it drives the simulated Cartesian device, the simulated
/// Phantom or any other device alike.
///
/// Master tick n (time t_n = n·T, T = 1/loop_rate):
///   1. newest SlaveFeedback, if one arrived (else the previous one is reused; stale_ticks counts);
///   2. intention x_intent(t_n); operator force F_h from the hand = handle state at the start of the tick. With
///      `lump_arm_mass` the arm mass m_a is part of the device mass (MakeSessionMasterDevice) and
///      `force_without_inertia` is applied (teleop/human_operator.h), so the coupled hand–device mass is integrated
///      exactly. A replay (MasterSideParams::recorded_operator_drive_force) applies the logged drive force instead;
///   3. measurement (the device's measured p_MH and filtered v_MH, optional handle force sensor F_h);
///   4. ScalingMap: p_ST,c = clamp_S(o_S + α_p∘clamp_M(p_MH)) with the clutch schedule (indexing), and the force
///      shaping f = shape(α_f∘f_T_S) (compression + saturation, scaling/force_shaping.h). The f_T_S shaped is the
///      received one, or with `SessionParams::force_feedback = kLocalModel` the slave's local force model of the
///      newest feedback evaluated at this tick's command, f̂_T_S = f_0 + G∘(p_ST,c − p_0) (docs/models.md §10.7;
///      AFM convention: f > 0 repulsive, z away from the sample, so a contact has G_z < 0 and pressing deeper,
///      p_ST,c below p_0, raises f̂_z). It is rendered every master tick, however old or slow the model: over a
///      delayed link the hand feels the model's stiffness at once, α_f·α_p·|G| at the handle (the
///      Colgate–Schenkel bound of §10.2 applies to it, 2·b_m/T);
///   5. controller (any of the four laws) on the measurement in *controller coordinates*:
///      p̃_MH = p_MH + (o_S − o_0)⊘α_p (o_0 = the anchor offset the controller was built with; the shift follows the
///      clutch re-anchoring, so every law sees a consistent master–slave map) and on the feedback whose f_T_S is
///      replaced by the shaped force f⊘α_f. The slave reference it returns is replaced by the ScalingMap command
///      (clamped, held while the clutch is open). While the clutch is open f_A_M = 0 (force feedback disengaged);
///   6. scaled passivity observer (always) and its controller (passivity_method one_port) on (f_A_M, v_MH, raw
///      received f_T_S, v_ST); with two_port, the master port of the two-port passivity controller
///      (teleop/two_port_passivity.h) on that force and v_MH, against the slave's input energy of the newest
///      feedback taken (step 1; a lost or late feedback adds none), the master's input energy sent in step 8.
///      With wave_variables (teleop/wave_variables.h; force_reflecting only) the force of step 5 is replaced by the
///      wave rendering f_A_M = √(2b)·w_m − b·v_MH of the returning wave of a newer feedback (zero when none arrived
///      this tick), and the forward wave u_m = √(2b)·v_MH − w_m goes out in step 8 (both zero with the clutch open).
///      With the local model on, the observer and the passivity controllers keep the received, measured force (they
///      watch the slave port's energy);
///   7. with `path_fixture_enabled` and the clutch engaged, the PathGuidanceFixture (teleop/virtual_fixture.h,
///      polyline in S) at the commanded tip p_S = α_p∘p_MH + o_S (measured p_MH, v_MH): f_A_M += α_f∘f_S, added
///      after the passivity controller (the observer watches the bilateral channel only; the fixture is a passive
///      spring–damper). Then the device step with F_h and f_A_M (the device saturates it: 3 N peak by default);
///   8. MasterCommand {sequence n, timestamp t_n, p_MH, v_MH, p_ST_command, …, incarnation} sent.
/// Safety (SessionParams::safety.enabled, docs/safety.md; off, none of this runs): in step 1 the feedback watchdog
/// (teleop/link_watchdog.h) takes the feedback that arrived (or a frame noted by NotePeerFrame) and the safety gate
/// (teleop/master_safety.h) is evaluated with it, the newest feedback's kSlaveSafeHold, the operator's re-enable
/// (RequestReEnable, or a scripted safety.re_enable_at time at or before t_n) and emergency stop (EmergencyStop, or
/// a scripted safety.emergency_stop_at time at or before t_n),
/// and the controller's commanded force |f| of the previous tick. Outside kEngaged the clutch is open in step 4
/// and the device's force of step 7 is 0 (from the tick of the trip on); in kRejoining, before step 4, the held
/// command and the offset are re-anchored to the newest feedback's p_ST, o_S = clamp_S(p_ST) − α_p∘clamp_M(p_MH), so
/// the controller of step 5 sees no position error and its |f| is what the quiet-time rule judges, and engaging
/// (the clutch closes on the tick the gate engages, re-anchoring on that held command) moves neither the tip nor
/// the hand. The
/// command of step 8 carries kMasterSafeStop in kSafeStop and kMasterRejoin in kRejoining.
/// Real time: everything is built at construction; `Tick()` is noexcept, never allocates and never throws.

#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "scaling/scaling_map.h"
#include "session/session_params.h"
#include "teleop/controller.h"
#include "teleop/intention.h"
#include "teleop/link_watchdog.h"
#include "teleop/master_device.h"
#include "teleop/master_safety.h"
#include "teleop/messages.h"
#include "teleop/passivity.h"
#include "teleop/transport.h"
#include "teleop/two_port_passivity.h"
#include "teleop/virtual_fixture.h"

namespace nanoteleop::session {

/// The simulated device `params.master.device` describes, at rest at the intention's start, stepping at the loop
/// rate, with the operator's arm mass added to the device mass when `params.master.lump_arm_mass` (step 2 above).
/// Throws common::ValidationError.
std::unique_ptr<teleop::MasterDevice> MakeSessionMasterDevice(const SessionParams& params);

/// Master side: operator + device + controller master half + master transport end.
class MasterSide {
 public:
  /// Builds from validated params (Session validates) around `device` (owned, non-null, at the intention's start).
  /// `transport` must outlive this object.
  MasterSide(const SessionParams& params, std::unique_ptr<teleop::MasterDevice> device,
             teleop::MasterSideTransport* transport, const teleop::SlaveFeedback& initial_feedback);
  ~MasterSide();
  MasterSide(const MasterSide&) = delete;
  MasterSide& operator=(const MasterSide&) = delete;

  /// One master tick at t = sequence·T (see the file comment). noexcept, no allocation.
  void Tick() noexcept;

  // --- safety (docs/safety.md; without SessionParams::safety.enabled these change nothing) ---
  /// The operator pressed re-enable: the next tick's gate sees it (refused while the link is down). noexcept.
  void RequestReEnable() noexcept;
  /// The emergency stop was pressed: the next tick's gate stops and latches until a re-enable. noexcept.
  void EmergencyStop() noexcept;
  /// A live operator (docs/live.md): from the next tick on, the operator model follows `intention` (m, in M) in
  /// place of the script (teleop/intention.h), until the next call. The script still gives the start (the handle's
  /// and the scaling anchor's). Not used by a replay (recorded_operator_drive_force). noexcept.
  void SteerIntention(const teleop::IntentionSample& intention) noexcept;
  /// A live operator's clutch key (indexing, docs/live.md): from the next tick on the clutch is open while `open`
  /// (as in a clutch interval of the schedule: the command holds, no force), and closing re-anchors the scaling map
  /// (scaling/scaling_map.h) so the tip goes on from where it stopped. A live session records the toggles as
  /// scaling.clutch_toggle_at, which replay turns into the same schedule. noexcept.
  void SetClutchOpen(bool open) noexcept;
  /// A frame of the slave peer that did not come through the transport (e.g. a remote slave's tick record): the
  /// next tick's watchdog counts it as an arrival with this sequence and incarnation. noexcept.
  void NotePeerFrame(std::uint64_t sequence, std::uint64_t incarnation) noexcept;
  bool safety_enabled() const noexcept;
  /// The gate's mode and counters after the last tick (kEngaged and zeros with the safety off).
  const teleop::MasterSafetyState& safety_state() const noexcept;
  /// The feedback watchdog after the last tick (kWaitingForPeer and zeros with the safety off).
  const teleop::LinkWatchdogState& watchdog_state() const noexcept;

  // --- what the last tick did (for the sample) ---
  std::uint64_t sequence() const noexcept;
  const Eigen::Vector3d& p_MH() const noexcept;   ///< true handle position after the tick, m
  const Eigen::Vector3d& f_A_M() const noexcept;  ///< applied actuator force, N
  const Eigen::Vector3d& f_human() const noexcept;
  /// The force applied to the device integration this tick (see SessionSample::f_operator_drive), N.
  const Eigen::Vector3d& f_operator_drive() const noexcept;
  const teleop::ControllerOutput& controller_output() const noexcept;
  /// The status of the passivity layer's master side: the two-port PC's with two_port, else the one-port's.
  teleop::PassivityStatus passivity_status() const noexcept;
  const teleop::PassivityState& passivity_state() const noexcept;
  /// The master port's energies (two_port; zero otherwise).
  const teleop::TwoPortState& two_port_state() const noexcept;
  /// The device's status of the last tick.
  const teleop::MasterDeviceStatus& device_status() const noexcept;
  bool clutch_engaged() const noexcept;
  bool feedback_fresh() const noexcept;
  /// Offset o_S of the current engagement, m.
  const Eigen::Vector3d& slave_offset() const noexcept;
  const scaling::ScalingMap& scaling_map() const noexcept;
  const teleop::SlaveFeedback& last_feedback() const noexcept;
  double time_step() const noexcept;
  /// The fixture force of the last tick (zero when the fixture is off or the clutch open).
  const teleop::FixtureForce& fixture_force() const noexcept;
  /// The device the side drives.
  const teleop::MasterDevice& device() const noexcept;
  /// The local force model's f̂_T_S of the last tick (step 4) and its gradient G; zero with the option off.
  const Eigen::Vector3d& local_model_force() const noexcept;    ///< N (S)
  const Eigen::Vector3d& local_model_gradient() const noexcept;  ///< N/m


 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nanoteleop::session
