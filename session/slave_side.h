#pragma once
/// The slave side of the session (session/session.h): stage servo, slave plant, force sensor, the optional particle
/// plant, and the slave's end of the transport seam. It talks to the master only through
/// `teleop::SlaveSideTransport` (MasterCommand in, SlaveFeedback out).
///
/// Slave tick n (from t_n to t_n + T, `slave_substeps` sub-steps of T/N):
///   1. newest MasterCommand, if one arrived (else the stage holds the last reference);
///   2. servo: the stage reference is p_ST_command, clamped to the slave workspace. The AFM stage is a position
///      source (docs/models.md §9.3(b)): the force commands f_S_command of the force-driven laws (position–position,
///      four-channel) are carried on the wire but not realised — all four laws drive the stage through
///      p_ST_command;
///   3. X, Y: ideal (p = reference at the end of the tick) or second-order closed-loop stage G(s) (exact ZOH per
///      sub-step, actuators/piezo_dynamics.h; default §12: 500 Hz, ζ = 0.7). Z: the SlaveModel — quasi-static
///      (ideal piezo, equilibrium with jumps) or dynamic (CVODE across each sub-step, 2 kHz second-order piezo inside
///      the plant); the Z command ramps linearly from the previous reference over the tick. Lateral motion over the
///      flat sample does NOT change the gap (no topography yet; the lateral tip force is 0 unless the particle plant
///      below is on);
///   4. read-out: normal force k·δ_r and lateral (torsion) force through the cantilever sensor model (optical lever
///      + optional detector noise + 16-bit ADC, actuators/cantilever_sensor.h) — or the ideal k_c·δ with
///      `use_force_sensor = false`;
///   5. SlaveFeedback {sequence n, timestamp t_n + T, p_ST (stage), v_ST, f_T_S = (0, F_lat, F_n)} sent.
///      f_T_S.x (along the beam axis) is not sensed by an optical lever and is 0; f_T_S.y is the torsion channel
///      (with the particle plant on: f_T_S.x/y = the push reaction, sent ideally).
///
/// Optional particle pushing (default off; issue 5 item 5.5): with `slave.particle.enabled` the slave side carries a
/// lateral particle plant (contact/particle_pushing.h): per sub-step, with the tip axis at the stage's (x, y) and the
/// apex at the current gap d above the sample, the particle on the sample plane is pushed quasi-statically (it moves
/// so the push never exceeds the critical force of the active mode: sliding, rolling; sticking = the tip slips over
/// it and it stays). The reaction −F·e is the lateral tip force f_T_S.x/y, sent ideally (not through the optical
/// lever) in the feedback, so the controller reflects it to the hand. Off, it leaves every computation unchanged.
/// Real time: everything is built at construction (the dynamic slave's CVODE workspace too); `Tick()` is noexcept,
/// never allocates and never throws. A slave failure sets kSlaveFault in the feedback (controllers then stop) and
/// the failure message is kept (`failure_message()`).

#include <memory>
#include <string_view>

#include <Eigen/Core>

#include "contact/particle_pushing.h"
#include "session/session_params.h"
#include "simulation/slave_model.h"
#include "teleop/messages.h"
#include "teleop/transport.h"

namespace nanoteleop::session {

/// Slave side: slave plant + force sensor + slave servo + slave transport end.
class SlaveSide {
 public:
  /// Builds the plant and resets it at `params.initial_p_ST` (throws common::ValidationError if no equilibrium
  /// exists there). `transport` must outlive this object.
  SlaveSide(const SessionParams& params, teleop::SlaveSideTransport* transport);
  ~SlaveSide();
  SlaveSide(const SlaveSide&) = delete;
  SlaveSide& operator=(const SlaveSide&) = delete;

  /// One slave tick from t = sequence·T to (sequence + 1)·T. noexcept, no allocation.
  void Tick() noexcept;

  /// The feedback the slave would publish for its current state (the initial one before the first tick).
  const teleop::SlaveFeedback& last_feedback() const noexcept;
  const simulation::SlaveState& state() const noexcept;
  const simulation::SlaveOutput& output() const noexcept;
  const Eigen::Vector3d& p_ST() const noexcept;
  const Eigen::Vector3d& reference() const noexcept;
  /// True tip force (0, lateral, k_c·δ), N.
  Eigen::Vector3d CalcTrueTipForce() const noexcept;
  simulation::SlaveStatus status() const noexcept;
  int num_events_last_tick() const noexcept;
  std::string_view failure_message() const noexcept;
  const simulation::SlaveModel& model() const noexcept;
  double time_step() const noexcept;
  bool particle_enabled() const noexcept;
  /// The particle plant's state (zero when the plant is off) and its last sub-step.
  const contact::ParticlePushState& particle_state() const noexcept;
  const contact::ParticlePushStep& last_push() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nanoteleop::session
