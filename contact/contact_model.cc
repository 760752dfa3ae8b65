#include "contact/contact_model.h"

#include "common/enum_names.h"
#include "common/validation.h"

namespace nanoteleop::contact {
namespace {

constexpr common::NameTable<ContactModel, 4> kModelNames = {{
    {ContactModel::kHertz, "hertz"},
    {ContactModel::kDmt, "dmt"},
    {ContactModel::kJkr, "jkr"},
    {ContactModel::kMaugisDugdale, "maugis_dugdale"},
}};

constexpr double kMinMaugisParameter = 1e-3;
constexpr double kMaxMaugisParameter = 1e3;

}  // namespace

std::string_view ContactModelName(ContactModel model) noexcept { return common::NameOf(kModelNames, model); }

ContactModel ParseContactModel(std::string_view name) { return common::ParseName(kModelNames, "contact.model", name); }

void ContactParams::ValidateOrThrow() const {
  const common::Validator v("contact");
  v.Positive("reduced_modulus", reduced_modulus, "Pa");
  v.Positive("effective_radius", effective_radius, "m");
  v.NonNegative("work_of_adhesion", work_of_adhesion, "J/m²");
  v.Positive("effective_shear_modulus", effective_shear_modulus, "Pa");
  v.Positive("equilibrium_separation", equilibrium_separation, "m");
  if (model == ContactModel::kMaugisDugdale) {
    v.Positive("work_of_adhesion", work_of_adhesion, "J/m²");
    const double lambda = CalcMaugisParameter(*this);
    v.Require(lambda >= kMinMaugisParameter && lambda <= kMaxMaugisParameter, "equilibrium_separation",
              equilibrium_separation, "m",
              "such that the Maugis parameter λ (" + common::FormatQuantity(lambda, "") +
                  ") is in [0.001, 1000] for the maugis_dugdale model (use dmt or jkr outside)");
  }
}

ContactParams MakeContactParams(const ContactPair& pair, ContactModel model) {
  ContactParams out;
  out.model = model;
  out.reduced_modulus = CalcReducedModulus(pair.body1, pair.body2);
  out.effective_radius = CalcEffectiveRadius(pair.radius1, pair.radius2);
  out.work_of_adhesion = pair.work_of_adhesion;
  out.effective_shear_modulus = CalcEffectiveShearModulus(pair.body1, pair.body2);
  out.equilibrium_separation = pair.equilibrium_separation;
  return out;
}

double CalcTaborParameter(const ContactParams& params) {
  return CalcTaborParameter(params.reduced_modulus, params.effective_radius, params.work_of_adhesion,
                            params.equilibrium_separation);
}

double CalcMaugisParameter(const ContactParams& params) {
  return CalcMaugisParameter(params.reduced_modulus, params.effective_radius, params.work_of_adhesion,
                             params.equilibrium_separation);
}

AdhesionRegime RecommendAdhesionRegime(const ContactParams& params) {
  return ClassifyAdhesionRegime(CalcMaugisParameter(params));
}

double CalcPullOffForce(const ContactParams& params) {
  const double r = params.effective_radius;
  const double w = params.work_of_adhesion;
  switch (params.model) {
    case ContactModel::kHertz:
      return 0.0;
    case ContactModel::kDmt:
      return CalcDmtPullOffForce(r, w);
    case ContactModel::kJkr:
      return CalcJkrPullOffForce(r, w, JkrControl::kLoad);
    case ContactModel::kMaugisDugdale:
      return CalcMaugisDugdalePullOffForce(params.reduced_modulus, r, w, params.equilibrium_separation);
  }
  return 0.0;
}

double CalcMinimumIndentation(const ContactParams& params) {
  const double e = params.reduced_modulus;
  const double r = params.effective_radius;
  const double w = params.work_of_adhesion;
  switch (params.model) {
    case ContactModel::kHertz:
    case ContactModel::kDmt:
      return 0.0;
    case ContactModel::kJkr:
      return w > 0.0 ? CalcJkrMinimumIndentation(e, r, w) : 0.0;
    case ContactModel::kMaugisDugdale:
      return CalcMaugisDugdaleMinimumIndentation(e, r, w, params.equilibrium_separation);
  }
  return 0.0;
}

double CalcContactRadiusFromLoad(const ContactParams& params, double load) {
  const double e = params.reduced_modulus;
  const double r = params.effective_radius;
  const double w = params.work_of_adhesion;
  switch (params.model) {
    case ContactModel::kHertz:
      return CalcHertzContactRadiusFromLoad(e, r, load);
    case ContactModel::kDmt:
      return CalcDmtContactRadiusFromLoad(e, r, w, load);
    case ContactModel::kJkr:
      return CalcJkrContactRadiusFromLoad(e, r, w, load);
    case ContactModel::kMaugisDugdale:
      return CalcMaugisDugdaleContactRadiusFromLoad(e, r, w, params.equilibrium_separation, load);
  }
  return 0.0;
}

bool UpdateContactBranch(double minimum_indentation, double indentation, ContactBranchState* state) {
  if (state->in_contact) {
    if (indentation < minimum_indentation) state->in_contact = false;
  } else if (indentation >= 0.0) {
    state->in_contact = true;
  }
  return state->in_contact;
}

namespace internal {

ContactSolution<double> CalcMaugisDugdaleContact(const ContactParams& params, double indentation) {
  return contact::CalcMaugisDugdaleContact(params.reduced_modulus, params.effective_radius,
                                           params.work_of_adhesion, params.equilibrium_separation, indentation);
}

}  // namespace internal
}  // namespace nanoteleop::contact
