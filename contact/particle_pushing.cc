#include "contact/particle_pushing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/enum_names.h"
#include "common/validation.h"
#include "contact/effective_properties.h"
#include "nanophysics/capillary.h"
#include "nanophysics/hamaker.h"

namespace nanoteleop::contact {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

constexpr common::NameTable<PushingContactLaw, 2> kContactLawNames = {{
    {PushingContactLaw::kJkr, "jkr"},
    {PushingContactLaw::kDmt, "dmt"},
}};

double CalcRadius(const ParticlePushingParams& p, const PushingInterface& i, double load) {
  return CalcPushingContactRadius(p.contact_law, i.reduced_modulus, i.effective_radius, i.work_of_adhesion,
                                  std::max(load, 0.0));
}

// g(F) = F·sin θ − V·cos θ − τ_tp·π·a_tp(N_tp + F_cap)²: negative at F = 0, convex, → +∞ (sin θ > 0).
double TipSlipResidual(const ParticlePushingParams& p, double sin_theta, double cos_theta, double push) {
  const PushingInterface& tp = p.tip_particle;
  const double normal = push * cos_theta + p.tip_vertical_load * sin_theta + tp.capillary_force;
  const double a = CalcRadius(p, tp, normal);
  return push * sin_theta - p.tip_vertical_load * cos_theta - tp.shear_strength * common::kPi * a * a;
}

double SolveStickingForce(const ParticlePushingParams& p, double sin_theta, double cos_theta) {
  if (!(sin_theta > 0.0)) return kInfinity;
  double low = 0.0;
  double high = 1e-9;
  for (int i = 0; i < 200 && TipSlipResidual(p, sin_theta, cos_theta, high) < 0.0; ++i) {
    low = high;
    high *= 2.0;
  }
  if (TipSlipResidual(p, sin_theta, cos_theta, high) < 0.0) return kInfinity;
  // 100 halvings shrink any bracket below one ulp of the root.
  for (int i = 0; i < 100 && high - low > 1e-15 * high; ++i) {
    const double mid = 0.5 * (low + high);
    (TipSlipResidual(p, sin_theta, cos_theta, mid) < 0.0 ? low : high) = mid;
  }
  return high;
}

void ValidateInterface(const common::Validator& v, const std::string& name, const PushingInterface& i) {
  v.Positive(name + ".reduced_modulus", i.reduced_modulus, "Pa");
  v.Positive(name + ".effective_radius", i.effective_radius, "m");
  v.NonNegative(name + ".work_of_adhesion", i.work_of_adhesion, "J/m²");
  v.NonNegative(name + ".capillary_force", i.capillary_force, "N");
  v.Positive(name + ".shear_strength", i.shear_strength, "Pa");
}

}  // namespace

std::string_view ToString(PushingContactLaw law) { return common::NameOf(kContactLawNames, law); }

PushingContactLaw ParsePushingContactLaw(std::string_view name) {
  return common::ParseName(kContactLawNames, "particle_pushing.contact_law", name);
}

std::string_view ToString(PushingMode mode) {
  switch (mode) {
    case PushingMode::kSliding: return "sliding";
    case PushingMode::kRolling: return "rolling";
    case PushingMode::kSticking: return "sticking";
    case PushingMode::kNone: break;
  }
  return "none";
}

void ParticlePushingParams::ValidateOrThrow() const {
  const common::Validator v("particle_pushing");
  v.Positive("tip_radius", tip_radius, "m");
  v.Positive("particle_radius", particle_radius, "m");
  v.NonNegative("tip_vertical_load", tip_vertical_load, "N");
  v.NonNegative("particle_weight", particle_weight, "N");
  v.Positive("lateral_stiffness", lateral_stiffness, "N/m");
  ValidateInterface(v, "tip_particle", tip_particle);
  ValidateInterface(v, "particle_substrate", particle_substrate);
  // A resting tip must not slide down the particle's side under V alone (else no static push exists). The
  // steepest contact is the tip touching the substrate (h = 0).
  const double sin_theta = std::clamp(CalcPushingContactSine(tip_radius, particle_radius, 0.0), -1.0, 1.0);
  const double cos_theta = std::sqrt(1.0 - sin_theta * sin_theta);
  const double hold = tip_particle.shear_strength * common::kPi *
                      std::pow(CalcRadius(*this, tip_particle, tip_vertical_load * sin_theta +
                                                                   tip_particle.capillary_force),
                               2);
  v.Require(tip_vertical_load * cos_theta <= hold, "tip_vertical_load", tip_vertical_load, "N",
            "<= the tip–particle friction that holds the tip on the particle's side (" +
                common::FormatQuantity(hold / cos_theta, "N") + ")");
}

ParticlePushingParams MakeParticlePushingParams(const ParticlePushingSetup& s) {
  const common::Validator v("particle_pushing");
  v.Positive("tip_radius", s.tip_radius, "m");
  v.Positive("particle_radius", s.particle_radius, "m");
  v.Positive("contact_distance", s.contact_distance, "m");
  v.Positive("surface_tension", s.surface_tension, "N/m");
  ParticlePushingParams p;
  p.contact_law = s.contact_law;
  p.tip_radius = s.tip_radius;
  p.particle_radius = s.particle_radius;
  p.tip_vertical_load = s.tip_vertical_load;
  p.lateral_stiffness = s.lateral_stiffness;
  p.particle_weight = 4.0 / 3.0 * common::kPi * std::pow(s.particle_radius, 3) * s.particle.density * s.gravity;
  const auto make_interface = [&](const nanophysics::Material& a, const nanophysics::Material& b, double radius,
                                  double shear_strength) {
    PushingInterface i;
    i.reduced_modulus = nanophysics::CalcReducedModulus(a, b);
    i.effective_radius = radius;
    i.work_of_adhesion =
        nanophysics::CalcWorkOfAdhesion(nanophysics::CalcCombinedHamakerConstant(a, b), s.contact_distance);
    if (s.capillary) {
      i.capillary_force = std::max(0.0, nanophysics::CalcMeniscusContactForce(
                                            radius, s.surface_tension, a.water_contact_angle, b.water_contact_angle));
    }
    i.shear_strength = shear_strength;
    return i;
  };
  p.tip_particle = make_interface(s.tip, s.particle, CalcEffectiveRadius(s.tip_radius, s.particle_radius),
                                  s.tip_particle_shear_strength);
  p.particle_substrate = make_interface(s.particle, s.substrate, s.particle_radius,
                                        s.particle_substrate_shear_strength);
  p.ValidateOrThrow();
  return p;
}

PushingThresholds CalcPushingThresholds(const ParticlePushingParams& p, double tip_height) noexcept {
  PushingThresholds t;
  const double h = std::max(tip_height, 0.0);
  const double rt = p.tip_radius;
  const double rp = p.particle_radius;
  t.sin_theta = std::clamp(CalcPushingContactSine(rt, rp, h), -1.0, 1.0);
  const double cos_theta = std::sqrt(1.0 - t.sin_theta * t.sin_theta);
  t.contact_height = rp * (1.0 + t.sin_theta);
  t.contact_distance = (rt + rp) * cos_theta;
  const PushingInterface& ps = p.particle_substrate;
  t.substrate_load = p.tip_vertical_load + p.particle_weight + ps.capillary_force;
  t.substrate_contact_radius = CalcRadius(p, ps, t.substrate_load);
  t.substrate_adhesion = CalcPushingAdhesionForce(p.contact_law, ps.effective_radius, ps.work_of_adhesion);
  t.sliding_force = ps.shear_strength * common::kPi * t.substrate_contact_radius * t.substrate_contact_radius;
  t.rolling_force = CalcRollingPushForce(rp, t.sin_theta, t.substrate_contact_radius, p.tip_vertical_load,
                                         t.substrate_adhesion + ps.capillary_force + p.particle_weight);
  t.sticking_force = SolveStickingForce(p, t.sin_theta, cos_theta);
  if (h >= 2.0 * rp) return t;  // the apex passes above the particle
  t.mode = PushingMode::kSliding;
  t.critical_force = t.sliding_force;
  if (t.rolling_force < t.critical_force) {
    t.mode = PushingMode::kRolling;
    t.critical_force = t.rolling_force;
  }
  if (t.sticking_force < t.critical_force) {
    t.mode = PushingMode::kSticking;
    t.critical_force = t.sticking_force;
  }
  return t;
}

ParticlePushStep StepParticlePush(const ParticlePushingParams& p, const Eigen::Vector2d& p_TS, double tip_height,
                                  ParticlePushState* state) noexcept {
  ParticlePushStep out;
  const Eigen::Vector2d tip_motion = state->has_previous_tip ? Eigen::Vector2d(p_TS - state->previous_p_TS)
                                                             : Eigen::Vector2d::Zero();
  state->previous_p_TS = p_TS;
  state->has_previous_tip = true;
  const Eigen::Vector2d r = state->p_PS - p_TS;
  const double distance = r.norm();
  const double sin_theta =
      std::clamp(CalcPushingContactSine(p.tip_radius, p.particle_radius, std::max(tip_height, 0.0)), -1.0, 1.0);
  const double contact_distance = (p.tip_radius + p.particle_radius) * std::sqrt(1.0 - sin_theta * sin_theta);
  if (tip_height >= 2.0 * p.particle_radius || distance >= contact_distance) {
    state->riding_over = false;
    return out;
  }
  // The thresholds (with the sticking root) are needed only in contact.
  out.thresholds = CalcPushingThresholds(p, tip_height);
  const PushingThresholds& t = out.thresholds;
  out.in_contact = true;
  if (state->riding_over) {
    out.mode = PushingMode::kSticking;
    return out;
  }
  // A tip axis exactly on the particle centre has no push direction: treat it as riding over.
  if (!(distance > 0.0)) {
    state->riding_over = true;
    out.mode = PushingMode::kSticking;
    return out;
  }
  const Eigen::Vector2d e = r / distance;
  const double overlap = t.contact_distance - distance;
  double force = p.lateral_stiffness * overlap;
  // At the threshold (a particle held at limiting friction counts as moving with the push).
  if (force >= t.critical_force * (1.0 - 1e-12)) out.mode = t.mode;
  if (force > t.critical_force) {
    if (t.mode == PushingMode::kSticking) {
      state->riding_over = true;
    } else {
      const double loaded_distance = t.contact_distance - t.critical_force / p.lateral_stiffness;
      Eigen::Vector2d direction = e;
      double advance = overlap - t.critical_force / p.lateral_stiffness;
      const double motion = tip_motion.norm();
      if (motion > 0.0) {
        // Carried along the tip's motion d when the tip–particle friction holds the in-plane tangential part
        // F_c·sin φ (φ between d and e) together with the vertical demand F_c·cos φ·sin θ − V·cos θ.
        const Eigen::Vector2d d = tip_motion / motion;
        const double cos_phi = d.dot(e);
        if (cos_phi > 0.0) {
          const double sin_phi = std::sqrt(std::max(0.0, 1.0 - cos_phi * cos_phi));
          const double cos_theta = std::sqrt(1.0 - t.sin_theta * t.sin_theta);
          const PushingInterface& tp = p.tip_particle;
          const double normal = t.critical_force * cos_phi * cos_theta + p.tip_vertical_load * t.sin_theta +
                                tp.capillary_force;
          const double a = CalcRadius(p, tp, normal);
          const double capacity = tp.shear_strength * common::kPi * a * a;
          const double vertical = t.critical_force * cos_phi * t.sin_theta - p.tip_vertical_load * cos_theta;
          const double in_plane = t.critical_force * sin_phi;
          if (vertical * vertical + in_plane * in_plane <= capacity * capacity) {
            // |r + s·d| = ρ_c − F_c/k, the positive root (|r| is below it while overloaded).
            const double rd = r.dot(d);
            direction = d;
            advance = -rd + std::sqrt(rd * rd + loaded_distance * loaded_distance - distance * distance);
          }
        }
      }
      state->p_PS += advance * direction;
      state->travelled += advance;
      if (t.mode == PushingMode::kRolling) state->rolled_angle += advance / p.particle_radius;
      out.f_T_S = -t.critical_force * direction;
      out.push_force = t.critical_force;
      return out;
    }
    force = t.critical_force;
  }
  out.push_force = force;
  out.f_T_S = -force * e;
  return out;
}

}  // namespace nanoteleop::contact
