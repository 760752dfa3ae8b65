#pragma once
/// The `nanoteleop identify` pipeline (docs/identify.md), as a library so tests can call it without the program:
/// read an AFM file → preprocess (baseline) → contact point → segment and fit range → fit the model.
/// All quantities SI. Errors are thrown as one-line exceptions: OptionError when the message names an option,
/// else AfmDataError / common::ValidationError.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/validation.h"

#include "identification/contact_point.h"
#include "identification/fit_options.h"
#include "identification/fit_result.h"
#include "identification/option_message.h"
#include "identification/preprocess.h"
#include "identification/readers.h"
#include "identification/thermal_fit.h"

namespace nanoteleop::identification {

/// Force–curve models of `identify`: the IndentationModel names plus "vdw-approach".
bool IsForceCurveModel(const std::string& model);

struct IdentifyOptions {
  std::string model;                       ///< "hertz-paraboloid", ..., "vdw-approach"
  std::optional<double> tip_radius_m;      ///< R, m
  std::optional<double> half_angle_rad;    ///< cone / four-sided pyramid half-angle, rad
  std::optional<double> face_angle_rad;    ///< three-sided pyramid face angle, rad
  double poisson_ratio = 0.5;
  bool baseline_free = false;              ///< fit a force offset b (else fixed at 0 after baseline removal)
  ContactMethod contact_method = ContactMethod::kBaselineDeviation;
  std::optional<double> contact_threshold_N;  ///< force level of the threshold method, N
  std::optional<FitRange> fit_range;  ///< tip position, relative to the contact point or absolute
  std::optional<ForceRange> force_range;  ///< force after baseline removal (N), within fit_range
  std::string segment;                     ///< "approach" or "retract"; empty = the model's default
  RobustLoss loss = RobustLoss::kNone;
  ReaderOptions reader;
};

/// What a fit of one file produced, ready for a table row, JSON and a plot.
struct IdentifyOutcome {
  std::string file;
  FitResult fit;
  double contact_tip_position_m = 0.0;         ///< z_c of the contact-point estimator (m); vdw: tip before jump-in
  /// Fitted contact tip position (m) = z_c − c, c = the fit's "contact_point_offset"; vdw-approach: the fitted
  /// surface position s0 ("surface_offset") in the tip-position coordinate.
  double contact_point_m = 0.0;
  double contact_point_stderr_m = 0.0;
  std::string segment;                         ///< segment that was fitted
  std::vector<double> x_m;                     ///< fitted abscissa: indentation δ (m), or separation (vdw)
  std::vector<double> force_N;                 ///< fitted forces (N)
  /// Series models (piezo-*, cantilever-thermal): the plotted abscissa, the data and the fitted model, SI —
  /// voltage (V) / displacement (m) for the hysteresis loops, time since the step (s) / displacement (m) for
  /// creep, frequency (Hz) / PSD (m²/Hz) for the thermal spectrum.
  std::vector<double> series_x;
  std::vector<double> series_data;
  std::vector<double> series_model;
  /// piezo-bouc-wen and piezo-creep (log law): the scenario keys of the piezo_tracking z stage the fit maps to
  /// (runner/piezo_tracking.h), as (key, value) with the value a quantity the scenario parser accepts
  /// ("1.2e-07 m/V", 10 significant digits), in schema order. Empty for the other models: the stage takes
  /// Bouc–Wen and the log creep law only, so the Kelvin–Voigt chain and Prandtl–Ishlinskii have no scenario form.
  std::vector<std::pair<std::string, std::string>> scenario_keys;
  /// The stage's own refusal of these values (e.g. Γ > B, γ > 0.1), one line; empty when it takes them.
  std::string scenario_keys_refusal;
  /// One-line warnings about the fit's validity, e.g. a Hertz fit deeper than the model's δ/R limit
  /// (MaxValidIndentationOverRadius). Empty when there is nothing to warn about.
  std::vector<OptionMessage> warnings;
};

/// One file of a batch: its outcome, or the one-line error that refused it.
struct FileOutcome {
  std::string file;
  std::optional<IdentifyOutcome> outcome;
  std::string error;  ///< the exception's message on one line (newlines and tabs collapsed)
};

/// Fits every file of `paths` with `identify_one` on min(jobs, files) threads (jobs >= 1): each free thread takes
/// the next file, results come back in input order, a file's exception becomes its `error` and the others go on.
/// `on_done(finished, total)`, if given, is called after each file, one call at a time.
std::vector<FileOutcome> IdentifyFiles(const std::vector<std::string>& paths, unsigned jobs,
                                       const std::function<IdentifyOutcome(const std::string&)>& identify_one,
                                       const std::function<void(std::size_t, std::size_t)>& on_done = {});

/// Validates the model-specific options (throws OptionError naming the option, its value and the rule, or the
/// missing option).
void ValidateIdentifyOptions(const IdentifyOptions& options);

/// Fits one file. Throws on any refusal.
IdentifyOutcome IdentifyForceCurve(const std::string& path, const IdentifyOptions& options);

/// Same on a curve already in memory (`file` names it in the outcome).
IdentifyOutcome IdentifyForceCurve(AfmCurve curve, const std::string& file,
                                   const IdentifyOptions& options);

// ----- series models: piezo-bouc-wen, piezo-prandtl-ishlinskii, piezo-creep, cantilever-thermal -----------------

/// "piezo-bouc-wen", "piezo-prandtl-ishlinskii", "piezo-creep".
bool IsPiezoModel(const std::string& model);

/// Options of the models fitted to column time series (a CSV/TSV log read with identification/series_csv.h).
/// All SI. Validity is checked by ValidateSeriesOptions (an OptionError naming the option).
struct SeriesIdentifyOptions {
  std::string model;
  std::vector<CsvColumn> columns;  ///< voltage, displacement, time / deflection, time
  std::optional<double> sensitivity_m_per_V;       ///< for a deflection logged in V
  // Piezo hysteresis (bouc-wen, prandtl-ishlinskii).
  int warmup_samples = 0;                 ///< samples that only drive the hysteresis state
  int play_operators = 16;                ///< PI: number of play operators, 1..32
  std::optional<double> max_threshold_V;  ///< PI: largest play threshold, default max|u|
  // Creep (log law).
  double step_time_s = 0.0;               ///< t_s, time of the voltage step
  double reference_time_s = 0.1;          ///< t0 of the log law
  // Creep (Kelvin–Voigt chain; FitKelvinVoigtStepResponse).
  bool kelvin_voigt = false;              ///< the Kelvin–Voigt chain (else the log law)
  std::optional<double> tau_min_s;        ///< shortest time constant, default the first sample time after the step
  std::optional<double> tau_max_s;        ///< longest time constant, default the last sample time after the step
  int elements_per_decade = 2;            ///< chain elements per decade of τ, 1..kMaxCreepElements
  std::optional<double> input_step;       ///< step amplitude Δu, SI: V (gains in m/V) or m (dimensionless)
  bool input_step_is_voltage = false;     ///< the unit of input_step: V (true) or m
  // Thermal.
  std::optional<double> sample_rate_Hz;   ///< else from the time column
  std::optional<double> temperature_K;
  int segment_length = 0;                 ///< 0 = ThermalFitOptions default (reduced for short series)
  SaderOptions sader;     ///< enabled when width and length were given
};

void ValidateSeriesOptions(const SeriesIdentifyOptions& options);

/// Piezo models (docs/identify.md): reads the log, checks it (finite, enough samples, increasing time), fits,
/// and renames the parameters to the CLI's names (piezo_coefficient, bouc_wen_a, …, creep_coefficient).
IdentifyOutcome IdentifyPiezo(const std::string& path, const SeriesIdentifyOptions& options);

/// cantilever-thermal: Welch PSD of the deflection series, SHO fit, equipartition and (optionally) Sader
/// spring constants.
IdentifyOutcome IdentifyThermal(const std::string& path, const SeriesIdentifyOptions& options);

}  // namespace nanoteleop::identification
