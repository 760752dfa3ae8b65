#include "runner/particle_pushing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "common/quantity.h"
#include "common/text.h"
#include "common/validation.h"
#include "runner/log_writer.h"
#include "runner/scenario_errors.h"

#ifdef NANOTELEOP_HAVE_SESSION
#include "runner/session_loop.h"
#include "contact/particle_pushing.h"
#include "nanophysics/materials.h"
#include "runner/teleoperation.h"
#include "session/session.h"
#endif

namespace nanoteleop::runner {

namespace {

constexpr int kMaxPathVertices = 6;  // 5 strokes with their repositioning fit the fixture's 32 vertices
constexpr double kSettle_s = 0.4;    // hold at the end of a stroke (the hand's ~0.1 s lag settles)

// "60 nm 40 nm" → {"60 nm", "40 nm"}: a token starting a number opens a new quantity, others are its unit.
std::vector<std::string> SplitQuantities(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    const char c = token.front();
    const bool starts_number = (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
    if (starts_number || out.empty()) {
      out.push_back(token);
    } else {
      out.back() += " " + token;
    }
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> ParsePushingPath(const config::Scenario& scenario) {
  constexpr const char* kKey = "pushing.path";
  const std::string& text = scenario.GetText(kKey);
  std::vector<Eigen::Vector2d> path;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    const std::string vertex(common::Trim(std::string_view(text).substr(start, end - start)));
    const std::string label = "vertex " + std::to_string(path.size() + 1);
    const std::vector<std::string> parts = SplitQuantities(vertex);
    if (parts.size() != 2) {
      scenario.Fail(kKey, label + " (\"" + vertex + "\") must be two lengths \"x y\", e.g. \"60 nm 0 nm\"");
    }
    Eigen::Vector2d p;
    for (int i = 0; i < 2; ++i) {
      std::string reason;
      try {
        const common::Quantity q = common::ParseQuantity(parts[static_cast<std::size_t>(i)]);
        reason = common::DimensionMismatch(q, common::dimensions::kLength);
        p[i] = q.value;
      } catch (const common::QuantityError& error) {
        reason = error.what();
      }
      if (!reason.empty()) scenario.Fail(kKey, label + ": \"" + parts[static_cast<std::size_t>(i)] + "\" " + reason);
    }
    if (!path.empty() && p == path.back()) {
      scenario.Fail(kKey, label + " must differ from the vertex before it (a segment needs a length)");
    }
    path.push_back(p);
    start = end + 1;
  }
  if (path.size() < 2 || path.size() > static_cast<std::size_t>(kMaxPathVertices)) {
    scenario.Fail(kKey, "must have 2 to 6 vertices \"x y\" separated by ';' (has " + std::to_string(path.size()) + ")");
  }
  return path;
}

#ifdef NANOTELEOP_HAVE_SESSION
namespace {

namespace fs = std::filesystem;

nanophysics::Material MaterialOf(const config::Scenario& scenario, const char* key) {
  try {
    return nanophysics::FindMaterial(scenario.GetText(key));
  } catch (const common::ValidationError& error) {
    scenario.Fail(key, error.what());
  }
}

Eigen::Vector2d Rotate(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

double CrossZ(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Distance of p from the polyline (m).
double DistanceToPolyline(const std::vector<Eigen::Vector2d>& line, const Eigen::Vector2d& p) {
  double best = (p - line.front()).norm();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d d = line[i + 1] - line[i];
    const double u = std::clamp((p - line[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (line[i] + u * d)).norm());
  }
  return best;
}

/// One move of the tip plan (slave plane), with the path segment it serves and whether it is a pushing stroke.
struct PlanMove {
  Eigen::Vector2d target;     ///< intended tip position (with deviation and lean), m
  Eigen::Vector2d fixture;    ///< the same without the deviation, m
  double duration = 0.0;      ///< s
  int segment = -1;
  bool stroke = false;
  bool fixture_vertex = true;  ///< a corner of the fixture polyline (the mid-stroke point is not)
  bool hold = false;           ///< stay at the previous target (the hand settles against the felt push)
};

struct PushingPlan {
  std::vector<Eigen::Vector2d> particle_path;
  Eigen::Vector2d tip_start = Eigen::Vector2d::Zero();
  std::vector<PlanMove> moves;
  double hold_start_s = 0.3;
  double hold_end_s = 0.3;
};

PushingPlan MakePlan(const config::Scenario& scenario, const std::vector<Eigen::Vector2d>& path,
                     const contact::PushingThresholds& t, double lateral_stiffness, double lean) {
  PushingPlan plan;
  plan.particle_path = path;
  const double speed = scenario.GetQuantity("pushing.speed");
  const double margin = scenario.GetQuantity("pushing.approach_margin");
  const double deviation = scenario.GetQuantity("pushing.operator_deviation");
  const double trail = t.contact_distance - t.critical_force / lateral_stiffness;  // tip–particle distance
  const double clear = t.contact_distance + margin;
  const auto add = [&](const Eigen::Vector2d& target, const Eigen::Vector2d& fixture, double v, int segment,
                       bool stroke, bool fixture_vertex = true) {
    const Eigen::Vector2d from = plan.moves.empty() ? plan.tip_start : plan.moves.back().target;
    plan.moves.push_back(
        {target, fixture, std::max((target - from).norm() / v, 0.2), segment, stroke, fixture_vertex});
  };
  plan.tip_start = path[0] - (path[1] - path[0]).normalized() * clear;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int segment = static_cast<int>(i);
    const Eigen::Vector2d d = (path[i + 1] - path[i]).normalized();
    const Eigen::Vector2d n(-d.y(), d.x());
    const Eigen::Vector2d behind = path[i] - d * clear;
    if (i > 0) {
      // Circle the particle (now at path[i]) at the clearance radius from behind the last direction to behind
      // this one, in steps of at most 30° (each chord then stays ≥ cos 15° · clearance > ρ_c from its centre).
      const Eigen::Vector2d from = plan.moves.back().target - path[i];
      const Eigen::Vector2d to = behind - path[i];
      const double angle = std::atan2(CrossZ(from, to), from.dot(to));
      const int steps = static_cast<int>(std::ceil(std::abs(angle) / (common::kPi / 6.0) - 1e-9));
      for (int k = 1; k < steps; ++k) {
        const Eigen::Vector2d w = path[i] + Rotate(from.normalized(), angle * k / steps) * clear;
        add(w, w, 2.0 * speed, segment, false);
      }
      add(behind, behind, 2.0 * speed, segment, false);
    }
    const double side = (i % 2 == 0) ? 1.0 : -1.0;
    const Eigen::Vector2d end = path[i + 1] - d * trail + d * lean;
    const Eigen::Vector2d mid = 0.5 * (behind + end);
    add(mid + n * (side * deviation), mid, speed, segment, true, false);
    add(end, end, speed, segment, true);
    plan.moves.push_back({end, end, kSettle_s, segment, true, false, true});
    // Back off along the stroke.
    const Eigen::Vector2d back = path[i + 1] - d * clear;
    add(back, back, 2.0 * speed, i + 2 < path.size() ? segment + 1 : -1, false);
  }
  return plan;
}

struct PushingSetupResult {
  session::SessionParams params;
  contact::ParticlePushingParams model;
  contact::PushingThresholds thresholds;
  PushingPlan plan;
  std::vector<int> move_segment;  // per intention segment (index into the script)
  std::vector<Eigen::Vector2d> fixture_line;
  double stage_height = 0.0;
};

PushingSetupResult BuildPushingOrThrow(const config::Scenario& scenario) {
  const std::vector<Eigen::Vector2d> path = ParsePushingPath(scenario);
  const double tip_height = scenario.GetQuantity("pushing.tip_height");
  const double particle_radius = scenario.GetQuantity("particle.radius");
  if (!(tip_height < 2.0 * particle_radius)) {
    scenario.Fail("pushing.tip_height", "must be < 2·particle.radius (" +
                                            common::FormatQuantity(2.0 * particle_radius, "m") +
                                            "): the tip would pass above the particle");
  }
  PushingSetupResult r;
  // The teleoperation session (tip, sample, interaction, cantilever, device, operator, controller, loop) …
  r.params = BuildTeleoperationParams(scenario);

  // … with the particle plant.
  contact::ParticlePushingSetup setup;
  setup.contact_law = contact::ParsePushingContactLaw(scenario.GetChoice("pushing.contact_law"));
  setup.tip = MaterialOf(scenario, "tip.material");
  setup.particle = MaterialOf(scenario, "particle.material");
  setup.substrate = MaterialOf(scenario, "sample.material");
  if (const auto e = scenario.GetQuantityOrAuto("tip.youngs_modulus")) setup.tip.youngs_modulus = *e;
  if (const auto nu = scenario.GetQuantityOrAuto("tip.poisson_ratio")) setup.tip.poisson_ratio = *nu;
  if (const auto e = scenario.GetQuantityOrAuto("sample.youngs_modulus")) setup.substrate.youngs_modulus = *e;
  if (const auto nu = scenario.GetQuantityOrAuto("sample.poisson_ratio")) setup.substrate.poisson_ratio = *nu;
  if (const auto angle = scenario.GetQuantityOrAuto("interaction.capillary.contact_angle")) {
    setup.tip.water_contact_angle = setup.particle.water_contact_angle = setup.substrate.water_contact_angle = *angle;
  }
  setup.tip_radius = scenario.GetQuantity("tip.radius");
  setup.particle_radius = particle_radius;
  setup.tip_vertical_load = scenario.GetQuantity("pushing.tip_vertical_load");
  setup.lateral_stiffness = scenario.GetQuantity("pushing.lateral_stiffness");
  setup.tip_particle_shear_strength = scenario.GetQuantity("pushing.tip_particle_shear_strength");
  setup.particle_substrate_shear_strength = scenario.GetQuantity("pushing.particle_substrate_shear_strength");
  setup.contact_distance = scenario.GetQuantity("interaction.contact.intermolecular_distance");
  setup.capillary = scenario.GetBoolean("interaction.capillary.enabled");
  setup.surface_tension = scenario.GetQuantity("interaction.capillary.surface_tension");
  r.model = contact::MakeParticlePushingParams(setup);
  r.thresholds = contact::CalcPushingThresholds(r.model, tip_height);

  // The operator's static stiffness (k_a + K_p)/(1 + C/λ), for the lean on the felt push.
  const teleop::HumanOperatorParams& human = r.params.master.human;
  const double hand_stiffness =
      (human.arm_stiffness + human.position_gain) / (1.0 + human.feedback_gain / human.feedback_pole);
  const scaling::ScaleFactors& scales = r.params.scaling.scale_factors;
  const double alpha_p = scales.slave_meters_per_master_meter.x();
  const double lean = hand_stiffness > 0.0 ? alpha_p * scales.master_newtons_per_tip_newton.x() *
                                                 r.thresholds.critical_force / hand_stiffness
                                           : 0.0;
  r.plan = MakePlan(scenario, path, r.thresholds, r.model.lateral_stiffness, lean);

  // Geometry in S: the sample at z = 0, the stage held at the push height (gap ≈ h less the small vdW deflection).
  r.stage_height = tip_height;
  r.params.slave.surface_z_S = 0.0;
  r.params.initial_p_ST = Eigen::Vector3d(r.plan.tip_start.x(), r.plan.tip_start.y(), r.stage_height);
  r.params.master.clutch.clear();
  r.params.slave.particle.enabled = true;
  r.params.slave.particle.model = r.model;
  r.params.slave.particle.initial_p_PS = path.front();

  // Handle script: p_MH = (p_S − p_ST0)/α_p from the origin of M.
  const Eigen::Vector3d alpha = scales.slave_meters_per_master_meter;
  const auto to_master = [&](const Eigen::Vector2d& p_S) {
    return Eigen::Vector3d((p_S.x() - r.plan.tip_start.x()) / alpha.x(), (p_S.y() - r.plan.tip_start.y()) / alpha.y(),
                           0.0);
  };
  teleop::IntentionScript script(Eigen::Vector3d::Zero());
  script.Hold(r.plan.hold_start_s);
  r.move_segment.push_back(0);
  for (const PlanMove& move : r.plan.moves) {
    if (move.hold) {
      script.Hold(move.duration);
    } else {
      script.Approach(to_master(move.target), move.duration);
    }
    r.move_segment.push_back(move.segment);
  }
  script.Hold(r.plan.hold_end_s);
  r.move_segment.push_back(-1);
  r.params.intention = script;
  r.params.duration_s = scenario.GetQuantityOrAuto("run.duration").value_or(0.0);

  r.fixture_line.push_back(r.plan.tip_start);
  for (const PlanMove& move : r.plan.moves) {
    if (move.fixture_vertex && (move.fixture - r.fixture_line.back()).norm() > 1e-12) {
      r.fixture_line.push_back(move.fixture);
    }
  }
  if (r.fixture_line.size() > static_cast<std::size_t>(teleop::PathGuidanceFixture::kMaxVertices)) {
    scenario.Fail("pushing.path", "needs " + std::to_string(r.fixture_line.size()) +
                                      " fixture vertices with its turns (at most 32: fewer or gentler turns)");
  }
  r.params.master.path_fixture_enabled = scenario.GetBoolean("pushing.fixture");
  teleop::PathGuidanceFixture& fixture = r.params.master.path_fixture;
  fixture.vertex_count = static_cast<int>(r.fixture_line.size());
  for (std::size_t i = 0; i < r.fixture_line.size(); ++i) {
    fixture.vertices_S[i] = Eigen::Vector3d(r.fixture_line[i].x(), r.fixture_line[i].y(), r.stage_height);
  }
  fixture.stiffness = scenario.GetQuantity("pushing.fixture_stiffness");
  fixture.damping = scenario.GetQuantity("pushing.fixture_damping");
  r.params.ValidateOrThrow();
  return r;
}

// Path deviation of the particle from the particle path (m).
double ParticleDeviation(const PushingSetupResult& r, const Eigen::Vector2d& p) {
  return DistanceToPolyline(r.plan.particle_path, p);
}

}  // namespace

void ValidateParticlePushing(const config::Scenario& scenario) {
  AsScenarioError(scenario, [&] {
    const PushingSetupResult r = BuildPushingOrThrow(scenario);
    session::Session probe(r.params);
    return 0;
  });
}

RunResult RunParticlePushingExperiment(const config::Scenario& scenario, const RunOptions& options,
                                       nlohmann::json& summary) {
  PushingSetupResult r = AsScenarioError(scenario, [&] { return BuildPushingOrThrow(scenario); });
  const long every = scenario.GetInteger("logging.every");
  LogWriter log((fs::path(options.out_dir) / "log.csv").string(),
                "sequence,time_s,master_x_m,master_y_m,tip_x_m,tip_y_m,particle_x_m,particle_y_m,push_force_N,"
                "master_force_x_N,master_force_y_N,pushing_mode,segment,gap_m,master_z_m,fixture_force_x_N,"
                "fixture_force_y_N,tip_path_deviation_m,energy_observed_x_J,energy_observed_y_J,"
                "operator_drive_force_x_N,operator_drive_force_y_N,operator_drive_force_z_N",
                scenario.GetInteger("logging.block_rows"));
  ApplyReplayInput(options, r.params);
  session::Session session(r.params);
  const std::size_t segments = r.plan.particle_path.size() - 1;
  // Ticks per (segment, mode) while a threshold was reached.
  std::vector<std::array<long, 4>> mode_ticks(segments, std::array<long, 4>{});
  double max_push = 0.0;
  double max_particle_deviation = 0.0;
  double tip_deviation_sq = 0.0;
  double tip_deviation_max = 0.0;
  long stroke_ticks = 0;
  const double dt = 1.0 / r.params.loop_rate_hz;
  // What observe() derived for the tick that format() writes.
  int segment = -1;
  contact::PushingMode mode = contact::PushingMode::kNone;
  double tip_deviation = 0.0;
  const auto observe = [&](const session::SessionSample& s) {
    const teleop::IntentionSample intention = r.params.intention.Sample(static_cast<double>(s.sequence) * dt);
    const int move = std::clamp(intention.segment, 0, static_cast<int>(r.move_segment.size()) - 1);
    segment = r.move_segment[static_cast<std::size_t>(move)];
    const bool stroke = move >= 1 && move <= static_cast<int>(r.plan.moves.size()) &&
                        r.plan.moves[static_cast<std::size_t>(move - 1)].stroke;
    mode = static_cast<contact::PushingMode>(s.pushing_mode);
    if (segment >= 0 && mode != contact::PushingMode::kNone) {
      ++mode_ticks[static_cast<std::size_t>(segment)][static_cast<std::size_t>(mode)];
    }
    max_push = std::max(max_push, s.push_force_N);
    const Eigen::Vector2d particle(s.p_PS[0], s.p_PS[1]);
    max_particle_deviation = std::max(max_particle_deviation, ParticleDeviation(r, particle));
    tip_deviation = DistanceToPolyline(r.fixture_line, Eigen::Vector2d(s.p_ST[0], s.p_ST[1]));
    if (stroke) {
      tip_deviation_sq += tip_deviation * tip_deviation;
      tip_deviation_max = std::max(tip_deviation_max, tip_deviation);
      ++stroke_ticks;
    }
  };
  char line[640];
  const auto format = [&](const session::SessionSample& s) {
    const int n = std::snprintf(
        line, sizeof line,
        "%llu,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%s,%d,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,"
        "%.12g,%.17g,%.17g,%.17g\n",
        static_cast<unsigned long long>(s.sequence), s.time_s, s.p_MH[0], s.p_MH[1], s.p_ST[0], s.p_ST[1],
        s.p_PS[0], s.p_PS[1], s.push_force_N, s.f_H_M[0], s.f_H_M[1], contact::ToString(mode).data(), segment,
        s.gap_m, s.p_MH[2], s.f_fixture_M[0], s.f_fixture_M[1], tip_deviation, s.energy_observed_J[0],
        s.energy_observed_J[1], s.f_operator_drive[0], s.f_operator_drive[1], s.f_operator_drive[2]);
    return std::string_view(line, static_cast<std::size_t>(std::max(n, 0)));
  };
  RunResult run = RunSessionLoop(session, options, every, log, observe, format);
  const session::SessionSummary s = session.summary();

  const contact::ParticlePushState& particle = session.slave().particle_state();
  const contact::PushingThresholds& t = r.thresholds;
  const double final_error = (particle.p_PS - r.plan.particle_path.back()).norm();
  const auto finite = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
  run.summary = {
      {"final_particle_position_error_m", final_error},
      {"critical_force_N", t.critical_force},
      {"sliding_force_N", t.sliding_force},
      {"rolling_force_N", t.rolling_force},
      {"sticking_force_N", finite(t.sticking_force)},
      {"max_push_force_N", max_push},
      {"contact_angle_rad", std::asin(t.sin_theta)},
      {"contact_distance_m", t.contact_distance},
      {"substrate_contact_radius_m", t.substrate_contact_radius},
      {"particle_travel_m", particle.travelled},
      {"rolled_angle_rad", particle.rolled_angle},
      {"max_particle_path_deviation_m", max_particle_deviation},
      {"tip_path_deviation_rms_m",
       stroke_ticks > 0 ? std::optional<double>(std::sqrt(tip_deviation_sq / static_cast<double>(stroke_ticks)))
                        : std::nullopt},
      {"tip_path_deviation_max_m", tip_deviation_max},
      {"max_master_force_N", s.max_master_force_N},
      {"min_energy_observed_J", s.min_energy_observed_J},
  };
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& counts : mode_ticks) {
    std::size_t best = 0;
    for (std::size_t m = 1; m < counts.size(); ++m) {
      if (counts[m] > counts[best]) best = m;
    }
    modes.push_back(contact::ToString(static_cast<contact::PushingMode>(best)));
  }
  summary["segment_modes"] = modes;
  summary["predicted_mode"] = contact::ToString(t.mode);
  for (const auto& value : run.summary) {
    summary[value.name] = value.value ? nlohmann::json(*value.value) : nlohmann::json(nullptr);
  }
  summary["final_particle_position_m"] = {particle.p_PS.x(), particle.p_PS.y()};
  summary["target_particle_position_m"] = {r.plan.particle_path.back().x(), r.plan.particle_path.back().y()};
  summary["fixture"] = r.params.master.path_fixture_enabled;
  summary["passive"] = s.passive;
  summary["simulated_time_s"] = s.simulated_time_s;
  summary["samples"] = s.num_ticks;
  summary["device_saturated_ticks"] = s.device_saturated_ticks;
  return run;
}

#else

void ValidateParticlePushing(const config::Scenario& scenario) {
  scenario.Fail("experiment.kind", "needs the session module, which is not part of this build");
}
RunResult RunParticlePushingExperiment(const config::Scenario& scenario, const RunOptions&, nlohmann::json&) {
  ValidateParticlePushing(scenario);
  return {};
}

#endif

}  // namespace nanoteleop::runner
