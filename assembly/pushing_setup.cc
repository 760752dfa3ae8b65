#include "assembly/pushing_setup.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "assembly/quantity_pairs.h"
#include "assembly/scenario_errors.h"
#include "assembly/teleoperation_setup.h"
#include "common/physical_constants.h"
#include "common/quantity.h"
#include "common/text.h"
#include "common/validation.h"
#include "nanophysics/materials.h"

namespace nanoteleop::assembly {

namespace {

constexpr int kMaxPathVertices = 6;  // 5 strokes with their repositioning fit the fixture's 32 vertices
constexpr double kSettle_s = 0.4;    // hold at the end of a stroke (the hand's ~0.1 s lag settles)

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

PushingSetup BuildPushingOrThrow(const config::Scenario& scenario) {
  const std::vector<Eigen::Vector2d> path = ParsePushingPath(scenario);
  const double tip_height = scenario.GetQuantity("pushing.tip_height");
  const double particle_radius = scenario.GetQuantity("particle.radius");
  if (!(tip_height < 2.0 * particle_radius)) {
    scenario.Fail("pushing.tip_height", "must be < 2·particle.radius (" +
                                            common::FormatQuantity(2.0 * particle_radius, "m") +
                                            "): the tip would pass above the particle");
  }
  PushingSetup r;
  // The closed loop of the teleoperation kind (tip, sample, interaction, cantilever, device, operator, controller,
  // loop) …
  r.slave = BuildSlaveSetup(scenario);
  r.params = BuildClosedLoopParams(scenario, r.slave);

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
  r.duration_s = r.params.duration_s > 0.0 ? r.params.duration_s : script.duration();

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

}  // namespace

std::vector<Eigen::Vector2d> ParsePushingPath(const config::Scenario& scenario) {
  constexpr const char* kKey = "pushing.path";
  std::vector<Eigen::Vector2d> path;
  for (const auto& [x, y] : ParseQuantityPairs(scenario, kKey, common::dimensions::kLength,
                                              {"vertex", "two lengths \"x y\", e.g. \"60 nm 0 nm\""})) {
    const Eigen::Vector2d p(x, y);
    if (!path.empty() && p == path.back()) {
      scenario.Fail(kKey, "vertex " + std::to_string(path.size() + 1) +
                              " must differ from the vertex before it (a segment needs a length)");
    }
    path.push_back(p);
  }
  if (path.size() < 2 || path.size() > static_cast<std::size_t>(kMaxPathVertices)) {
    scenario.Fail(kKey, "must have 2 to 6 vertices \"x y\" separated by ';' (has " + std::to_string(path.size()) + ")");
  }
  return path;
}

PushingSetup BuildPushingSetup(const config::Scenario& scenario) {
  // The keys of the fields whose validation rules the schema's rules do not already imply.
  static constexpr FieldKey kFieldKeys[] = {
      {"session.loop_rate_hz", "loop.rate"},
      {"particle_pushing.tip_vertical_load", "pushing.tip_vertical_load"},
  };
  return AsScenarioError(scenario, [&] { return BuildPushingOrThrow(scenario); }, kFieldKeys);
}

}  // namespace nanoteleop::assembly
