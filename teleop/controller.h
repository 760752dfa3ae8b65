#pragma once
/// Scaled bilateral controllers (docs/models.md §9.3), one per-tick law each, behind one interface.
///
/// Conventions (stated once, used by every law):
///  - Scale factors per axis (scaling/scale_factors.h): α_p = slave_meters_per_master_meter,
///    α_f = master_newtons_per_tip_newton; ∘ is the element-wise product; each axis is an independent 1-DOF loop.
///  - AFM sign convention at the interfaces (§9.3(a)): p_MH, p_ST and z point away from the sample; f_T_S is the
///    force of the sample on the tip, > 0 repulsive; f_A_M is the force the master actuators put on the handle.
///    A repulsive tip force therefore pushes the hand back (f_A_M = +α_f·f_T_S) and adhesion pulls it in.
///  - The two-port formulas of §9.3/§9.4 use F_e, the force the slave exerts on the environment; along the same
///    axis F_e = −f_T_S, and v_s = v_ST, v_m = v_MH. With that identity the laws below are the §9.3 laws.
///  - Workspace offset: the slave reference is p_ST,ref = α_p∘p_MH + p_ST_offset; master-scale slave positions are
///    (p_ST − p_ST_offset)/α_p.
///  - C_m = B_m + K_m/s and C_s = B_s + K_s/s act on velocities in §9.3; a K/s acting on a velocity error is
///    realised exactly as K acting on the position error (the integrator is the position itself), so no
///    integrator state is kept and no drift accumulates.
///
/// The laws (all per axis):
///  (a) force_reflecting:  p_ST,ref = α_p∘p_MH + offset;   f_A_M = α_f∘H_f[f_T_S] − b_v∘v_MH.
///  (b) position_position: f_A_M = K_m∘e_m + B_m∘ė_m,  e_m = (p_ST − offset)/α_p − p_MH;
///                         f_S   = K_s∘e_s + B_s∘ė_s,  e_s = α_p∘p_MH + offset − p_ST   (slave PD force).
///      No force sensor; the effective force scale is K_m/(α_p·K_s) at low frequency (analysis.h), so choose
///      K_m = α_f·α_p·K_s for consistency with α_f.
///  (c) four_channel (Lawrence 1993, scaled; C1 = α_p(Z_s + C_s), C2 = α_f, C3 = 1/α_f, C4 = −(Z_m + C_m)/α_p,
///      C5 = C6 = 0). With master Z_m·v_m = F_h + F_a and slave Z_s·v_s = F_sa − F_e these channels give
///        F_a  = C_m(v_s/α_p − v_m) + Ẑ_m[v_s]/α_p + α_f·f_T_S            (master actuator)
///        F_sa = C_s(α_p·v_m − v_s) + α_p·Ẑ_s[v_m] + F_h/α_f              (slave actuator)
///      with Ẑ[v] = m̂·a + b̂·v from the model masses/dampings (Z = m·s + b).
///      Discretisation: C terms from position and velocity errors (exact, see above); accelerations a_m, a_s by
///      backward difference of the measured velocities, a(n) = (v(n) − v(n−1))/Δt (Δt = the time between the two
///      samples: the tick dt on the master, the slave timestamp difference for a new feedback message), followed
///      by a first-order step-invariant low-pass at acceleration_filter_hz; continuous equivalent
///      s/(s/ω_a + 1) (analysis.h models it). Forces f_T_S and f_H_M go through the same H_f.
///      F_h needs a handle force sensor (MasterMeasurement::has_handle_force); without one the C3 channel is
///      dropped (3-channel, status kMissingHandleForce).
///      Acceleration estimate (FourChannelParams::acceleration_estimate):
///       - kDifferentiator: as above (docs/models.md §9.3(c)). With an encoder of resolution Δ every count is a
///         velocity step Δ/T, so a_m and the slave's a_s (its stage follows the quantised reference) carry spikes of
///         ~Δ·ω_v·ω_a·T (ω_v the device's velocity filter): 7 m/s² for Δ = 55 µm at 1 kHz, which C4's m̂_m·a_s/α_p
///         turns into 0.7 N pushes along the motion — energy the network gives the hand (stability_map.md).
///       - kObserver: the slave's disturbance observer (session/slave_side.h step 2b; Ohnishi, Shibata & Murakami
///         1996) estimates the external force on the stage, f̂_ext = Q(s)·[m̂_s·s·v_s + b̂_s·v_s − F_sa] with
///         Q = ω_o/(s + ω_o), from its own actuator force and velocity, and removes it (F_sa − f̂_ext): local force
///         feedback C5 = −Q (Hashtrudi-Zaad & Salcudean 2001), so the stage tracks α_p·p_MH through C_s whatever
///         the tip force, and the hand feels α_f·f_T_S through C2. No acceleration is differentiated: the model
///         terms keep only the slave's damping, C1 = α_p(C_s + b̂_s), C4 = −C_m/α_p (the device's own m_m, b_m are
///         felt, as in (a)). Master law
///           F_a  = C_m(v_s/α_p − v_m) + α_f·H_f[f_T_S],
///           F_sa = C_s(α_p·v_m − v_s) + α_p·b̂_s·v_m                 (the slave subtracts f̂_ext itself),
///         and no C3: transparency with local force feedback needs C3 = 1 + C5 (Hashtrudi-Zaad & Salcudean 2001),
///         which is 0 below ω_o — a hand force sent to a slave that cancels the tip force would push it unopposed —
///         so F_h is not used and no kMissingHandleForce is reported. Validity: ω_o below the slave's sub-step rate;
///         the stage model (m_s, b_s) the observer inverts is the force-driven stage's own (assembly).
///  (d) virtual_coupling: f_A_M = −F_vc + γ_ff·α_f∘H_f[f_T_S],
///                        F_vc = K_vc∘(p_MH − (p_ST − offset)/α_p) + B_vc∘(v_MH − v_ST/α_p)   (N, at the master);
///                        f_S  = F_vc/α_f   (the coupling's reaction on the slave, N; slave reference as (a)).
///      The same spring–damper acts on both ends, so it stores (α_p/α_f-scaled) energy and returns no more: in
///      slave units it is the servo K_s = K_vc/(α_f·α_p), B_s = B_vc/(α_f·α_p) (assembly/teleoperation_setup.cc
///      passes those to the force-driven slave). §9.3(d) writes the feed-forward as −α_f·F̂_s·γ_ff in the F_e
///      convention; in the AFM convention it is +γ_ff·α_f·f_T_S, so γ_ff = 1, K_vc = B_vc = 0 reduces to (a) with
///      b_v = 0.
///
/// Slave side: (a) commands the stage position; (b)–(d) command the slave actuator force F_sa = f_S, realised by the
/// force-driven stage of session/slave_side.h (step 2b), which runs the servo part of f_S (K_s, B_s on
/// p_ST_reference, v_ST_reference) at its own rate and takes the rest, f_S_feedforward, from the wire.
///
/// Real-time contract: `Update` is noexcept, does not allocate, throw or do I/O, and returns a status. Parameters
/// are validated once at construction (common::ValidationError). State lives in a separate struct; the laws are
/// const and may be shared.
/// Reference: docs/models.md §9.3(a)–(d); real-time contract of docs/conventions.md ("Errors").

#include <Eigen/Core>
#include <memory>
#include <string_view>

#include "scaling/scale_factors.h"
#include "teleop/force_filter.h"
#include "teleop/messages.h"

namespace nanoteleop::teleop {

enum class ControllerKind { kForceReflecting, kPositionPosition, kFourChannel, kVirtualCoupling };

/// How the four-channel law gets its acceleration terms (law (c) above).
enum class AccelerationEstimate { kDifferentiator, kObserver };

/// "differentiator" | "observer" (the controller.acceleration_estimate values); throws common::ValidationError.
AccelerationEstimate ParseAccelerationEstimate(std::string_view name);
std::string_view AccelerationEstimateName(AccelerationEstimate estimate) noexcept;

/// "force_reflecting" | "position_position" | "four_channel" | "virtual_coupling"; throws common::ValidationError.
ControllerKind ParseControllerKind(std::string_view name);
std::string_view ControllerKindName(ControllerKind kind) noexcept;

/// Worst condition met in a tick (later entries win).
enum class ControllerStatus {
  kOk,
  kSaturated,           ///< f_A_M was clamped to max_master_force_N
  kMissingHandleForce,  ///< four-channel without a handle force: ran as 3-channel (C3 = 0)
  kStaleFeedback,       ///< slave feedback older than stale_feedback_timeout_s (output computed from it anyway)
  kSlaveFault,          ///< kSlaveFault flag set: f_A_M = 0, slave told to hold p_ST
  kInvalidInput,        ///< dt <= 0 or a non-finite input: f_A_M = 0, slave told to hold p_ST
};

struct SlaveCommand {
  Eigen::Vector3d p_ST_reference = Eigen::Vector3d::Zero();  ///< m, for position-servo slaves (the piezo loop)
  Eigen::Vector3d v_ST_reference = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d f_S_actuator = Eigen::Vector3d::Zero();    ///< N, F_sa of the force-driven laws (b)–(d); (a): 0
  /// N, the part of f_S_actuator that does not depend on the slave state (the C1 model term and C3 of (c); 0 for
  /// (b), (d)): what the master sends as MasterCommand::f_S_command. The slave side closes the rest, its servo
  /// C_s on (p_ST_reference, v_ST_reference), itself at its own rate (session/slave_side.h step 2b).
  Eigen::Vector3d f_S_feedforward = Eigen::Vector3d::Zero();
};

struct ControllerOutput {
  ControllerStatus status = ControllerStatus::kOk;
  Eigen::Vector3d f_A_M = Eigen::Vector3d::Zero();  ///< N, master actuator force on the handle
  SlaveCommand slave;
};

/// Packs a tick into the wire command for the slave side.
MasterCommand MakeMasterCommand(std::uint64_t sequence, const MasterMeasurement& master,
                                const ControllerOutput& output) noexcept;

/// Fields every law shares.
struct BilateralCommonParams {
  scaling::ScaleFactors scales{};
  Eigen::Vector3d p_ST_offset = Eigen::Vector3d::Zero();  ///< m, slave position for p_MH = 0
  double max_master_force_N = 0.0;        ///< per-axis clamp of f_A_M, N; 0 disables
  double stale_feedback_timeout_s = 0.0;  ///< s; 0 disables the check
  void ValidateOrThrow(const char* struct_name) const;
};

struct ForceReflectingParams {
  BilateralCommonParams common{};
  Eigen::Vector3d virtual_damping = Eigen::Vector3d::Constant(0.5);  ///< b_v, N·s/m at the master
  ForceFilterParams force_filter{};                                   ///< H_f
  void ValidateOrThrow() const;
};

struct PositionPositionParams {
  BilateralCommonParams common{};
  Eigen::Vector3d master_stiffness = Eigen::Vector3d::Constant(200.0);  ///< K_m, N/m at the master
  Eigen::Vector3d master_damping = Eigen::Vector3d::Constant(2.0);      ///< B_m, N·s/m at the master
  Eigen::Vector3d slave_stiffness = Eigen::Vector3d::Constant(2.0);     ///< K_s, N/m at the slave
  Eigen::Vector3d slave_damping = Eigen::Vector3d::Constant(2e-5);      ///< B_s, N·s/m at the slave
  void ValidateOrThrow() const;
};

struct FourChannelParams {
  BilateralCommonParams common{};
  Eigen::Vector3d master_mass = Eigen::Vector3d::Constant(0.1);        ///< m̂_m, kg (model of Z_m)
  Eigen::Vector3d master_damping = Eigen::Vector3d::Constant(0.5);     ///< b̂_m, N·s/m
  Eigen::Vector3d slave_mass = Eigen::Vector3d::Constant(1e-9);        ///< m̂_s, kg (model of Z_s)
  Eigen::Vector3d slave_damping = Eigen::Vector3d::Constant(1e-6);     ///< b̂_s, N·s/m
  Eigen::Vector3d master_pd_stiffness = Eigen::Vector3d::Constant(100.0);  ///< K_m of C_m, N/m
  Eigen::Vector3d master_pd_damping = Eigen::Vector3d::Constant(2.0);      ///< B_m of C_m, N·s/m
  Eigen::Vector3d slave_pd_stiffness = Eigen::Vector3d::Constant(1.0);     ///< K_s of C_s, N/m
  Eigen::Vector3d slave_pd_damping = Eigen::Vector3d::Constant(1e-5);      ///< B_s of C_s, N·s/m
  /// kDifferentiator: backward differences + the low-pass below; kObserver: the slave's disturbance observer
  /// (law (c) above), no acceleration term on either side.
  AccelerationEstimate acceleration_estimate = AccelerationEstimate::kDifferentiator;
  double acceleration_filter_hz = 100.0;  ///< f_a of the acceleration estimate, Hz, > 0
  double sample_period_s = 1e-3;          ///< T of the acceleration filter, s
  ForceFilterParams force_filter{};        ///< H_f on f_T_S and f_H_M
  void ValidateOrThrow() const;
};

struct VirtualCouplingParams {
  BilateralCommonParams common{};
  Eigen::Vector3d coupling_stiffness = Eigen::Vector3d::Constant(300.0);  ///< K_vc, N/m at the master
  Eigen::Vector3d coupling_damping = Eigen::Vector3d::Constant(2.0);      ///< B_vc, N·s/m at the master
  double feedforward_fraction = 0.0;                                      ///< γ_ff in [0, 1]
  ForceFilterParams force_filter{};                                       ///< H_f
  void ValidateOrThrow() const;
};

// --- the laws: const parameters, state outside --------------------------------------------------------------------

class ForceReflectingServo {
 public:
  struct State {
    ForceFilter::State filter;
  };
  explicit ForceReflectingServo(const ForceReflectingParams& params);
  ControllerOutput Update(const MasterMeasurement& master, const SlaveFeedback& slave, double dt,
                          State* state) const noexcept;
  const ForceReflectingParams& params() const noexcept { return params_; }

 private:
  const ForceReflectingParams params_;
  const ForceFilter filter_;
};

class PositionPositionController {
 public:
  struct State {};
  explicit PositionPositionController(const PositionPositionParams& params);
  ControllerOutput Update(const MasterMeasurement& master, const SlaveFeedback& slave, double dt,
                          State* state) const noexcept;
  const PositionPositionParams& params() const noexcept { return params_; }

 private:
  const PositionPositionParams params_;
};

class FourChannelController {
 public:
  struct State {
    ForceFilter::State tip_force_filter;
    ForceFilter::State hand_force_filter;
    FirstOrderLowPass::State master_acceleration;  ///< filtered a_m, m/s²
    FirstOrderLowPass::State slave_acceleration;   ///< filtered a_s, m/s²
    Eigen::Vector3d previous_v_MH = Eigen::Vector3d::Zero();
    Eigen::Vector3d previous_v_ST = Eigen::Vector3d::Zero();
    double previous_slave_timestamp_s = 0.0;
    std::uint64_t previous_slave_sequence = 0;
    bool has_previous_master = false;
    bool has_previous_slave = false;
  };
  explicit FourChannelController(const FourChannelParams& params);
  ControllerOutput Update(const MasterMeasurement& master, const SlaveFeedback& slave, double dt,
                          State* state) const noexcept;
  const FourChannelParams& params() const noexcept { return params_; }

 private:
  /// The backward-difference accelerations a_m, a_s of kDifferentiator (a_s held until new feedback arrives).
  void UpdateAccelerations(const MasterMeasurement& master, const SlaveFeedback& slave, double dt, State* state,
                           Eigen::Vector3d* a_m, Eigen::Vector3d* a_s) const noexcept;
  const FourChannelParams params_;
  const ForceFilter filter_;
  const FirstOrderLowPass acceleration_filter_;
};

class VirtualCouplingController {
 public:
  struct State {
    ForceFilter::State filter;
  };
  explicit VirtualCouplingController(const VirtualCouplingParams& params);
  ControllerOutput Update(const MasterMeasurement& master, const SlaveFeedback& slave, double dt,
                          State* state) const noexcept;
  const VirtualCouplingParams& params() const noexcept { return params_; }

 private:
  const VirtualCouplingParams params_;
  const ForceFilter filter_;
};

// --- the common interface and the factory ---------------------------------------------------------------------------

/// One law plus its state. Constructed (validated) → Update … → Reset (back to the just-constructed state).
class BilateralController {
 public:
  virtual ~BilateralController() = default;
  /// One tick. Real-time safe: noexcept, no allocation, no I/O.
  virtual ControllerOutput Update(const MasterMeasurement& master, const SlaveFeedback& slave, double dt) noexcept = 0;
  virtual void Reset() noexcept = 0;
  virtual ControllerKind kind() const noexcept = 0;
};

struct ControllerConfig {
  ControllerKind kind = ControllerKind::kForceReflecting;
  ForceReflectingParams force_reflecting{};
  PositionPositionParams position_position{};
  FourChannelParams four_channel{};
  VirtualCouplingParams virtual_coupling{};
};

/// Builds config.kind's law (validating its parameters; allocation happens here, never per tick).
std::unique_ptr<BilateralController> MakeBilateralController(const ControllerConfig& config);
/// Same, with the kind given by name (ParseControllerKind).
std::unique_ptr<BilateralController> MakeBilateralController(std::string_view kind_name, ControllerConfig config);

}  // namespace nanoteleop::teleop
