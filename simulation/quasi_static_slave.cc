#include "simulation/quasi_static_slave.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/validation.h"

namespace nanoteleop::simulation {

void QuasiStaticOptions::ValidateOrThrow() const {
  const common::Validator v("quasi_static");
  v.Positive("gap_tolerance", gap_tolerance, "m");
  v.NonNegative("relative_tolerance", relative_tolerance, "");
  v.Positive("max_iterations", max_iterations, "");
  v.Positive("max_search_step", max_search_step, "m");
  v.GreaterThan("max_search_distance", max_search_distance, "m", max_search_step, "> max_search_step");
}

namespace {

const contact::TipSampleContactParams& Validated(const contact::TipSampleContactParams& params, double stiffness,
                                                 const QuasiStaticOptions& options) {
  params.ValidateOrThrow();
  common::Validator("quasi_static").Positive("stiffness", stiffness, "N/m");
  options.ValidateOrThrow();
  return params;
}

double Below(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }

int Sign(double x) { return (x > 0.0) - (x < 0.0); }

}  // namespace

/// One solve at fixed Z and neck state. Counts force evaluations.
struct QuasiStaticSlave::Solver {
  const QuasiStaticSlave& s;
  double z;
  bool neck;
  bool contact;  // the contact-branch state the force law is evaluated in
  /// Sign of the piezo motion that led here (0: none); the jump direction when the branch is lost exactly at a
  /// fold, where r = r' = 0 gives no direction.
  int motion = 0;
  int evaluations = 0;

  struct Eval {
    double r = 0.0;
    double rp = 0.0;
  };

  enum class Outcome { kConverged, kLost, kFailed };

  Eval At(double d) {
    ++evaluations;
    const common::ForceGradient<double> f = s.CalcForce(neck, contact, d);
    return {s.stiffness_ * (d - z) - f.force, s.stiffness_ - f.gradient};
  }

  double Tolerance(double d) const { return s.options_.gap_tolerance + s.options_.relative_tolerance * std::abs(d); }

  /// Root in [lo, hi] where r(lo) and r(hi) have opposite signs: Newton with bisection fallback. Returns the
  /// evaluated point of smallest |r| (the bracket ends included), so a root at rounding level is never traded for
  /// a bisection midpoint.
  bool Bracketed(double lo, double hi, double* root) {
    if (lo > hi) std::swap(lo, hi);
    const Eval e_lo = At(lo);
    const Eval e_hi = At(hi);
    const int sign_lo = Sign(e_lo.r);
    double best = std::abs(e_lo.r) < std::abs(e_hi.r) ? lo : hi;
    double best_r = std::min(std::abs(e_lo.r), std::abs(e_hi.r));
    double x = 0.5 * (lo + hi);
    for (int i = 0; i < 4 * s.options_.max_iterations; ++i) {
      const Eval e = At(x);
      if (std::abs(e.r) < best_r) {
        best_r = std::abs(e.r);
        best = x;
      }
      if (e.r == 0.0) break;
      if (Sign(e.r) == sign_lo) {
        lo = x;
      } else {
        hi = x;
      }
      double next = e.rp != 0.0 ? x - e.r / e.rp : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      const bool done = std::abs(next - x) <= Tolerance(x) || hi - lo <= Tolerance(x);
      x = next;
      if (done) {
        const Eval last = At(x);
        if (std::abs(last.r) < best_r) best = x;
        *root = best;
        return true;
      }
    }
    *root = best;
    return best_r == 0.0;
  }

  /// The kinks of F_ts at this neck and contact-branch state: a0 (where the long-range terms saturate), the end
  /// of the contact law (d_f approaching, d_r in contact; a0 for hertz/dmt) and the neck rupture.
  int Breakpoints(std::array<double, 3>* points) const {
    int n = 0;
    (*points)[static_cast<std::size_t>(n++)] = s.contact_gap_;
    const double contact_end = contact ? s.contact_.release_gap() : s.contact_.formation_gap();
    if (contact_end != s.contact_gap_) (*points)[static_cast<std::size_t>(n++)] = contact_end;
    if (neck && s.rupture_distance_ > s.contact_gap_) (*points)[static_cast<std::size_t>(n++)] = s.rupture_distance_;
    return n;
  }

  /// Continues the stable branch from d0. On kLost, *d = the point where it was lost.
  Outcome Continue(double d0, double* d) {
    double x = d0;
    Eval e = At(x);
    if (e.r == 0.0 && e.rp > 0.0) {
      *d = x;
      return Outcome::kConverged;
    }
    if (!(e.rp > 0.0)) {
      *d = x;
      return Outcome::kLost;
    }
    const int s0 = Sign(e.r);
    std::array<double, 3> kinks{};
    const int num_kinks = Breakpoints(&kinks);
    for (int it = 0; it < s.options_.max_iterations; ++it) {
      double next = x - e.r / e.rp;
      // Never jump over a kink: visit it and check both sides.
      int crossed = -1;
      for (int k = 0; k < num_kinks; ++k) {
        const double b = kinks[static_cast<std::size_t>(k)];
        if ((x >= b && next < b) || (x < b && next >= b)) {
          if (crossed < 0 || std::abs(b - x) < std::abs(kinks[static_cast<std::size_t>(crossed)] - x)) crossed = k;
        }
      }
      if (crossed >= 0) {
        const double b = kinks[static_cast<std::size_t>(crossed)];
        const double near = x >= b ? b : Below(b);
        const double far = x >= b ? Below(b) : b;
        const Eval en = At(near);
        if (Sign(en.r) != s0) {
          if (!Bracketed(x, near, d)) return Outcome::kFailed;
          return At(*d).rp > 0.0 ? Outcome::kConverged : Lost(*d, d);
        }
        if (!(en.rp > 0.0)) return Lost(near, d);
        const Eval ef = At(far);
        if (Sign(ef.r) != s0) {  // a force step at the kink
          *d = far;
          return ef.rp > 0.0 ? Outcome::kConverged : Outcome::kLost;
        }
        if (!(ef.rp > 0.0)) return Lost(far, d);
        x = far;
        e = ef;
        continue;
      }
      const Eval en = At(next);
      if (en.rp > 0.0 && std::abs(en.r) <= en.rp * Tolerance(next)) {  // the next Newton step would be negligible
        *d = next;
        return Outcome::kConverged;
      }
      if (Sign(en.r) != s0 && en.r != 0.0) {
        if (!Bracketed(x, next, d)) return Outcome::kFailed;
        return At(*d).rp > 0.0 ? Outcome::kConverged : Lost(*d, d);
      }
      if (!(en.rp > 0.0)) return Lost(next, d);
      const bool done = std::abs(next - x) <= Tolerance(next) || en.r == 0.0;
      x = next;
      e = en;
      if (done) {
        *d = x;
        return Outcome::kConverged;
      }
    }
    *d = x;
    return Outcome::kFailed;
  }

  Outcome Lost(double where, double* d) {
    *d = where;
    return Outcome::kLost;
  }

  /// After the branch was lost at `from`: march in the direction that reduces |r| until r changes sign, then
  /// bracket; the root must be stable.
  bool Jump(double from, double* d) {
    const Eval e0 = At(from);
    int s0 = Sign(e0.r);
    if (s0 == 0 && (e0.rp > 0.0 || motion == 0)) {
      *d = from;
      return e0.rp > 0.0;
    }
    if (s0 == 0) s0 = -motion;  // beyond a fold r takes the sign that drives the tip along the motion
    const double direction = s0 > 0 ? -1.0 : 1.0;
    double a = from;
    double step = 1e-12;
    double travelled = 0.0;
    while (travelled < s.options_.max_search_distance) {
      const double b = a + direction * step;
      const Eval eb = At(b);
      if (Sign(eb.r) != s0) {
        double root = b;
        if (eb.r != 0.0 && !Bracketed(a, b, &root)) return false;
        if (At(root).rp > 0.0) {
          *d = root;
          return true;
        }
        // An unstable root: keep marching beyond it.
        return false;
      }
      travelled += step;
      a = b;
      step = std::min(2.0 * step, s.options_.max_search_step);
    }
    return false;
  }

  /// An equilibrium candidate on a branch: the gap, F_ts there and the stability r' = k_c − ∂F_ts/∂d; the piezo
  /// position that holds it is Z(d) = d − F_ts(d)/k_c.
  struct BranchPoint {
    double gap = 0.0;
    double force = 0.0;
    double stability = 0.0;
  };

  BranchPoint Point(double d) {
    ++evaluations;
    const common::ForceGradient<double> f = s.CalcForce(neck, contact, d);
    return {d, f.force, s.stiffness_ - f.gradient};
  }

  double PiezoAt(const BranchPoint& p) const { return p.gap - p.force / s.stiffness_; }

  /// The last stable point of a smooth fold between `lo` (r' > 0) and `hi` (r' ≤ 0) of one smooth piece of F_ts:
  /// regula falsi (Illinois) on r', bisection when an estimate is not strictly inside. Returns the stable end.
  BranchPoint LocateFold(BranchPoint lo, BranchPoint hi) {
    double weight_lo = 1.0, weight_hi = 1.0;
    int last_side = 0;
    for (int i = 0; i < 4 * s.options_.max_iterations; ++i) {
      if (std::abs(hi.gap - lo.gap) <= Tolerance(lo.gap)) break;
      const double f_lo = weight_lo * lo.stability;
      const double f_hi = weight_hi * hi.stability;
      double x = f_lo != f_hi ? (lo.gap * f_hi - hi.gap * f_lo) / (f_hi - f_lo) : 0.5 * (lo.gap + hi.gap);
      if (!(std::min(lo.gap, hi.gap) < x && x < std::max(lo.gap, hi.gap))) x = 0.5 * (lo.gap + hi.gap);
      const BranchPoint m = Point(x);
      if (m.stability > 0.0) {
        lo = m;
        weight_lo = 1.0;
        if (last_side == 1) weight_hi *= 0.5;
        last_side = 1;
      } else {
        hi = m;
        weight_hi = 1.0;
        if (last_side == -1) weight_lo *= 0.5;
        last_side = -1;
      }
    }
    return lo;
  }

  /// Where the stable branch through `start` (an equilibrium of an earlier piezo position) ends when it is followed
  /// in `direction` (+1: the piezo and the gap rise; −1: they fall) towards this solver's piezo position z: the
  /// first point where Z(d) stops moving in `direction` — a smooth fold (r' = 0), or a kink of F_ts where r' on the
  /// far side is ≤ 0 or F_ts steps against the motion (the tip then sits at the kink while Z crosses the step).
  /// Marches in d with doubling steps, never across a kink. false when the branch reaches z first (it did not end
  /// in this step) or the search gives up.
  bool LocateBranchEnd(double start, int direction, BranchPoint* end, bool* at_kink) {
    const double sense = direction > 0 ? 1.0 : -1.0;
    BranchPoint a = Point(start);
    if (!(a.stability > 0.0)) return false;
    std::array<double, 3> kinks{};
    const int num_kinks = Breakpoints(&kinks);
    // The solver lost the branch at z, so it ends before z up to the resolution of that decision (a fold within
    // ~1e-18 m of z in Z can be declared lost): a branch reaching 1e-9·|z| past z did not end in this step.
    const double z_slack = 1e-9 * std::abs(z) + s.options_.gap_tolerance;
    const auto beyond_z = [&](const BranchPoint& p) { return sense * (PiezoAt(p) - z) > z_slack; };
    double step = std::max(std::abs(z - PiezoAt(a)), 1e-15);
    double travelled = 0.0;
    while (travelled < s.options_.max_search_distance) {
      const double target = a.gap + sense * step;
      int crossed = -1;
      for (int k = 0; k < num_kinks; ++k) {
        const double b = kinks[static_cast<std::size_t>(k)];
        const bool crosses = direction > 0 ? (a.gap < b && target >= b) : (a.gap >= b && target < b);
        if (crosses && (crossed < 0 || std::abs(b - a.gap) < std::abs(kinks[static_cast<std::size_t>(crossed)] - a.gap))) {
          crossed = k;
        }
      }
      if (crossed >= 0) {
        const double b = kinks[static_cast<std::size_t>(crossed)];
        const BranchPoint near = Point(direction > 0 ? Below(b) : b);
        if (!(near.stability > 0.0)) {
          *end = LocateFold(a, near);
          *at_kink = false;
          return true;
        }
        if (beyond_z(near)) return false;
        const BranchPoint far = Point(direction > 0 ? b : Below(b));
        if (sense * (PiezoAt(far) - PiezoAt(near)) < 0.0) {  // F_ts steps against the motion
          *end = near;
          *at_kink = true;
          return true;
        }
        if (beyond_z(far)) return false;
        if (!(far.stability > 0.0)) {
          *end = far;
          *at_kink = true;
          return true;
        }
        travelled += std::abs(far.gap - a.gap);
        a = far;
        continue;
      }
      const BranchPoint p = Point(target);
      if (!(p.stability > 0.0)) {
        *end = LocateFold(a, p);
        *at_kink = false;
        return true;
      }
      if (beyond_z(p)) return false;
      a = p;
      travelled += step;
      step = std::min(2.0 * step, s.options_.max_search_step);
    }
    return false;
  }

  /// Continue, and jump if the branch is lost. *jumped tells which.
  bool Solve(double d0, double* d, bool* jumped) {
    *jumped = false;
    double x = d0;
    const Outcome outcome = Continue(d0, &x);
    if (outcome == Outcome::kConverged) {
      *d = x;
      return true;
    }
    if (outcome == Outcome::kFailed) return false;
    *jumped = true;
    // A tip that loses the contact branch has left it (the neck broke): it lands on the out-of-contact law. For
    // hertz and dmt both laws are the same.
    contact = false;
    return Jump(x, d);
  }

  /// True when d is a stable root of r to the convergence tolerance.
  bool IsEquilibrium(double d) {
    const Eval e = At(d);
    return e.rp > 0.0 && std::abs(e.r) <= e.rp * Tolerance(d);
  }
};

QuasiStaticSlave::QuasiStaticSlave(const contact::TipSampleContactParams& tip_sample, double stiffness,
                                   const QuasiStaticOptions& options)
    : contact_(Validated(tip_sample, stiffness, options)), stiffness_(stiffness), options_(options) {
  contact_gap_ = contact_.contact_gap();
  const nanophysics::CapillaryModel* capillary = contact_.interaction().capillary();
  rupture_distance_ = capillary && capillary->can_form_neck() ? capillary->rupture_distance() : 0.0;
  formation_gap_ = capillary && capillary->can_form_neck() ? capillary->formation_gap() : 0.0;
}

namespace {

void Store(const QuasiStaticSlave& slave, double z, double d, nanophysics::CapillaryNeckState neck, bool in_contact,
           QuasiStaticState* state) {
  const common::ForceGradient<double> f = slave.CalcForce(neck.formed, in_contact, d);
  state->piezo_position = z;
  state->gap = d;
  state->deflection = d - z;
  state->force = f.force;
  state->gradient = f.gradient;
  state->in_contact = in_contact;
  state->neck = neck;
  state->initialized = true;
}

SlaveEventType JumpType(bool before_contact, bool after_contact) {
  if (!before_contact && after_contact) return SlaveEventType::kJumpToContact;
  if (before_contact && !after_contact) return SlaveEventType::kJumpOffContact;
  return SlaveEventType::kJump;
}

}  // namespace

bool QuasiStaticSlave::LocateJump(const QuasiStaticState& before, double piezo_position, SlaveEvent* event,
                                  int* evaluations) const noexcept {
  const int direction = piezo_position > before.piezo_position ? 1 : -1;
  Solver branch{*this, piezo_position, before.neck.formed, before.in_contact};
  Solver::BranchPoint end;
  bool at_kink = false;
  const bool located = branch.LocateBranchEnd(before.gap, direction, &end, &at_kink);
  *evaluations += branch.evaluations;
  if (!located || !Land(end.gap, end.force, direction, before.neck.formed, event, evaluations)) {
    return false;
  }
  event->branch_ended_at_kink = at_kink;
  return true;
}

bool QuasiStaticSlave::Land(double gap, double force, int direction, bool neck_formed, SlaveEvent* event,
                            int* evaluations) const noexcept {
  const double deflection = force / stiffness_;
  const double piezo = gap - deflection;
  Solver landing{*this, piezo, neck_formed, false};  // a jump lands on the out-of-contact law (see Solve)
  landing.motion = direction;
  // March from just past the end, where the residual's sign points towards the other branch.
  const double start = gap * (1.0 + direction * 1e-6);
  double landed = start;
  const bool ok = landing.Jump(start, &landed);
  *evaluations += landing.evaluations;
  if (!ok) return false;
  event->piezo_position = piezo;
  event->gap_before = gap;
  event->deflection_before = deflection;
  event->force_before = force;
  event->gap_after = landed;
  event->deflection_after = landed - piezo;
  event->force_after = CalcForce(neck_formed, contact_.UpdateContactBranch(false, landed), landed).force;
  return true;
}

SlaveEvent QuasiStaticSlave::CrossingEvent(SlaveEventType type, double gap, double force_before,
                                           double force_after) const noexcept {
  SlaveEvent event;
  event.type = type;
  event.gap_before = event.gap_after = gap;
  event.deflection_before = event.deflection_after = force_before / stiffness_;
  event.piezo_position = gap - event.deflection_before;
  event.force_before = force_before;
  event.force_after = force_after;
  return event;
}

QuasiStaticStatus QuasiStaticSlave::Initialize(double piezo_position, bool neck_formed,
                                               QuasiStaticState* state) const noexcept {
  if (!std::isfinite(piezo_position) || state == nullptr) return QuasiStaticStatus::kInvalidInput;
  nanophysics::CapillaryNeckState neck{neck_formed && rupture_distance_ > 0.0};
  // Reached from far away: the approach law (not in contact), then the branch state at the equilibrium.
  Solver solver{*this, piezo_position, neck.formed, false};
  const double formation_gap = contact_.formation_gap();
  const double guess = piezo_position > formation_gap ? piezo_position : Below(formation_gap);
  double d = guess;
  bool jumped = false;
  if (!solver.Solve(guess, &d, &jumped)) return QuasiStaticStatus::kNoEquilibrium;
  // A neck can only persist below the rupture distance.
  if (neck.formed && d >= rupture_distance_) neck.formed = false;
  Store(*this, piezo_position, d, neck, contact_.UpdateContactBranch(false, d), state);
  return QuasiStaticStatus::kOk;
}

QuasiStaticStatus QuasiStaticSlave::Step(double piezo_position, QuasiStaticState* state,
                                         QuasiStaticStepResult* result) const noexcept {
  if (!std::isfinite(piezo_position) || state == nullptr || !state->initialized) {
    return QuasiStaticStatus::kInvalidInput;
  }
  if (result) {
    result->num_events = 0;
    result->num_force_evaluations = 0;
  }
  auto add_event = [&](const SlaveEvent& event) {
    if (result && result->num_events < QuasiStaticStepResult::kMaxEvents) {
      result->events[static_cast<std::size_t>(result->num_events++)] = event;
    }
  };
  const QuasiStaticState before = *state;
  nanophysics::CapillaryNeckState neck = state->neck;
  bool contact = state->in_contact;
  double d_start = state->gap;
  bool any_jump = false;
  int evaluations = 0;
  // A threshold the branch of the previous step crossed within this step without a jump (the contact-branch end,
  // the neck's formation gap or rupture distance): the state there, where a jump the change causes starts.
  struct Crossing {
    bool located = false;
    bool from_contact = false;
    double gap = 0.0;
    double force = 0.0;
  } crossing;
  const int motion = Sign(piezo_position - before.piezo_position);
  // At most: solve, then a re-solve after each neck change (formation, rupture) and after a contact-branch end
  // that leaves the tip off its equilibrium (the step at d_r).
  for (int pass = 0; pass < 5; ++pass) {
    Solver solver{*this, piezo_position, neck.formed, contact};
    if (pass == 0) solver.motion = motion;
    double d = d_start;
    bool jumped = false;
    const bool ok = solver.Solve(d_start, &d, &jumped);
    evaluations += solver.evaluations;
    if (!ok) {
      if (result) result->num_force_evaluations = evaluations;
      *state = before;
      return QuasiStaticStatus::kNoEquilibrium;
    }
    const bool contact_after = contact_.UpdateContactBranch(solver.contact, d);
    if (jumped) {
      any_jump = true;
      SlaveEvent event;
      event.type = JumpType(crossing.located ? crossing.from_contact : contact, contact_after);
      // The first pass follows the branch of the previous step: the jump happened where that branch ended, inside
      // the step. Later passes jump where the threshold of the previous pass was crossed (F_ts steps there).
      const bool located =
          pass == 0 ? LocateJump(before, piezo_position, &event, &evaluations)
                    : crossing.located && Land(crossing.gap, crossing.force, motion, neck.formed, &event,
                                               &evaluations);
      if (located && pass > 0) event.branch_ended_at_kink = true;
      if (!located) {
        event.piezo_position = piezo_position;
        event.gap_before = d_start;
        event.deflection_before = d_start - piezo_position;
        event.force_before = CalcForce(neck.formed, contact, d_start).force;
        event.gap_after = d;
        event.deflection_after = d - piezo_position;
        event.force_after = CalcForce(neck.formed, contact_after, d).force;
      }
      add_event(event);
    }
    // The branch state changes where the two laws agree (below d_f, beyond d_r), except when the solve ended on
    // the step at d_r itself: then the tip is re-solved on the out-of-contact law.
    bool off_equilibrium = false;
    if (contact_after != solver.contact && contact_.release_gap() != contact_.formation_gap()) {
      Solver check{*this, piezo_position, neck.formed, contact_after};
      off_equilibrium = !check.IsEquilibrium(d);
      evaluations += check.evaluations;
    }
    if (pass == 0 && !jumped && contact_after != solver.contact) {
      // The contact-side state at the branch threshold: d_r leaving, d_f entering.
      const bool leaving = solver.contact;
      const double threshold = leaving ? contact_.release_gap() : contact_.formation_gap();
      crossing = {true, leaving, threshold,
                  CalcForce(neck.formed, leaving, leaving ? Below(threshold) : threshold).force};
      if (!off_equilibrium) {
        add_event(CrossingEvent(leaving ? SlaveEventType::kContactLost : SlaveEventType::kContactMade, crossing.gap,
                                crossing.force, CalcForce(neck.formed, !leaving, crossing.gap).force));
      }
    }
    contact = contact_after;
    if (off_equilibrium) {
      d_start = d;
      continue;
    }
    const nanophysics::CapillaryNeckState updated = contact_.UpdateNeck(neck, d, d - state->gap);
    if (updated.formed == neck.formed) {
      Store(*this, piezo_position, d, neck, contact, state);
      if (result) result->num_force_evaluations = evaluations;
      return any_jump ? QuasiStaticStatus::kJumped : QuasiStaticStatus::kOk;
    }
    const SlaveEventType type = updated.formed ? SlaveEventType::kNeckFormed : SlaveEventType::kNeckRuptured;
    const double threshold = updated.formed ? formation_gap_ : rupture_distance_;
    if (pass == 0 && !jumped &&
        (updated.formed ? before.gap > threshold && d <= threshold : before.gap < threshold && d >= threshold)) {
      // On the branch, exactly at the threshold, with the force of the side the tip comes from.
      crossing = {true, contact, threshold,
                  CalcForce(neck.formed, contact, updated.formed ? threshold : Below(threshold)).force};
      add_event(CrossingEvent(type, threshold, crossing.force, CalcForce(updated.formed, contact, threshold).force));
    } else {
      crossing.located = false;
      SlaveEvent event;
      event.type = type;
      event.piezo_position = piezo_position;
      event.gap_before = event.gap_after = d;
      event.deflection_before = event.deflection_after = d - piezo_position;
      event.force_before = CalcForce(neck.formed, contact, d).force;
      event.force_after = CalcForce(updated.formed, contact, d).force;
      add_event(event);
    }
    neck = updated;
    d_start = d;
  }
  Store(*this, piezo_position, d_start, neck, contact, state);
  if (result) result->num_force_evaluations = evaluations;
  return any_jump ? QuasiStaticStatus::kJumped : QuasiStaticStatus::kOk;
}

// ---------------------------------------------------------------------------------------------------------------

QuasiStaticSlaveModel::QuasiStaticSlaveModel(const SlaveParams& params, const QuasiStaticOptions& options)
    : slave_((params.ValidateOrThrow(), params.tip_sample), params.cantilever.stiffness, options) {}

void QuasiStaticSlaveModel::Fill(double previous_piezo, double previous_gap, double dt,
                                 SlaveOutput* output) const noexcept {
  SlaveState& s = output->state;
  s.time = time_;
  s.piezo_position = state_.piezo_position;
  s.piezo_velocity = dt > 0.0 ? (state_.piezo_position - previous_piezo) / dt : 0.0;
  s.gap = state_.gap;
  s.tip_velocity = dt > 0.0 ? (state_.gap - previous_gap) / dt : 0.0;
  s.deflection = state_.deflection;
  s.cantilever_force = slave_.stiffness() * state_.deflection;
  s.tip_sample_force = state_.force;
  s.force_gradient = state_.gradient;
  s.lateral_position = 0.0;
  s.lateral_velocity = 0.0;
  s.in_contact = state_.in_contact;
  s.neck_formed = state_.neck.formed;
}

SlaveStatus QuasiStaticSlaveModel::Reset(double piezo_position, bool neck_formed, SlaveOutput* output) noexcept {
  message_[0] = '\0';
  time_ = 0.0;
  output->ClearEvents();
  const QuasiStaticStatus status = slave_.Initialize(piezo_position, neck_formed, &state_);
  if (status != QuasiStaticStatus::kOk) {
    std::snprintf(message_.data(), message_.size(),
                  "quasi-static slave: no stable equilibrium at piezo position %.9g m (reset)", piezo_position);
    return status == QuasiStaticStatus::kInvalidInput ? SlaveStatus::kInvalidInput : SlaveStatus::kNoEquilibrium;
  }
  Fill(state_.piezo_position, state_.gap, 0.0, output);
  return SlaveStatus::kOk;
}

SlaveStatus QuasiStaticSlaveModel::Advance(double piezo_command, double dt, SlaveOutput* output) noexcept {
  message_[0] = '\0';
  output->ClearEvents();
  if (!(dt > 0.0) || !std::isfinite(piezo_command) || !state_.initialized) {
    std::snprintf(message_.data(), message_.size(),
                  "quasi-static slave: invalid input (piezo command %.9g m, dt %.9g s%s)", piezo_command, dt,
                  state_.initialized ? "" : ", not reset");
    return SlaveStatus::kInvalidInput;
  }
  const double previous_piezo = state_.piezo_position;
  const double previous_gap = state_.gap;
  QuasiStaticStepResult result;
  const QuasiStaticStatus status = slave_.Step(piezo_command, &state_, &result);
  if (status == QuasiStaticStatus::kNoEquilibrium || status == QuasiStaticStatus::kInvalidInput) {
    std::snprintf(message_.data(), message_.size(),
                  "quasi-static slave: no stable equilibrium at t = %.9g s, piezo position %.9g m (previous gap "
                  "%.9g m, neck %s)",
                  time_ + dt, piezo_command, previous_gap, state_.neck.formed ? "formed" : "not formed");
    return status == QuasiStaticStatus::kInvalidInput ? SlaveStatus::kInvalidInput : SlaveStatus::kNoEquilibrium;
  }
  time_ += dt;
  for (int i = 0; i < result.num_events; ++i) {
    SlaveEvent event = result.events[static_cast<std::size_t>(i)];
    event.time = time_;
    output->AddEvent(event);
  }
  Fill(previous_piezo, previous_gap, dt, output);
  return SlaveStatus::kOk;
}

std::string_view QuasiStaticSlaveModel::failure_message() const noexcept { return std::string_view(message_.data()); }

}  // namespace nanoteleop::simulation
