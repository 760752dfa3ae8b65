// Ceres TU: indentation and van der Waals fits (keep the Ceres functors of the force-curve fits here, B7).
#include "identification/fit_indentation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "common/physical_constants.h"
#include "common/robust_statistics.h"
#include "common/validation.h"
#include "identification/fit_problem.h"
#include "nanophysics/hamaker.h"

namespace nanoteleop::identification {

namespace {

using internal::ScaledParameter;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kPointsPerBlock = 256;
/// Margin before the initial contact point, in indentation depths, beyond which LumpedElasticCost lumps the points.
/// Any margin gives the same fit (a contact point found below it repeats the fit unlumped); 0.1 keeps the repeats
/// rare — initial contact points from the estimators of contact_point.h or the linearised guess are within a few %
/// of the depth (2.5 % on the real .ibw curve of the benchmarks) — and the rows few.
constexpr double kLumpMarginDepths = 0.1;

void CheckCurve(std::span<const double> x, std::span<const double> force, int min_points,
                std::string_view struct_name, std::string_view x_name) {
  const common::Validator check(struct_name);
  check.Require(x.size() == force.size(), "force_N.size", static_cast<double>(force.size()), "",
                "equal to " + std::string(x_name) + ".size (" + std::to_string(x.size()) + ")");
  check.Require(static_cast<int>(x.size()) >= min_points, "points", static_cast<double>(x.size()), "",
                ">= " + std::to_string(min_points) + " (too few points)");
  if (common::AllFinite(x) && common::AllFinite(force)) return;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) check.Finite(std::string(x_name) + "[" + std::to_string(i) + "]", x[i], "m");
    if (!std::isfinite(force[i])) check.Finite("force_N[" + std::to_string(i) + "]", force[i], "N");
  }
}

/// 1.4826·MAD (σ of Gaussian noise), 0 for fewer than 3 values.
double RobustSigma(const std::vector<double>& v) { return v.size() < 3 ? 0.0 : common::RobustSigma(v); }

/// x value at the given fraction of the sorted values.
double Quantile(std::span<const double> x, double fraction) {
  std::vector<double> v(x.begin(), x.end());
  const auto k = static_cast<size_t>(std::clamp(fraction, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Line {
  double slope = 0.0;
  double intercept = 0.0;
  bool ok = false;
};

Line FitLine(const std::vector<double>& x, const std::vector<double>& y) {
  Line line;
  const auto n = static_cast<double>(x.size());
  if (x.size() < 2) return line;
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) return line;
  line.slope = sxy / sxx;
  line.intercept = my - line.slope * mx;
  line.ok = std::isfinite(line.slope) && std::isfinite(line.intercept);
  return line;
}

// ----- indentation cost functions ------------------------------------------------------------------------------

struct IndentationData {
  const double* indentation = nullptr;
  const double* force = nullptr;
  int count = 0;
  IndentationModel model = IndentationModel::kHertzParaboloid;
  IndenterGeometry geometry{};
  double modulus_factor = 1.0;  // 1/(1 − ν²)
  double e_center = 0.0, e_scale = 1.0;
  double c_center = 0.0, c_scale = 1.0;
  double b_center = 0.0, b_scale = 1.0;
  double w_center = 0.0, w_scale = 1.0;
  double l_center = 0.0, l_scale = 1.0;
  double inv_unit = 1.0;

  template <typename T>
  bool Evaluate(const T& e, const T& c, const T& b, const T& w, T* residuals) const {
    const T modulus = e_center + e_scale * e;
    const T work = w_center + w_scale * w;
    if (!(modulus > 0.0)) return false;
    const T reduced = modulus * modulus_factor;
    const T contact = c_center + c_scale * c;
    const T base = b_center + b_scale * b;
    // Out of contact the elastic laws give exactly 0 (value and derivatives), so those points — most of an
    // approach curve — skip the force law; the residuals are the same bits.
    const bool zero_out_of_contact = !HasWorkOfAdhesion(model);
    for (int i = 0; i < count; ++i) {
      const T delta = indentation[i] - contact;
      if (zero_out_of_contact && !(delta > 0.0)) {
        residuals[i] = (base - force[i]) * inv_unit;
        continue;
      }
      const T f = base + CalcIndentationForce(model, geometry, reduced, work, delta);
      residuals[i] = (f - force[i]) * inv_unit;
    }
    return true;
  }
};

struct ElasticCost {
  IndentationData data;
  template <typename T>
  bool operator()(const T* e, const T* c, const T* b, T* residuals) const {
    return data.Evaluate(e[0], c[0], b[0], T(0.0), residuals);
  }
};

struct AdhesiveCost {
  IndentationData data;
  template <typename T>
  bool operator()(const T* e, const T* c, const T* b, const T* w, T* residuals) const {
    if (!(data.w_center + data.w_scale * w[0] > 0.0)) return false;
    return data.Evaluate(e[0], c[0], b[0], w[0], residuals);
  }
};

struct MaugisCost {
  IndentationData data;
  bool operator()(const double* e, const double* c, const double* b, const double* w, const double* l,
                  double* residuals) const {
    const IndentationData& d = data;
    const double modulus = d.e_center + d.e_scale * e[0];
    const double work = d.w_center + d.w_scale * w[0];
    const double lambda = d.l_center + d.l_scale * l[0];
    if (!(modulus > 0.0 && work > 0.0 && lambda >= 1e-3 && lambda <= 1e3)) return false;
    const double reduced = modulus * d.modulus_factor;
    const double contact = d.c_center + d.c_scale * c[0];
    const double base = d.b_center + d.b_scale * b[0];
    for (int i = 0; i < d.count; ++i) {
      const double f = base + CalcMaugisDugdaleIndentationForce(reduced, d.geometry.tip_radius, work, lambda,
                                                                d.indentation[i] - contact);
      residuals[i] = (f - d.force[i]) * d.inv_unit;
    }
    return true;
  }
};

// ----- elastic laws without a robust loss: analytic Jacobian, lumped far baseline -------------------------------

/// F = E*·φ(δ) for the elastic laws (linear in E*, φ(δ <= 0) = 0): φ and dφ/dδ at δ > 0. The power laws are
/// φ = K·δ^n with K the model's own law (models_indentation.h) at E* = 1, δ = 1 m, so dφ/dδ = n·φ/δ; the exact
/// sphere goes through its law with a one-dimensional Jet.
struct ElasticShape {
  enum class Kind { kThreeHalves, kSquare, kSneddonSphere };
  Kind kind = Kind::kThreeHalves;
  double coefficient = 0.0;  ///< K of the power laws, m^{2−n} (√m·4/3·... for n = 3/2, 1 for n = 2); 0 for the sphere
  double tip_radius = 0.0;   ///< R (sphere), m

  ElasticShape(IndentationModel model, const IndenterGeometry& geometry)
      : kind(model == IndentationModel::kSneddonSphere ? Kind::kSneddonSphere
             : IsConical(model)                         ? Kind::kSquare
                                                        : Kind::kThreeHalves),
        coefficient(kind == Kind::kSneddonSphere ? 0.0 : CalcIndentationForce(model, geometry, 1.0, 0.0, 1.0)),
        tip_radius(geometry.tip_radius) {}

  void Evaluate(double delta, double* phi, double* dphi_ddelta) const {
    switch (kind) {
      case Kind::kThreeHalves: {
        const double root = std::sqrt(delta);
        *phi = coefficient * delta * root;
        *dphi_ddelta = 1.5 * coefficient * root;
        return;
      }
      case Kind::kSquare:
        *phi = coefficient * delta * delta;
        *dphi_ddelta = 2.0 * coefficient * delta;
        return;
      case Kind::kSneddonSphere: {
        const ceres::Jet<double, 1> f =
            CalcSneddonSphereForce(ceres::Jet<double, 1>(1.0), tip_radius, ceres::Jet<double, 1>(delta, 0));
        *phi = f.a;
        *dphi_ddelta = f.v[0];
        return;
      }
    }
  }
};

/// One residual block for an elastic fit without a robust loss. The m points with indentation ι_i <= ι_lump
/// (far before contact) enter as two residuals
///   r_a = √m·(b − F̄)/u,   r_s = √(Σ (F_i − F̄)²)/u       (F̄ their mean force)
/// instead of m residuals (b − F_i)/u. While the contact point c stays at or above max ι_i of those points they
/// are all out of contact, their Jacobian rows are identical (only ∂/∂θ_b = b_s/u), and the pair has the same cost,
/// gradient and JᵀJ as the m residuals — so Levenberg–Marquardt takes the same steps and the covariance is the
/// same, for a fraction of the rows. An evaluation at c below that sets `lump_violated`; the caller then solves
/// again without lumping. The other points get their residual (b + E*·φ(ι − c) − F)/u with analytic derivatives
/// ∂/∂θ_E = f_ν·φ·e_s/u, ∂/∂θ_c = −E*·φ'·c_s/u, ∂/∂θ_b = b_s/u (E* = f_ν·E).
class LumpedElasticCost final : public ceres::CostFunction {
 public:
  LumpedElasticCost(const IndentationData& data, std::span<const double> indentation, std::span<const double> force,
                    double lump_limit, bool* lump_violated)
      : data_(data), shape_(data.model, data.geometry), lump_violated_(lump_violated) {
    // Locals, not members, in the loops: the compiler keeps them in registers.
    double sum = 0.0;
    int lumped = 0;
    double lump_max = -kInf;
    for (size_t i = 0; i < indentation.size(); ++i) {
      const bool far = indentation[i] <= lump_limit;
      sum += far ? force[i] : 0.0;
      lumped += far ? 1 : 0;
      lump_max = far && indentation[i] > lump_max ? indentation[i] : lump_max;  // not std::max: its reference
                                                                                 // result keeps lump_max in memory
    }
    indentation_.resize(indentation.size() - static_cast<size_t>(lumped));
    force_.resize(indentation_.size());
    for (size_t i = 0, k = 0; i < indentation.size(); ++i) {
      if (indentation[i] <= lump_limit) continue;
      indentation_[k] = indentation[i];
      force_[k] = force[i];
      ++k;
    }
    lumped_ = lumped;
    lump_max_indentation_ = lump_max;
    if (lumped > 0) {
      lump_mean_ = sum / lumped;
      double spread = 0.0;
      for (size_t i = 0; i < indentation.size(); ++i) {
        if (indentation[i] <= lump_limit) spread += (force[i] - lump_mean_) * (force[i] - lump_mean_);
      }
      lump_spread_ = std::sqrt(spread);
    }
    set_num_residuals(static_cast<int>(indentation_.size()) + 2);
    mutable_parameter_block_sizes()->assign(3, 1);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const IndentationData& d = data_;
    const double modulus = d.e_center + d.e_scale * parameters[0][0];
    if (!(modulus > 0.0)) return false;
    const double contact = d.c_center + d.c_scale * parameters[1][0];
    const double base = d.b_center + d.b_scale * parameters[2][0];
    if (lumped_ > 0 && contact < lump_max_indentation_) *lump_violated_ = true;
    const double reduced = d.modulus_factor * modulus;
    const double u = d.inv_unit;
    double* je = jacobians != nullptr ? jacobians[0] : nullptr;
    double* jc = jacobians != nullptr ? jacobians[1] : nullptr;
    double* jb = jacobians != nullptr ? jacobians[2] : nullptr;
    const double sqrt_lumped = std::sqrt(static_cast<double>(lumped_));
    residuals[0] = sqrt_lumped * (base - lump_mean_) * u;
    residuals[1] = lump_spread_ * u;
    if (je != nullptr) je[0] = je[1] = 0.0;
    if (jc != nullptr) jc[0] = jc[1] = 0.0;
    if (jb != nullptr) {
      jb[0] = sqrt_lumped * d.b_scale * u;
      jb[1] = 0.0;
    }
    switch (shape_.kind) {
      case ElasticShape::Kind::kThreeHalves:
        EvaluatePoints<ElasticShape::Kind::kThreeHalves>(contact, base, reduced, residuals, je, jc, jb);
        break;
      case ElasticShape::Kind::kSquare:
        EvaluatePoints<ElasticShape::Kind::kSquare>(contact, base, reduced, residuals, je, jc, jb);
        break;
      case ElasticShape::Kind::kSneddonSphere:
        EvaluatePoints<ElasticShape::Kind::kSneddonSphere>(contact, base, reduced, residuals, je, jc, jb);
        break;
    }
    return true;
  }

 private:
  // One loop per law so the compiler sees the law inline.
  template <ElasticShape::Kind kKind>
  void EvaluatePoints(double contact, double base, double reduced, double* residuals, double* je, double* jc,
                      double* jb) const {
    const IndentationData& d = data_;
    const double u = d.inv_unit;
    const int n = static_cast<int>(indentation_.size());
    ElasticShape shape = shape_;
    shape.kind = kKind;
    const double k = shape.coefficient;
    for (int i = 0; i < n; ++i) {
      const double delta = indentation_[i] - contact;
      double phi = 0.0;
      double dphi = 0.0;
      if constexpr (kKind == ElasticShape::Kind::kSneddonSphere) {
        if (delta > 0.0) shape.Evaluate(delta, &phi, &dphi);
      } else {
        // Branch-free (φ(0) = φ'(0) = 0), so the loop vectorises; the same expressions as ElasticShape::Evaluate.
        const double depth = std::max(delta, 0.0);
        if constexpr (kKind == ElasticShape::Kind::kThreeHalves) {
          const double root = std::sqrt(depth);
          phi = k * depth * root;
          dphi = 1.5 * k * root;
        } else {
          phi = k * depth * depth;
          dphi = 2.0 * k * depth;
        }
      }
      residuals[i + 2] = (base + reduced * phi - force_[i]) * u;
      if (je != nullptr) je[i + 2] = d.modulus_factor * phi * d.e_scale * u;
      if (jc != nullptr) jc[i + 2] = -reduced * dphi * d.c_scale * u;
      if (jb != nullptr) jb[i + 2] = d.b_scale * u;
    }
  }

  IndentationData data_;
  ElasticShape shape_;
  bool* lump_violated_;
  std::vector<double> indentation_;
  std::vector<double> force_;
  int lumped_ = 0;
  double lump_mean_ = 0.0;
  double lump_spread_ = 0.0;
  double lump_max_indentation_ = -kInf;
};

/// Residuals (b + E*·φ(ι − c) − F)/u of every point in input order, at the parameters' current values.
std::vector<double> ElasticPointResiduals(const IndentationData& d, const ElasticShape& shape, double modulus,
                                          double contact, double base) {
  std::vector<double> residuals(static_cast<size_t>(d.count));
  const double reduced = d.modulus_factor * modulus;
  for (int i = 0; i < d.count; ++i) {
    const double delta = d.indentation[i] - contact;
    double phi = 0.0;
    double dphi = 0.0;
    if (delta > 0.0) shape.Evaluate(delta, &phi, &dphi);
    residuals[static_cast<size_t>(i)] = (base + reduced * phi - d.force[i]) * d.inv_unit;
  }
  return residuals;
}

double ForceExponent(IndentationModel model) { return IsConical(model) ? 2.0 : 1.5; }

/// κ → E: F = κ·δ^n with κ = (4/3)E*√R (spherical) or coefficient·tan α·E* (conical).
double ModulusFromCoefficient(const IndentationFitOptions& o, double kappa) {
  double reduced = 0.0;
  switch (o.model) {
    case IndentationModel::kHertzCone:
      reduced = kappa / (kConeCoefficient * std::tan(o.geometry.half_angle));
      break;
    case IndentationModel::kHertzPyramid:
      reduced = kappa / (kThreeSidedPyramidCoefficient * std::tan(o.geometry.half_angle));
      break;
    case IndentationModel::kHertzPyramid4:
      reduced = kappa / (kFourSidedPyramidCoefficient * std::tan(o.geometry.half_angle));
      break;
    default:
      reduced = 3.0 * kappa / (4.0 * std::sqrt(o.geometry.tip_radius));
      break;
  }
  return reduced * (1.0 - o.poisson_ratio * o.poisson_ratio);
}

void AddReducedModulus(double poisson_ratio, FitResult* result) {
  const FittedParameter& e = result->parameters[0];
  const double factor = 1.0 / (1.0 - poisson_ratio * poisson_ratio);
  result->derived.push_back(
      FittedParameter{"reduced_modulus", e.value * factor, e.stderr_ * factor, "Pa", e.fixed, 0.0, kInf});
}

}  // namespace

void IndentationFitOptions::ValidateOrThrow() const {
  geometry.ValidateOrThrow();
  const common::Validator check("indentation_fit");
  check.InHalfOpenRange("poisson_ratio", -poisson_ratio, "", -0.5, 1.0);  // ν in (−1, 0.5]
  check.NonNegative("noise_stddev", noise_stddev, "N");
  check.Require(min_points >= 3, "min_points", min_points, "", ">= 3");
  check.Require(min_contact_points >= 1, "min_contact_points", min_contact_points, "", ">= 1");
  loss.ValidateOrThrow();
}

FitResult FitIndentation(std::span<const double> indentation_m, std::span<const double> force_N,
                         const IndentationFitOptions& options) {
  options.ValidateOrThrow();
  CheckCurve(indentation_m, force_N, options.min_points, "indentation_fit", "indentation_m");
  const common::Validator check("indentation_fit");
  const size_t n = indentation_m.size();
  const IndentationModel model = options.model;
  const bool adhesive = HasWorkOfAdhesion(model);
  const double radius = options.geometry.tip_radius;

  // --- initial guess ---
  const double far_limit = Quantile(indentation_m, 0.2);
  std::vector<double> far_forces;
  for (size_t i = 0; i < n; ++i) {
    if (indentation_m[i] <= far_limit) far_forces.push_back(force_N[i]);
  }
  const double baseline0 = std::isfinite(options.baseline.value) ? options.baseline.value : common::Median(far_forces);
  const double noise0 = RobustSigma(far_forces);
  // max/min(F_i − b) = max/min(F_i) − b exactly (rounding is monotone).
  const auto [force_min, force_max] = std::minmax_element(force_N.begin(), force_N.end());
  const double rise = *force_max - baseline0;
  const double lowest = *force_min - baseline0;
  check.Require(rise > 5.0 * noise0 && rise > 0.0, "force_rise", rise, "N",
                "> 5 x baseline noise (" + common::FormatQuantity(5.0 * noise0, "N") +
                    "): no contact found in the curve");
  const double n_exp = ForceExponent(model);
  const double threshold = std::max(5.0 * noise0, 0.1 * rise);
  double contact0 = options.contact_point.value;
  double kappa = 0.0;
  if (!std::isfinite(contact0)) {
    std::vector<double> x, y;
    for (size_t i = 0; i < n; ++i) {
      const double f = force_N[i] - baseline0;
      if (f >= threshold) {
        x.push_back(indentation_m[i]);
        y.push_back(n_exp == 2.0 ? std::sqrt(f) : std::cbrt(f * f));  // f^{1/n}, n = 2 or 3/2
      }
    }
    const Line line = FitLine(x, y);
    check.Require(line.ok && line.slope > 0.0, "force_rise", rise, "N",
                  "a force that grows with indentation: no contact found in the curve");
    contact0 = -line.intercept / line.slope;
    kappa = std::pow(line.slope, n_exp);
  }
  const auto contact_points = static_cast<int>(
      std::count_if(indentation_m.begin(), indentation_m.end(), [&](double x) { return x > contact0; }));
  const double deepest = *std::max_element(indentation_m.begin(), indentation_m.end()) - contact0;
  check.Require(contact_points >= options.min_contact_points, "contact_points", contact_points, "",
                ">= " + std::to_string(options.min_contact_points) +
                    ": no contact (every indentation <= contact point " + common::FormatQuantity(contact0, "m") +
                    ")");
  if (!(kappa > 0.0)) {  // contact point given: κ from Σ F·g/Σ g², g = δ^n
    double sfg = 0.0, sgg = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double delta = indentation_m[i] - contact0;
      if (delta <= 0.0) continue;
      const double g = n_exp == 2.0 ? delta * delta : delta * std::sqrt(delta);  // δ^n, n = 2 or 3/2
      sfg += (force_N[i] - baseline0) * g;
      sgg += g * g;
    }
    kappa = sgg > 0.0 ? sfg / sgg : 0.0;
    if (!(kappa > 0.0)) kappa = rise / std::pow(deepest, n_exp);
  }
  const double modulus0 = ModulusFromCoefficient(options, kappa);
  double work0 = 0.0;
  if (adhesive) {
    const double factor = model == IndentationModel::kJkr ? 1.5 : (model == IndentationModel::kDmt ? 2.0 : 1.75);
    work0 = std::max(-lowest, 1e-3 * rise) / (factor * common::kPi * radius);
  }

  // --- parameters (value = center + scale·θ) ---
  std::vector<ScaledParameter> params;
  params.push_back(internal::MakeParameter("youngs_modulus", "Pa", options.youngs_modulus, modulus0,
                                           std::isfinite(options.youngs_modulus.value)
                                               ? std::abs(options.youngs_modulus.value)
                                               : modulus0,
                                           0.0, kInf, false, "indentation_fit"));
  params.back().lower = std::max(params.back().lower, 1e-9 * params.back().scale);
  // Every indentation cost rejects E <= 0 (Ceres then shortens the step), so the model's bound E > 0 need not be a
  // solver bound: an unconstrained problem spares Ceres a projected line search at every step.
  params.back().solver_enforces_lower = options.youngs_modulus.lower > 0.0;
  params.push_back(internal::MakeParameter("contact_point", "m", options.contact_point, contact0,
                                           std::max(deepest, 1e-12), -kInf, kInf, true, "indentation_fit"));
  params.push_back(internal::MakeParameter("baseline", "N", options.baseline, baseline0,
                                           std::max(1e-2 * rise, noise0), -kInf, kInf, true, "indentation_fit"));
  if (adhesive) {
    params.push_back(internal::MakeParameter("work_of_adhesion", "J/m^2", options.work_of_adhesion, work0,
                                             std::isfinite(options.work_of_adhesion.value)
                                                 ? std::abs(options.work_of_adhesion.value)
                                                 : work0,
                                             0.0, kInf, false, "indentation_fit"));
    params.back().lower = std::max(params.back().lower, 1e-9 * params.back().scale);
  }
  if (model == IndentationModel::kMaugisDugdale) {
    params.push_back(internal::MakeParameter("maugis_parameter", "1", options.maugis_parameter, 1.0, 0.0, 1e-3,
                                             1e3, false, "indentation_fit"));
  }
  int free_count = 0;
  for (const ScaledParameter& p : params) free_count += p.fixed ? 0 : 1;
  check.Require(static_cast<int>(n) > free_count, "points", static_cast<double>(n), "",
                "> number of free parameters (" + std::to_string(free_count) + ")");

  const bool noise_known = options.noise_stddev > 0.0;
  const double unit = noise_known ? options.noise_stddev : rise;
  IndentationData data;
  data.indentation = indentation_m.data();
  data.force = force_N.data();
  data.count = static_cast<int>(n);
  data.model = model;
  data.geometry = options.geometry;
  data.modulus_factor = 1.0 / (1.0 - options.poisson_ratio * options.poisson_ratio);
  data.e_center = params[0].center;
  data.e_scale = params[0].scale;
  data.c_center = params[1].center;
  data.c_scale = params[1].scale;
  data.b_center = params[2].center;
  data.b_scale = params[2].scale;
  if (adhesive) {
    data.w_center = params[3].center;
    data.w_scale = params[3].scale;
  }
  if (model == IndentationModel::kMaugisDugdale) {
    data.l_center = params[4].center;
    data.l_scale = params[4].scale;
  }
  data.inv_unit = 1.0 / unit;

  ceres::LossFunction* loss = internal::MakeLoss(options.loss, unit);
  if (loss == nullptr && !adhesive) {
    // Points more than kLumpMarginDepths indentation depths before the initial contact point are lumped
    // (LumpedElasticCost);
    // should the solver visit a contact point below them, the fit is repeated with every point individual.
    const ElasticShape shape(model, options.geometry);
    const std::vector<ScaledParameter> initial = params;
    const double first_limit =
        options.lump_far_baseline ? contact0 - kLumpMarginDepths * std::max(deepest, 0.0) : -kInf;
    for (const double lump_limit : {first_limit, -kInf}) {
      params = initial;
      bool lump_violated = false;
      ceres::Problem problem;
      problem.AddResidualBlock(new LumpedElasticCost(data, indentation_m, force_N, lump_limit, &lump_violated),
                               nullptr, &params[0].theta, &params[1].theta, &params[2].theta);
      FitResult result = internal::SolveAndSummarize(
          &problem, params, options.solver, unit, noise_known, std::string(ToString(model)),
          [&] { return ElasticPointResiduals(data, shape, params[0].Value(), params[1].Value(), params[2].Value()); });
      if (lump_violated && std::isfinite(lump_limit)) continue;
      AddReducedModulus(options.poisson_ratio, &result);
      return result;
    }
  }
  ceres::Problem problem;
  // Blocks of kPointsPerBlock points without a robust loss (few, cache-sized blocks: Ceres then needs no large
  // per-evaluation scratch allocations); one block per point with it (the loss acts per residual block).
  const int block_points = loss == nullptr ? kPointsPerBlock : 1;
  for (int start = 0; start < static_cast<int>(n); start += block_points) {
    IndentationData chunk = data;
    chunk.indentation += start;
    chunk.force += start;
    chunk.count = std::min(block_points, static_cast<int>(n) - start);
    if (model == IndentationModel::kMaugisDugdale) {
      auto* cost = new ceres::NumericDiffCostFunction<MaugisCost, ceres::CENTRAL, ceres::DYNAMIC, 1, 1, 1, 1, 1>(
          new MaugisCost{chunk}, ceres::TAKE_OWNERSHIP, chunk.count);
      problem.AddResidualBlock(cost, loss, &params[0].theta, &params[1].theta, &params[2].theta, &params[3].theta,
                               &params[4].theta);
    } else if (adhesive) {
      auto* cost = new ceres::AutoDiffCostFunction<AdhesiveCost, ceres::DYNAMIC, 1, 1, 1, 1>(
          new AdhesiveCost{chunk}, chunk.count);
      problem.AddResidualBlock(cost, loss, &params[0].theta, &params[1].theta, &params[2].theta, &params[3].theta);
    } else {
      auto* cost =
          new ceres::AutoDiffCostFunction<ElasticCost, ceres::DYNAMIC, 1, 1, 1>(new ElasticCost{chunk}, chunk.count);
      problem.AddResidualBlock(cost, loss, &params[0].theta, &params[1].theta, &params[2].theta);
    }
  }
  FitResult result = internal::SolveAndSummarize(&problem, params, options.solver, unit, noise_known,
                                                 std::string(ToString(model)));
  AddReducedModulus(options.poisson_ratio, &result);
  return result;
}

// ----- van der Waals ---------------------------------------------------------------------------------------------

namespace {

// Floor of 1 − (dF/ds)/k in the weighted vdW residual: the fold of the static branch (dF/ds = k) would give one
// point an unbounded weight; 0.1 caps the weight at 10 (a point that close to the fold is not quasi-static anyway).
constexpr double kMinDeflectionNoiseShare = 0.1;

struct VdwCost {
  const double* separation = nullptr;
  const double* force = nullptr;
  int count = 0;
  double radius = 0.0;
  double a_scale = 1.0;
  double o_center = 0.0, o_scale = 1.0;
  double b_center = 0.0, b_scale = 1.0;
  double slope_scale = 1.0;
  double reference_separation = 0.0;  // s_ref of the baseline tilt, m
  double inv_stiffness = 0.0;         // 1/k_c (m/N); 0: force noise only, residuals unweighted
  double inv_unit = 1.0;

  template <typename T>
  bool operator()(const T* a, const T* o, const T* b, const T* slope, T* residuals) const {
    const T hamaker = a_scale * a[0];
    const T offset = o_center + o_scale * o[0];
    const T base = b_center + b_scale * b[0];
    const T tilt = slope_scale * slope[0];
    for (int i = 0; i < count; ++i) {
      const T gap = separation[i] - offset;
      if (!(gap > 0.0)) return false;
      T residual = base + tilt * (separation[i] - reference_separation) - hamaker * radius / (6.0 * gap * gap) -
                   force[i];
      if (inv_stiffness > 0.0) {
        // Deflection noise ε moves F by k·ε and s by ε: the residual carries (k − dF/ds)·ε (header).
        T share = 1.0 - (tilt + hamaker * radius / (3.0 * gap * gap * gap)) * inv_stiffness;
        if (share < kMinDeflectionNoiseShare) share = T(kMinDeflectionNoiseShare);
        residual /= share;
      }
      residuals[i] = residual * inv_unit;
    }
    return true;
  }
};

}  // namespace

void VdwApproachFitOptions::ValidateOrThrow() const {
  const common::Validator check("vdw_fit");
  check.Positive("tip_radius", tip_radius, "m");
  check.NonNegative("noise_stddev", noise_stddev, "N");
  check.NonNegative("lever_stiffness", lever_stiffness, "N/m");
  check.Require(min_points >= 3, "min_points", min_points, "", ">= 3");
  loss.ValidateOrThrow();
}

FitResult FitVdwApproach(std::span<const double> separation_m, std::span<const double> force_N,
                         const VdwApproachFitOptions& options) {
  options.ValidateOrThrow();
  CheckCurve(separation_m, force_N, options.min_points, "vdw_fit", "separation_m");
  const common::Validator check("vdw_fit");
  const size_t n = separation_m.size();
  const double radius = options.tip_radius;
  const double s_min = *std::min_element(separation_m.begin(), separation_m.end());
  const double s_max = *std::max_element(separation_m.begin(), separation_m.end());
  check.Require(s_max > s_min, "separation_m.range", s_max - s_min, "m", "> 0");

  const double far_limit = Quantile(separation_m, 0.8);
  std::vector<double> far_forces;
  for (size_t i = 0; i < n; ++i) {
    if (separation_m[i] >= far_limit) far_forces.push_back(force_N[i]);
  }
  const double baseline0 = std::isfinite(options.baseline.value) ? options.baseline.value : common::Median(far_forces);
  const double noise0 = RobustSigma(far_forces);
  double attraction = 0.0;
  for (size_t i = 0; i < n; ++i) attraction = std::max(attraction, baseline0 - force_N[i]);
  check.Require(attraction > 5.0 * noise0 && attraction > 0.0, "attraction", attraction, "N",
                "> 5 x baseline noise (" + common::FormatQuantity(5.0 * noise0, "N") + "): no attractive force");
  const double offset_upper = s_min - 1e-3 * (s_max - s_min);
  double offset0 = options.surface_offset.value;
  double hamaker0 = options.hamaker_constant.value;
  {
    std::vector<double> x, y;
    const double threshold = std::max(5.0 * noise0, 0.1 * attraction);
    for (size_t i = 0; i < n; ++i) {
      const double f = baseline0 - force_N[i];
      if (f >= threshold) {
        x.push_back(separation_m[i]);
        y.push_back(1.0 / std::sqrt(f));
      }
    }
    const Line line = FitLine(x, y);
    if (line.ok && line.slope > 0.0) {
      if (!std::isfinite(offset0)) offset0 = std::min(-line.intercept / line.slope, offset_upper);
      if (!std::isfinite(hamaker0)) hamaker0 = 6.0 / (radius * line.slope * line.slope);
    }
    if (!std::isfinite(offset0)) offset0 = s_min - 0.5 * (s_max - s_min);
    if (!std::isfinite(hamaker0)) {
      const double gap = s_min - offset0;
      hamaker0 = 6.0 * attraction * gap * gap / radius;
    }
  }
  std::vector<ScaledParameter> params;
  params.push_back(internal::MakeParameter("hamaker_constant", "J", options.hamaker_constant, hamaker0,
                                           std::abs(hamaker0), 0.0, kInf, false, "vdw_fit"));
  params.back().lower = std::max(params.back().lower, 1e-9 * params.back().scale);
  params.push_back(internal::MakeParameter("surface_offset", "m", options.surface_offset, offset0,
                                           std::max(s_min - offset0, 1e-3 * (s_max - s_min)), -kInf, offset_upper,
                                           true, "vdw_fit"));
  params.push_back(internal::MakeParameter("baseline", "N", options.baseline, baseline0,
                                           std::max(1e-2 * attraction, noise0), -kInf, kInf, true, "vdw_fit"));
  params.push_back(internal::MakeParameter("baseline_slope", "N/m", options.baseline_slope, 0.0,
                                           std::max(1e-2 * attraction, noise0) / (s_max - s_min), -kInf, kInf,
                                           false, "vdw_fit"));
  int free_count = 0;
  for (const ScaledParameter& p : params) free_count += p.fixed ? 0 : 1;
  check.Require(static_cast<int>(n) > free_count, "points", static_cast<double>(n), "",
                "> number of free parameters (" + std::to_string(free_count) + ")");

  const bool noise_known = options.noise_stddev > 0.0;
  const double unit = noise_known ? options.noise_stddev : attraction;
  VdwCost base{separation_m.data(), force_N.data(), static_cast<int>(n), radius, params[0].scale,
               params[1].center,    params[1].scale, params[2].center,    params[2].scale, params[3].scale,
               s_max,               options.lever_stiffness > 0.0 ? 1.0 / options.lever_stiffness : 0.0,
               1.0 / unit};
  ceres::Problem problem;
  ceres::LossFunction* loss = internal::MakeLoss(options.loss, unit);
  const int block_points = loss == nullptr ? kPointsPerBlock : 1;
  for (int start = 0; start < static_cast<int>(n); start += block_points) {
    VdwCost chunk = base;
    chunk.separation += start;
    chunk.force += start;
    chunk.count = std::min(block_points, static_cast<int>(n) - start);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<VdwCost, ceres::DYNAMIC, 1, 1, 1, 1>(new VdwCost(chunk), chunk.count), loss,
        &params[0].theta, &params[1].theta, &params[2].theta, &params[3].theta);
  }
  return internal::SolveAndSummarize(&problem, params, options.solver, unit, noise_known, "vdw-approach");
}

FitResult EstimateHamakerFromJumpIn(double lever_stiffness, double jump_in_deflection, double tip_radius,
                                    double deflection_stderr, double stiffness_stderr, double radius_stderr) {
  const common::Validator check("vdw_jump_in");
  check.Positive("lever_stiffness", lever_stiffness, "N/m");
  check.Finite("jump_in_deflection", jump_in_deflection, "m");
  check.Require(jump_in_deflection != 0.0, "jump_in_deflection", jump_in_deflection, "m", "!= 0 (no jump-in)");
  check.Positive("tip_radius", tip_radius, "m");
  check.NonNegative("deflection_stderr", deflection_stderr, "m");
  check.NonNegative("stiffness_stderr", stiffness_stderr, "N/m");
  check.NonNegative("radius_stderr", radius_stderr, "m");
  const double hamaker = nanophysics::CalcHamakerFromJumpInDeflection(lever_stiffness, jump_in_deflection, tip_radius);
  const double rel_d = 3.0 * deflection_stderr / std::abs(jump_in_deflection);
  const double rel_k = stiffness_stderr / lever_stiffness;
  const double rel_r = radius_stderr / tip_radius;
  FitResult result;
  result.model = "vdw-jump-in";
  result.converged = true;
  result.termination = "closed form A = 24 k |delta_jtc|^3 / R (docs/models.md V22)";
  result.num_points = 1;
  result.num_free = 1;
  result.noise_known = true;
  result.covariance_ok = true;
  result.covariance_method = "linear error propagation";
  result.parameters.push_back(FittedParameter{
      "hamaker_constant", hamaker, hamaker * std::sqrt(rel_d * rel_d + rel_k * rel_k + rel_r * rel_r), "J", false,
      0.0, kInf});
  result.parameters.push_back(FittedParameter{"lever_stiffness", lever_stiffness, stiffness_stderr, "N/m", true,
                                              lever_stiffness, lever_stiffness});
  result.parameters.push_back(FittedParameter{"jump_in_deflection", jump_in_deflection, deflection_stderr, "m", true,
                                              jump_in_deflection, jump_in_deflection});
  result.parameters.push_back(
      FittedParameter{"tip_radius", tip_radius, radius_stderr, "m", true, tip_radius, tip_radius});
  result.correlation = Eigen::MatrixXd::Identity(1, 1);
  return result;
}

}  // namespace nanoteleop::identification
