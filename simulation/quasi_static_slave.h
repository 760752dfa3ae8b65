#pragma once
/// Quasi-static slave: the cantilever at static equilibrium with the tip–sample force, followed by continuation
/// on the stable branch, with jump-to-contact / jump-off-contact when the branch disappears [docs/models.md §8,
/// "quasi-static force–distance algorithm"; SyFoS].
///
/// Equations, for the piezo position Z (m, upward from the sample surface, Z = 0: undeflected tip touching):
///   residual   r(d) = k_c·(d − Z) − F_ts(d)          (deflection δ = d − Z, so r = 0 ⇔ k_c·δ = F_ts(d))
///   stability  r'(d) = k_c − ∂F_ts/∂d > 0
/// At each Step the equilibrium is continued from the previous gap by Newton's method on r with these safeguards:
///   - every iterate must keep r' > 0 and the sign of the first residual, otherwise the branch is lost
///     (a fold: the attractive gradient exceeds k_c);
///   - an iterate never jumps over a kink of F_ts (the contact gap a0, and the rupture distance while the neck is
///     formed): the kink is visited and r' is checked on both sides (a DMT-M contact branch ends at a0 this way
///     when ∂F/∂d just above a0 exceeds k_c — the pull-off of soft levers);
///   - a sign change of r brackets the root, which is then polished by Newton with bisection fallback.
/// When the branch is lost the tip jumps: the new equilibrium is searched in the direction the piezo demands by
/// marching (steps doubling from 1 pm up to `max_search_step`) until r changes sign, then bracketing; it must be
/// stable (r' > 0).
/// The jump event is exact, not a property of the piezo grid: the branch of the previous step is followed in d
/// (Z(d) = d − F_ts(d)/k_c, dZ/dd = r'/k_c) to where it ends — a smooth fold r'(d) = 0 (regula falsi on r' to the
/// gap tolerance, the stable side kept), or a kink of F_ts where r' on the far side is ≤ 0 or F_ts steps against
/// the motion (a DMT-M contact on a soft lever ends at d = a0: `branch_ended_at_kink`). The event carries that
/// last stable state (its Z, gap, δ = F_ts/k_c, F_ts) as "before" and the equilibrium the tip lands on at the same
/// Z as "after"; the state at the end of the step is the equilibrium at the step's Z as before.
/// A branch that enters or leaves the contact branch without a jump (levers stiffer than the largest attractive
/// gradient) gives a kContactMade / kContactLost event at the threshold itself (d_f entering, d_r leaving; a0
/// for hertz/dmt), with the force of the side the tip comes from.
/// Capillary hysteresis: after an equilibrium is found the neck state is updated with the gap and its change
/// (forms on approach at the formation gap, ruptures at the rupture distance); a change re-solves the
/// equilibrium from the current gap (neck formation on a soft lever is itself a jump-to-contact). When the branch
/// crossed the threshold within the step, the neck event is the state at the threshold itself (d = g_f or D_rup,
/// Z = d − F_ts/k_c with the force of the side the tip comes from), and a jump the change causes starts there
/// (likewise a jump off the step at d_r).
/// Contact state: the contact-branch state of contact/tip_sample_contact.h, kept in QuasiStaticState::in_contact
/// like the neck: the law is evaluated in the current state (approaching: contact law below the formation gap
/// d_f; in contact: contact law below the release gap d_r, through the JKR/Maugis–Dugdale neck), and after each
/// equilibrium the state is updated at its gap (contact made below d_f, lost at d ≥ d_r). For hertz and dmt
/// d_f = d_r = a0, i.e. in contact ⇔ d < a0. A contact branch lost at its fold (r' = k_c + dF/dδ → 0) jumps off
/// onto the outside law across the step at d_r.
/// Cost: no allocation; a step without a jump takes 2–4 force evaluations (see the benchmark for the time).
/// Sign: F < 0 attractive. Units SI.

#include <array>
#include <string_view>

#include "contact/tip_sample_contact.h"
#include "nanophysics/capillary.h"
#include "simulation/slave_model.h"

namespace nanoteleop::simulation {

struct QuasiStaticOptions {
  double gap_tolerance = 1e-17;      ///< m, absolute part of the convergence test on the gap
  double relative_tolerance = 1e-13; ///< relative part (× |d|)
  int max_iterations = 100;          ///< Newton iterations per solve
  double max_search_step = 0.5e-9;   ///< m, largest march step of the jump search
  double max_search_distance = 20e-6;  ///< m, the jump search gives up beyond this distance

  void ValidateOrThrow() const;
};

/// Caller-owned hysteretic state: the current equilibrium (branch) and the neck.
struct QuasiStaticState {
  double piezo_position = 0.0;  ///< Z, m
  double gap = 0.0;             ///< d, m
  double deflection = 0.0;      ///< δ = d − Z, m
  double force = 0.0;           ///< F_ts(d) = k_c·δ, N
  double gradient = 0.0;        ///< ∂F_ts/∂d, N/m
  bool in_contact = false;      ///< contact-branch state (hysteretic for jkr/maugis_dugdale, d < a0 otherwise)
  nanophysics::CapillaryNeckState neck{};
  bool initialized = false;
};

enum class QuasiStaticStatus {
  kOk,             ///< continued on the branch
  kJumped,         ///< at least one jump (see the step result's events)
  kNoEquilibrium,  ///< no stable equilibrium found (state unchanged)
  kInvalidInput,   ///< non-finite Z or an uninitialized state
};

/// Events of one step (jumps, neck changes), with time 0: the caller stamps the time.
struct QuasiStaticStepResult {
  static constexpr int kMaxEvents = 6;
  std::array<SlaveEvent, kMaxEvents> events{};
  int num_events = 0;
  int num_force_evaluations = 0;
};

/// Constant model; the state lives in QuasiStaticState.
class QuasiStaticSlave {
 public:
  /// Validates `tip_sample` and `stiffness` (> 0, N/m). Throws common::ValidationError.
  QuasiStaticSlave(const contact::TipSampleContactParams& tip_sample, double stiffness,
                   const QuasiStaticOptions& options = {});

  /// The equilibrium at Z reached from far away (out of contact if Z > a0 and one exists), neck as given.
  QuasiStaticStatus Initialize(double piezo_position, bool neck_formed, QuasiStaticState* state) const noexcept;

  /// Moves the piezo to `piezo_position` and follows the equilibrium; `result` (optional) receives the events.
  QuasiStaticStatus Step(double piezo_position, QuasiStaticState* state,
                         QuasiStaticStepResult* result = nullptr) const noexcept;

  const contact::TipSampleContact& tip_sample() const noexcept { return contact_; }
  double stiffness() const noexcept { return stiffness_; }
  /// F_ts(d) with gap rate 0 in the given neck and contact-branch states, N and N/m.
  common::ForceGradient<double> CalcForce(bool neck_formed, bool in_contact, double gap) const noexcept {
    return contact_.CalcForces<double>(neck_formed, in_contact, gap, 0.0).Total();
  }

 private:
  struct Solver;
  /// Fills the jump of a step that left the branch of `before`: at the end of that branch (the fold or kink
  /// inside the step), the landing equilibrium at the same Z. false if the end cannot be located.
  bool LocateJump(const QuasiStaticState& before, double piezo_position, SlaveEvent* event,
                  int* evaluations) const noexcept;
  /// The jump from the last stable state (gap, F_ts = force; Z = gap − force/k_c) to the equilibrium found by
  /// marching from just past `gap` in `direction` (±1, the piezo motion) at that Z with the given neck state.
  /// false if none is found.
  bool Land(double gap, double force, int direction, bool neck_formed, SlaveEvent* event,
            int* evaluations) const noexcept;
  /// A threshold crossed on the branch (contact-branch end, neck formation or rupture): the state at `gap` with
  /// the force of the side the tip comes from (Z = gap − force_before/k_c).
  SlaveEvent CrossingEvent(SlaveEventType type, double gap, double force_before, double force_after) const noexcept;
  contact::TipSampleContact contact_;
  double stiffness_;
  QuasiStaticOptions options_;
  double contact_gap_;
  double rupture_distance_;  // 0 without a capillary neck model
  double formation_gap_;     // 0 without a capillary neck model
};

/// The quasi-static SlaveModel: an ideal piezo (Z = command at the end of each tick) and QuasiStaticSlave.
/// Velocities are the finite differences over the tick.
class QuasiStaticSlaveModel final : public SlaveModel {
 public:
  explicit QuasiStaticSlaveModel(const SlaveParams& params, const QuasiStaticOptions& options = {});

  SlaveStatus Reset(double piezo_position, bool neck_formed, SlaveOutput* output) noexcept override;
  SlaveStatus Advance(double piezo_command, double dt, SlaveOutput* output) noexcept override;
  std::string_view failure_message() const noexcept override;
  SlaveModelKind kind() const noexcept override { return SlaveModelKind::kQuasiStatic; }
  double cantilever_stiffness() const noexcept override { return slave_.stiffness(); }
  const contact::TipSampleContact& tip_sample() const noexcept override { return slave_.tip_sample(); }

  const QuasiStaticState& state() const noexcept { return state_; }

 private:
  void Fill(double previous_piezo, double previous_gap, double dt, SlaveOutput* output) const noexcept;

  QuasiStaticSlave slave_;
  QuasiStaticState state_{};
  double time_ = 0.0;
  std::array<char, 512> message_{};
};

}  // namespace nanoteleop::simulation
