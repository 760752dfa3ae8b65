#pragma once
/// Two-port time-domain passivity approach (TDPA) on the delayed, lossy channel, per axis (docs/models.md §10.6;
/// Ryu, Artigas & Preusche, "A passive bilateral control scheme for a teleoperator with time-varying communication
/// delay", Mechatronics 20 (2010) 812–823; Artigas, Ryu, Preusche & Hirzinger, "Network representation and
/// passivity of delayed teleoperation systems", IROS 2011).
///
/// Observed network: everything between the master device port and the environment port at the tip (controller,
/// link, slave servo), as in teleop/passivity.h. Each port splits its power into an input and an output part and
/// accumulates them, in joules per axis at MASTER scale (forces ×α_f, velocities ÷α_p):
///   master port  P_M = F_1·v_m,  F_1 = −f_A_M, v_m = v_MH        (P_M > 0: energy INTO the network);
///   slave port   P_S = F·v,      F = α_f·F_e, v = v_s/α_p, F_e = −f_T_S, v_s = v_ST
///                (= (α_f/α_p)·F_e·v_s; P_S > 0: energy OUT of the network into the environment);
///   E_in_M(n)  = ΔT·Σ max(P_M, 0),   E_out_M(n) = ΔT·Σ max(−P_M, 0) − E_PC,M(n),
///   E_in_S(n)  = ΔT·Σ max(−P_S, 0),  E_out_S(n) = ΔT·Σ max(P_S, 0) − E_PC,S(n),
/// with E_PC what each side's passivity controller (PC) has dissipated. Each side sends its E_in in every message
/// (MasterCommand::energy_in_J, SlaveFeedback::energy_in_J). The network is passive if each port never puts out
/// more than the other has put in:  E_out_M(n) ≤ E_in_S(n − D_f),  E_out_S(n) ≤ E_in_M(n − D_c).
/// Received energies: a value is taken only if its sequence is newer than the last one taken (TakePeerEnergy), so a
/// lost, late or reordered sample adds ZERO energy (the last taken value stays; never extrapolated). The cumulative
/// values make any later sample carry what a lost one would have.
///
/// Master PC (impedance causality: velocity in, force out), when P_M < 0 and W = E_out_M − E_in_S,rx > 0:
///   α = W/(ΔT·v_m²) if |v_m| > v_min, α ≤ max_damping;  f_A_M' = f_A_M − α·v_m;  E_PC,M += ΔT·α·v_m².
/// Slave PC, position-commanded stage (admittance causality: force measured, motion commanded; force_reflecting),
/// when P_S > 0 and W = E_out_S − E_in_M,rx > 0:
///   β = W/(ΔT·F²), β ≤ v/F (the PC at most halts the commanded motion);  v' = v − β·F;  E_PC,S += ΔT·β·F².
///   The caller integrates v' into the stage reference, so the reference drifts from the master's command by
///   −Σ α_p·β·F·ΔT and keeps that offset: this is the known position drift of the TDPA (Ryu, Artigas & Preusche 2010).
/// Slave PC, force-driven stage (impedance causality: velocity measured, actuator force commanded; slave_side.h
/// 2b), when P_S > 0 and W > 0: damping added to the slave actuator force,
///   β = W/(ΔT·v²) if |v| > v_min, β ≤ max_damping and ≤ the caller's per-axis limit;  F_sa' = F_sa − β/(α_f·α_p)·v_s;
///   E_PC,S += ΔT·β·v²  (booked at the velocity of the tick's start, over which the damping force is held).
/// A PC at its limit (or |v| ≤ v_min) leaves the deficit to later ticks: status kSaturated. Non-finite input: state
/// unchanged, the force or velocity passed through, kInvalidInput.
/// Units: forces N, velocities m/s, energies J at master scale; α and the force-driven β in N·s/m, the motion β in
/// m/(N·s), both at master scale (TwoPortState::correction holds the one of the port). Validity: any delay, loss or reordering of the link (the bound holds for the
/// sampled values the ports see); the environment and the operator are assumed passive.

#include <cstdint>

#include <Eigen/Core>

#include "scaling/scale_factors.h"
#include "teleop/passivity.h"

namespace nanoteleop::teleop {

struct TwoPortPassivityParams {
  scaling::ScaleFactors scales{};
  double sample_period_s = 1e-3;                                   ///< ΔT, s
  Eigen::Vector3d max_damping = Eigen::Vector3d::Constant(50.0);  ///< α and force β limit, N·s/m master scale (> 0)
  double min_velocity = 1e-6;                                      ///< v_min, m/s at master scale (> 0)
  void ValidateOrThrow() const;
};

/// One side's port energies, per axis, J at master scale.
struct TwoPortState {
  Eigen::Vector3d input_J = Eigen::Vector3d::Zero();       ///< E_in of this port (what the side sends)
  Eigen::Vector3d output_J = Eigen::Vector3d::Zero();      ///< E_out of this port, net of its PC
  Eigen::Vector3d dissipated_J = Eigen::Vector3d::Zero();  ///< E_PC of this side
  Eigen::Vector3d peer_input_J = Eigen::Vector3d::Zero();  ///< the other side's E_in as last taken
  std::uint64_t peer_sequence = 0;                         ///< sequence of that message
  bool peer_taken = false;                                 ///< a peer value has been taken
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();    ///< α or β of the last tick (master scale, see above)
};

/// Takes the peer's cumulative input energy of message `sequence` if it is the first or newer than the last taken
/// and finite; returns whether it was taken. noexcept.
bool TakePeerEnergy(std::uint64_t sequence, const Eigen::Vector3d& peer_input_J, TwoPortState* state) noexcept;

struct TwoPortMasterOutput {
  PassivityStatus status = PassivityStatus::kPassive;
  Eigen::Vector3d f_A_M = Eigen::Vector3d::Zero();  ///< corrected master actuator force, N
};

struct TwoPortSlaveMotionOutput {
  PassivityStatus status = PassivityStatus::kPassive;
  Eigen::Vector3d v_ST = Eigen::Vector3d::Zero();  ///< corrected commanded stage velocity, m/s (slave scale)
};

struct TwoPortSlaveForceOutput {
  PassivityStatus status = PassivityStatus::kPassive;
  Eigen::Vector3d f_damping_S = Eigen::Vector3d::Zero();  ///< force to add to F_sa, N (slave scale)
};

class TwoPortPassivityController {
 public:
  explicit TwoPortPassivityController(const TwoPortPassivityParams& params);
  /// Master port: `f_A_M` the controller's force of this tick, `v_MH` the measured handle velocity. noexcept.
  TwoPortMasterOutput UpdateMaster(const Eigen::Vector3d& f_A_M, const Eigen::Vector3d& v_MH,
                                   TwoPortState* state) const noexcept;
  /// Slave port of the position-commanded stage: `v_ST_command` the commanded stage velocity of this tick, `f_T_S`
  /// the measured tip force the slave holds. noexcept.
  TwoPortSlaveMotionOutput UpdateSlaveMotion(const Eigen::Vector3d& v_ST_command, const Eigen::Vector3d& f_T_S,
                                             TwoPortState* state) const noexcept;
  /// Slave port of the force-driven stage: `v_ST` the stage velocity at the tick's start, `f_T_S` the measured tip
  /// force, `max_slave_damping` the caller's per-axis limit of the added damping in slave units (N·s/m, >= 0).
  TwoPortSlaveForceOutput UpdateSlaveForce(const Eigen::Vector3d& v_ST, const Eigen::Vector3d& f_T_S,
                                           const Eigen::Vector3d& max_slave_damping,
                                           TwoPortState* state) const noexcept;
  const TwoPortPassivityParams& params() const noexcept { return params_; }

 private:
  const TwoPortPassivityParams params_;
};

}  // namespace nanoteleop::teleop
