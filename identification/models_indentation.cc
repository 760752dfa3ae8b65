#include "identification/models_indentation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/enum_names.h"
#include "common/validation.h"
#include "contact/maugis_dugdale.h"

namespace nanoteleop::identification {

namespace {

constexpr common::NameTable<IndentationModel, 8> kModelNames = {{
    {IndentationModel::kHertzParaboloid, "hertz-paraboloid"},
    {IndentationModel::kHertzCone, "hertz-cone"},
    {IndentationModel::kHertzPyramid, "hertz-pyramid"},
    {IndentationModel::kHertzPyramid4, "hertz-pyramid4"},
    {IndentationModel::kSneddonSphere, "sneddon-sphere"},
    {IndentationModel::kDmt, "dmt"},
    {IndentationModel::kJkr, "jkr"},
    {IndentationModel::kMaugisDugdale, "maugis-dugdale"},
}};

}  // namespace

std::string_view ToString(IndentationModel model) { return common::NameOf(kModelNames, model); }

IndentationModel ParseIndentationModel(std::string_view name) {
  return common::ParseName(kModelNames, "fit.model", name);
}

bool HasWorkOfAdhesion(IndentationModel model) {
  return model == IndentationModel::kDmt || model == IndentationModel::kJkr ||
         model == IndentationModel::kMaugisDugdale;
}

std::optional<double> MaxValidIndentationOverRadius(IndentationModel model) {
  if (IsConical(model)) return std::nullopt;
  // a/R = 0.5 → δ/R = 0.5·atanh(0.5) (the sphere's δ(a), models_indentation.h).
  if (model == IndentationModel::kSneddonSphere) return 0.5 * std::atanh(0.5);
  return 0.1;
}

std::string_view IndentationValidityRule(IndentationModel model) {
  if (IsConical(model)) return "";
  if (model == IndentationModel::kSneddonSphere) {
    return "contact radius a/R <= 0.5: linear elasticity needs small strain and surface slope";
  }
  return "paraboloid profile of a spherical tip: 1 % above the exact sphere's force at delta/R = 0.1";
}

bool IsConical(IndentationModel model) {
  return model == IndentationModel::kHertzCone || model == IndentationModel::kHertzPyramid ||
         model == IndentationModel::kHertzPyramid4;
}

void IndenterGeometry::ValidateOrThrow() const {
  common::Validator("indenter")
      .Positive("tip_radius", tip_radius, "m")
      .InOpenRange("half_angle", half_angle, "rad", 0.0, common::kPi / 2.0);
}

namespace internal {

double SolveSneddonSphereRatio(double indentation_over_radius) {
  const double target = indentation_over_radius;
  if (!(target > 0.0)) return 0.0;
  if (!std::isfinite(target)) return 1.0;
  // In s = atanh u the equation is s·tanh s = target, h(s) increasing. tanh s >= s·tanh 1 on [0, 1] and
  // >= tanh 1 beyond, so the root lies below max(target, √target)/tanh 1.
  const double tanh1 = std::tanh(1.0);
  double lo = 0.0;
  double hi = std::max(target, std::sqrt(target)) / tanh1 + 1e-300;
  double s = std::min(std::sqrt(target), hi);  // Hertz guess (u ≈ s for small s)
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double t = std::tanh(s);
    const double f = s * t - target;
    if (f > 0.0) {
      hi = s;
    } else {
      lo = s;
    }
    const double df = t + s * (1.0 - t * t);
    double next = s - f / df;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) <= 1e-15 * s) {
      s = next;
      break;
    }
    s = next;
  }
  return std::tanh(s);
}

}  // namespace internal

double CalcSneddonSphereContactRadius(double radius, double indentation) {
  return radius * internal::SolveSneddonSphereRatio(indentation / radius);
}

double CalcMaugisDugdaleIndentationForce(double reduced_modulus, double radius, double work_of_adhesion,
                                         double maugis_parameter, double indentation) {
  // λ = 1.1570·(R W²/(E*² z0³))^{1/3}  ⇒  z0 = 1.1570·(R W²/E*²)^{1/3}/λ.
  const double z0 = contact::MaugisPerTaborFactor() *
                    std::cbrt(radius * work_of_adhesion * work_of_adhesion / (reduced_modulus * reduced_modulus)) /
                    maugis_parameter;
  const contact::ContactSolution<double> s =
      contact::CalcMaugisDugdaleContact(reduced_modulus, radius, work_of_adhesion, z0, indentation);
  return s.in_contact ? s.force : 0.0;
}

}  // namespace nanoteleop::identification
