#pragma once
/// The `scenario` model of `nanoteleop identify` (issue 6, docs/identify.md "scenario"): numeric scenario keys
/// fitted so that a channel of the simulated run's log.csv matches a column of logged data — a `nanoteleop run`
/// log or a lab CSV — closing the loop simulate → log → identify → simulate.
///
/// Problem: minimise Σ_m Σ_j ρ( ((y_sim,m(x_j; θ) − y_j) / σ_m)² ) over the free keys, with
///   x_j         the data's abscissa (`match_by`, default time_s = time_s), SI;
///   y_sim,m(x)  the simulated column of match m, linearly interpolated onto x_j within the same segment
///               (approach/retract, when the simulated log has a `segment` column and the abscissa is not time);
///   σ_m         the match's σ when given (then noise_known: the covariance is not rescaled), else a noise
///               estimate of the data column: 1.4826·MAD of its second differences / √6 (the covariance is then
///               scaled by the reduced χ²);
///   ρ           the robust loss (identification/fit_options.h; scale in units of σ_m: c = 2.5).
/// Signs and units are those of the log columns (SI, named with their unit; forces > 0 repulsive).
///
/// Parameters: each free key is solved for as a scaled θ = O(1): θ = ln(v / v0) for a key whose lower bound is
/// > 0 (or whose schema rule is > 0 and has no bound given), else θ = (v − v0)/s with s = |v0| (or the bound
/// span, or 1). Bounds are passed to Ceres in θ space (SetParameterLowerBound/UpperBound).
///
/// Derivatives: own central finite differences in θ with the step h = 1e-4 per parameter (a relative step of
/// 1e-4 for log-scaled keys): the truncation error O(h²) ≈ 1e-8 is far below the noise, and the simulated values
/// are the run's exact doubles (no text rounding enters the difference). 2p + 1 simulations per Jacobian.
///
/// Jumps: a quasi-static force curve is piecewise smooth; the jump-in and the pull-off make y_sim(x_j; θ)
/// discontinuous in θ where a jump position crosses a data point. Three rules keep the problem workable for
/// Levenberg–Marquardt (`mask_jumps`, default on, enables 1 and 3):
///   1. masking: a jump is a single step of a curve (sorted by abscissa within its segment) larger than
///      max(20 × its median step, 5 % of its range). Each data jump is paired with the nearest simulated step of
///      the same sign that is a jump or at least half the data jump's size (the simulated range, and so its
///      threshold, changes with the keys: a teleoperated press scaled up would otherwise hide the snap-in the data
///      show); each remaining simulated jump with the nearest data step of the same sign at least half its size.
///      Data points between two paired jumps (both steps included) are on different branches in data and
///      simulation and get residual 0 — their gradient would only mislead. A jump without a partner (e.g. the simulated tip has not pulled off by the end of
///      the retract) masks the rest of its segment, in time order;
///   2. one-sided differences: when a residual's forward and backward differences disagree by more than half
///      their size, a jump lies inside the step and the smaller one-sided difference is used;
///   3. jump positions: masking alone would let a fit hide a wrong pull-off, and the jump positions carry the
///      adhesion. Each data jump adds one residual (x_jump,sim − x_jump,data)/σ_J, σ_J = √(Δx_sim² + Δx_data²)/√12,
///      with x_jump,sim its partner's position (the midpoint of its step, as for the data), or one sample past the
///      segment's end when the simulation has not jumped there (then a warning is returned). Why this σ_J: the
///      data's jump lies somewhere inside its sample interval, and where is unknown (the lab's grid phase is
///      arbitrary): a uniform error of SD Δx_data/√12. The simulated position is a deterministic step function of
///      θ with plateaus Δx_sim wide; because the data grid's phase relative to the simulation's grid is
///      arbitrary too, the plateau the fit settles on is offset from the true jump by a second, independent
///      uniform error (SD Δx_sim/√12). The seeded Monte-Carlo with the grid phase drawn per trial
///      (calibration/scenario_fit_monte_carlo.h) confirms both terms: the Hamaker constant's reported σ over its
///      spread is 0.94 with the simulation on the data's interval and 1.08 with 4× finer simulated sampling
///      (σ 25 % smaller); a study on one fixed grid never draws the quantisation and shows 1.5 (docs/identify.md).
///      Sampling the simulation finer than the data (force_curve.output_interval) therefore buys precision at a
///      higher simulation cost (≈ 7× per run for 4× finer, measured). The position is piecewise constant in θ, so its derivative is a central
///      difference with the coarse step 0.05 in θ (the jump moves ~10 samples; 4p + 1 simulations per Jacobian
///      when the data jump).
/// χ² and N include the jump residuals. Restricting the data (`segment`, `match_range`: e.g. the approach before
/// jump-in) and a robust loss are the user's further levers.
///
/// Teleoperation logs (matched by time): the master's Coulomb friction and encoder quantisation make the closed
/// loop, and so every logged channel, step where a key change moves the handle out of sticking or across an
/// encoder quantum; a central difference of 1e-4 in θ then sees those steps. A noiseless fit of the shortened
/// reference touch stalls with them (scaling.force alone 0.2 % off; with the Hamaker constant too, 50 % off and
/// not converged) and recovers both to < 1e-8 with an ideal device (measured, tests/calibration); in lab data
/// they are real.
///
/// Simulations: runner::RunExperimentInMemory (no file, no directory), the series built from its RunLog's exact
/// doubles and the `segment` column's labels; the scenario's run.seed fixed, so every evaluation is deterministic.
/// A failing simulation makes the evaluation infeasible (Ceres shortens the step).
///
/// Options arrive parsed (the command line's `--free`/`--match`/`--match-by` are parsed by
/// apps/scenario_fit_arguments.h). Errors: bad options throw config::ScenarioError with one line naming the option
/// and the rule; data problems throw common::ValidationError naming the file and column.

#include <optional>
#include <string>
#include <vector>

#include "calibration/log_table.h"
#include "config/scenario.h"
#include "identification/fit_options.h"
#include "identification/fit_result.h"

namespace nanoteleop::calibration {

/// A free key: a quantity key of the scenario, its initial value and optional bounds, SI in the key's dimension.
struct FreeKey {
  std::string key;
  std::string unit;  ///< SI unit symbol of the key's dimension ("m", "J", "N/m", "" for dimensionless)
  double initial = 0.0;
  std::optional<double> lower;
  std::optional<double> upper;
};

/// A channel to match: a simulated log column (SI, its unit the name's suffix: _N, _m, _s, _J, _Pa, _V, _Hz) against
/// a data column, whose values times `data_factor` are SI.
struct MatchSpec {
  std::string simulated_column;
  std::string data_column;
  std::string unit;             ///< the data column's unit as given ("" = SI)
  double data_factor = 1.0;     ///< SI per data unit
  std::optional<double> sigma;  ///< the data's noise σ, SI; none: estimated from the data
};

/// The abscissa both are matched along (default time_s = time_s).
struct AbscissaSpec {
  std::string simulated_column = "time_s";
  std::string data_column = "time_s";
  double data_factor = 1.0;  ///< SI per data unit
};

struct ScenarioFitOptions {
  std::vector<FreeKey> free;
  std::vector<MatchSpec> matches;
  AbscissaSpec abscissa;
  std::string data_path;
  /// Data column with approach/retract labels (approach, extend, 0, false / retract, 1, true). When absent and
  /// the simulated log has segments, the data are split at their lowest abscissa (matching by position) or
  /// labelled by the simulated segment at the same time (matching by time).
  std::string segment_column = "segment";
  std::string segment;  ///< "" = all, "approach" or "retract": only those data points are matched
  std::optional<double> range_low;   ///< abscissa range of the matched data points, SI (inclusive)
  std::optional<double> range_high;
  bool mask_jumps = true;
  identification::RobustLoss loss = identification::RobustLoss::kNone;
  double loss_scale_sigmas = 2.5;  ///< robust-loss scale c in units of σ_m
  int max_iterations = 50;
};

/// One data point of one match, for the residual plot.
struct ResidualPoint {
  int match = 0;              ///< index into ScenarioFitOptions::matches
  double abscissa = 0.0;      ///< x_j, SI
  double data = 0.0;          ///< y_j, SI of the simulated column
  double simulated = 0.0;     ///< y_sim(x_j) at the solution
  double residual = 0.0;      ///< simulated − data
  std::string segment;        ///< "approach", "retract" or ""
  bool used = true;           ///< false when masked (jump) at the solution
};

/// A jump of the data (a single step above the jump threshold) and its simulated partner at the solution.
struct JumpMatch {
  int match = 0;                   ///< index into ScenarioFitOptions::matches
  std::string segment;             ///< "approach", "retract" or ""
  double data_position = 0.0;      ///< abscissa of the data's jump (midpoint of its step), SI
  double simulated_position = 0.0; ///< the simulated partner's, SI (NaN: no simulated jump in the segment)
  double data_step = 0.0;          ///< size of the data's step, SI of the matched column
  double normalized_residual = 0.0;///< (simulated − data position)/σ_J, the residual in the fit
};

struct ScenarioFitResult {
  /// Parameters named by key (value, stderr_, unit SI, bounds, at_bound, identifiable), correlation of the free
  /// keys, reduced χ² (Σ(r/σ)² / (N − p), N = points used at the solution), convergence, covariance method.
  /// `residuals` are the used points' simulated − data in SI.
  identification::FitResult fit;
  std::vector<double> rms_residual;  ///< per match, over the used points, SI
  std::vector<double> sigma;         ///< per match: σ_m used (given or estimated), SI
  int evaluations = 0;               ///< simulations run (including the Jacobians and the covariance)
  double wall_time_s = 0.0;
  std::string fitted_yaml;           ///< the scenario with the fitted values (Scenario::ToYaml)
  std::vector<ResidualPoint> series; ///< every matched data point
  int masked_points = 0;             ///< points masked at the solution
  std::vector<JumpMatch> jumps;      ///< the data's jumps, one residual each (rule 3)
  std::vector<std::string> warnings; ///< one line each, e.g. a data jump without a simulated partner
};

/// The checks of the options alone, before any data are read: at least one free key and one match, no key twice,
/// every free key a quantity key of `scenario`, `segment` "", approach or retract, range_low < range_high, a
/// positive loss scale. Throws config::ScenarioError.
void ValidateScenarioFitOptions(const config::Scenario& scenario, const ScenarioFitOptions& options);

/// The segment of each data row, 0 approach, 1 retract, -1 unknown: the data's own segment column
/// (`LogTable::text`: approach, extend, 0, false / retract, 1, true; anything else throws
/// common::ValidationError naming the row); else, when the simulated log has segments, the rows up to the lowest
/// abscissa `data_x` are the approach (matching by position) or each row takes the simulated segment nearest in
/// time (matching by time_s, `data_x` scaled by options.abscissa.data_factor); else all unknown.
std::vector<int> LabelDataSegments(const LogTable& data, const std::vector<double>& data_x, const LogTable& simulated,
                                   const ScenarioFitOptions& options);

/// The data points each match fits, and the σ of each match.
struct MatchedData {
  /// Match by match, in row order: the rows with a finite abscissa and value, in `options.segment` (by `label`)
  /// and within range_low..range_high; match, abscissa, data (SI) and segment are set.
  std::vector<ResidualPoint> points;
  std::vector<double> sigma;  ///< per match: the given σ, else the noise estimate of its selected values
};
/// `data_x` the abscissa column as written, `data_y_columns` each match's column, `label` the rows' segments
/// (LabelDataSegments). Throws common::ValidationError for a match left without points.
MatchedData SelectMatchedPoints(const LogTable& data, const std::vector<double>& data_x,
                                const std::vector<std::size_t>& data_y_columns, const std::vector<int>& label,
                                const ScenarioFitOptions& options);

/// Checks the options against `scenario` and the data file, runs the fit. Throws config::ScenarioError or
/// common::ValidationError for bad options or data (before fitting: the initial simulation is run once to
/// check the simulated columns and the overlap of abscissae).
ScenarioFitResult FitScenario(const config::Scenario& scenario, const ScenarioFitOptions& options);

/// The scenario with `values` (SI, one per `free`) applied, as a `--set`-free copy.
config::Scenario ApplyFreeValues(const config::Scenario& scenario, const std::vector<FreeKey>& free,
                                 const std::vector<double>& values);

}  // namespace nanoteleop::calibration
