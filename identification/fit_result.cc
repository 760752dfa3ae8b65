#include "identification/fit_result.h"

#include <cstdio>
#include <sstream>

#include "common/validation.h"

namespace nanoteleop::identification {

namespace {
const FittedParameter* Find(const FitResult& result, std::string_view name) {
  for (const FittedParameter& p : result.parameters) {
    if (p.name == name) return &p;
  }
  for (const FittedParameter& p : result.derived) {
    if (p.name == name) return &p;
  }
  return nullptr;
}
}  // namespace

const FittedParameter& FitResult::Get(std::string_view name) const {
  const FittedParameter* p = Find(*this, name);
  if (p == nullptr) {
    throw common::ValidationError("fit_result." + std::string(name) + " does not exist in the result of model '" +
                                  model + "'");
  }
  return *p;
}

bool FitResult::Has(std::string_view name) const { return Find(*this, name) != nullptr; }

std::string FitResult::Format() const {
  std::ostringstream out;
  out << "model " << model << ": " << (converged ? "converged" : "NOT converged") << ", " << iterations
      << " iterations, N = " << num_points << ", p = " << num_free << ", reduced chi2 = " << reduced_chi_square
      << (noise_known ? " (residuals / the given noise)"
                      : " (solver units, not a goodness of fit: no noise was given, the standard errors are "
                        "scaled by it)") << "\n";
  auto line = [&out](const FittedParameter& p) {
    char buffer[256];
    std::snprintf(buffer, sizeof(buffer), "  %-28s %.6g +- %.3g %s%s%s%s\n", p.name.c_str(), p.value, p.stderr_,
                  p.unit.c_str(), p.fixed ? " [fixed]" : "", p.at_bound ? " [at bound]" : "",
                  p.identifiable ? "" : " [UNIDENTIFIABLE]");
    out << buffer;
  };
  for (const FittedParameter& p : parameters) line(p);
  for (const FittedParameter& p : derived) line(p);
  if (!covariance_ok) out << "  covariance unavailable (" << covariance_method << ")\n";
  return out.str();
}

}  // namespace nanoteleop::identification
