#pragma once
/// The slave (AFM tip side) as seen by a scenario, a force-curve driver or a teleoperation loop: one interface,
/// two models, chosen per scenario (`slave.model: quasi_static | dynamic`).
///   - quasi_static: the static equilibrium k_c·δ = F_ts(d) on the stable branch, with jump events
///     (simulation/quasi_static_slave.h). Cheap (< 1 µs per tick); no cantilever or piezo dynamics.
///   - dynamic: the ODE plant (second-order piezo stage + point-mass cantilever + tip–sample force), integrated by
///     CVODE with events at every force discontinuity (simulation/dynamic_slave.h).
/// Virtual dispatch happens once per tick (Advance), never per right-hand-side evaluation.
///
/// Conventions (docs/conventions.md): piezo position Z upward from the sample surface (Z = 0: the undeflected tip
/// touches the surface), deflection δ = z_tip − Z, gap d = Z + δ (= z_tip for a flat sample at 0), force F < 0
/// attractive. Everything SI. `cantilever_force` = k_c·δ is what the deflection sensor measures; at static
/// equilibrium it equals the tip–sample force.

#include <array>
#include <memory>
#include <string_view>

#include "actuators/cantilever_dynamics.h"
#include "contact/tip_sample_contact.h"

namespace nanoteleop::simulation {

enum class SlaveModelKind { kQuasiStatic, kDynamic };
/// "quasi_static", "dynamic".
std::string_view SlaveModelKindName(SlaveModelKind kind) noexcept;
/// Inverse of SlaveModelKindName; throws common::ValidationError (`slave.model ("x") must be one of quasi_static,
/// dynamic`).
SlaveModelKind ParseSlaveModelKind(std::string_view name);

/// Second-order piezo stage Z̈ = ω_n²(Z_cmd − Z) − 2ζω_n·Ż (closed loop), or an ideal stage Z = Z_cmd.
/// Defaults: the Z stage of docs/models.md §12 (2 kHz, ζ = 0.7).
struct PiezoStageParams {
  bool ideal = false;
  double natural_frequency = 2e3;  ///< f_n, Hz (> 0)
  double damping_ratio = 0.7;      ///< ζ (> 0)

  /// "piezo_stage.natural_frequency (0 Hz) must be > 0".
  void ValidateOrThrow() const;
};

/// Everything a slave model needs, SI.
struct SlaveParams {
  contact::TipSampleContactParams tip_sample{};
  actuators::CantileverDynamicsParams cantilever{};
  PiezoStageParams piezo{};
  bool lateral_mode = false;  ///< include the lateral (torsional) DOF (dynamic model; zero lateral force for now)

  void ValidateOrThrow() const;
};

enum class SlaveStatus {
  kOk,
  kSolverFailure,   ///< the integrator failed (message: time, state, CVODE flag)
  kNoEquilibrium,   ///< the quasi-static solver found no stable equilibrium (message says where)
  kInvalidInput,    ///< non-finite command or dt ≤ 0
};

/// The slave's state after a tick, SI.
struct SlaveState {
  double time = 0.0;               ///< s
  double piezo_position = 0.0;     ///< Z, m (actual stage position)
  double piezo_velocity = 0.0;     ///< Ż, m/s
  double gap = 0.0;                ///< d, m
  double tip_velocity = 0.0;       ///< ḋ, m/s
  double deflection = 0.0;         ///< δ = d − Z, m
  double cantilever_force = 0.0;   ///< k_c·δ, N
  double tip_sample_force = 0.0;   ///< F_ts(d, ḋ), N
  double force_gradient = 0.0;     ///< ∂F_ts/∂d, N/m
  double lateral_position = 0.0;   ///< m
  double lateral_velocity = 0.0;   ///< m/s
  bool in_contact = false;         ///< on the contact branch (d < a0 for hertz/dmt; hysteretic for jkr/M–D)
  bool neck_formed = false;        ///< capillary neck present
};

enum class SlaveEventType {
  kJumpToContact,   ///< quasi-static: the approach branch vanished, the tip jumped into contact
  kJumpOffContact,  ///< quasi-static: the contact branch vanished, the tip jumped off
  kJump,            ///< quasi-static: another jump between out-of-contact branches (e.g. at neck formation)
  kContactMade,     ///< the gap crossed the formation gap d_f downward (a0 for hertz/dmt); quasi-static: without a jump
  kContactLost,     ///< the gap crossed the release gap d_r upward (a0 for hertz/dmt); quasi-static: without a jump
  kNeckFormed,      ///< the capillary neck formed (gap ≤ formation gap on approach)
  kNeckRuptured,    ///< the capillary neck ruptured (gap ≥ rupture distance)
  /// dynamic: out of contact, ∂F_ts/∂d − k_c crossed 0 upward (the fold of the static branch, where the tip
  /// starts to fall), found by a root function; also emitted at a neck formation that lifts ∂F_ts/∂d from below
  /// to at least k_c. `force_before` is F_ts just before (for a neck: without the neck).
  kFoldReached,
};
std::string_view SlaveEventTypeName(SlaveEventType type) noexcept;

/// A discontinuity: for quasi-static jumps the last stable state where the branch ended (inside the step, at its
/// own piezo position) and the equilibrium landed on at that Z; for contact and neck events the state is
/// continuous (before = after) but the force may jump (neck formation).
struct SlaveEvent {
  SlaveEventType type = SlaveEventType::kJump;
  double time = 0.0;            ///< s
  double piezo_position = 0.0;  ///< Z, m
  double gap_before = 0.0;      ///< m
  double gap_after = 0.0;       ///< m
  double deflection_before = 0.0;
  double deflection_after = 0.0;
  double force_before = 0.0;    ///< tip–sample force, N
  double force_after = 0.0;     ///< N
  /// Quasi-static jumps: the branch ended at a kink of F_ts (e.g. d = a0), not at a smooth fold ∂F_ts/∂d = k_c.
  bool branch_ended_at_kink = false;
};

/// Extrema of the gap and of the deflection over one tick, including the instants between the tick's ends
/// (dynamic model: root functions ḋ = 0 in contact and δ̇ = 0 locate the interior minima, plus the tick's start,
/// end and event states), SI. `valid` is false when the model does not provide them (quasi-static).
struct SlaveTickExtrema {
  bool valid = false;
  double min_gap = 0.0;                       ///< smallest d, m
  double min_gap_time = 0.0;                  ///< s
  double min_gap_piezo_position = 0.0;        ///< Z there, m
  double min_deflection = 0.0;                ///< most negative δ (largest adhesive k_c·|δ|), m
  double min_deflection_time = 0.0;           ///< s
  double min_deflection_piezo_position = 0.0; ///< Z there, m

  /// Takes the state (t, Z, d, δ) into the minima (starting them when not valid yet).
  void Include(double time, double piezo_position, double gap, double deflection) noexcept {
    if (!valid || gap < min_gap) {
      min_gap = gap;
      min_gap_time = time;
      min_gap_piezo_position = piezo_position;
    }
    if (!valid || deflection < min_deflection) {
      min_deflection = deflection;
      min_deflection_time = time;
      min_deflection_piezo_position = piezo_position;
    }
    valid = true;
  }
};

/// Output of one tick: the state at its end and the events inside it.
struct SlaveOutput {
  static constexpr int kMaxEvents = 16;
  SlaveState state{};
  SlaveTickExtrema extrema{};  ///< over the tick, start and end included
  std::array<SlaveEvent, kMaxEvents> events{};
  int num_events = 0;          ///< events stored (≤ kMaxEvents)
  int num_events_dropped = 0;  ///< events beyond kMaxEvents (counted, not stored)

  void ClearEvents() noexcept {
    num_events = 0;
    num_events_dropped = 0;
    extrema.valid = false;
  }
  void AddEvent(const SlaveEvent& event) noexcept {
    if (num_events < kMaxEvents) {
      events[static_cast<std::size_t>(num_events++)] = event;
    } else {
      ++num_events_dropped;
    }
  }
};

/// The per-tick interface. Implementations are constructed with SlaveParams (validated; may allocate and throw)
/// and then never throw or allocate.
class SlaveModel {
 public:
  virtual ~SlaveModel() = default;

  /// Restarts at time 0 at rest with the piezo (and its command) at `piezo_position` and the given neck state,
  /// at the stable equilibrium reached by approaching from far away (out of contact if one exists there).
  virtual SlaveStatus Reset(double piezo_position, bool neck_formed, SlaveOutput* output) noexcept = 0;

  /// Advances by `dt` (s, > 0). The piezo command moves linearly from the previous command to `piezo_command`
  /// over the tick (a ramp; a constant command holds). Writes the state at the end and the events inside.
  virtual SlaveStatus Advance(double piezo_command, double dt, SlaveOutput* output) noexcept = 0;

  /// Why the last call failed (empty when it did not).
  virtual std::string_view failure_message() const noexcept = 0;
  virtual SlaveModelKind kind() const noexcept = 0;
  /// k_c, N/m.
  virtual double cantilever_stiffness() const noexcept = 0;
  virtual const contact::TipSampleContact& tip_sample() const noexcept = 0;
};

/// Integrator settings of the dynamic model (see simulation/dynamic_slave.h for their meaning and defaults).
struct DynamicSlaveOptions {
  bool use_adams = false;             ///< BDF (default) or Adams–Moulton
  double relative_tolerance = 1e-7;
  double position_tolerance = 1e-15;  ///< m, absolute tolerance of Z, z_tip and x; velocities get ×ω of the mode
  double max_step = 0.0;              ///< s; 0 = unlimited
  /// BDF order limit. 2 by default: BDF orders > 2 are not stable near the imaginary axis (CVODE guide, BDF stability
  /// limit detection), where the lightly damped contact mode sits (~370 kHz for k_c = 0.1 N/m on SiO₂, damping only
  /// ω0/2Q); with orders 3–5 the ringing excited at jump-in is sustained at the tolerance level and shakes the tip
  /// loose early (measured: pull-off 7.92 instead of 7.96 nN, 0.37 nm early). 0 = CVODE's default (5).
  int max_order = 2;
  bool stability_limit_detection = false;  ///< BDF: CVodeSetStabLimDet
  long max_num_steps = 2000000;       ///< per tick
  int max_events_per_tick = 100000;   ///< guards against Zeno chatter
};

/// The factory behind `slave.model`. Throws common::ValidationError for bad params.
std::unique_ptr<SlaveModel> MakeSlaveModel(SlaveModelKind kind, const SlaveParams& params,
                                           const DynamicSlaveOptions& dynamic_options = {});

}  // namespace nanoteleop::simulation
