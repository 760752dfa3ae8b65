#pragma once
/// A seeded Monte-Carlo study of the `scenario` fit (calibration/scenario_fit.h, issue 6: "parameters recovered
/// from seeded noisy simulated curves, each within 3 reported standard errors over many trials, and the reported
/// standard errors within 20 % of the Monte-Carlo spread"); docs/identify.md "scenario" records its numbers.
///
/// Trial t (independent substream t of the seed):
///   1. grid phase u_t ~ U(0, 1): the data scenario's `force_curve.start` and `force_curve.end` are raised by
///      u_t·speed·output_interval (a fraction of one sample interval), which shifts the sample grid of the
///      approach (anchored at start) and of the retract (anchored at the turning point, end) against the curve —
///      a lab's sampling does not know where the jump-in and the pull-off fall inside a sample interval, so a
///      fair study draws that position (`random_grid_phase`; off = every trial on the same grid). The lower
///      turning point moves by < 1 sample: the elastic DMT contact without capillary neck retracts on the same
///      branch whatever the maximum load;
///   2. the data scenario is run in memory (runner::RunExperimentInMemory), and N(0, σ) is added to its exact
///      force_N — the lab CSV `Z` (m), `F` (N), `seg` (0 approach / 1 retract);
///   3. FitScenario(fit scenario, free keys from their initial values, --match-by piezo_position_m=Z,
///      --match force_N=F with the true σ given).
/// Per key over the trials without a fit warning (the flagged wrong-basin trials, scenario_fit.h rule 3):
///   bias = mean(v̂) − v_true, spread = sample SD of v̂ (n − 1), mean reported σ, ratio = mean σ / spread;
/// over all trials: coverage = trials with |v̂ − v_true| ≤ 3σ̂, and which of those outside are flagged.
/// Units SI throughout. Deterministic for a given seed (the simulations are seeded by run.seed).

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/scenario_fit.h"
#include "config/scenario.h"
#include "config/scenario_schema.h"

namespace nanoteleop::calibration {

struct MonteCarloOptions {
  /// The force-curve scenario the data are simulated from (experiment.kind force_curve, piezo_position_m and
  /// force_N logged); its free keys at their true values.
  config::Scenario truth{config::ScenarioSchema()};
  /// The scenario the fit simulates (the truth with the free keys at any value; may sample differently).
  config::Scenario fit{config::ScenarioSchema()};
  std::vector<FreeKey> free;         ///< initial values and bounds of the fit
  std::vector<double> true_values;   ///< SI, one per free key
  double noise_sigma_N = 0.03e-9;    ///< σ of the force noise, N (given to the fit as known)
  int trials = 40;
  std::uint64_t seed = 20261214;
  bool random_grid_phase = true;
  std::string work_dir;              ///< directory for the trials' data (created; files overwritten)
};

struct MonteCarloTrial {
  double grid_phase = 0.0;           ///< u_t, fraction of one sample interval
  std::vector<double> values;        ///< fitted, SI
  std::vector<double> stderrs;       ///< reported σ, SI
  bool converged = false;
  bool flagged = false;              ///< the fit returned a warning (e.g. a wrong basin)
  double reduced_chi_square = 0.0;
  int evaluations = 0;
  double wall_time_s = 0.0;
};

struct MonteCarloKeyStats {
  std::string key;
  std::string unit;
  double true_value = 0.0;
  double mean = 0.0;                 ///< over unflagged trials
  double bias = 0.0;                 ///< mean − true
  double spread = 0.0;               ///< sample SD over unflagged trials
  double mean_reported_sigma = 0.0;  ///< over unflagged trials
  double ratio = 0.0;                ///< mean_reported_sigma / spread
  int within_3_sigma = 0;            ///< over all trials
  int outside_unflagged = 0;         ///< trials outside 3σ without a warning (must be 0)
  double max_abs_z = 0.0;            ///< max |v̂ − v_true|/σ̂ over unflagged trials
};

struct MonteCarloStudy {
  std::vector<MonteCarloTrial> trials;
  std::vector<MonteCarloKeyStats> keys;
  int unflagged = 0;
  int not_converged = 0;
  double wall_time_s = 0.0;
};

/// The reference study of docs/identify.md: a 45 nm quasi-static force curve without capillary (Hamaker
/// constant 6.5e-20 J, cantilever.stiffness 0.2 N/m, 0.2 nm per sample, jump-in ≈ 1.9 nm, pull-off ≈ 40 nm),
/// σ = 0.03 nN (the thermal force noise √(k_B·T·k_c) of a 0.2 N/m lever), both keys free from +23 % / −15 %
/// with bounds. `fit_oversampling` M ≥ 1: the fit's simulation logs M samples per data sample
/// (force_curve.output_interval / M).
MonteCarloOptions ReferenceMonteCarloOptions(const std::string& work_dir, int trials, std::uint64_t seed,
                                             int fit_oversampling = 1);

/// Runs the study. Throws what FitScenario and the runner throw, and config::ScenarioError for bad options
/// (trials < 2, a size mismatch of free/true_values, σ ≤ 0, no work_dir).
MonteCarloStudy RunScenarioFitMonteCarlo(const MonteCarloOptions& options);

}  // namespace nanoteleop::calibration
