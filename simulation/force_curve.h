#pragma once
/// Force spectroscopy driver: approach from `start` down to `end` (or until the cantilever force reaches
/// `trigger_force`), then retract to `retract_end`, at constant `speed`, with either slave model
/// [docs/models.md §8: zero line, attractive regime, jump-to-contact, contact line, retraction, jump-off-contact].
///
/// The piezo command is a ramp advanced by `tick` per call of SlaveModel::Advance (the last move of each segment,
/// clipped at `end`/`retract_end`, by the proportionally shorter time, so the ramp is the same for every tick); a
/// sample is recorded every `output_interval` (rounded to whole ticks), at the turning point and at the end.
/// Summary (events and extrema come from the slave, not from the sample grid, so for the dynamic model they do
/// not depend on `tick` or `output_interval` beyond the integration tolerance):
///   jump-in      quasi-static: the first jump event on approach, located at the fold itself (see
///                quasi_static_slave.h): Z where the branch vanished, the last stable gap and the force there,
///                independent of the piezo grid. Dynamic: the first kFoldReached event on approach — the
///                root of ∂F_ts/∂d − k_c out of contact (the fold of the static branch, where the tip starts to
///                fall), or a neck formation that lifts ∂F_ts/∂d past k_c: actual stage Z, gap and F_ts there (for
///                a neck: F_ts without the neck). Absent (std::nullopt) when the approach shows no instability
///                (stiff levers).
///   pull-off     the largest adhesive cantilever force −k_c·δ (δ < 0) on retraction, over samples, event states
///                and (dynamic) the deflection minima between ticks (root δ̇ = 0), and the stage Z there.
///                Quasi-statically the extremes are event states and exact: the end of the contact branch (a smooth
///                fold, or the kink at d = a0 of a DMT-M contact on a soft lever, where F = −2πRW) or, without a
///                jump, the crossing of a0. Only reported when the tip was released (pull_off_status); otherwise
///                std::nullopt.
///   pull-off status  released: the tip was out of contact at the end of the curve after touching the sample
///                (both models); never released within retract_end: still in contact at retract_end; no contact:
///                the tip never touched the sample; incomplete: the slave failed before the tip was released.
///   pull-off branch end  quasi-static and released only: fold (a smooth fold, ∂F_ts/∂d = k_c), kink (the contact
///                branch ended at a kink of F_ts, d = a0 for DMT-M: ∂F_ts/∂d steps past k_c there, no fold exists),
///                no jump (the branch crossed a0 continuously: stiff lever; the pull-off is the force at a0).
///   max indentation  max(δ(d), 0) over the curve, δ(d) the contact law's indentation (a0 − d for hertz/dmt,
///                d_f + δ_s − d for jkr/maugis_dugdale, contact/tip_sample_contact.h): ticks and (dynamic) the gap
///                minima between ticks (root ḋ = 0 in contact), so the impact peak after jump-in is included.
///   real-time factor simulated time / wall time.
/// Units SI. Force sign: cantilever force k_c·δ < 0 when the tip is pulled down (adhesion).

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "simulation/slave_model.h"

namespace nanoteleop::simulation {

struct ForceCurveParams {
  double start = 20e-9;          ///< piezo height above the surface at the start, m
  double end = -10e-9;           ///< lowest piezo position of the approach, m (< start)
  std::optional<double> trigger_force;  ///< N (> 0): stop the approach when k_c·δ ≥ this
  double retract_end = 150e-9;   ///< piezo position at the end of the retraction, m (> end)
  double speed = 1e-6;           ///< m/s (> 0)
  double tick = 1e-5;            ///< s, the SlaveModel::Advance interval (> 0)
  double output_interval = 1e-4; ///< s (≥ tick)
  bool neck_formed_initially = false;

  /// "force_curve.speed (0 m/s) must be > 0".
  void ValidateOrThrow() const;
};

enum class ForceCurveSegment { kApproach, kRetract };

struct ForceCurveSample {
  double time_s = 0.0;
  double piezo_position_m = 0.0;
  double deflection_m = 0.0;
  double gap_m = 0.0;
  double force_N = 0.0;              ///< cantilever force k_c·δ (what the deflection sensor measures)
  double tip_sample_force_N = 0.0;   ///< F_ts
  ForceCurveSegment segment = ForceCurveSegment::kApproach;
};

enum class PullOffStatus { kReleased, kNeverReleased, kNoContact, kIncomplete };
/// "released", "never released within retract_end", "no contact", "incomplete".
std::string_view PullOffStatusName(PullOffStatus status) noexcept;

enum class PullOffBranchEnd { kFold, kKink, kNoJump };
/// "fold", "kink", "no jump".
std::string_view PullOffBranchEndName(PullOffBranchEnd end) noexcept;

struct ForceCurveSummary {
  std::optional<double> jump_in_piezo_position_m;
  std::optional<double> jump_in_gap_m;
  std::optional<double> jump_in_force_N;
  std::optional<double> pull_off_force_N;           ///< magnitude, ≥ 0; only when released
  std::optional<double> pull_off_piezo_position_m;  ///< only when released
  PullOffStatus pull_off_status = PullOffStatus::kNoContact;
  std::optional<PullOffBranchEnd> pull_off_branch_end;  ///< quasi-static and released only
  double max_indentation_m = 0.0;
  bool trigger_reached = false;
  double wall_time_s = 0.0;
  double simulated_time_s = 0.0;
  double real_time_factor = 0.0;
  long num_ticks = 0;
  /// Events the slave found but a tick could not store (more than SlaveOutput::kMaxEvents in one tick, e.g. an
  /// undamped tip bouncing during a long tick): missing from ForceCurveResult::events.
  long num_events_dropped = 0;
};

struct ForceCurveResult {
  SlaveStatus status = SlaveStatus::kOk;
  std::string message;  ///< the slave's failure message, empty on success
  std::vector<ForceCurveSample> samples;
  std::vector<SlaveEvent> events;  ///< every event, with its segment implied by its time
  ForceCurveSummary summary;
};

/// Runs the curve on `slave` (Reset at `start`). `on_sample`, if set, is called for every sample as well.
/// Throws common::ValidationError for bad params; slave failures are returned in `status`/`message`, with the
/// samples up to the failure.
ForceCurveResult RunForceCurve(SlaveModel& slave, const ForceCurveParams& params,
                               const std::function<void(const ForceCurveSample&)>& on_sample = {});

}  // namespace nanoteleop::simulation
