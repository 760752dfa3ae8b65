#include "identification/preprocess.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/quantity.h"
#include "common/robust_statistics.h"
#include "common/validation.h"
#include "identification/readers.h"

namespace nanoteleop::identification {
namespace {

std::string SourceOr(std::string_view source) { return source.empty() ? std::string("<curve>") : std::string(source); }

}  // namespace

void BaselineOptions::ValidateOrThrow() const {
  const common::Validator v("BaselineOptions");
  v.Require(far_fraction > 0.0 && far_fraction <= 1.0, "far_fraction", far_fraction, "", "in (0, 1]");
  v.Require(min_points >= 3, "min_points", static_cast<double>(min_points), "", ">= 3");
}

void PreprocessOptions::ValidateOrThrow() const {
  baseline.ValidateOrThrow();
  common::Validator("PreprocessOptions")
      .Require(min_points >= 3, "min_points", static_cast<double>(min_points), "", ">= 3");
}

Baseline CalcBaseline(const AfmSegment& approach, const BaselineOptions& options, std::string_view source) {
  const std::vector<double>& h = approach.height_m();
  const std::vector<double>& f = approach.force_N;
  const std::size_t n = f.size();
  if (h.size() != n || n == 0) {
    ThrowAfmDataError(SourceOr(source), "approach has no height or force samples; the curve cannot be used");
  }
  const auto [h_min_at, h_max_at] = std::minmax_element(h.begin(), h.end());
  const double h_min = *h_min_at;
  const double h_max = *h_max_at;
  const double h_cut = h_max - options.far_fraction * (h_max - h_min);
  std::vector<double> x;
  std::vector<double> y;
  x.reserve(n);
  y.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (h[i] >= h_cut) {
      x.push_back(h[i]);
      y.push_back(f[i]);
    }
  }
  const std::size_t m = x.size();
  if (m < options.min_points) {
    ThrowAfmDataError(SourceOr(source), "baseline window (the far " +
                                            common::FormatQuantity(options.far_fraction * 100, "") +
                                            " % of the approach) has " + std::to_string(m) + " points; at least " +
                                            std::to_string(options.min_points) + " are needed");
  }
  Baseline result;
  result.num_points = m;
  double x_mean = 0.0;
  for (const double v : x) x_mean += v;
  x_mean /= static_cast<double>(m);
  result.height_ref_m = x_mean;
  for (double& v : x) v -= x_mean;

  // Start: least squares; then Tukey-biweight IRLS.
  std::vector<double> w(m, 1.0);
  std::vector<double> residual(m);
  std::vector<double> scratch(m);
  double c = 0.0;
  double b = 0.0;
  double sigma = 0.0;
  double previous_c = 0.0;
  double previous_b = 0.0;
  const double x_span = h_max - h_min;
  constexpr int kIterations = 10;
  for (int iteration = 0; iteration <= kIterations; ++iteration) {
    double sw = 0.0, swx = 0.0, swy = 0.0, swxx = 0.0, swxy = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      sw += w[i];
      swx += w[i] * x[i];
      swy += w[i] * y[i];
      swxx += w[i] * x[i] * x[i];
      swxy += w[i] * x[i] * y[i];
    }
    if (!(sw > 0.0)) break;
    if (options.model == BaselineModel::kLinear) {
      const double det = sw * swxx - swx * swx;
      if (det > 0.0 && std::abs(det) > 1e-300) {
        b = (sw * swxy - swx * swy) / det;
        c = (swy - b * swx) / sw;
      } else {
        b = 0.0;
        c = swy / sw;
      }
    } else {
      b = 0.0;
      c = swy / sw;
    }
    for (std::size_t i = 0; i < m; ++i) residual[i] = y[i] - (c + b * x[i]);
    for (std::size_t i = 0; i < m; ++i) scratch[i] = std::abs(residual[i]);
    const double previous_sigma = sigma;
    sigma = common::kMadToSigma * common::MedianInPlace(scratch);  // MAD about the fit, not the median
    // Converged when scale and fit change by < 1e-3 σ (the fit's own standard error σ/√m is ≥ 0.01 σ, m ≤ 1e4).
    const bool converged = iteration > 0 && std::abs(sigma - previous_sigma) <= 1e-3 * sigma &&
                           std::abs(c - previous_c) <= 1e-3 * sigma &&
                           std::abs(b - previous_b) * x_span <= 1e-3 * sigma;
    previous_c = c;
    previous_b = b;
    if (converged || iteration == kIterations || !(sigma > 0.0)) break;
    const double tuning = 4.685 * sigma;
    for (std::size_t i = 0; i < m; ++i) {
      const double u = residual[i] / tuning;
      w[i] = std::abs(u) < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
    }
  }
  result.offset_N = c;
  result.slope_N_per_m = b;
  result.noise_N = sigma;
  return result;
}

std::vector<AfmSegment> SplitApproachRetract(const AfmSegment& combined) {
  const std::vector<double>& h = combined.height_m();
  std::size_t turn = 0;
  for (std::size_t i = 1; i < h.size(); ++i) {
    if (h[i] < h[turn]) turn = i;
  }
  const auto slice = [](const std::vector<double>& v, std::size_t begin, std::size_t end) {
    return v.empty() ? std::vector<double>{}
                     : std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(begin),
                                           v.begin() + static_cast<std::ptrdiff_t>(end));
  };
  std::vector<AfmSegment> parts;
  const std::size_t n = combined.size();
  const std::size_t bounds[3] = {0, std::min(turn + 1, n), n};
  for (int p = 0; p < 2; ++p) {
    if (bounds[p + 1] <= bounds[p]) continue;
    AfmSegment s;
    s.kind = p == 0 ? SegmentKind::kApproach : SegmentKind::kRetract;
    s.name = std::string(SegmentKindName(s.kind));
    s.time_s = slice(combined.time_s, bounds[p], bounds[p + 1]);
    s.height_piezo_m = slice(combined.height_piezo_m, bounds[p], bounds[p + 1]);
    s.height_measured_m = slice(combined.height_measured_m, bounds[p], bounds[p + 1]);
    s.deflection_m = slice(combined.deflection_m, bounds[p], bounds[p + 1]);
    s.force_N = slice(combined.force_N, bounds[p], bounds[p + 1]);
    s.tip_position_m = slice(combined.tip_position_m, bounds[p], bounds[p + 1]);
    parts.push_back(std::move(s));
  }
  return parts;
}

const AfmSegment& SelectSegment(const AfmCurve& curve, SegmentKind kind) {
  const AfmSegment* segment = curve.FindSegment(kind);
  if (segment == nullptr) {
    ThrowAfmDataError(curve.SourceName(), "no " + std::string(SegmentKindName(kind)) + " segment among the " +
                                              std::to_string(curve.segments.size()) +
                                              " segments; the curve must contain one (check the segment column)");
  }
  return *segment;
}

PreprocessedCurve Preprocess(AfmCurve curve, const PreprocessOptions& options) {
  options.ValidateOrThrow();
  const bool split = curve.segments.size() == 1 && curve.segments[0].kind == SegmentKind::kUnknown;
  // Only the segments kept are checked (the readers have checked all of them once); splitting needs a checked
  // curve first, and an empty one is refused by the check.
  const bool check_after_selection = !split && !options.keep_other_segments && !curve.segments.empty();
  if (!check_after_selection) curve.ValidateOrThrow(2);
  const std::string source = curve.SourceName();
  if (split) curve.segments = SplitApproachRetract(curve.segments[0]);
  std::size_t approach_index = curve.segments.size();
  for (std::size_t s = 0; s < curve.segments.size(); ++s) {
    if (curve.segments[s].kind == SegmentKind::kApproach) {
      approach_index = s;
      break;
    }
  }
  if (approach_index == curve.segments.size()) SelectSegment(curve, SegmentKind::kApproach);  // throws
  if (!options.keep_other_segments) {
    AfmSegment approach = std::move(curve.segments[approach_index]);
    curve.segments.clear();
    curve.segments.push_back(std::move(approach));
    approach_index = 0;
  }
  if (check_after_selection) curve.ValidateOrThrow(2);
  const AfmSegment& approach = curve.segments[approach_index];
  if (approach.size() < options.min_points) {
    ThrowAfmDataError(source, "approach has " + std::to_string(approach.size()) + " points; at least " +
                                  std::to_string(options.min_points) + " are needed");
  }
  const std::vector<double>& h = approach.height_m();
  if (!(h.front() > h.back())) {
    ThrowAfmDataError(source, "the approach does not move toward the sample (height " +
                                  common::FormatQuantity(h.front(), "m") + " → " +
                                  common::FormatQuantity(h.back(), "m") +
                                  "); check the segment labels or the height direction");
  }
  PreprocessedCurve result;
  result.baseline = CalcBaseline(approach, options.baseline, source);
  if (options.subtract_baseline) {
    const std::optional<double> k = curve.metadata.spring_constant_N_per_m;
    if (!k || !(*k > 0.0)) {
      ThrowAfmDataError(source, OptionMessage()
                                    .Text("spring constant unknown; give ")
                                    .Field(kSpringConstantOption)
                                    .Text(" (needed to correct deflection)"));
    }
    const double inv_k = 1.0 / *k;
    for (AfmSegment& segment : curve.segments) {
      const std::vector<double>& height = segment.height_m();
      const std::size_t n = segment.size();
      for (std::size_t i = 0; i < n; ++i) {
        const double f = segment.force_N[i] - result.baseline.Evaluate(height[i]);
        segment.force_N[i] = f;
        segment.deflection_m[i] = f * inv_k;
        segment.tip_position_m[i] = height[i] + segment.deflection_m[i];
      }
    }
  }
  result.curve = std::move(curve);
  result.approach_index = approach_index;
  return result;
}

std::vector<double> CalcIndentation(const AfmSegment& segment, double contact_tip_position_m) {
  std::vector<double> indentation(segment.tip_position_m.size());
  for (std::size_t i = 0; i < indentation.size(); ++i) {
    indentation[i] = contact_tip_position_m - segment.tip_position_m[i];
  }
  return indentation;
}

FitRange ParseFitRange(std::string_view text, bool relative_to_contact, std::string_view field_name) {
  const std::size_t colon = text.find(':');
  const std::string field(field_name);
  if (colon == std::string_view::npos || text.find(':', colon + 1) != std::string_view::npos) {
    throw common::ValidationError(field + ": \"" + std::string(text) +
                                  "\" must be \"<lower>:<upper>\" with units, e.g. \"-2 um:1 um\"");
  }
  FitRange range;
  range.relative_to_contact = relative_to_contact;
  try {
    range.lower_m = common::ParseQuantityAs(text.substr(0, colon), common::dimensions::kLength, field + " lower");
    range.upper_m = common::ParseQuantityAs(text.substr(colon + 1), common::dimensions::kLength, field + " upper");
  } catch (const common::QuantityError& error) {
    throw common::ValidationError(error.what());
  }
  if (!(range.lower_m < range.upper_m)) {
    throw common::ValidationError(field + ": \"" + std::string(text) + "\" must have lower < upper");
  }
  return range;
}

std::pair<std::size_t, std::size_t> SelectFitRange(const AfmSegment& segment, const FitRange& range,
                                                   double contact_tip_position_m, std::size_t min_points,
                                                   std::string_view source) {
  const double shift = range.relative_to_contact ? contact_tip_position_m : 0.0;
  const double lower = range.lower_m + shift;
  const double upper = range.upper_m + shift;
  std::size_t begin = segment.tip_position_m.size();
  std::size_t end = 0;
  for (std::size_t i = 0; i < segment.tip_position_m.size(); ++i) {
    const double z = segment.tip_position_m[i];
    if (z >= lower && z <= upper) {
      begin = std::min(begin, i);
      end = i + 1;
    }
  }
  const std::size_t count = end > begin ? end - begin : 0;
  if (count < min_points) {
    ThrowAfmDataError(SourceOr(source), "fit range [" + common::FormatQuantity(range.lower_m, "m") + ", " +
                                            common::FormatQuantity(range.upper_m, "m") + "]" +
                                            (range.relative_to_contact ? " relative to the contact point" : "") +
                                            " holds " + std::to_string(count) + " points; at least " +
                                            std::to_string(min_points) + " are needed, widen the range");
  }
  return {begin, end};
}

ForceRange ParseForceRange(std::string_view text, std::string_view field_name) {
  const std::size_t colon = text.find(':');
  const std::string field(field_name);
  if (colon == std::string_view::npos || text.find(':', colon + 1) != std::string_view::npos) {
    throw common::ValidationError(field + ": \"" + std::string(text) +
                                  "\" must be \"<lower>:<upper>\" with units, e.g. \"0.1 nN:5 nN\"");
  }
  ForceRange range;
  try {
    range.lower_N = common::ParseQuantityAs(text.substr(0, colon), common::dimensions::kForce, field + " lower");
    range.upper_N = common::ParseQuantityAs(text.substr(colon + 1), common::dimensions::kForce, field + " upper");
  } catch (const common::QuantityError& error) {
    throw common::ValidationError(error.what());
  }
  if (!(range.lower_N < range.upper_N)) {
    throw common::ValidationError(field + ": \"" + std::string(text) + "\" must have lower < upper");
  }
  return range;
}

std::pair<std::size_t, std::size_t> SelectForceRange(std::span<const double> force_N, const ForceRange& range,
                                                     std::size_t min_points, std::string_view source) {
  std::size_t best_begin = 0, best_count = 0;
  for (std::size_t i = 0; i < force_N.size();) {
    if (!(force_N[i] >= range.lower_N && force_N[i] <= range.upper_N)) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    while (i < force_N.size() && force_N[i] >= range.lower_N && force_N[i] <= range.upper_N) ++i;
    if (i - start > best_count) {
      best_begin = start;
      best_count = i - start;
    }
  }
  if (best_count < min_points) {
    ThrowAfmDataError(SourceOr(source), "force range [" + common::FormatQuantity(range.lower_N, "N") + ", " +
                                            common::FormatQuantity(range.upper_N, "N") + "] holds " +
                                            std::to_string(best_count) + " consecutive points; at least " +
                                            std::to_string(min_points) + " are needed, widen the range");
  }
  return {best_begin, best_begin + best_count};
}

}  // namespace nanoteleop::identification
