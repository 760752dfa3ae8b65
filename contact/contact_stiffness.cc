#include "contact/contact_stiffness.h"

#include <cmath>

#include "common/physical_constants.h"

namespace nanoteleop::contact {

using common::kPi;

std::optional<ContactOperatingPoint> CalcContactAtLoad(const ContactParams& params, double load) {
  const double e = params.reduced_modulus;
  const double r = params.effective_radius;
  const double w = params.work_of_adhesion;
  if (!(load > CalcPullOffForce(params))) return std::nullopt;
  ContactOperatingPoint point;
  point.load = load;
  const ContactModel model = params.model == ContactModel::kJkr && !(w > 0.0) ? ContactModel::kHertz : params.model;
  switch (model) {
    case ContactModel::kHertz:
    case ContactModel::kDmt: {
      const double a = model == ContactModel::kHertz ? CalcHertzContactRadiusFromLoad(e, r, load)
                                                     : CalcDmtContactRadiusFromLoad(e, r, w, load);
      point.contact_radius = a;
      point.indentation = a * a / r;
      point.stiffness = 2.0 * e * a;
      return point;
    }
    case ContactModel::kJkr: {
      const double a = CalcJkrContactRadiusFromLoad(e, r, w, load);
      const double d_force_da = 4.0 * e * a * a / r - 1.5 * std::sqrt(8.0 * kPi * w * e * a);
      const double d_indentation_da = 2.0 * a / r - 0.5 * std::sqrt(2.0 * kPi * w / (e * a));
      point.contact_radius = a;
      point.indentation = CalcJkrIndentationFromRadius(e, r, w, a);
      point.stiffness = d_force_da / d_indentation_da;
      return point;
    }
    case ContactModel::kMaugisDugdale: {
      const MaugisDugdaleScales scales = CalcMaugisDugdaleScales(e, r, w);
      const std::optional<MaugisDugdalePoint> solution =
          SolveMaugisDugdaleAtLoad(CalcMaugisParameter(params), load / scales.force);
      if (!solution) return std::nullopt;
      point.contact_radius = scales.radius * solution->radius;
      point.indentation = scales.indentation * solution->indentation;
      point.stiffness = scales.force / scales.indentation * solution->dload_dindentation;
      return point;
    }
  }
  return std::nullopt;
}

}  // namespace nanoteleop::contact
