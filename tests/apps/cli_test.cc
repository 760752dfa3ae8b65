// End-to-end checks of the `nanoteleop` program: output contract, acceptance numbers, and that bad input exits
// non-zero with exactly one line on stderr naming the key, the value and the rule.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "common/physical_constants.h"
#include "contact/contact_stiffness.h"
#include "tests/apps/cli_runner.h"
#include "tests/identification/simulated_thermal_log.h"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using Result = nanoteleop::testing::CliResult;
using nanoteleop::testing::ReadFile;
using nanoteleop::testing::RunCli;

using nanoteleop::testing::CountLines;

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  return fields;
}

constexpr const char* kHeader =
    "gap_m,van_der_waals_N,capillary_approach_N,capillary_retract_N,electrostatic_N,contact_N,total_approach_N,"
    "total_retract_N";

TEST(CliTest, ForcesPrintsTheContractHeaderAndTheDefaultGrid) {
  const Result r = RunCli("forces -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith(std::string(kHeader) + "\n"));
  EXPECT_EQ(CountLines(r.out), 1 + 51);
  EXPECT_EQ(r.err, "");
}

TEST(CliTest, ForcesAcceptanceNumbers) {
  const Result r = RunCli(
      "forces -q --set tip.radius=\"20 nm\" --set interaction.van_der_waals.hamaker_constant=\"6.5e-20 J\" "
      "--set interaction.capillary.enabled=false --set interaction.electrostatic.enabled=false --gaps \"1 nm\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::stringstream lines(r.out);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  const auto fields = Fields(row);
  ASSERT_EQ(fields.size(), 8u);
  EXPECT_NEAR(std::stod(fields[1]), -0.217e-9, 0.0005e-9);  // printed digits of the acceptance value
  EXPECT_NEAR(std::stod(fields[6]), -0.217e-9, 0.0005e-9);
}

TEST(CliTest, ForcesWritesAFileAndDescribesTheSetupOnStderr) {
  const std::string path = ::testing::TempDir() + "/forces_" + std::to_string(::getpid()) + ".csv";
  const Result r = RunCli("forces --gaps \"0.5 nm,1 nm,2 nm\" --out " + path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr("A = 6.5e-20 J"));
  EXPECT_THAT(r.err, HasSubstr("Kelvin radius"));
  EXPECT_EQ(CountLines(ReadFile(path)), 4);
}

void ExpectOneLineError(const std::string& arguments, const std::string& expected_part) {
  const Result r = RunCli(arguments);
  EXPECT_NE(r.exit_code, 0) << arguments;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(expected_part)) << arguments;
  EXPECT_THAT(r.err, StartsWith("nanoteleop: error: "));
  EXPECT_EQ(r.out, "") << "nothing on stdout when the input is refused";
}

TEST(CliTest, BadInputIsRefusedWithOneLine) {
  ExpectOneLineError("forces --set tip.radiuss=\"20 nm\"", "tip.radiuss: 20 nm: unknown key (did you mean tip.radius?)");
  ExpectOneLineError("forces --set tip.radius=20", "tip.radius: 20: has no unit; expected a length (m)");
  ExpectOneLineError("forces --set tip.radius=\"-20 nm\"", "tip.radius: -20 nm: must be > 0");
  ExpectOneLineError("forces --set tip.radius=\"2x0 nm\"", "tip.radius: 2x0 nm:");
  ExpectOneLineError("forces --set tip.radius=abc", "tip.radius: abc: \"abc\" is not a number with a unit");
  ExpectOneLineError("forces --gaps \"1 nm,2\"", "--gaps: \"2\" has no unit");
  ExpectOneLineError("forces --from \"5 nm\" --to \"1 nm\"", "--to (1 nm) must be > --from (5 nm)");
  ExpectOneLineError("forces --set interaction.capillary.rupture_distance=\"0.5 nm\"",
                     "capillary.rupture_distance (0.5 nm) must be >= the neck formation gap");
  ExpectOneLineError("forces --bogus", "bogus");
  ExpectOneLineError("forces /no/such/scenario.yaml", "scenario");
}

TEST(CliTest, ScenarioFileErrorsCarryFileAndLine) {
  const std::string path = ::testing::TempDir() + "/bad_scenario_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "tip:\n  radius: 20 nm\n  material: silicon\ninteraction:\n  contact:\n    model: hertzian\n";
  ExpectOneLineError("forces " + path,
                     path + ":6: interaction.contact.model: hertzian: must be one of dmt, hertz, jkr, maugis_dugdale");
}

TEST(CliTest, PlotIsDrawnOrExplainedButNeverFailsTheCommand) {
  const std::string png = ::testing::TempDir() + "/forces_" + std::to_string(::getpid()) + ".png";
  Result r = RunCli("forces -q --plot " + png);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith(kHeader));
  if (r.err.empty()) {
    std::ifstream file(png, std::ios::binary);
    char magic[4] = {};
    file.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  } else {
    EXPECT_THAT(r.err, HasSubstr("nanoteleop: warning:"));
  }
  // An interpreter without matplotlib (here: one that does not exist) is a warning, not a failure.
  const Result missing = [&] {
    ::setenv("NANOTELEOP_PYTHON", "/nonexistent/python3", 1);
    Result result = RunCli("forces -q --plot " + png + ".3");
    ::unsetenv("NANOTELEOP_PYTHON");
    return result;
  }();
  EXPECT_EQ(missing.exit_code, 0);
  EXPECT_THAT(missing.err, HasSubstr("nanoteleop: warning:"));
  EXPECT_THAT(missing.out, StartsWith(kHeader));
}

TEST(CliTest, ForceCurveJsonHasTheContractKeys) {
  const std::string csv = ::testing::TempDir() + "/curve_" + std::to_string(::getpid()) + ".csv";
  const Result r = RunCli("force-curve -q --json --out " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* key : {"\"jump_in_piezo_position_m\"", "\"jump_in_gap_m\"", "\"jump_in_force_N\"",
                          "\"pull_off_force_N\"", "\"pull_off_piezo_position_m\"", "\"max_indentation_m\"",
                          "\"wall_time_s\"", "\"simulated_time_s\"", "\"real_time_factor\"",
                          "\"pull_off_status\": \"released\"", "\"pull_off_branch_end\": \"kink\""}) {
    EXPECT_THAT(r.out, HasSubstr(key));
  }
  const std::string table = ReadFile(csv);
  EXPECT_THAT(table, StartsWith("time_s,piezo_position_m,deflection_m,gap_m,force_N,segment\n"));
  EXPECT_THAT(table, HasSubstr(",approach\n"));
  EXPECT_THAT(table, HasSubstr(",retract\n"));
  // Default pair: van der Waals (7.96 nN) + meniscus (17.0 nN) ≈ 25 nN of pull-off (docs/models.md §8), to 1 %.
  const auto position = r.out.find("\"pull_off_force_N\": ");
  ASSERT_NE(position, std::string::npos);
  EXPECT_NEAR(std::stod(r.out.substr(position + 20)), 24.96e-9, 0.25e-9);
}

// The once-per-run warning of the d ≪ R electrostatic law (issue 11): `forces` decides it from its largest gap and
// prints it on stderr, even with --quiet; `force-curve --json` lists it under `warnings` and prints it once on
// stderr. R = 40 nm: R/5 = 8 nm.
TEST(CliTest, ProximityElectrostaticLawBeyondAFifthOfTheRadiusIsWarnedOnce) {
  const std::string electrostatics = " --set tip.radius=\"40 nm\" --set interaction.electrostatic.enabled=true "
                                     "--set interaction.electrostatic.bias=\"2 V\"";
  const Result far = RunCli("forces -q --gaps \"1 nm,30 nm\"" + electrostatics);
  ASSERT_EQ(far.exit_code, 0) << far.err;
  EXPECT_THAT(far.err, HasSubstr("nanoteleop: warning: the electrostatic model sphere_plane (−πε0εr·R·V²/d, valid for "
                                 "d ≪ R) is evaluated up to a gap of 30 nm, beyond R/5 = 8 nm for R = 40 nm"));
  const Result near = RunCli("forces -q --gaps \"1 nm,8 nm\"" + electrostatics);
  ASSERT_EQ(near.exit_code, 0) << near.err;
  EXPECT_THAT(near.err, Not(HasSubstr("warning")));
  const Result exact =
      RunCli("forces -q --gaps \"1 nm,30 nm\"" + electrostatics + " --set interaction.electrostatic.model=sphere_plane_exact");
  ASSERT_EQ(exact.exit_code, 0) << exact.err;
  EXPECT_THAT(exact.err, Not(HasSubstr("warning")));
  const Result curve = RunCli("force-curve -q --json --set force_curve.start=\"30 nm\" --set force_curve.retract_end=\"60 nm\"" +
                              electrostatics);
  ASSERT_EQ(curve.exit_code, 0) << curve.err;
  const auto count = [](const std::string& text, const std::string& what) {
    long n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(curve.out, "the electrostatic model sphere_plane"), 1) << curve.out;
  EXPECT_THAT(curve.out, HasSubstr("\"warnings\": ["));
  EXPECT_EQ(count(curve.err, "nanoteleop: warning: the electrostatic model sphere_plane"), 1) << curve.err;
}

TEST(CliTest, ForceCurveWithoutJumpReportsNull) {
  // No jump-in when the lever is stiffer than the largest attractive gradient AR/(3a0³) = 96.5 N/m (docs/models.md §8:
  // d_jtc = (AR/(3k))^(1/3) then lies inside a0) and the capillary neck, which would snap the tip in, is off.
  const Result r = RunCli("force-curve -q --json --set cantilever.stiffness=\"200 N/m\" "
                          "--set interaction.capillary.enabled=false --set force_curve.start=\"5 nm\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"jump_in_piezo_position_m\": null"));
  EXPECT_THAT(r.out, HasSubstr("\"jump_in_force_N\": null"));
}

// Issue 11 item 4: a retraction that ends before the pull-off (default pair, 0.2 N/m: released at a0 + 24.97 nN /
// k_c = 125 nm; here 30 nm on a stiffer 0.5 N/m lever, release at 50 nm) reports no pull-off, in JSON and in text.
TEST(CliTest, ForceCurveNeverReleasedReportsNullAndSaysWhy) {
  const std::string set = " --set cantilever.stiffness=\"0.5 N/m\" --set force_curve.retract_end=\"30 nm\" "
                          "--set force_curve.start=\"5 nm\"";
  const Result r = RunCli("force-curve -q --json" + set);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"pull_off_force_N\": null"));
  EXPECT_THAT(r.out, HasSubstr("\"pull_off_piezo_position_m\": null"));
  EXPECT_THAT(r.out, HasSubstr("\"pull_off_status\": \"never released within retract_end\""));
  const Result text = RunCli("force-curve --json" + set);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.err, HasSubstr("no pull-off (never released within retract_end)"));
}

TEST(CliTest, ForceCurveRefusesInconsistentGeometry) {
  ExpectOneLineError("force-curve --set cantilever.length=\"450 um\"",
                     "cantilever.width: auto: must be given together with the other beam dimensions");
  ExpectOneLineError("force-curve --set force_curve.end=\"300 nm\"", "force_curve.end: 300 nm: must be below");
  ExpectOneLineError("force-curve --model banana", "banana");
}

double JsonNumber(const std::string& json, const std::string& key) {
  const auto position = json.find("\"" + key + "\": ");
  EXPECT_NE(position, std::string::npos) << key;
  if (position == std::string::npos) return 0.0;
  return std::stod(json.substr(position + key.size() + 4));
}

TEST(CliTest, AnalyzeJsonHasTheContractKeysAndTheDefaults) {
  const Result r = RunCli("analyze --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* key : {"\"architecture\": \"force_reflecting\"", "\"llewellyn_absolutely_stable\": ",
                          "\"colgate_schenkel_max_stiffness_N_per_m\"",
                          "\"coupled_stability_max_felt_stiffness_N_per_m\"", "\"felt_contact_stiffness_N_per_m\"",
                          "\"transparency_error_max\"", "\"z_width_max_stiffness_N_per_m\""}) {
    EXPECT_THAT(r.out, HasSubstr(key));
  }
  // docs/models.md §9.5: α_f·α_p = 100 on a 0.2 N/m lever (in series with a much stiffer contact) is felt as ≈ 20 N/m.
  EXPECT_NEAR(JsonNumber(r.out, "felt_contact_stiffness_N_per_m"), 20.0, 0.1);
  // A force-reflecting servo with any lag is not absolutely stable (docs/models.md §9.4).
  EXPECT_THAT(r.out, HasSubstr("\"llewellyn_absolutely_stable\": false"));
}

TEST(CliTest, AnalyzeReproducesV17AndV18) {
  // V17: b = 2 N·s/m, T = 1 ms, no rendered damping → 2b/T = 4000 N/m. V18: m = 0.1 + 0.1 kg, b = 2, k_h = 300,
  // τ = one 1 ms tick (the force filter made negligible) → 2023 N/m.
  const Result r = RunCli(
      "analyze --json --set master.damping=\"2 N*s/m\" --set controller.virtual_damping=\"0 N*s/m\" "
      "--set operator.damping=\"0 N*s/m\" --set controller.force_filter_cutoff=\"1 GHz\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(JsonNumber(r.out, "colgate_schenkel_max_stiffness_N_per_m"), 4000.0, 1e-9);
  EXPECT_NEAR(JsonNumber(r.out, "coupled_stability_max_felt_stiffness_N_per_m"), 2023.0, 0.5);  // printed digits
}

// Issue 11.7: the contact stiffness is k_n = dF/dδ of interaction.contact.model at analysis.contact_load, for every
// model, in series with the lever: k_e = k_c·k_n/(k_c + k_n), felt α_f·α_p·k_e. Non-default parameters: a 40 N/m
// lever (so the series matters), E* = 9 GPa, R = 35 nm, W = 0.05 J/m², F = 6 nN. Expected: Hertz (6E*²RF)^{1/3},
// DMT the same with F + 2πRW (contact/hertz.h), JKR and Maugis–Dugdale contact::CalcContactAtLoad (itself checked
// against the JKR parametric curve and the Maugis displacement solution in contact_stiffness_test). The JSON
// prints 17 significant digits: 1e-12 relative.
TEST(CliTest, AnalyzeContactStiffnessForEveryContactModel) {
  const double k_c = 40.0, e = 9e9, r = 35e-9, w = 0.05, load = 6e-9;
  const std::string sets =
      " --set cantilever.stiffness=\"40 N/m\" --set interaction.contact.reduced_modulus=\"9 GPa\" "
      "--set tip.radius=\"35 nm\" --set interaction.contact.work_of_adhesion=\"0.05 J/m^2\" "
      "--set analysis.contact_load=\"6 nN\"";
  for (const char* model : {"hertz", "dmt", "jkr", "maugis_dugdale"}) {
    const Result out = RunCli(std::string("analyze --json --set interaction.contact.model=") + model + sets);
    ASSERT_EQ(out.exit_code, 0) << out.err;
    nanoteleop::contact::ContactParams params;
    params.model = nanoteleop::contact::ParseContactModel(model);
    params.reduced_modulus = e;
    params.effective_radius = r;
    params.work_of_adhesion = w;
    const double k_n = params.model == nanoteleop::contact::ContactModel::kHertz ? std::cbrt(6.0 * e * e * r * load)
                       : params.model == nanoteleop::contact::ContactModel::kDmt
                           ? std::cbrt(6.0 * e * e * r * (load + 2.0 * nanoteleop::common::kPi * r * w))
                           : nanoteleop::contact::CalcContactAtLoad(params, load)->stiffness;
    const double k_e = k_c * k_n / (k_c + k_n);
    EXPECT_NEAR(JsonNumber(out.out, "contact_stiffness_N_per_m"), k_n, 1e-12 * k_n) << model;
    EXPECT_NEAR(JsonNumber(out.out, "environment_stiffness_N_per_m"), k_e, 1e-12 * k_e) << model;
    EXPECT_NEAR(JsonNumber(out.out, "felt_contact_stiffness_N_per_m"), 100.0 * k_e, 1e-12 * 100.0 * k_e) << model;
    EXPECT_GT(k_n, 10.0) << model;  // far from the zero of issue 11.7 (46–66 N/m here)
  }
  // Hertz at zero load has no contact: refused at load, naming the key and the rule.
  const Result zero = RunCli("analyze --json --set interaction.contact.model=hertz --set analysis.contact_load=\"0 N\"");
  EXPECT_NE(zero.exit_code, 0);
  EXPECT_THAT(zero.err, HasSubstr("analysis.contact_load"));
  EXPECT_THAT(zero.err, HasSubstr("must be above the pull-off force of interaction.contact.model = hertz"));
}

// The linear four-channel with its model masses (differentiator) cancels the device impedance; with the slave's
// disturbance observer (the default) the device is felt as in force reflection (docs/analyze.md: 183 against 178).
TEST(CliTest, AnalyzeFourChannelIsMoreTransparentThanForceReflection) {
  const Result fr = RunCli("analyze --json");
  const Result fc = RunCli("analyze --json --set controller.architecture=four_channel "
                           "--set controller.acceleration_estimate=differentiator");
  ASSERT_EQ(fc.exit_code, 0) << fc.err;
  EXPECT_LT(JsonNumber(fc.out, "transparency_error_max"), 0.1 * JsonNumber(fr.out, "transparency_error_max"));
  const Result observer = RunCli("analyze --json --set controller.architecture=four_channel");
  ASSERT_EQ(observer.exit_code, 0) << observer.err;
  EXPECT_NEAR(JsonNumber(observer.out, "transparency_error_max") / JsonNumber(fr.out, "transparency_error_max"), 1.0,
              0.05);
}

// --frequency-response: the header names every quantity with its unit; 300 rows from analysis.band_min to the
// Nyquist frequency; at the band's lower edge the lever's spring dominates, so |Z_t| ≈ the ideal α_f·α_p·k_e/ω
// within the servo's own impedance (checked loosely here; the closed form is in teleop/controller_analysis_test).
TEST(CliTest, AnalyzeWritesTheFrequencyResponseWithUnits) {
  const std::string path = ::testing::TempDir() + "/analyze_response.csv";
  std::remove(path.c_str());
  const Result r = RunCli("analyze --frequency-response " + path +
                          " --set loop.rate=\"2 kHz\" --set analysis.band_min=\"0.05 Hz\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream table(ReadFile(path));
  std::string header;
  std::getline(table, header);
  EXPECT_EQ(header,
            "frequency_Hz,transmitted_impedance_magnitude_N_s_per_m,transmitted_impedance_phase_deg,"
            "scaled_environment_impedance_magnitude_N_s_per_m,scaled_environment_impedance_phase_deg,"
            "h11_magnitude_N_s_per_m,h11_phase_deg,h12_magnitude,h12_phase_deg,h21_magnitude,h21_phase_deg,"
            "h22_magnitude_m_per_N_s,h22_phase_deg");
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(table, line);) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(std::stod(field));
    ASSERT_EQ(row.size(), 13u) << line;
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 300u);
  EXPECT_DOUBLE_EQ(rows.front()[0], 0.05);
  EXPECT_NEAR(rows.back()[0], 1000.0, 1e-6);
  EXPECT_NEAR(rows.front()[4], -90.0, 1e-9);  // a spring: −90°
  EXPECT_NEAR(rows.front()[1] / rows.front()[3], 1.0, 0.1);
  EXPECT_NEAR(rows.front()[9], 1e-6, 1e-8);  // |h21| → α_p at low frequency
}

TEST(CliTest, HelpAndVersion) {
  Result r = RunCli("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("forces"));
  r = RunCli("forces --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("--gaps"));
  r = RunCli("keys --help");
  EXPECT_EQ(r.exit_code, 0);
  r = RunCli("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("0."));
  r = RunCli("");
  EXPECT_NE(r.exit_code, 0) << "a subcommand is required";
}

TEST(CliTest, KeysListsEveryKey) {
  const Result r = RunCli("keys");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("tip.radius = 20 nm"));
  EXPECT_THAT(r.out, HasSubstr("interaction.contact.work_of_adhesion = auto"));
}

// --- nanoteleop run / replay / sweep (docs/run.md) ---

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + dir + "'").c_str());
  return dir;
}

const char* const kShortRun =
    " --set force_curve.start=\"30 nm\" --set force_curve.end=\"-5 nm\" --set force_curve.retract_end=\"140 nm\"";

TEST(CliTest, RunWritesTheRunDirectoryAndNoProgressOnAPipe) {
  const std::string dir = FreshDir("run");
  const Result r = RunCli("run " + std::string(NANOTELEOP_SOURCE_DIR) + "/experiments/approach_retract.yaml --out " +
                          dir + " --no-plot");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no progress bar on a pipe";
  EXPECT_THAT(ReadFile(dir + "/log.csv"),
              StartsWith("sequence,time_s,piezo_position_m,deflection_m,gap_m,force_N,tip_sample_force_N,segment\n"));
  EXPECT_THAT(ReadFile(dir + "/summary.json"), HasSubstr("\"pull_off_force_N\""));
  EXPECT_THAT(ReadFile(dir + "/scenario.resolved.yaml"), HasSubstr("name: approach_retract"));
  // A second run into the same directory is refused, with one line, and the log is untouched.
  const std::string log = ReadFile(dir + "/log.csv");
  const Result again = RunCli("run --out " + dir + kShortRun);
  EXPECT_NE(again.exit_code, 0);
  EXPECT_EQ(CountLines(again.err), 1) << again.err;
  EXPECT_THAT(again.err, HasSubstr("exists and is not empty"));
  EXPECT_EQ(ReadFile(dir + "/log.csv"), log);
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(CliTest, ReplayReportsMatchAndMismatch) {
  const std::string dir = FreshDir("replay");
  ASSERT_EQ(RunCli("run --out " + dir + " --no-plot --seed 3" + kShortRun).exit_code, 0);
  Result r = RunCli("replay " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("replay matches"));
  // Edit one logged value (the force of data row 2).
  std::string log = ReadFile(dir + "/log.csv");
  std::size_t line_start = 0;
  for (int i = 0; i < 2; ++i) line_start = log.find('\n', line_start) + 1;
  std::size_t field = line_start;
  for (int i = 0; i < 5; ++i) field = log.find(',', field) + 1;
  log.replace(field, log.find(',', field) - field, "-1e-09");
  std::ofstream(dir + "/log.csv", std::ios::trunc) << log;
  r = RunCli("replay " + dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.out, HasSubstr("mismatch at row 2, column force_N: logged -1e-09"));
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(CliTest, SweepWritesOneRowPerPoint) {
  const std::string dir = FreshDir("sweep");
  const Result r = RunCli("sweep --out " + dir + " --no-plot --jobs 2 --vary environment.relative_humidity=20%:60%:3" +
                          " --vary tip.radius=\"10 nm:20 nm:2\"" + kShortRun);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string table = ReadFile(dir + "/sweep.csv");
  EXPECT_THAT(table, StartsWith("environment.relative_humidity_1,tip.radius_m,jump_in_piezo_position_m,"));
  EXPECT_EQ(CountLines(table), 1 + 6);
  const Result bad = RunCli("sweep --out " + dir + "_bad --vary tip.radius=\"10 V:20 nm:2\"");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_EQ(CountLines(bad.err), 1) << bad.err;
  EXPECT_THAT(bad.err, HasSubstr("--vary: tip.radius=10 V:20 nm:2"));
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(CliTest, SigintStopsARunCleanlyAndKeepsTheLog) {
  const std::string dir = FreshDir("sigint");
  // ~840 000 quasi-static ticks (several seconds); SIGINT after 0.5 s.
  const std::string command = "timeout --preserve-status -s INT 0.5 " + std::string(NANOTELEOP_CLI) + " run --out " + dir +
                              " --no-plot --set force_curve.output_interval=\"0.5 us\" >/dev/null 2>&1 </dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string log = ReadFile(dir + "/log.csv");
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back(), '\n');
  const std::string summary = ReadFile(dir + "/summary.json");
  EXPECT_THAT(summary, HasSubstr("\"interrupted\": true"));
  EXPECT_THAT(summary, HasSubstr("\"log_rows\": " + std::to_string(CountLines(log) - 1)));
  std::system(("rm -rf '" + dir + "'").c_str());
}


// ----- nanoteleop identify (docs/identify.md) -----------------------------------------------------------------

const std::string kAfmDir = std::string(NANOTELEOP_AFM_DATA_DIR);
const std::string kIbw = kAfmDir + "/fmt-igor-fd_U3_3_p10004.ibw";
const std::string kJpk = kAfmDir + "/fmt-jpk-fd_single-modified_2023.jpk-force";

bool HaveAfmData() { return std::ifstream(kIbw).good() && std::ifstream(kJpk).good(); }

TEST(CliTest, IdentifyHertzOnTheRealIbwFile) {
  ASSERT_TRUE(HaveAfmData()) << kAfmDir << " absent";
  const Result r = RunCli("identify hertz-paraboloid " + kIbw + " --tip-radius \"20 nm\" --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double e = nanoteleop::testing::JsonNumber(r.out, "youngs_modulus_Pa");
  const double e_stderr = nanoteleop::testing::JsonNumber(r.out, "youngs_modulus_Pa_stderr");
  EXPECT_TRUE(std::isfinite(e) && e > 0.0) << r.out;
  EXPECT_TRUE(std::isfinite(e_stderr) && e_stderr > 0.0) << r.out;
  EXPECT_TRUE(std::isfinite(nanoteleop::testing::JsonNumber(r.out, "contact_point_m"))) << r.out;
  EXPECT_TRUE(std::isfinite(nanoteleop::testing::JsonNumber(r.out, "contact_point_m_stderr"))) << r.out;
  EXPECT_TRUE(std::isfinite(nanoteleop::testing::JsonNumber(r.out, "reduced_chi_square"))) << r.out;
  EXPECT_GT(nanoteleop::testing::JsonNumber(r.out, "num_points"), 10.0);
  EXPECT_THAT(r.out, HasSubstr("\"correlation\""));
  EXPECT_THAT(r.out, HasSubstr("\"converged\": true"));
}

TEST(CliTest, IdentifyRefusesTheJpkFileWithoutSpringConstantAndUnitlessOptions) {
  ASSERT_TRUE(HaveAfmData()) << kAfmDir << " absent";
  ExpectOneLineError("identify hertz-paraboloid " + kJpk + " --tip-radius \"20 nm\"", "spring constant");
  ExpectOneLineError("identify hertz-paraboloid " + kJpk + " --tip-radius \"20 nm\"", "--spring-constant");
  ExpectOneLineError("identify hertz-paraboloid " + kIbw + " --tip-radius 20", "--tip-radius: \"20\" has no unit");
  ExpectOneLineError("identify hertz-paraboloid " + kIbw + " --tip-radius \"20 nm\" --spring-constant 0.2",
                     "--spring-constant: \"0.2\" has no unit");
  ExpectOneLineError("identify hertz-paraboloid " + kIbw, "--tip-radius");
  ExpectOneLineError("identify banana " + kIbw, "unknown model 'banana'");
}

TEST(CliTest, IdentifyBatchWritesOneRowPerFileAndReportsTheBadOne) {
  ASSERT_TRUE(HaveAfmData()) << kAfmDir << " absent";
  const std::string table_path = ::testing::TempDir() + "/identify_batch_" + std::to_string(::getpid()) + ".csv";
  const Result r = RunCli("identify hertz-paraboloid " + kIbw + " " + kJpk +
                          " --tip-radius \"20 nm\" --jobs 2 -q --out " + table_path);
  EXPECT_NE(r.exit_code, 0) << "one file failed";
  const std::string table = ReadFile(table_path);
  EXPECT_THAT(table, StartsWith("file,model,youngs_modulus_Pa,youngs_modulus_Pa_stderr,contact_point_m,"
                                "contact_point_m_stderr,"));
  ASSERT_EQ(CountLines(table), 1 + 2) << table;
  std::stringstream lines(table);
  std::string header, ibw_row, jpk_row;
  std::getline(lines, header);
  std::getline(lines, ibw_row);
  std::getline(lines, jpk_row);
  EXPECT_THAT(header, HasSubstr(",reduced_chi_square,converged,error"));
  EXPECT_THAT(ibw_row, HasSubstr("fmt-igor-fd_U3_3_p10004.ibw,hertz-paraboloid,"));
  EXPECT_THAT(ibw_row, HasSubstr(",true,"));
  EXPECT_THAT(jpk_row, HasSubstr("jpk-force,hertz-paraboloid,"));
  EXPECT_THAT(jpk_row, HasSubstr("spring constant"));
  std::remove(table_path.c_str());
}

// Simulated Hertz approach and retract (E = 1 MPa, ν = 0.5, R = 1 µm, k_c = 0.1 N/m, deflection noise 0.2 nm,
// seeded): the fit recovers E within 3 of its reported standard errors (a 3σ band: fails by chance < 0.3 %
// for a correct standard error; the seed is fixed, so the test is deterministic).
TEST(CliTest, IdentifyRecoversASimulatedHertzCurve) {
  const double E = 1e6, nu = 0.5, R = 1e-6, k = 0.1, noise = 0.2e-9;
  const double K = 4.0 / 3.0 * E / (1.0 - nu * nu) * std::sqrt(R);  // F = K·δ^1.5
  std::mt19937 rng(12345);
  std::normal_distribution<double> gauss(0.0, noise);
  const std::string csv = ::testing::TempDir() + "/identify_hertz_" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream out(csv);
    out << "z_nm,d_nm,segment\n";
    const int n = 1500;
    for (int s = 0; s < 2; ++s) {
      for (int i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) / (n - 1);
        const double h = s == 0 ? 1.0e-6 - 1.6e-6 * t : -0.6e-6 + 1.6e-6 * t;  // base height (upward), m
        double deflection = 0.0;
        if (h < 0.0) {  // contact: k·(−h − δ) = K·δ^1.5, δ ∈ (0, −h); bisection to machine precision
          double lo = 0.0, hi = -h;
          for (int it = 0; it < 200; ++it) {
            const double mid = 0.5 * (lo + hi);
            (K * std::pow(mid, 1.5) - k * (-h - mid) > 0.0 ? hi : lo) = mid;
          }
          deflection = -h - 0.5 * (lo + hi);
        }
        out << h * 1e9 << "," << (deflection + gauss(rng)) * 1e9 << "," << (s == 0 ? "approach" : "retract")
            << "\n";
      }
    }
  }
  const Result r = RunCli("identify hertz-paraboloid " + csv +
                          " --column height=z_nm:nm --column deflection=d_nm:nm --column segment=segment"
                          " --spring-constant \"0.1 N/m\" --tip-radius \"1 um\" --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double e = nanoteleop::testing::JsonNumber(r.out, "youngs_modulus_Pa");
  const double e_stderr = nanoteleop::testing::JsonNumber(r.out, "youngs_modulus_Pa_stderr");
  ASSERT_TRUE(std::isfinite(e) && std::isfinite(e_stderr) && e_stderr > 0.0) << r.out;
  EXPECT_LT(e_stderr, 0.05 * E) << "the data determine E to a few percent";
  EXPECT_NEAR(e, E, 3.0 * e_stderr) << r.out;
  const double cp = nanoteleop::testing::JsonNumber(r.out, "contact_point_m");
  const double cp_stderr = nanoteleop::testing::JsonNumber(r.out, "contact_point_m_stderr");
  EXPECT_NEAR(cp, 0.0, 3.0 * cp_stderr + 1e-12) << r.out;
  std::remove(csv.c_str());
}


// Thermal noise of a simulated simple harmonic oscillator (f0 = 20 kHz, Q = 50, sampled at 200 kHz; Euler–
// Maruyama with 20 substeps, seeded): f0 is recovered within 3 reported standard errors (3σ band), and a
// unitless --sample-rate is refused.
TEST(CliTest, IdentifyCantileverThermalRecoversTheResonance) {
  const double f0 = 20e3;
  const std::string csv = ::testing::TempDir() + "/identify_thermal_" + std::to_string(::getpid()) + ".csv";
  nanoteleop::testing::WriteThermalDeflectionLog(csv, 65536, 7);
  const Result r = RunCli("identify cantilever-thermal " + csv +
                          " --column deflection=d_nm:nm --sample-rate \"200 kHz\" --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double f = nanoteleop::testing::JsonNumber(r.out, "resonance_frequency_Hz");
  const double f_stderr = nanoteleop::testing::JsonNumber(r.out, "resonance_frequency_Hz_stderr");
  ASSERT_TRUE(std::isfinite(f_stderr) && f_stderr > 0.0) << r.out;
  EXPECT_NEAR(f, f0, 3.0 * f_stderr) << r.out;
  EXPECT_TRUE(std::isfinite(nanoteleop::testing::JsonNumber(r.out, "spring_constant_N_per_m"))) << r.out;
  EXPECT_TRUE(std::isfinite(nanoteleop::testing::JsonNumber(r.out, "spring_constant_N_per_m_stderr"))) << r.out;
  ExpectOneLineError("identify cantilever-thermal " + csv + " --column deflection=d_nm:nm --sample-rate 200000",
                     "--sample-rate: \"200000\" has no unit");
  std::remove(csv.c_str());
}

}  // namespace

namespace {

const std::string kMap2x2 = kAfmDir + "/fmt-jpk-fd_map2x2_extracted.jpk-force-map";

TEST(CliTest, InspectShowsEveryCurveOfAMap) {
  const Result r = RunCli("inspect " + kMap2x2);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("jpk-force-map, 4 curves"));
  EXPECT_THAT(r.out, HasSubstr("grid 10 x 10 pixels, 600 µm x 600 µm"));
  EXPECT_THAT(r.out, HasSubstr("index grid_x grid_y position_x"));
  EXPECT_THAT(r.out, HasSubstr("approach 1627, retract 1599"));  // curve 2
  EXPECT_EQ(CountLines(r.out), 3 + 1 + 4);
  EXPECT_EQ(r.err, "");
}

TEST(CliTest, InspectJsonHoldsTheContractNamesAndColumns) {
  const Result r = RunCli("inspect --json " + kMap2x2);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"\"index\":", "\"grid_index_x\":", "\"grid_index_y\":", "\"position_x_m\":",
                           "\"position_y_m\":", "\"spring_constant_N_per_m\":", "\"sensitivity_m_per_V\":",
                           "\"force_N\":", "\"height_measured_m\":", "\"height_piezo_m\":", "\"time_s\":",
                           "\"segment\":", "\"instrument\":\"JPK00758-CellHesion-200\"", "\"software_version\":",
                           "\"imaging_mode\":\"force-distance\"", "\"date\":", "\"time\":"}) {
    EXPECT_THAT(r.out, HasSubstr(name));
  }
  // Curve 2's first force (SOURCES.md), printed by nlohmann::json with 17 significant digits.
  EXPECT_THAT(r.out, HasSubstr("\"force_N\":[-5.854019294383471e-10"));
  EXPECT_THAT(r.out, HasSubstr("\"grid_index_x\":9,\"grid_index_y\":9"));
}

TEST(CliTest, InspectRefusalNamesTheFlag) {
  const Result r = RunCli("inspect " + kJpk);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "nanoteleop: error: fmt-jpk-fd_single-modified_2023.jpk-force: spring constant missing from the "
                   "file (vDeflection has no 'force' conversion); give --spring-constant\n");
  const Result k = RunCli("inspect --spring-constant \"12 N/m\" --json " + kJpk);
  ASSERT_EQ(k.exit_code, 0) << k.err;
  EXPECT_THAT(k.out, HasSubstr("\"force_N\":[-5.261711536426128e-07"));
  EXPECT_THAT(k.out, HasSubstr("\"spring_constant_N_per_m\":12.0"));
}

}  // namespace
