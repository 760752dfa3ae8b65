#pragma once
/// Scaled wave variables on the delayed, lossy channel, per axis (docs/models.md §10.6; Niemeyer & Slotine, "Stable
/// adaptive teleoperation", IEEE J. Oceanic Engineering 16 (1991) 152–162; the scaled form expresses the slave's
/// velocity and force at master scale before the wave transform).
///
/// Port variables at master scale: master F_m = F_1 = −f_A_M (the force into the network), v_m = v_MH; slave
/// F_s = α_f·F_e = −α_f·f_T_S (the measured tip force), ẋ_s = v_ST/α_p. With the wave impedance b (N·s/m, master
/// scale) the forward and returning waves (√W) are
///     u = (F + b·v)/√(2b),   w = (b·v − F)/√(2b),   so that   F·v = (u² − w²)/2
/// (Niemeyer & Slotine's sign of the returning wave; the w of docs/models.md §10.3 with the opposite sign).
/// Master (impedance causality: velocity in, force out), with w_m the returning wave received this tick:
///     F_m = b·v_m − √(2b)·w_m   ⇔   f_A_M = √(2b)·w_m − b·v_m;   u_m = √(2b)·v_m − w_m   (sent).
/// Slave (admittance causality: force measured, motion commanded; the force-reflecting architecture: position
/// forward, force back), with u_s the forward wave received this tick:
///     ẋ_sd = (√(2b)·u_s − F_s)/b,   v_ST,command = α_p·ẋ_sd (integrated into the stage reference),
///     w_s = u_s − √(2/b)·F_s  ( = (b·ẋ_sd − F_s)/√(2b), sent).
/// Each port then exchanges exactly (u² − w²)/2 per unit time with the channel, and a channel that only delays the
/// waves stores their energy and returns no more: the network is passive for any constant or varying delay. A wave
/// sample that is missing this tick (lost, late, or not yet arrived) is ZERO: a zero wave carries no energy, which
/// is what makes the lossy channel passive (holding the last wave would inject its energy again).
/// The sampled loop has a round trip of at least one tick, and both ends reflect a wave (the master as a velocity
/// source, the slave as a force source), so an echo at the Nyquist frequency circulates undamped, and the master's
/// lagging velocity estimate can feed it. The master therefore renders the two-tap mean of the returning wave,
///     ŵ_m(n) = (w_m(n) + w_m(n − 1))/2   (FilterWave),
/// which is a passive wave filter (|H(e^{jωT})| = |cos(ωT/2)| ≤ 1: it never puts out more wave energy than it
/// received) and nulls the Nyquist echo; F_m and u_m above use ŵ_m.
/// Without delay the coupling is transparent (F_m = F_s, ẋ_sd = v_m); a round-trip delay τ adds the series
/// compliance τ/(2b): on an environment of stiffness k (master scale, k = α_f·α_p·k_e) the felt stiffness of a slow
/// press is k/(1 + k·τ/(2b)), and the slave drifts from the master's position (no position channel).
/// Sampled slave port (LimitSlaveWave): the slave takes F_s measured at the start of the tick while the commanded
/// motion Δx acts over it, so the environment takes (F_s(n) + F_s(n+1))/2·Δx where the waves account F_s(n)·Δx;
/// on a spring k that is k·Δx²/2 more per tick, an active sampled spring (negative damping k·ΔT/2) that made a
/// stiff delayed contact produce energy. The slave therefore keeps a wave-domain energy reservoir (the
/// time-domain passivity idea in the wave domain: Ryu, Preusche, Hannaford & Hirzinger, "Time domain passivity
/// control with reference energy following", IEEE T. Control Systems Technology 13 (2005) 737–742; Artigas, Ryu,
/// Preusche & Hirzinger 2011): E = Σ (u_s² − w_s²)/2·ΔT − Σ ½(F_s(k) + F_s(k+1))·Δx(k), the port's work booked
/// one tick late with the measured force at both ends, and caps the returning wave, |w_s| ≤ √(u_s² + 2E/ΔT)
/// (w_s = 0 if that is negative), so that E ≥ 0 after every tick: the slave never sends back more wave energy
/// than it received minus what it delivered. Lowering |w_s| only withholds energy, so the correction is passive
/// itself; it is inactive whenever the sampled port is (free space) and costs no position drift (the motion
/// command is untouched). What remains is the one tick not yet booked, bounded by one tick's work.
/// Validity: the slave's force is the last measured one and its reference is integrated explicitly, which is stable
/// for b > k·ΔT/2; large b gives a stiff coupling but more drag b·(v_m − ẋ_s) in motion.
/// Units: forces N, velocities m/s, b N·s/m (master scale), waves √W, energies J at master scale.

#include <Eigen/Core>

#include "scaling/scale_factors.h"

namespace nanoteleop::teleop {

struct WaveVariableParams {
  scaling::ScaleFactors scales{};
  double impedance = 1.0;  ///< b, N·s/m at master scale (> 0)
  double period_s = 1e-3;  ///< ΔT, the loop period, s (> 0)
  void ValidateOrThrow() const;
};

struct MasterWaveOutput {
  Eigen::Vector3d f_A_M = Eigen::Vector3d::Zero();  ///< master actuator force, N
  Eigen::Vector3d u = Eigen::Vector3d::Zero();      ///< forward wave u_m to send, √W
};

struct SlaveWaveOutput {
  Eigen::Vector3d v_ST_command = Eigen::Vector3d::Zero();  ///< commanded stage velocity, m/s (slave scale)
  Eigen::Vector3d w = Eigen::Vector3d::Zero();             ///< returning wave w_s to send, √W
};

/// The master's side from its measured `v_MH` and the returning wave `w` of this tick (zero if none). noexcept.
MasterWaveOutput CalcMasterWave(const WaveVariableParams& params, const Eigen::Vector3d& v_MH,
                                const Eigen::Vector3d& w) noexcept;
/// The two-tap mean (w + w_previous)/2 of the returning wave of this tick and of the last (each zero if none
/// arrived). noexcept.
Eigen::Vector3d FilterWave(const Eigen::Vector3d& w, const Eigen::Vector3d& w_previous) noexcept;
/// The slave's side from the forward wave `u` of this tick (zero if none) and its measured tip force. noexcept.
SlaveWaveOutput CalcSlaveWave(const WaveVariableParams& params, const Eigen::Vector3d& u,
                              const Eigen::Vector3d& f_T_S) noexcept;

/// The slave port's wave-domain energy reservoir, per axis at master scale.
struct SlaveWaveReservoir {
  Eigen::Vector3d energy_J = Eigen::Vector3d::Zero();    ///< Σ (u_s² − w_s²)/2·ΔT − Σ port work, J
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();     ///< F_s at the start of the last tick, N (master scale)
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< stage position at the start of the last tick, m (S)
  bool started = false;                                  ///< a tick has been booked
};

/// Books the last tick's port work ΔT·F_s·ẋ_s with the measured force at its start and end (trapezoid) against
/// the reservoir, then limits the returning wave `out->w` of this tick so that the reservoir stays ≥ 0 after
/// its wave energy is booked: |w_s| ≤ √(u_s² + 2·E/ΔT), w_s = 0 if that is negative. `f_T_S` and `p_ST` are the
/// measured tip force and stage position at the start of this tick. noexcept.
void LimitSlaveWave(const WaveVariableParams& params, const Eigen::Vector3d& u, const Eigen::Vector3d& f_T_S,
                    const Eigen::Vector3d& p_ST, SlaveWaveReservoir* reservoir, SlaveWaveOutput* out) noexcept;

}  // namespace nanoteleop::teleop
