// Preprocessing: baseline removal, segment selection/split, indentation, fit ranges, refusals.
// Baseline tolerances: the least-squares standard errors σ/√m (offset) and σ/(√m·s_h) (slope, s_h the standard
// deviation of the heights in the window) for m window points with white noise σ; checked at 5 standard errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/random.h"
#include "identification/preprocess.h"

namespace nanoteleop::identification {
namespace {

constexpr double kK = 0.1;
constexpr double kSigma = 20e-12;
constexpr double kOffset = 0.3e-9;   // N
constexpr double kTilt = 1e-4;       // N/m (interference tilt)
constexpr double kContact = 1e-6;    // base height of contact, m (rigid sample: F = k·(z_c − h))
constexpr std::size_t kN = 1000;

AfmCurve TiltedCurve(std::uint64_t seed) {
  common::RandomGenerator rng(seed);
  AfmCurve curve;
  curve.metadata.spring_constant_N_per_m = kK;
  curve.metadata.source_file = "/tmp/synthetic.csv";
  AfmSegment approach;
  approach.kind = SegmentKind::kApproach;
  for (std::size_t i = 0; i < kN; ++i) {
    const double h = 5e-6 - 4.5e-6 * static_cast<double>(i) / (kN - 1);
    const double contact = h < kContact ? kK * (kContact - h) / 2 : 0.0;  // series stiffness k/2
    const double f = contact + kOffset + kTilt * (h - 3e-6) + kSigma * rng.Normal();
    approach.height_piezo_m.push_back(h);
    approach.force_N.push_back(f);
    approach.deflection_m.push_back(f / kK);
  }
  AfmSegment retract = approach;
  retract.kind = SegmentKind::kRetract;
  std::reverse(retract.height_piezo_m.begin(), retract.height_piezo_m.end());
  std::reverse(retract.force_N.begin(), retract.force_N.end());
  std::reverse(retract.deflection_m.begin(), retract.deflection_m.end());
  curve.segments = {approach, retract};
  ComputeTipPosition(curve);
  return curve;
}

std::string ErrorOf(AfmCurve curve) {
  try {
    Preprocess(std::move(curve));
  } catch (const AfmDataError& error) {
    return error.what();
  }
  return "";
}

// The spring constant the correction needs is asked for by its ReaderOptions member, kept as a message field.
TEST(Preprocess, RefusesWithoutSpringConstant) {
  AfmCurve curve = TiltedCurve(3);
  curve.metadata.spring_constant_N_per_m.reset();
  try {
    Preprocess(std::move(curve));
    FAIL() << "no refusal";
  } catch (const AfmDataError& error) {
    EXPECT_STREQ(error.what(), "synthetic.csv: spring constant unknown; give ReaderOptions.spring_constant_N_per_m "
                               "(needed to correct deflection)");
    EXPECT_EQ(error.message().Render([](const std::string&) { return std::string("--k"); }),
              "synthetic.csv: spring constant unknown; give --k (needed to correct deflection)");
  }
}

TEST(Preprocess, RemovesOffsetAndTilt) {
  const PreprocessedCurve p = Preprocess(TiltedCurve(7));
  const Baseline& b = p.baseline;
  // Window: heights in the far 50 % of [0.5, 5] um → 500 points, s_h = 2.25 um/√12.
  const double m = static_cast<double>(b.num_points);
  EXPECT_NEAR(m, 500, 2);
  const double s_h = 2.25e-6 / std::sqrt(12.0);
  EXPECT_NEAR(b.Evaluate(3e-6), kOffset, 5 * kSigma / std::sqrt(m));
  EXPECT_NEAR(b.slope_N_per_m, kTilt, 5 * kSigma / (std::sqrt(m) * s_h));
  // Robust σ from 500 residuals: relative standard error of the MAD ≈ 1.1/√m ≈ 5 %; 5 of them.
  EXPECT_NEAR(b.noise_N, kSigma, 0.25 * kSigma);
  // Corrected: far points average to 0, deflection and tip position follow.
  const AfmSegment& a = p.approach();
  double mean = 0;
  for (std::size_t i = 0; i < 400; ++i) mean += a.force_N[i] / 400;
  EXPECT_NEAR(mean, 0.0, 5 * kSigma / std::sqrt(400.0) + 5 * kSigma / std::sqrt(m));
  EXPECT_DOUBLE_EQ(a.deflection_m[10], a.force_N[10] / kK);
  EXPECT_DOUBLE_EQ(a.tip_position_m[10], a.height_piezo_m[10] + a.deflection_m[10]);
  EXPECT_EQ(p.curve.segments.size(), 2u);
}

TEST(Preprocess, RobustToContactInsideTheWindow) {
  // A window reaching past the contact (far_fraction 0.95 includes 0.2 um of contact) is still fitted by the
  // biweight: the offset stays within 10 standard errors.
  PreprocessOptions options;
  options.baseline.far_fraction = 0.95;
  options.baseline.model = BaselineModel::kConstant;
  AfmCurve curve = TiltedCurve(3);
  for (AfmSegment& s : curve.segments) {
    for (std::size_t i = 0; i < s.size(); ++i) s.force_N[i] -= kTilt * (s.height_piezo_m[i] - 3e-6);
  }
  const PreprocessedCurve p = Preprocess(std::move(curve), options);
  EXPECT_NEAR(p.baseline.offset_N, kOffset, 10 * kSigma / std::sqrt(static_cast<double>(p.baseline.num_points)));
}

TEST(Preprocess, SplitsACombinedSegmentAndSelects) {
  AfmCurve curve = TiltedCurve(1);
  AfmSegment combined = curve.segments[0];
  combined.kind = SegmentKind::kUnknown;
  for (std::size_t i = 0; i < curve.segments[1].size(); ++i) {
    combined.height_piezo_m.push_back(curve.segments[1].height_piezo_m[i]);
    combined.force_N.push_back(curve.segments[1].force_N[i]);
    combined.deflection_m.push_back(curve.segments[1].deflection_m[i]);
    combined.tip_position_m.push_back(curve.segments[1].tip_position_m[i]);
  }
  curve.segments = {combined};
  const PreprocessedCurve p = Preprocess(std::move(curve));
  ASSERT_EQ(p.curve.segments.size(), 2u);
  EXPECT_EQ(p.approach().kind, SegmentKind::kApproach);
  EXPECT_EQ(p.approach().size(), kN);  // the minimum height is the last approach sample
  EXPECT_EQ(&SelectSegment(p.curve, SegmentKind::kRetract), &p.curve.segments[1]);
}

TEST(Preprocess, Refusals) {
  AfmCurve nan_curve = TiltedCurve(1);
  nan_curve.segments[0].force_N[17] = std::numeric_limits<double>::quiet_NaN();
  const std::string nan_error = ErrorOf(nan_curve);
  EXPECT_EQ(nan_error.rfind("synthetic.csv: segment 0 (approach): channel 'force' has a non-finite value", 0), 0u)
      << nan_error;
  EXPECT_NE(nan_error.find("index 17"), std::string::npos);

  AfmCurve inf_curve = TiltedCurve(1);
  inf_curve.segments[1].height_piezo_m[3] = std::numeric_limits<double>::infinity();
  EXPECT_NE(ErrorOf(inf_curve).find("'height (piezo)' has a non-finite value"), std::string::npos);

  AfmCurve lengths = TiltedCurve(1);
  lengths.segments[0].height_piezo_m.pop_back();
  EXPECT_NE(ErrorOf(lengths).find("all channels must have the same length"), std::string::npos);

  AfmCurve few = TiltedCurve(1);
  for (AfmSegment& s : few.segments) {
    for (auto* v : {&s.height_piezo_m, &s.force_N, &s.deflection_m, &s.tip_position_m}) v->resize(10);
  }
  EXPECT_NE(ErrorOf(few).find("approach has 10 points; at least 20 are needed"), std::string::npos);

  AfmCurve no_approach = TiltedCurve(1);
  no_approach.segments.erase(no_approach.segments.begin());
  EXPECT_EQ(ErrorOf(no_approach).rfind("synthetic.csv: no approach segment", 0), 0u) << ErrorOf(no_approach);

  AfmCurve backwards = TiltedCurve(1);
  backwards.segments[0].kind = SegmentKind::kRetract;
  backwards.segments[1].kind = SegmentKind::kApproach;
  EXPECT_NE(ErrorOf(backwards).find("does not move toward the sample"), std::string::npos);

  AfmCurve empty;
  EXPECT_NE(ErrorOf(empty).find("no segments"), std::string::npos);
}

TEST(Preprocess, IndentationAndFitRange) {
  const PreprocessedCurve p = Preprocess(TiltedCurve(2));
  const double z_c = 1e-6;
  const std::vector<double> indentation = CalcIndentation(p.approach(), z_c);
  EXPECT_DOUBLE_EQ(indentation[5], z_c - p.approach().tip_position_m[5]);
  EXPECT_LT(indentation.front(), 0.0);  // far above the contact: negative indentation (separation)

  const FitRange range = ParseFitRange("-200 nm:0.1 um");
  EXPECT_DOUBLE_EQ(range.lower_m, -200e-9);
  EXPECT_DOUBLE_EQ(range.upper_m, 0.1e-6);
  const auto [begin, end] = SelectFitRange(p.approach(), range, z_c);
  for (std::size_t i = begin; i < end; ++i) {
    EXPECT_GT(p.approach().tip_position_m[i], z_c - 200e-9 - 1e-9);  // noise-sized slack at the edges
    EXPECT_LT(p.approach().tip_position_m[i], z_c + 100e-9 + 1e-9);
  }
  EXPECT_GT(end - begin, 50u);

  EXPECT_THROW(ParseFitRange("-2 um"), common::ValidationError);
  EXPECT_THROW(ParseFitRange("1 um:-1 um"), common::ValidationError);
  EXPECT_THROW(ParseFitRange("-2 nN:1 um"), common::ValidationError);
  EXPECT_THROW(ParseFitRange("-2:1 um"), common::ValidationError);
  EXPECT_THROW(SelectFitRange(p.approach(), ParseFitRange("10 um:20 um"), z_c), AfmDataError);
}

// An absolute range selects the same samples as the relative one shifted by the contact point.
TEST(Preprocess, AbsoluteFitRangeEqualsTheShiftedRelativeOne) {
  const PreprocessedCurve p = Preprocess(TiltedCurve(2));
  const double z_c = 1e-6;
  const auto relative = SelectFitRange(p.approach(), ParseFitRange("-200 nm:0.1 um"), z_c);
  const auto absolute = SelectFitRange(p.approach(), ParseFitRange("800 nm:1.1 um", false), 123.0);
  EXPECT_EQ(relative, absolute);
}

// Force ranges: the longest run of consecutive samples inside [lower, upper], so an isolated noise sample inside
// the range (index 1 here) does not extend the selection.
TEST(Preprocess, ForceRangeSelectsTheLongestRun) {
  const std::vector<double> force = {0.0, 2e-9, 0.0, 0.5e-9, 1e-9, 2e-9, 3e-9, 4e-9, 6e-9, 7e-9};
  const ForceRange range = ParseForceRange("0.1 nN:5 nN");
  EXPECT_DOUBLE_EQ(range.lower_N, 0.1e-9);
  EXPECT_DOUBLE_EQ(range.upper_N, 5e-9);
  const auto [begin, end] = SelectForceRange(force, range, 3);
  EXPECT_EQ(begin, 3u);
  EXPECT_EQ(end, 8u);
  EXPECT_THROW(SelectForceRange(force, ParseForceRange("10 nN:20 nN"), 3), AfmDataError);
  EXPECT_THROW(ParseForceRange("1 nN"), common::ValidationError);
  EXPECT_THROW(ParseForceRange("5 nN:1 nN"), common::ValidationError);
  EXPECT_THROW(ParseForceRange("1 nm:5 nN"), common::ValidationError);
}

}  // namespace
}  // namespace nanoteleop::identification
