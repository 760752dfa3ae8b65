// The identify pipeline (pipeline.h, docs/identify.md).
#include "identification/pipeline.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <tuple>

#include "actuators/piezo_creep.h"
#include "actuators/piezo_hysteresis.h"
#include "common/physical_constants.h"
#include "common/robust_statistics.h"
#include "common/validation.h"
#include "identification/afm_curve.h"
#include "identification/fit_indentation.h"
#include "identification/models_indentation.h"
#include "identification/piezo_fit.h"
#include "identification/series_csv.h"

namespace nanoteleop::identification {

namespace {


bool NeedsRadius(IndentationModel model) {
  return model == IndentationModel::kHertzParaboloid || model == IndentationModel::kSneddonSphere ||
         model == IndentationModel::kDmt || model == IndentationModel::kJkr ||
         model == IndentationModel::kMaugisDugdale;
}

void Refuse(const std::string& message) { throw common::ValidationError(message); }
[[noreturn]] void Refuse(OptionMessage message) { throw OptionError(std::move(message)); }

// The option fields named in messages (OptionMessage).
constexpr const char* kTipRadius = "IdentifyOptions.tip_radius_m";
constexpr const char* kHalfAngle = "IdentifyOptions.half_angle_rad";
constexpr const char* kFaceAngle = "IdentifyOptions.face_angle_rad";
constexpr const char* kPoissonRatio = "IdentifyOptions.poisson_ratio";
constexpr const char* kFitRange = "IdentifyOptions.fit_range";
constexpr const char* kForceRange = "IdentifyOptions.force_range";
constexpr const char* kSegment = "IdentifyOptions.segment";
constexpr const char* kColumns = "SeriesIdentifyOptions.columns";
constexpr const char* kWarmupSamples = "SeriesIdentifyOptions.warmup_samples";
constexpr const char* kPlayOperators = "SeriesIdentifyOptions.play_operators";
constexpr const char* kMaxThreshold = "SeriesIdentifyOptions.max_threshold_V";
constexpr const char* kStepTime = "SeriesIdentifyOptions.step_time_s";
constexpr const char* kReferenceTime = "SeriesIdentifyOptions.reference_time_s";
constexpr const char* kKelvinVoigt = "SeriesIdentifyOptions.kelvin_voigt";
constexpr const char* kTauMin = "SeriesIdentifyOptions.tau_min_s";
constexpr const char* kTauMax = "SeriesIdentifyOptions.tau_max_s";
constexpr const char* kElementsPerDecade = "SeriesIdentifyOptions.elements_per_decade";
constexpr const char* kInputStep = "SeriesIdentifyOptions.input_step";
constexpr const char* kSampleRate = "SeriesIdentifyOptions.sample_rate_Hz";
constexpr const char* kTemperature = "SeriesIdentifyOptions.temperature_K";
constexpr const char* kSensitivity = "SeriesIdentifyOptions.sensitivity_m_per_V";
constexpr const char* kSegmentLength = "SeriesIdentifyOptions.segment_length";
constexpr const char* kSaderWidth = "SeriesIdentifyOptions.sader.width";
constexpr const char* kSaderLength = "SeriesIdentifyOptions.sader.length";
constexpr const char* kFluidDensity = "SeriesIdentifyOptions.sader.fluid_density";
constexpr const char* kFluidViscosity = "SeriesIdentifyOptions.sader.fluid_viscosity";

// "<field> (<value>) must be <rule>", the conventions' form of a refusal.
OptionMessage MustBe(const char* field, const std::string& value, const std::string& rule) {
  return OptionMessage().Field(field).Text(" (" + value + ") must be " + rule);
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// Robust force noise σ of the first half of a segment (1.4826·MAD), N.
double RobustSigma(const std::vector<double>& force) {
  if (force.size() < 4) return 0.0;
  std::vector<double> first_half(force.begin(), force.begin() + static_cast<std::ptrdiff_t>(force.size() / 2));
  return common::RobustSigma(std::move(first_half), common::EvenMedian::kUpperMiddle);
}

// Root mean square of the residuals (in `unit`: m for the piezo models, N for force curves) as a derived quantity:
// the reduced χ² of a fit with unknown noise is in solver units, the rms is what a user compares with the sensor
// noise.
void AddResidualRms(FitResult* fit, const char* unit = "m") {
  double sum = 0.0;
  for (double r : fit->residuals) sum += r * r;
  const double rms = fit->residuals.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(fit->residuals.size()));
  fit->derived.push_back(FittedParameter{"residual_rms", rms, 0.0, unit, true, 0.0,
                                                         std::numeric_limits<double>::infinity()});
}

void Rename(FitResult* fit, const std::string& from, const std::string& to) {
  for (auto* list : {&fit->parameters, &fit->derived}) {
    for (auto& p : *list) {
      if (p.name == from) p.name = to;
    }
  }
}

// Derived diagnostics of a force-curve fit: residual_rms (N), baseline_noise σ_b (N, the robust σ of the baseline
// window, preprocess.h) and reduced_chi2_baseline_noise = Σ(r_i/g_i)²/((N − p)·σ_b²), the reduced χ² the fit would
// have with σ_b as the known noise (≈ 1: the law describes the curve to within the noise of the baseline; ≫ 1: a
// misfit). g_i = 1 + S_i/k_c (`noise_gain`, empty = all 1) is how much a deflection error ε grows in residual i:
// F = k_c·δ and the tip position both move with ε, so in contact (stiffness S = dF/dδ) the residual is
// (k_c + S)·ε, not k_c·ε as on the baseline. NaN when σ_b = 0 (a noiseless curve has no noise scale).
void AddForceCurveDiagnostics(double baseline_noise_N, const std::vector<double>& noise_gain,
                              FitResult* fit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  AddResidualRms(fit, "N");
  fit->derived.push_back(FittedParameter{"baseline_noise", baseline_noise_N, 0.0, "N", true, 0.0, kInf});
  double sum = 0.0;
  for (std::size_t i = 0; i < fit->residuals.size(); ++i) {
    const double r = fit->residuals[i] / (i < noise_gain.size() ? noise_gain[i] : 1.0);
    sum += r * r;
  }
  const int dof = fit->num_points - fit->num_free;
  const double chi2 = baseline_noise_N > 0.0 && dof > 0
                          ? sum / (static_cast<double>(dof) * baseline_noise_N * baseline_noise_N)
                          : std::numeric_limits<double>::quiet_NaN();
  fit->derived.push_back(FittedParameter{"reduced_chi2_baseline_noise", chi2, 0.0, "1", true, 0.0, kInf});
}

// g_i = 1 + S_i/k_c of AddForceCurveDiagnostics for a fitted contact law at the true indentations δ_i (m):
// S = n·F/δ for the power laws (n = 3/2 or 2, F the fitted law's force, `model_force_N`), else a central
// difference of the law at the fitted parameters (step 1e-4 of the deepest indentation: truncation ≪ 1 %).
std::vector<double> ContactNoiseGain(const FitResult& fit, const IndentationFitOptions& options,
                                     const std::vector<double>& indentation_m, const std::vector<double>& model_force_N,
                                     double lever_stiffness) {
    const IndentationModel model = options.model;
  std::vector<double> gain(indentation_m.size(), 1.0);
  const bool power_law = model == IndentationModel::kHertzParaboloid || IsConical(model);
  const double reduced = fit.Value("reduced_modulus");
  const double work = fit.Has("work_of_adhesion") ? fit.Value("work_of_adhesion") : 0.0;
  const double lambda = fit.Has("maugis_parameter") ? fit.Value("maugis_parameter") : 1.0;
  const auto law = [&](double delta) {
    return model == IndentationModel::kMaugisDugdale
               ? CalcMaugisDugdaleIndentationForce(reduced, options.geometry.tip_radius, work, lambda, delta)
               : CalcIndentationForce<double>(model, options.geometry, reduced, work, delta);
  };
  double deepest = 0.0;
  for (const double d : indentation_m) deepest = std::max(deepest, std::abs(d));
  const double step = 1e-4 * std::max(deepest, 1e-12);
  for (std::size_t i = 0; i < indentation_m.size(); ++i) {
    const double delta = indentation_m[i];
    double stiffness = 0.0;
    if (power_law) {
      if (delta > 0.0) stiffness = (IsConical(model) ? 2.0 : 1.5) * model_force_N[i] / delta;
    } else if (delta > 0.0 || HasWorkOfAdhesion(model)) {
      stiffness = (law(delta + step) - law(delta - step)) / (2.0 * step);
    }
    gain[i] = 1.0 + std::abs(stiffness) / lever_stiffness;
  }
  return gain;
}

// The validity warning of a spherical-tip model whose deepest fitted indentation exceeds its stated limit
// (models_indentation.h, MaxValidIndentationOverRadius); none within it or for the models without a radius.
std::optional<OptionMessage> IndentationValidityWarning(IndentationModel model, double deepest_m, double radius_m) {
  const std::optional<double> limit = MaxValidIndentationOverRadius(model);
  if (!limit || !(deepest_m > *limit * radius_m)) return std::nullopt;
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%.3g", deepest_m / radius_m);
  char bound[32];
  std::snprintf(bound, sizeof bound, "%.3g", *limit);
  return OptionMessage()
      .Text(std::string(ToString(model)) + ": the deepest fitted indentation " + common::FormatQuantity(deepest_m, "m") +
            " is delta/R = " + ratio + " of the tip radius " + common::FormatQuantity(radius_m, "m") +
            ", beyond the model's validity delta/R <= " + bound + " (" + std::string(IndentationValidityRule(model)) +
            "); limit the fit with ")
      .Field(kFitRange)
      .Text(model == IndentationModel::kHertzParaboloid ? " or fit sneddon-sphere" : "");
}

}  // namespace

bool IsForceCurveModel(const std::string& model) {
  if (model == "vdw-approach") return true;
  try {
    (void)ParseIndentationModel(model);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void ValidateIdentifyOptions(const IdentifyOptions& options) {
  if (options.model == "vdw-approach") {
    if (!options.tip_radius_m) Refuse(OptionMessage().Text("vdw-approach needs ").Field(kTipRadius).Text(" (e.g. \"20 nm\")"));
    if (options.force_range) {
      Refuse(OptionMessage().Field(kForceRange).Text(" does not apply to vdw-approach (it fits up to the jump-in)"));
    }
  } else {
    const IndentationModel model = ParseIndentationModel(options.model);
    if (NeedsRadius(model) && !options.tip_radius_m) {
      Refuse(OptionMessage().Text(options.model + " needs ").Field(kTipRadius).Text(" (e.g. \"20 nm\")"));
    }
    if ((model == IndentationModel::kHertzCone || model == IndentationModel::kHertzPyramid4) &&
        !options.half_angle_rad) {
      Refuse(OptionMessage().Text(options.model + " needs ").Field(kHalfAngle).Text(" (e.g. \"20 deg\")"));
    }
    if (model == IndentationModel::kHertzPyramid && !options.face_angle_rad) {
      Refuse(OptionMessage().Text(options.model + " needs ").Field(kFaceAngle).Text(" (e.g. \"35 deg\")"));
    }
  }
  if (!options.segment.empty() && options.segment != "approach" && options.segment != "retract") {
    Refuse(MustBe(kSegment, options.segment, "approach or retract"));
  }
  if (options.tip_radius_m && !(*options.tip_radius_m > 0.0)) {
    Refuse(MustBe(kTipRadius, common::FormatQuantity(*options.tip_radius_m, "m"), "> 0"));
  }
  for (const auto& [angle, field] : {std::pair{options.half_angle_rad, kHalfAngle}, std::pair{options.face_angle_rad, kFaceAngle}}) {
    if (angle && !(*angle > 0.0 && *angle < common::kPi / 2)) {
      Refuse(MustBe(field, Number(*angle * 180.0 / common::kPi) + " deg", "in (0, 90 deg)"));
    }
  }
  if (!(options.poisson_ratio > -1.0 && options.poisson_ratio <= 0.5)) {
    Refuse(MustBe(kPoissonRatio, Number(options.poisson_ratio), "in (-1, 0.5]"));
  }
  options.reader.ValidateOrThrow();
}

IdentifyOutcome IdentifyForceCurve(const std::string& path, const IdentifyOptions& options) {
  ValidateIdentifyOptions(options);
  return IdentifyForceCurve(ReadAfmCurve(path, options.reader), path, options);
}

IdentifyOutcome IdentifyForceCurve(AfmCurve curve, const std::string& file,
                                   const IdentifyOptions& options) {
  ValidateIdentifyOptions(options);
  const std::string source = curve.SourceName();
  const bool vdw = options.model == "vdw-approach";
  const IndentationModel model = vdw ? IndentationModel::kHertzParaboloid : ParseIndentationModel(options.model);

  // vdw-approach fits its baseline together with the law (fit_indentation.h): the curve keeps its raw forces, and
  // Preprocess only measures the baseline noise.
  PreprocessOptions preprocess_options;
  preprocess_options.subtract_baseline = !vdw;
  PreprocessedCurve pre = Preprocess(std::move(curve), preprocess_options);
  IdentifyOutcome outcome;
  outcome.file = file;

  if (vdw) {
    const AfmSegment& approach = pre.approach();
    const std::size_t n = approach.size();
    // Jump-in: the largest single-step force drop on the approach; the fit uses the points before it.
    std::size_t jump = 0;
    double largest_drop = 0.0;
    for (std::size_t i = 1; i < n; ++i) {
      const double drop = approach.force_N[i - 1] - approach.force_N[i];
      if (drop > largest_drop) {
        largest_drop = drop;
        jump = i;
      }
    }
    const double sigma = std::max(pre.baseline.noise_N, 1e-300);
    if (jump == 0 || largest_drop < 5.0 * sigma) {
      ThrowAfmDataError(source, "no jump-in on the approach (no force drop above 5 noise sigma); vdw-approach needs "
                                "an attractive snap-in");
    }
    std::size_t begin = 0;
    if (options.fit_range) {
      // Relative to the tip position just before the jump, or absolute.
      const double z_ref = options.fit_range->relative_to_contact ? approach.tip_position_m[jump - 1] : 0.0;
      while (begin < jump && approach.tip_position_m[begin] - z_ref > options.fit_range->upper_m) ++begin;
    }
    outcome.segment = "approach";
    outcome.x_m.assign(approach.tip_position_m.begin() + static_cast<std::ptrdiff_t>(begin),
                       approach.tip_position_m.begin() + static_cast<std::ptrdiff_t>(jump));
    outcome.force_N.assign(approach.force_N.begin() + static_cast<std::ptrdiff_t>(begin),
                           approach.force_N.begin() + static_cast<std::ptrdiff_t>(jump));
    VdwApproachFitOptions fit;
    fit.tip_radius = *options.tip_radius_m;
    fit.baseline = ParameterSetting::Free();
    fit.baseline_slope = ParameterSetting::Free();
    fit.lever_stiffness = pre.curve.metadata.spring_constant_N_per_m.value_or(0.0);
    fit.loss.kind = options.loss;
    if (options.loss != RobustLoss::kNone) fit.loss.scale = 2.5 * sigma;
    outcome.fit = FitVdwApproach(outcome.x_m, outcome.force_N, fit);
    if (fit.lever_stiffness > 0.0) {
      // The model's own range: a point closer than the fold of the static branch, where dF/ds = A·R/(3d³) reaches
      // k_c, is no equilibrium (the tip was already falling: a dynamic curve's snap-in, or noise on the last point),
      // and the deflection-noise weighting would give it the largest weight. Such trailing points are dropped and
      // the fit repeated; a quasi-static curve ends at the fold and loses none.
      for (int pass = 0; pass < 3; ++pass) {
        const double fold_gap = std::cbrt(outcome.fit.Value("hamaker_constant") * fit.tip_radius /
                                          (3.0 * fit.lever_stiffness));
        const double surface = outcome.fit.Value("surface_offset");
        std::size_t kept = outcome.x_m.size();
        while (kept > 0 && outcome.x_m[kept - 1] - surface < fold_gap) --kept;
        if (kept == outcome.x_m.size() || kept < static_cast<std::size_t>(fit.min_points)) break;
        outcome.x_m.resize(kept);
        outcome.force_N.resize(kept);
        outcome.fit = FitVdwApproach(outcome.x_m, outcome.force_N, fit);
      }
    }
    AddForceCurveDiagnostics(pre.baseline.noise_N, {}, &outcome.fit);  // its residuals are weighted already
    outcome.contact_point_m = outcome.fit.Value("surface_offset");
    outcome.contact_point_stderr_m = outcome.fit.StdErr("surface_offset");
    outcome.contact_tip_position_m = approach.tip_position_m[jump - 1];
    outcome.fit.model = "vdw-approach";
    return outcome;
  }

  ContactPointOptions contact_options;
  contact_options.method = options.contact_method;
  contact_options.exponent = IsConical(model) ? 2.0 : 1.5;
  contact_options.threshold_N = options.contact_threshold_N;
  const ContactPoint contact = CalcContactPoint(pre, contact_options);
  outcome.contact_tip_position_m = contact.tip_position_m;

  std::string segment_name = options.segment;
  if (segment_name.empty()) segment_name = HasWorkOfAdhesion(model) ? "retract" : "approach";
  const AfmSegment* segment = &pre.approach();
  if (segment_name == "retract") {
    segment = pre.curve.FindSegment(SegmentKind::kRetract);
    if (segment == nullptr || segment->size() == 0) {
      Refuse(OptionMessage().Text(source + ": no retract segment; fit the approach (").Field(kSegment).Text(" approach)"));
    }
  }
  outcome.segment = segment_name;

  std::size_t begin = 0, end = segment->size();
  if (options.fit_range) {
    std::tie(begin, end) = SelectFitRange(*segment, *options.fit_range, contact.tip_position_m, 10, source);
  }
  if (options.force_range) {
    const auto [run_begin, run_end] = SelectForceRange(
        std::span<const double>(segment->force_N).subspan(begin, end - begin), *options.force_range, 10, source);
    end = begin + run_end;
    begin += run_begin;
  }
  const std::vector<double> indentation = CalcIndentation(*segment, contact.tip_position_m);
  outcome.x_m.assign(indentation.begin() + static_cast<std::ptrdiff_t>(begin),
                     indentation.begin() + static_cast<std::ptrdiff_t>(end));
  outcome.force_N.assign(segment->force_N.begin() + static_cast<std::ptrdiff_t>(begin),
                         segment->force_N.begin() + static_cast<std::ptrdiff_t>(end));

  if (model == IndentationModel::kSneddonSphere && options.tip_radius_m) {
    // The spherical-cap solution holds for contact radius a < R; δ = 2R already means a ≈ 0.96 R, and beyond
    // it the law's Jacobian turns non-finite (the covariance then fails inside Ceres).
    const double deepest = *std::max_element(outcome.x_m.begin(), outcome.x_m.end());
    if (deepest > 2.0 * *options.tip_radius_m) {
      Refuse(OptionMessage()
                 .Text(source + ": sneddon-sphere: indentation up to " + common::FormatQuantity(deepest, "m") +
                       " exceeds twice the tip radius (" + common::FormatQuantity(*options.tip_radius_m, "m") +
                       "); limit it with ")
                 .Field(kFitRange)
                 .Text(" or check ")
                 .Field(kTipRadius));
    }
  }
  IndentationFitOptions fit;
  fit.model = model;
  if (options.tip_radius_m) fit.geometry.tip_radius = *options.tip_radius_m;
  if (options.half_angle_rad) fit.geometry.half_angle = *options.half_angle_rad;
  if (options.face_angle_rad) fit.geometry.half_angle = *options.face_angle_rad;
  fit.poisson_ratio = options.poisson_ratio;
  fit.contact_point = ParameterSetting::Free(0.0);
  fit.baseline = options.baseline_free ? ParameterSetting::Free() : ParameterSetting::Fixed(0.0);
  fit.loss.kind = options.loss;
  const double sigma = pre.baseline.noise_N > 0.0 ? pre.baseline.noise_N : RobustSigma(outcome.force_N);
  if (options.loss != RobustLoss::kNone) fit.loss.scale = 2.5 * std::max(sigma, 1e-300);
  outcome.fit = FitIndentation(outcome.x_m, outcome.force_N, fit);
  // δ = ι − c with ι = z_c − z_tip: contact at tip position z_c − c. The fitted c is an offset from the estimator's
  // z_c, not a contact point: it is renamed so that "contact_point" means the tip position in every output.
  const double c = outcome.fit.Value("contact_point");
  outcome.contact_point_m = contact.tip_position_m - c;
  outcome.contact_point_stderr_m = outcome.fit.StdErr("contact_point");
  Rename(&outcome.fit, "contact_point", "contact_point_offset");
  for (double& x : outcome.x_m) x -= c;  // true indentation for the plot
  std::vector<double> model_force(outcome.force_N.size());
  const double baseline = outcome.fit.Value("baseline");
  for (std::size_t i = 0; i < model_force.size(); ++i) {
    model_force[i] = outcome.force_N[i] + outcome.fit.residuals[i] - baseline;
  }
  // Preprocess has refused a curve without a spring constant, so it is known here.
  AddForceCurveDiagnostics(
      pre.baseline.noise_N,
      ContactNoiseGain(outcome.fit, fit, outcome.x_m, model_force, *pre.curve.metadata.spring_constant_N_per_m),
      &outcome.fit);
  if (options.tip_radius_m && !outcome.x_m.empty()) {
    const double deepest = *std::max_element(outcome.x_m.begin(), outcome.x_m.end());
    std::optional<OptionMessage> warning = IndentationValidityWarning(model, deepest, *options.tip_radius_m);
    if (warning) outcome.warnings.push_back(std::move(*warning));
  }
  return outcome;
}

}  // namespace nanoteleop::identification

// ----- series models ------------------------------------------------------------------------------------------

namespace nanoteleop::identification {
namespace {

constexpr const char* kBoucWen = "piezo-bouc-wen";
constexpr const char* kPrandtlIshlinskii = "piezo-prandtl-ishlinskii";
constexpr const char* kCreep = "piezo-creep";
constexpr int kMinHysteresisSamples = 20;  // BoucWenFitOptions::min_points; PI uses the same floor
constexpr int kMinCreepSamples = 5;        // LogCreepFitOptions::min_points

// A value as the scenario parser reads it: 10 significant digits and the SI unit ("" for a dimensionless one).
std::string ScenarioQuantity(double value, const std::string& unit) {
  char number[32];
  std::snprintf(number, sizeof number, "%.10g", value);
  return unit.empty() ? std::string(number) : std::string(number) + " " + unit;
}

// The piezo.z.* keys (config/scenario_schema.cc) of a Bouc–Wen fit, and whether the stage takes them.
void AddBoucWenScenarioKeys(IdentifyOutcome* outcome) {
  const FitResult& fit = outcome->fit;
  const actuators::BoucWenParams params{fit.Value("piezo_coefficient"), fit.Value("bouc_wen_a"),
                                        fit.Value("bouc_wen_b"), fit.Value("bouc_wen_gamma")};
  outcome->scenario_keys = {{"piezo.z.piezo_coefficient", ScenarioQuantity(params.piezo_gain, "m/V")},
                            {"piezo.z.bouc_wen_a", ScenarioQuantity(params.a, "")},
                            {"piezo.z.bouc_wen_b", ScenarioQuantity(params.b, "1/V")},
                            {"piezo.z.bouc_wen_gamma", ScenarioQuantity(params.gamma, "1/V")}};
  try {
    params.ValidateOrThrow();
  } catch (const common::ValidationError& error) {
    outcome->scenario_keys_refusal = error.what();
  }
}

// The piezo.z.* creep keys of a log-law fit: γ and the t0 it was fitted with (γ is only meaningful with its t0).
void AddLogCreepScenarioKeys(IdentifyOutcome* outcome, double reference_time_s) {
  const actuators::LogCreepParams law{outcome->fit.Value("creep_coefficient"), reference_time_s};
  outcome->scenario_keys = {{"piezo.z.creep_factor", ScenarioQuantity(law.creep_factor, "")},
                            {"piezo.z.creep_reference_time", ScenarioQuantity(law.reference_time, "s")}};
  try {
    (void)actuators::FitKelvinVoigtCreep(law);  // what the stage does with it: validates γ, t0 and the fit window
  } catch (const common::ValidationError& error) {
    outcome->scenario_keys_refusal = error.what();
  }
}

// "<file>: too few samples (<have>) for <model>; need at least <need> <what>", `model` and `what` naming options.
[[noreturn]] void RefuseTooFew(const std::string& name, const OptionMessage& model, std::size_t have, int need,
                               const OptionMessage& what) {
  OptionMessage message;
  message.Text(name + ": too few samples (" + std::to_string(have) + ") for ").Append(model);
  message.Text("; need at least " + std::to_string(need) + " ").Append(what);
  throw OptionError(std::move(message));
}

// piezo-creep with the Kelvin–Voigt chain on a read log (time t in s, displacement x in m, level before the step
// `offset` in m): the τ grid from the options or the log, NNLS, units and derived quantities, the plotted series.
IdentifyOutcome IdentifyKelvinVoigtCreep(const std::string& name, const std::vector<double>& t,
                                         const std::vector<double>& x, double offset,
                                         const SeriesIdentifyOptions& options) {
  const OptionMessage model = OptionMessage().Text("piezo-creep (").Field(kKelvinVoigt).Text(")");
  std::size_t after = 0;
  double first_positive = std::numeric_limits<double>::infinity(), last = 0.0, mean_change = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double elapsed = t[i] - options.step_time_s;
    if (elapsed < 0.0) continue;
    ++after;
    mean_change += x[i] - offset;
    if (elapsed > 0.0) first_positive = std::min(first_positive, elapsed);
    last = std::max(last, elapsed);
  }
  constexpr int kMinSamples = 3;  // one element + g0 + one degree of freedom
  if (after < static_cast<std::size_t>(kMinSamples) || !(last > first_positive)) {
    RefuseTooFew(name, model, after, kMinSamples,
                 OptionMessage().Text("at or after ").Field(kStepTime).Text(" (check it and the time unit)"));
  }
  KelvinVoigtStepFitOptions fit;
  fit.step_time = options.step_time_s;
  fit.offset = offset;
  fit.elements_per_decade = options.elements_per_decade;
  fit.min_time_constant = options.tau_min_s.value_or(first_positive);
  fit.max_time_constant = options.tau_max_s.value_or(last);
  if (!(fit.max_time_constant > fit.min_time_constant)) {
    Refuse(OptionMessage()
               .Field(kTauMax)
               .Text(" (" + common::FormatQuantity(fit.max_time_constant, "s") +
                     (options.tau_max_s ? "" : ", the log's last time since the step") + ") must be > ")
               .Field(kTauMin)
               .Text(" (" + common::FormatQuantity(fit.min_time_constant, "s") +
                     (options.tau_min_s ? "" : ", the log's first time after the step") + ")"));
  }
  const int n = fit.elements_per_decade;
  if (fit.ElementCount() > actuators::kMaxCreepElements) {
    // A defaulted end of the range gives way; two given ends are the user's choice and are refused.
    const double span = std::pow(10.0, static_cast<double>(actuators::kMaxCreepElements - 1) / n);
    if (!options.tau_min_s) {
      fit.min_time_constant = fit.max_time_constant / span;
    } else if (!options.tau_max_s) {
      fit.max_time_constant = fit.min_time_constant * span;
    } else {
      Refuse(OptionMessage()
                 .Field(kTauMin)
                 .Text("/")
                 .Field(kTauMax)
                 .Text("/")
                 .Field(kElementsPerDecade)
                 .Text(" give " + std::to_string(fit.ElementCount()) + " chain elements; at most " +
                       std::to_string(actuators::kMaxCreepElements) + " (narrow the range or lower ")
                 .Field(kElementsPerDecade)
                 .Text(")"));
    }
  }
  const int elements = fit.ElementCount();
  if (after < static_cast<std::size_t>(elements + 2)) {
    RefuseTooFew(name, model, after, elements + 2,
                 OptionMessage()
                     .Text("at or after ")
                     .Field(kStepTime)
                     .Text(" (the chain has " + std::to_string(elements) + " elements; narrow ")
                     .Field(kTauMin)
                     .Text("/")
                     .Field(kTauMax)
                     .Text(" or lower ")
                     .Field(kElementsPerDecade)
                     .Text(")"));
  }
  fit.step_amplitude = options.input_step.value_or(1.0);
  if (mean_change * fit.step_amplitude <= 0.0) {
    Refuse(options.input_step
               ? OptionMessage().Text(name + ": the displacement moves against the sign of ").Field(kInputStep)
               : OptionMessage()
                     .Text(name + ": the displacement does not rise after the step; give the step with its sign in ")
                     .Field(kInputStep)
                     .Text(" (e.g. \"-10 V\")"));
  }
  IdentifyOutcome outcome;
  outcome.fit = FitKelvinVoigtStepResponse(t, x, fit).result;
  FitResult& result = outcome.fit;
  result.model = options.model;
  // Gains per unit of Δu: m/V for a voltage step, dimensionless for a length step (the stage's form), and the
  // displacement amplitudes of this step (m) when no step amplitude is given (Δu = 1).
  const std::string gain_unit = !options.input_step ? "m" : (options.input_step_is_voltage ? "m/V" : "1");
  const std::string step_unit = !options.input_step ? "1" : (options.input_step_is_voltage ? "V" : "m");
  const std::string offset_unit = "m";  // a named string: assigning the literal trips GCC 12's -Wrestrict
  for (FittedParameter& p : result.parameters) {
    if (p.name == "instantaneous_gain" || p.name.rfind("compliance_", 0) == 0) p.unit = gain_unit;
    if (p.name == "input_step") p.unit = step_unit;
    if (p.name == "offset") p.unit = offset_unit;
  }
  Rename(&result, "offset", "displacement_offset");
  // Settled gain g0 + ΣC_i = r(∞), with its standard error from the free parameters' covariance
  // (stderr_i·stderr_j·ρ_ij; fixed parameters contribute 0).
  double settled = 0.0, variance = 0.0;
  std::vector<double> free_stderr;
  for (const FittedParameter& p : result.parameters) {
    const bool gain = p.name == "instantaneous_gain" || p.name.rfind("compliance_", 0) == 0;
    if (gain) settled += p.value;
    if (!p.fixed) free_stderr.push_back(gain ? p.stderr_ : 0.0);
  }
  const auto m = static_cast<Eigen::Index>(free_stderr.size());
  if (result.correlation.rows() == m) {
    for (Eigen::Index r = 0; r < m; ++r) {
      for (Eigen::Index c = 0; c < m; ++c) {
        variance += free_stderr[static_cast<std::size_t>(r)] * free_stderr[static_cast<std::size_t>(c)] *
                    result.correlation(r, c);
      }
    }
  }
  result.derived.push_back(FittedParameter{"settled_gain", settled, std::sqrt(std::max(0.0, variance)), gain_unit,
                                           false, 0.0, std::numeric_limits<double>::infinity()});
  // The chain in the form of actuators::KelvinVoigtCreepParams for each free element: stiffness k_i = 1/C_i and
  // damping c_i = τ_i/C_i from the compliance C_i, stderr by first-order propagation (σ_C/C², τ_i·σ_C/C²).
  const std::string stiffness_unit = !options.input_step ? "1/m" : (options.input_step_is_voltage ? "V/m" : "1");
  const std::string damping_unit = !options.input_step ? "s/m" : (options.input_step_is_voltage ? "V*s/m" : "s");
  int active = 0;
  std::vector<FittedParameter> chain;
  for (const FittedParameter& p : result.parameters) {
    if (p.name.rfind("compliance_", 0) != 0 || p.fixed) continue;
    ++active;
    const std::string index = p.name.substr(std::string("compliance_").size());
    const double tau = result.Value("time_constant_" + index), c = p.value;
    const double inf = std::numeric_limits<double>::infinity();
    chain.push_back(FittedParameter{"stiffness_" + index, 1.0 / c, p.stderr_ / (c * c), stiffness_unit, false, 0.0, inf});
    chain.push_back(
        FittedParameter{"damping_" + index, tau / c, tau * p.stderr_ / (c * c), damping_unit, false, 0.0, inf});
  }
  result.derived.insert(result.derived.end(), chain.begin(), chain.end());
  result.derived.push_back(FittedParameter{"active_elements", static_cast<double>(active), 0.0, "1", true, 0.0,
                                           static_cast<double>(elements)});
  AddResidualRms(&result);
  std::size_t k = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double elapsed = t[i] - options.step_time_s;
    if (elapsed < 0.0) continue;
    const double model_x = x[i] + result.residuals[k++];
    if (elapsed <= 0.0) continue;  // the plot's time axis is logarithmic
    outcome.series_x.push_back(elapsed);
    outcome.series_data.push_back(x[i]);
    outcome.series_model.push_back(model_x);
  }
  return outcome;
}

}  // namespace

bool IsPiezoModel(const std::string& model) {
  return model == kBoucWen || model == kPrandtlIshlinskii || model == kCreep;
}

void ValidateSeriesOptions(const SeriesIdentifyOptions& options) {
  if (options.warmup_samples < 0) {
    Refuse(MustBe(kWarmupSamples, std::to_string(options.warmup_samples), ">= 0"));
  }
  if (options.play_operators < 1 || options.play_operators > actuators::kMaxPlayOperators) {
    Refuse(MustBe(kPlayOperators, std::to_string(options.play_operators),
                  "in [1, " + std::to_string(actuators::kMaxPlayOperators) + "]"));
  }
  if (options.max_threshold_V && !(*options.max_threshold_V > 0.0)) {
    Refuse(MustBe(kMaxThreshold, common::FormatQuantity(*options.max_threshold_V, "V"), "> 0"));
  }
  if (!std::isfinite(options.step_time_s)) {
    Refuse(MustBe(kStepTime, common::FormatQuantity(options.step_time_s, "s"), "finite"));
  }
  if (!(options.reference_time_s > 0.0)) {
    Refuse(MustBe(kReferenceTime, common::FormatQuantity(options.reference_time_s, "s"), "> 0"));
  }
  if (options.tau_min_s && !(*options.tau_min_s > 0.0)) {
    Refuse(MustBe(kTauMin, common::FormatQuantity(*options.tau_min_s, "s"), "> 0"));
  }
  if (options.tau_max_s && !(*options.tau_max_s > 0.0)) {
    Refuse(MustBe(kTauMax, common::FormatQuantity(*options.tau_max_s, "s"), "> 0"));
  }
  if (options.tau_min_s && options.tau_max_s && !(*options.tau_max_s > *options.tau_min_s)) {
    Refuse(MustBe(kTauMax, common::FormatQuantity(*options.tau_max_s, "s"), "> ")
               .Field(kTauMin)
               .Text(" (" + common::FormatQuantity(*options.tau_min_s, "s") + ")"));
  }
  if (options.elements_per_decade < 1 || options.elements_per_decade > actuators::kMaxCreepElements) {
    Refuse(MustBe(kElementsPerDecade, std::to_string(options.elements_per_decade),
                  "in [1, " + std::to_string(actuators::kMaxCreepElements) + "]"));
  }
  if (options.input_step && !(std::isfinite(*options.input_step) && *options.input_step != 0.0)) {
    Refuse(MustBe(kInputStep, Number(*options.input_step), "finite and != 0"));
  }
  if (options.sample_rate_Hz && !(*options.sample_rate_Hz > 0.0)) {
    Refuse(MustBe(kSampleRate, common::FormatQuantity(*options.sample_rate_Hz, "Hz"), "> 0"));
  }
  if (options.temperature_K && !(*options.temperature_K > 0.0)) {
    Refuse(MustBe(kTemperature, common::FormatQuantity(*options.temperature_K, "K"), "> 0"));
  }
  if (options.sensitivity_m_per_V && !(*options.sensitivity_m_per_V > 0.0)) {
    Refuse(MustBe(kSensitivity, common::FormatQuantity(*options.sensitivity_m_per_V, "m/V"), "> 0"));
  }
  if (options.segment_length != 0 && (options.segment_length < 16 ||
                                      (options.segment_length & (options.segment_length - 1)) != 0)) {
    Refuse(MustBe(kSegmentLength, std::to_string(options.segment_length), "a power of two >= 16"));
  }
  if (options.sader.enabled) {
    if (!(options.sader.width > 0.0)) Refuse(MustBe(kSaderWidth, common::FormatQuantity(options.sader.width, "m"), "> 0"));
    if (!(options.sader.length > 0.0)) {
      Refuse(MustBe(kSaderLength, common::FormatQuantity(options.sader.length, "m"), "> 0"));
    }
    if (!(options.sader.fluid_density > 0.0)) {
      Refuse(MustBe(kFluidDensity, common::FormatQuantity(options.sader.fluid_density, "kg/m^3"), "> 0"));
    }
    if (!(options.sader.fluid_viscosity > 0.0)) {
      Refuse(MustBe(kFluidViscosity, common::FormatQuantity(options.sader.fluid_viscosity, "Pa*s"), "> 0"));
    }
  }
}

IdentifyOutcome IdentifyPiezo(const std::string& path, const SeriesIdentifyOptions& options) {
  if (!IsPiezoModel(options.model)) Refuse("unknown piezo model '" + options.model + "'");
  ValidateSeriesOptions(options);
  const std::string name = FileNameOf(path);
  IdentifyOutcome outcome;
  outcome.file = path;

  if (options.model == kCreep) {
    const SeriesData data = ReadSeriesCsv(
        path, options.columns,
        {{"time", common::dimensions::kTime, true, "time=t:s"},
         {"displacement", common::dimensions::kLength, true, "displacement=z:um"}},
        options.model, options.sensitivity_m_per_V);
    const std::vector<double>& t = data.values[0];
    const std::vector<double>& x = data.values[1];
    // The level before the step: the mean of the samples logged before it (0 when the log starts at the step).
    double offset = 0.0;
    std::size_t before = 0, after_t0 = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < options.step_time_s) {
        offset += x[i];
        ++before;
      } else if (t[i] - options.step_time_s >= options.reference_time_s) {
        ++after_t0;
      }
    }
    if (before > 0) offset /= static_cast<double>(before);
    if (options.kelvin_voigt) {
      outcome = IdentifyKelvinVoigtCreep(name, t, x, offset, options);
      outcome.file = path;
      return outcome;
    }
    if (after_t0 < static_cast<std::size_t>(kMinCreepSamples)) {
      RefuseTooFew(name, OptionMessage().Text(options.model), after_t0, kMinCreepSamples,
                   OptionMessage()
                       .Text("at least ")
                       .Field(kReferenceTime)
                       .Text(" after ")
                       .Field(kStepTime)
                       .Text(" (check it and the time unit)"));
    }
    LogCreepFitOptions fit;
    fit.step_time = options.step_time_s;
    fit.reference_time = options.reference_time_s;
    fit.offset = offset;
    fit.min_points = kMinCreepSamples;
    outcome.fit = FitLogCreep(t, x, fit);
    outcome.fit.model = options.model;
    Rename(&outcome.fit, "creep_factor", "creep_coefficient");
    Rename(&outcome.fit, "offset", "displacement_offset");
    AddResidualRms(&outcome.fit);
    AddLogCreepScenarioKeys(&outcome, options.reference_time_s);
    std::size_t k = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] - options.step_time_s < options.reference_time_s) continue;
      outcome.series_x.push_back(t[i] - options.step_time_s);
      outcome.series_data.push_back(x[i]);
      outcome.series_model.push_back(x[i] + outcome.fit.residuals[k++]);
    }
    return outcome;
  }

  const SeriesData data = ReadSeriesCsv(
      path, options.columns,
      {{"voltage", common::dimensions::kVoltage, true, "voltage=U:V"},
       {"displacement", common::dimensions::kLength, true, "displacement=z:um"},
       {"time", common::dimensions::kTime, false, "time=t:s"}},
      options.model, options.sensitivity_m_per_V);
  const std::vector<double>& u = data.values[0];
  const std::vector<double>& x = data.values[1];
  const int n = static_cast<int>(u.size());
  if (n - options.warmup_samples < kMinHysteresisSamples) {
    RefuseTooFew(name, OptionMessage().Text(options.model), u.size(), options.warmup_samples + kMinHysteresisSamples,
                 OptionMessage().Text("(").Field(kWarmupSamples).Text(" + 20 fitted)"));
  }
  const auto [u_min, u_max] = std::minmax_element(u.begin(), u.end());
  if (!(*u_max > *u_min)) ThrowAfmDataError(name, "the voltage is constant; a hysteresis fit needs a voltage sweep");

  if (options.model == kBoucWen) {
    BoucWenFitOptions fit;
    fit.first_fitted_sample = options.warmup_samples;
    fit.min_points = kMinHysteresisSamples;
    outcome.fit = FitBoucWen(u, x, fit);
    Rename(&outcome.fit, "piezo_gain", "piezo_coefficient");
    Rename(&outcome.fit, "a", "bouc_wen_a");
    Rename(&outcome.fit, "b", "bouc_wen_b");
    Rename(&outcome.fit, "gamma", "bouc_wen_gamma");
    Rename(&outcome.fit, "offset", "displacement_offset");
    AddBoucWenScenarioKeys(&outcome);
  } else {
    actuators::PrandtlIshlinskiiFitOptions fit;
    fit.operator_count = options.play_operators;
    fit.first_fitted_sample = options.warmup_samples;
    if (options.max_threshold_V) fit.max_threshold = *options.max_threshold_V;
    outcome.fit = FitPrandtlIshlinskiiLog(u, x, fit).result;
  }
  outcome.fit.model = options.model;
  AddResidualRms(&outcome.fit);
  for (int i = options.warmup_samples; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i - options.warmup_samples);
    outcome.series_x.push_back(u[static_cast<std::size_t>(i)]);
    outcome.series_data.push_back(x[static_cast<std::size_t>(i)]);
    outcome.series_model.push_back(x[static_cast<std::size_t>(i)] + outcome.fit.residuals[k]);
  }
  return outcome;
}

IdentifyOutcome IdentifyThermal(const std::string& path, const SeriesIdentifyOptions& options) {
  ValidateSeriesOptions(options);
  const std::string name = FileNameOf(path);
  const SeriesData data = ReadSeriesCsv(
      path, options.columns,
      {{"deflection", common::dimensions::kLength, true, "deflection=d:nm"},
       {"time", common::dimensions::kTime, false, "time=t:s"}},
      "cantilever-thermal", options.sensitivity_m_per_V);
  const std::vector<double>& deflection = data.values[0];
  const std::vector<double>& time = data.values[1];
  double dt = 0.0;
  if (options.sample_rate_Hz) {
    dt = 1.0 / *options.sample_rate_Hz;
  } else if (time.size() >= 2) {
    dt = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  }
  if (!(dt > 0.0)) {
    Refuse(OptionMessage()
               .Text("cantilever-thermal needs ")
               .Field(kSampleRate)
               .Text(" (e.g. \"100 kHz\") or a time column in ")
               .Field(kColumns));
  }
  ThermalFitOptions fit;
  if (options.temperature_K) fit.temperature = *options.temperature_K;
  if (options.segment_length > 0) fit.segment_length = options.segment_length;
  while (fit.segment_length > 16 && deflection.size() < static_cast<std::size_t>(fit.segment_length) * 4) {
    fit.segment_length /= 2;
  }
  if (deflection.size() < 64) {
    ThrowAfmDataError(name, "too few samples (" + std::to_string(deflection.size()) +
                                ") for a thermal spectrum; record at least a few thousand");
  }
  fit.sader = options.sader;
  const WelchSpectrum spectrum = CalcWelchPsd(deflection, dt, fit.segment_length);
  IdentifyOutcome outcome;
  outcome.file = path;
  outcome.fit = FitThermalSpectrum(spectrum, fit);
  Rename(&outcome.fit, "sader_spring_constant", "spring_constant_sader");
  const double f0 = outcome.fit.Value("resonance_frequency"), q = outcome.fit.Value("quality_factor");
  const double level = outcome.fit.Value("sho_level"), white = outcome.fit.Value("white_level");
  for (std::size_t k = 1; k < spectrum.frequency.size(); ++k) {
    const double f = spectrum.frequency[k];
    const double detune = f0 * f0 - f * f;
    outcome.series_x.push_back(f);
    outcome.series_data.push_back(spectrum.psd[k]);
    outcome.series_model.push_back(white + level * f0 * f0 * f0 * f0 / (detune * detune + (f * f0 / q) * (f * f0 / q)));
  }
  return outcome;
}

namespace {

std::string OneLine(const std::string& text) {
  std::string out;
  for (char c : text) {
    const char d = (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
    if (d == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += d;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

std::vector<FileOutcome> IdentifyFiles(const std::vector<std::string>& paths, unsigned jobs,
                                       const std::function<IdentifyOutcome(const std::string&)>& identify_one,
                                       const std::function<void(std::size_t, std::size_t)>& on_done) {
  std::vector<FileOutcome> files(paths.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex done_mutex;
  const auto worker = [&]() {
    for (std::size_t i = next++; i < files.size(); i = next++) {
      files[i].file = paths[i];
      try {
        files[i].outcome = identify_one(paths[i]);
      } catch (const std::exception& error) {
        files[i].error = OneLine(error.what());
      }
      const std::lock_guard<std::mutex> lock(done_mutex);
      ++done;
      if (on_done) on_done(done, files.size());
    }
  };
  const unsigned threads_wanted = std::min<unsigned>(std::max(jobs, 1u), static_cast<unsigned>(files.size()));
  if (threads_wanted <= 1) {
    worker();
  } else {
    std::vector<std::thread> threads;
    for (unsigned t = 0; t < threads_wanted; ++t) threads.emplace_back(worker);
    for (auto& thread : threads) thread.join();
  }
  return files;
}

}  // namespace nanoteleop::identification
