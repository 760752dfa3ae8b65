#include "simulation/force_curve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "common/validation.h"

namespace nanoteleop::simulation {

void ForceCurveParams::ValidateOrThrow() const {
  const common::Validator v("force_curve");
  v.Finite("start", start, "m");
  v.Finite("end", end, "m");
  v.Require(end < start, "end", end, "m", "< start");
  v.Require(retract_end > end, "retract_end", retract_end, "m", "> end");
  if (trigger_force) v.Positive("trigger_force", *trigger_force, "N");
  v.Positive("speed", speed, "m/s");
  v.Positive("tick", tick, "s");
  v.Require(output_interval >= tick, "output_interval", output_interval, "s", ">= tick");
}

std::string_view PullOffStatusName(PullOffStatus status) noexcept {
  switch (status) {
    case PullOffStatus::kReleased:
      return "released";
    case PullOffStatus::kNeverReleased:
      return "never released within retract_end";
    case PullOffStatus::kNoContact:
      return "no contact";
    case PullOffStatus::kIncomplete:
      return "incomplete";
  }
  return "incomplete";
}

std::string_view PullOffBranchEndName(PullOffBranchEnd end) noexcept {
  switch (end) {
    case PullOffBranchEnd::kFold:
      return "fold";
    case PullOffBranchEnd::kKink:
      return "kink";
    case PullOffBranchEnd::kNoJump:
      return "no jump";
  }
  return "no jump";
}

namespace {

// Quasi-static jumps, and the dynamic model's fold of the static branch (a root of the plant, tick-independent).
bool IsJumpIn(const SlaveEvent& e) {
  return e.type == SlaveEventType::kJumpToContact || e.type == SlaveEventType::kJump ||
         e.type == SlaveEventType::kFoldReached;
}

}  // namespace

ForceCurveResult RunForceCurve(SlaveModel& slave, const ForceCurveParams& params,
                               const std::function<void(const ForceCurveSample&)>& on_sample) {
  params.ValidateOrThrow();
  ForceCurveResult result;
  ForceCurveSummary& summary = result.summary;
  const double k = slave.cantilever_stiffness();
  const contact::TipSampleContact& tip_sample = slave.tip_sample();
  const long output_every = std::max(1L, std::lround(params.output_interval / params.tick));
  const double step = params.speed * params.tick;
  const double travel = (params.start - params.end) + (params.retract_end - params.end);
  result.samples.reserve(static_cast<std::size_t>(travel / step / static_cast<double>(output_every)) + 16);

  const auto wall_start = std::chrono::steady_clock::now();
  SlaveOutput output;
  SlaveStatus status = slave.Reset(params.start, params.neck_formed_initially, &output);
  ForceCurveSegment segment = ForceCurveSegment::kApproach;

  auto record = [&](const SlaveState& s) {
    ForceCurveSample sample;
    sample.time_s = s.time;
    sample.piezo_position_m = s.piezo_position;
    sample.deflection_m = s.deflection;
    sample.gap_m = s.gap;
    sample.force_N = s.cantilever_force;
    sample.tip_sample_force_N = s.tip_sample_force;
    sample.segment = segment;
    result.samples.push_back(sample);
    if (on_sample) on_sample(sample);
  };
  double pull_off_force = 0.0;
  double pull_off_piezo = 0.0;
  auto consider_pull_off = [&](double deflection, double piezo) {
    const double adhesive = -k * deflection;
    if (segment == ForceCurveSegment::kRetract && adhesive > pull_off_force) {
      pull_off_force = adhesive;
      pull_off_piezo = piezo;
    }
  };
  // Contact history for the pull-off status: touched at all, and how the tip last left contact on retraction.
  bool touched = false;
  std::optional<PullOffBranchEnd> release;

  if (status != SlaveStatus::kOk) {
    result.status = status;
    result.message = std::string(slave.failure_message());
    return result;
  }
  record(output.state);
  touched = output.state.in_contact;
  bool in_contact_now = output.state.in_contact;
  double command = params.start;
  long tick_index = 0;
  double simulated_time = 0.0;
  bool jump_found = false;
  for (;;) {
    const bool approach = segment == ForceCurveSegment::kApproach;
    const double previous_command = command;
    command = approach ? std::max(params.end, command - step) : std::min(params.retract_end, command + step);
    // A move clipped at end/retract_end takes proportionally less time, so the command is the same ramp at
    // `speed` whatever the tick (dt > 0: the segment turns as soon as the command reaches its end).
    const double dt = params.tick * std::min(1.0, std::abs(command - previous_command) / step);
    status = slave.Advance(command, dt, &output);
    if (status != SlaveStatus::kOk) break;
    ++tick_index;
    simulated_time += dt;
    const SlaveState& s = output.state;
    summary.num_events_dropped += output.num_events_dropped;
    for (int i = 0; i < output.num_events; ++i) {
      const SlaveEvent& e = output.events[static_cast<std::size_t>(i)];
      result.events.push_back(e);
      if (approach && !jump_found && IsJumpIn(e)) {
        jump_found = true;
        summary.jump_in_piezo_position_m = e.piezo_position;
        summary.jump_in_gap_m = e.gap_before;
        summary.jump_in_force_N = e.force_before;
      }
      consider_pull_off(e.deflection_before, e.piezo_position);
      consider_pull_off(e.deflection_after, e.piezo_position);
      if (e.type == SlaveEventType::kJumpToContact || e.type == SlaveEventType::kContactMade) touched = true;
      if (!approach && e.type == SlaveEventType::kJumpOffContact) {
        release = e.branch_ended_at_kink ? PullOffBranchEnd::kKink : PullOffBranchEnd::kFold;
      } else if (!approach && e.type == SlaveEventType::kContactLost) {
        release = PullOffBranchEnd::kNoJump;
      }
    }
    touched = touched || s.in_contact;
    in_contact_now = s.in_contact;
    if (approach && !jump_found) {
      bool neck_pull_in = false;
      SlaveEvent neck_event;
      for (int i = 0; i < output.num_events; ++i) {
        const SlaveEvent& e = output.events[static_cast<std::size_t>(i)];
        if (e.type == SlaveEventType::kNeckFormed && !neck_pull_in) {
          neck_pull_in = true;
          neck_event = e;
        }
      }
      // The quasi-static model reports its jumps as events; the dynamic one its fold (kFoldReached, above).
      const double after = s.force_gradient - k;
      if (slave.kind() == SlaveModelKind::kQuasiStatic && neck_pull_in && (s.in_contact || after >= 0.0)) {
        jump_found = true;
        summary.jump_in_piezo_position_m = neck_event.piezo_position;
        summary.jump_in_gap_m = neck_event.gap_before;
        summary.jump_in_force_N = neck_event.force_before;
      }
    }
    consider_pull_off(s.deflection, s.piezo_position);
    summary.max_indentation_m = std::max(summary.max_indentation_m, tip_sample.CalcIndentation(s.gap));
    if (output.extrema.valid) {  // the dynamic model's minima between the ticks
      consider_pull_off(output.extrema.min_deflection, output.extrema.min_deflection_piezo_position);
      summary.max_indentation_m =
          std::max(summary.max_indentation_m, tip_sample.CalcIndentation(output.extrema.min_gap));
    }

    const bool triggered = approach && params.trigger_force && s.cantilever_force >= *params.trigger_force;
    const bool turn = approach && (triggered || command <= params.end);
    const bool finished = !approach && command >= params.retract_end;
    if (tick_index % output_every == 0 || turn || finished) record(s);
    if (triggered) summary.trigger_reached = true;
    if (turn) segment = ForceCurveSegment::kRetract;
    if (finished) break;
  }
  const auto wall_end = std::chrono::steady_clock::now();
  summary.num_ticks = tick_index;
  summary.simulated_time_s = simulated_time;
  summary.wall_time_s = std::chrono::duration<double>(wall_end - wall_start).count();
  summary.real_time_factor = summary.wall_time_s > 0.0 ? summary.simulated_time_s / summary.wall_time_s : 0.0;
  summary.max_indentation_m = std::max(summary.max_indentation_m, 0.0);
  const bool released = touched && segment == ForceCurveSegment::kRetract && !in_contact_now;
  if (released) {
    summary.pull_off_status = PullOffStatus::kReleased;
    summary.pull_off_force_N = pull_off_force;
    summary.pull_off_piezo_position_m = pull_off_piezo;
    if (slave.kind() == SlaveModelKind::kQuasiStatic) summary.pull_off_branch_end = release;
  } else {
    summary.pull_off_status = status != SlaveStatus::kOk ? PullOffStatus::kIncomplete
                              : !touched                   ? PullOffStatus::kNoContact
                                                           : PullOffStatus::kNeverReleased;
  }
  result.status = status;
  if (status != SlaveStatus::kOk) result.message = std::string(slave.failure_message());
  return result;
}

}  // namespace nanoteleop::simulation
