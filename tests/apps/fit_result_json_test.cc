// The one FitResult → JSON form of `nanoteleop identify` (apps/fit_result_json.h), against hand-written values.
#include "apps/fit_result_json.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace nanoteleop::apps {
namespace {

using identification::FitResult;
using identification::FittedParameter;

constexpr double kInf = std::numeric_limits<double>::infinity();

FittedParameter Parameter(const std::string& name, const std::string& unit) {
  return FittedParameter{name, 1.0, 0.1, unit, false, -kInf, kInf, false, true};
}

TEST(FitResultJsonTest, ColumnNamesSpellTheUnit) {
  EXPECT_EQ(ParameterColumnName(Parameter("work_of_adhesion", "J/m\xC2\xB2")), "work_of_adhesion_J_per_m2");
  EXPECT_EQ(ParameterColumnName(Parameter("psd_level", "m^2/Hz")), "psd_level_m2_per_Hz");
  EXPECT_EQ(ParameterColumnName(Parameter("bouc_wen_b", "1/V")), "bouc_wen_b_per_V");
  EXPECT_EQ(ParameterColumnName(Parameter("damping_1", "V*s/m")), "damping_1_V_s_per_m");
  EXPECT_EQ(ParameterColumnName(Parameter("bouc_wen_a", "1")), "bouc_wen_a");
  EXPECT_EQ(ParameterColumnName(Parameter("scaling.force", "")), "scaling.force");
}

TEST(FitResultJsonTest, ParametersCorrelationAndSummary) {
  FitResult fit;
  fit.parameters = {FittedParameter{"reduced_modulus", 2e6, 3e4, "Pa", false, 0.0, kInf, false, true},
                    FittedParameter{"baseline", 0.0, 0.0, "N", true, 0.0, 0.0, false, true},
                    FittedParameter{"contact_point", 1e-9, std::numeric_limits<double>::quiet_NaN(), "m", false,
                                    -kInf, kInf, true, false}};
  fit.derived = {FittedParameter{"residual_rms", 5e-11, 0.0, "N", true, 0.0, kInf, false, true}};
  fit.correlation.resize(2, 2);
  fit.correlation << 1.0, -0.5, -0.5, 1.0;
  fit.reduced_chi_square = 1.25;
  fit.num_points = 40;
  fit.num_free = 2;
  fit.iterations = 7;
  fit.converged = true;
  fit.covariance_ok = true;
  fit.covariance_method = "DENSE_SVD";
  fit.termination = "CONVERGENCE";
  nlohmann::json j;
  AddFitResult(fit, &j);

  EXPECT_EQ(j["reduced_modulus_Pa"], 2e6);
  EXPECT_EQ(j["reduced_modulus_Pa_stderr"], 3e4);
  EXPECT_TRUE(j["contact_point_m_stderr"].is_null());  // NaN has no JSON form
  EXPECT_EQ(j["residual_rms_N"], 5e-11);                // derived quantities too
  const nlohmann::json& modulus = j["parameters"]["reduced_modulus"];
  EXPECT_EQ(modulus["unit"], "Pa");
  EXPECT_EQ(modulus["lower"], 0.0);
  EXPECT_TRUE(modulus["upper"].is_null());  // +inf: no bound
  EXPECT_EQ(modulus["fixed"], false);
  EXPECT_EQ(j["parameters"]["baseline"]["fixed"], true);
  EXPECT_EQ(j["parameters"]["contact_point"]["at_bound"], true);
  EXPECT_EQ(j["parameters"]["contact_point"]["identifiable"], false);
  EXPECT_EQ(j["correlation"]["parameters"], nlohmann::json({"reduced_modulus", "contact_point"}));  // free only
  EXPECT_EQ(j["correlation"]["matrix"], nlohmann::json({{1.0, -0.5}, {-0.5, 1.0}}));
  EXPECT_EQ(j["reduced_chi_square"], 1.25);
  EXPECT_EQ(j["num_points"], 40);
  EXPECT_EQ(j["num_free"], 2);
  EXPECT_EQ(j["iterations"], 7);
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["noise_known"], false);
  EXPECT_EQ(j["covariance_ok"], true);
  EXPECT_EQ(j["covariance_method"], "DENSE_SVD");
  EXPECT_EQ(j["termination"], "CONVERGENCE");
}

}  // namespace
}  // namespace nanoteleop::apps
