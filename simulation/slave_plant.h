#pragma once
/// The slave plant as ONE ODE system for CVODE: piezo stage + point-mass cantilever + tip–sample force, with the
/// discrete states (contact, capillary neck) switched at events [docs/models.md §8].
///
/// State (SI), indices in SlavePlant::Index:
///   y0 = Z     piezo position, m (upward from the sample surface; Z = 0: the undeflected tip touches it)
///   y1 = Ż     piezo velocity, m/s
///   y2 = z_t   tip position, m (upward from the sample surface, so the gap d = z_t and the deflection δ = z_t − Z)
///   y3 = ż_t   tip velocity = gap rate ḋ, m/s
///   y4 = x_t   lateral tip position, m      (only with `lateral_mode`; lateral force 0 for now, base at 0)
///   y5 = ẋ_t   lateral tip velocity, m/s
/// Equations:
///   piezo      Z̈ = ω_n²(Z_cmd(t) − Z) − 2ζω_n·Ż          (ideal stage: Z = Z_cmd(t), y0/y1 follow the command)
///   cantilever m*·z̈_t + c·(ż_t − ε·Ż) + k_c·(z_t − Z) = F_ts(d, ḋ)   (actuators/cantilever_dynamics.h)
///   lateral    m_l·ẍ_t + c_l·ẋ_t + k_l·x_t = 0
/// Z_cmd(t) is piecewise linear: SetCommandRamp sets the ramp of the current tick.
///
/// Discrete modes and events. The right-hand side is *mode-locked*: it uses the contact branch and the neck state
/// of the current mode, extended smoothly past the switching surface (out of contact below d_f: the first-order
/// Taylor extension of F_ts at d_f; in contact above d_r: F_ts(d_r⁻), constant), so that CVODE never integrates
/// across a kink or a jump of F_ts. d_f and d_r are the contact formation and release gaps of
/// contact/tip_sample_contact.h (both a0 for hertz and dmt; for jkr and maugis_dugdale the contact law is followed
/// through the neck up to d_r, so the contact mode is hysteretic). Root functions stop the integrator exactly at
/// each switching surface:
///   g0 = d − (g_f − ε) (neck not formed: formation on approach)  or  d − (D_rup + ε) (formed: rupture)
///   g1 = d − (d_f − ε) out of contact (contact made when decreasing), d − (d_r + ε) in contact (lost when
///        increasing)
/// with ε = kSwitchingHysteresis, so that a restart never starts exactly on the new mode's surface.
/// Three more root functions change no mode; they make the summaries of a curve independent of the tick
/// (only the crossing direction noted is reported, CVodeSetRootDirection):
///   g2 = ∂F_ts/∂d − k_c out of contact (1 in contact), increasing: the fold of the static branch, kFoldReached
///   g3 = ḋ − v_rest in contact (1 out of contact), increasing: a minimum of the gap (maximum indentation)
///   g4 = δ̇ − v_rest = ḋ − Ż − v_rest, increasing: a minimum of the deflection (maximum adhesive cantilever force)
/// v_rest (SetRestVelocity, m/s; default DynamicSlaveOptions::position_tolerance × ω0) is the tip-velocity
/// tolerance: at rest, or in steady free flight (δ̇ ≡ 0), g3/g4 stay at −v_rest instead of wandering through zero
/// in round-off (CVODE refuses a root function that is zero at and just after a root). The root then lies v_rest
/// past the true minimum, which misplaces the minimum by v_rest²/(2|ẍ|) = tolerance²/(2·amplitude) for a swing
/// at ω0: nothing at any physical amplitude.
/// ApplyRoots switches the modes; the caller then restarts CVODE (CVodeReInit) if a mode changed. A trial state
/// more than 0.1·a0 on the wrong side of its mode's surface is refused as kRecoverable (CVODE shortens the step),
/// so a double crossing within one step cannot go unnoticed.
/// Jacobian: analytic, from the ForceGradient gradients (∂F/∂d) and the viscous damping (∂F/∂ḋ).
/// Right-hand side, Jacobian and roots never throw or allocate.

#include <array>
#include <span>

#include "actuators/cantilever_dynamics.h"
#include "contact/tip_sample_contact.h"
#include "nanophysics/capillary.h"
#include "simulation/cvode_integrator.h"
#include "simulation/slave_model.h"

namespace nanoteleop::simulation {

class SlavePlant {
 public:
  enum Index : int {
    kPiezoPosition = 0,
    kPiezoVelocity = 1,
    kTipPosition = 2,
    kTipVelocity = 3,
    kLateralPosition = 4,
    kLateralVelocity = 5,
  };
  enum Root : int {
    kNeckRoot = 0,
    kContactRoot = 1,
    kFoldRoot = 2,
    kGapMinimumRoot = 3,
    kDeflectionMinimumRoot = 4,
  };
  static constexpr int kNumRoots = 5;
  static constexpr int kMaxSize = 6;
  /// ε, m: the switching surfaces carry a hysteresis of ±ε (1e-18 m, far below any physical length here).
  static constexpr double kSwitchingHysteresis = 1e-18;

  /// The discrete state.
  struct Modes {
    bool in_contact = false;
    nanophysics::CapillaryNeckState neck{};
  };

  /// Mode-locked tip–sample force: F (N), ∂F/∂d (N/m), ∂F/∂ḋ (N·s/m).
  struct TipForce {
    double force = 0.0;
    double gradient = 0.0;
    double rate_gradient = 0.0;
  };

  /// Validates `params` (throws common::ValidationError).
  explicit SlavePlant(const SlaveParams& params);

  int size() const noexcept { return size_; }
  const SlaveParams& params() const noexcept { return params_; }
  const contact::TipSampleContact& tip_sample() const noexcept { return contact_; }
  const actuators::CantileverDynamics& cantilever() const noexcept { return cantilever_; }

  /// v_rest of g3/g4, m/s (> 0).
  void SetRestVelocity(double rest_velocity) noexcept { rest_velocity_ = rest_velocity; }

  const Modes& modes() const noexcept { return modes_; }
  void SetModes(const Modes& modes) noexcept { modes_ = modes; }

  /// Command ramp through (t0, z0) and (t1, z1), extended with the same slope outside [t0, t1] (a hold at z1
  /// would put a kink at t1 exactly where CVODE evaluates at its stop time; the stop time at t1 keeps the solver
  /// from ever using the extension). t1 = t0 gives the constant z1.
  void SetCommandRamp(double t0, double z0, double t1, double z1) noexcept;
  double CommandAt(double t) const noexcept;
  double CommandRateAt(double t) const noexcept;

  /// The plant functions in SI (the OdeSystem callbacks forward to these).
  OdeStatus CalcTimeDerivatives(double t, std::span<const double> y, std::span<double> ydot) const noexcept;
  OdeStatus CalcJacobian(double t, std::span<const double> y, std::span<double> jacobian) const noexcept;
  OdeStatus CalcRoots(double t, std::span<const double> y, std::span<double> g) const noexcept;

  /// F_ts in the current mode at (d, ḋ).
  TipForce CalcTipForce(double gap, double gap_rate) const noexcept;
  /// F_ts without mode locking (the physical force in the given neck and contact-branch states), N and N/m.
  common::ForceGradient<double> CalcPhysicalForce(bool neck_formed, bool in_contact, double gap,
                                                  double gap_rate) const noexcept;

  /// ∂F_ts/∂d − k_c out of contact in the current mode (N/m): ≥ 0 past the fold of the static branch.
  double CalcFoldFunction(double gap, double gap_rate) const noexcept;

  /// Applies the crossings reported by CVODE (+1 increasing, −1 decreasing) at (t, y). Writes the events to
  /// `events` (time, piezo, gap, deflection and the force before/after; a neck formation that lifts the fold
  /// function from < 0 to ≥ 0 adds a kFoldReached); returns how many modes changed.
  int ApplyRoots(std::span<const int> roots, double t, std::span<const double> y,
                 std::array<SlaveEvent, kNumRoots>* events, int* num_events) noexcept;

  /// The OdeSystem whose context is this plant (must outlive the integrator using it).
  OdeSystem MakeOdeSystem() noexcept;
  /// Scales (CharacteristicScales: 1 nm, 1 nm/µs, 1 µs), tolerances and state names for this plant.
  CvodeOptions MakeCvodeOptions(const DynamicSlaveOptions& options) const;

  /// The slave state at (t, y) in the current modes.
  SlaveState MakeState(double t, std::span<const double> y) const noexcept;

 private:
  SlaveParams params_;
  contact::TipSampleContact contact_;
  actuators::CantileverDynamics cantilever_;
  int size_ = 4;
  Modes modes_{};
  double contact_gap_ = 0.0;        // a0
  double formation_gap_ = 0.0;      // d_f: contact made below
  double release_gap_ = 0.0;        // d_r: contact lost at
  double release_gap_below_ = 0.0;  // the largest double below d_r
  double neck_formation_gap_ = 0.0;
  double rupture_distance_ = 0.0;
  bool has_neck_model_ = false;
  double viscosity_root_r_ = 0.0;  // η√R when the viscous term is enabled, else 0
  double rest_velocity_ = 0.0;
  double piezo_omega_ = 0.0;
  double piezo_zeta_ = 0.0;
  double ramp_t0_ = 0.0;
  double ramp_z0_ = 0.0;
  double ramp_t1_ = 0.0;
  double ramp_z1_ = 0.0;
};

}  // namespace nanoteleop::simulation
