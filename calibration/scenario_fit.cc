#include "calibration/scenario_fit.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>

#include "calibration/log_table.h"
#include "common/error.h"
#include "common/quantity.h"
#include "common/robust_statistics.h"
#include "common/validation.h"
#include "identification/covariance.h"
#include "identification/option_message.h"
#include "runner/run_log.h"
#include "runner/runner.h"

namespace nanoteleop::calibration {
namespace {

using identification::OptionError;
using identification::OptionMessage;

// The options by their library names (identification/option_message.h); `nanoteleop identify scenario` renders them
// as its flags.
constexpr const char* kFree = "ScenarioFitOptions.free";
constexpr const char* kMatches = "ScenarioFitOptions.matches";
constexpr const char* kAbscissa = "ScenarioFitOptions.abscissa";
constexpr const char* kSegment = "ScenarioFitOptions.segment";
constexpr const char* kRange = "ScenarioFitOptions.range_low/range_high";
constexpr const char* kLossScale = "ScenarioFitOptions.loss_scale_sigmas";


constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Central-difference step in the scaled parameter θ (see the header for why 1e-4).
constexpr double kThetaStep = 1e-4;
// Jump detection (header, rule 1).
constexpr double kJumpMedianFactor = 20.0;
constexpr double kJumpRangeFraction = 0.05;
constexpr double kDataJumpFraction = 0.5;
// Coarse central-difference step in θ for the jump-position residuals: moves a 40 nm pull-off by ≈ 2 nm, i.e.
// ~10 samples, so the quantisation of the jump to the sample grid costs ~5 % of the derivative.
constexpr double kJumpThetaStep = 0.05;
// Series indices: approach, retract, or the whole log when it is not matched per segment.
constexpr int kApproach = 0;
constexpr int kRetract = 1;
constexpr int kWhole = 2;
constexpr int kNumSeries = 3;
const char* const kSeriesNames[kNumSeries] = {"approach", "retract", ""};

std::string FormatExact(double value, const std::string& unit) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return unit.empty() ? std::string(buffer) : std::string(buffer) + " " + unit;
}

// This module's spacing, jump and noise scales take the upper middle of an even count.
double Median(std::vector<double> values) { return common::Median(std::move(values), common::EvenMedian::kUpperMiddle); }

// The simulated run log as a table of its exact doubles (no text, no rounding): a text column is NaN in `numeric`;
// the `segment` column's fields, as the log writes them, are the table's text (as ReadCsvTable(…, "segment") reads
// log.csv).
LogTable TableOf(const runner::RunLog& log) {
  LogTable table;
  table.source = "the simulated log";
  for (const runner::LogColumn& column : log.columns()) {
    table.columns.emplace_back(column.name);
    const auto numbers = log.Numbers(column.name);
    table.numeric.push_back(numbers ? std::vector<double>(numbers->begin(), numbers->end())
                                    : std::vector<double>(log.rows(), kNaN));
  }
  if (const auto segment = log.Find("segment")) {
    for (std::size_t row = 0; row < log.rows(); ++row) log.AppendField(table.text.emplace_back(), *segment, row);
  }
  return table;
}

// One matched data point (fixed over the fit).
struct DataPoint {
  int match = 0;
  int series = kWhole;
  double x = 0.0;      // SI
  double y = 0.0;      // SI
};

// The simulated log, sorted by abscissa within each series.
struct SimSeries {
  std::vector<double> x;
  std::vector<std::vector<double>> y;  // per match
  bool ascending = true;               // the abscissa grows with time
};

// How a parameter maps to θ.
struct ParameterMap {
  bool log_scale = false;
  double reference = 1.0;  // v0 (log) or the centre (linear)
  double scale = 1.0;      // linear: SI per θ
  double theta_lower = -std::numeric_limits<double>::infinity();
  double theta_upper = std::numeric_limits<double>::infinity();

  double Value(double theta) const { return log_scale ? reference * std::exp(theta) : reference + scale * theta; }
  double Theta(double value) const { return log_scale ? std::log(value / reference) : (value - reference) / scale; }
  double Derivative(double theta) const { return log_scale ? Value(theta) : scale; }  // dv/dθ
};

ParameterMap MakeMap(const FreeKey& free, const config::KeySpec& spec) {
  ParameterMap map;
  const bool positive_rule = spec.rule == config::ValueRule::kPositive;
  map.log_scale = free.initial > 0.0 && ((free.lower && *free.lower > 0.0) || (!free.lower && positive_rule));
  map.reference = free.initial;
  if (!map.log_scale) {
    if (free.initial != 0.0) {
      map.scale = std::abs(free.initial);
    } else if (free.lower && free.upper) {
      map.scale = *free.upper - *free.lower;
    }
  }
  if (free.lower) map.theta_lower = map.Theta(*free.lower);
  if (free.upper) map.theta_upper = map.Theta(*free.upper);
  return map;
}

// Runs the scenario and matches its log against the data.
class Matcher {
 public:
  Matcher(const config::Scenario& scenario, const ScenarioFitOptions& options, std::vector<DataPoint> points,
          std::vector<double> sigma, bool per_segment)
      : scenario_(scenario), options_(options), points_(std::move(points)), sigma_(std::move(sigma)),
        per_segment_(per_segment) {
    // Data points of each (match, series), sorted by abscissa, for the data's jumps.
    for (std::size_t i = 0; i < points_.size(); ++i) {
      sorted_data_[Slot(points_[i].match, points_[i].series)].push_back(i);
    }
    for (auto& [slot, indices] : sorted_data_) {
      std::sort(indices.begin(), indices.end(), [&](std::size_t a, std::size_t b) { return points_[a].x < points_[b].x; });
      if (!options_.mask_jumps || indices.size() < 3) continue;
      std::vector<double> y(indices.size());
      for (std::size_t k = 0; k < indices.size(); ++k) y[k] = points_[indices[k]].y;
      const std::vector<double> steps = Steps(y);
      const double threshold = JumpThreshold(y, steps);
      std::vector<double> spacing;
      for (std::size_t k = 0; k + 1 < indices.size(); ++k) spacing.push_back(points_[indices[k + 1]].x - points_[indices[k]].x);
      for (std::size_t k = 0; k < steps.size(); ++k) {
        if (std::abs(steps[k]) > threshold) {
          data_jumps_.push_back(DataJump{slot, k, 0.5 * (points_[indices[k]].x + points_[indices[k + 1]].x), steps[k],
                                         Median(spacing)});
        }
      }
    }
  }

  /// A jump of the data (fixed over the fit): its slot, step index in the sorted slot, position, size.
  struct DataJump {
    int slot = 0;
    std::size_t k = 0;
    double x = 0.0;
    double step = 0.0;
    double spacing = 0.0;  // median data spacing of the slot
  };

  std::size_t num_points() const { return points_.size(); }
  std::size_t num_residuals() const { return points_.size() + data_jumps_.size(); }
  const std::vector<DataJump>& data_jumps() const { return data_jumps_; }
  const std::vector<DataPoint>& points() const { return points_; }
  int simulations() const { return simulations_; }

  /// Simulates at `values` (SI) into `table`; false when the scenario is refused or the slave model fails.
  bool Simulate(const std::vector<double>& values, LogTable* table, std::string* message) {
    ++simulations_;
    try {
      const config::Scenario scenario = ApplyFreeValues(scenario_, options_.free, values);
      const runner::RunResult result = runner::RunExperimentInMemory(scenario, {});
      if (!result.ok) {
        if (message) *message = result.message;
        return false;
      }
      *table = TableOf(result.log);
      return true;
    } catch (const std::exception& error) {
      if (message) *message = error.what();
      return false;
    }
  }

  /// Sorted series of a simulated log. Throws common::ValidationError for a non-monotonic abscissa without
  /// segments (only checked when `check`).
  std::array<SimSeries, kNumSeries> MakeSeries(const LogTable& table, bool check) const {
    std::array<SimSeries, kNumSeries> series;
    const std::size_t x_column = *table.Find(options_.abscissa.simulated_column);
    std::vector<std::size_t> y_columns;
    for (const auto& m : options_.matches) y_columns.push_back(*table.Find(m.simulated_column));
    std::array<std::vector<std::size_t>, kNumSeries> rows;
    for (std::size_t r = 0; r < table.rows(); ++r) {
      int s = kWhole;
      if (per_segment_) {
        const std::string& label = table.text[r];
        s = label == "approach" ? kApproach : label == "retract" ? kRetract : -1;
      }
      if (s < 0 || !std::isfinite(table.numeric[x_column][r])) continue;
      rows[static_cast<std::size_t>(s)].push_back(r);
    }
    for (int s = 0; s < kNumSeries; ++s) {
      auto& indices = rows[static_cast<std::size_t>(s)];
      if (check && s == kWhole && indices.size() > 2) {
        const auto& x = table.numeric[x_column];
        bool up = true, down = true;
        for (std::size_t i = 1; i < indices.size(); ++i) {
          up = up && x[indices[i]] >= x[indices[i - 1]];
          down = down && x[indices[i]] <= x[indices[i - 1]];
        }
        if (!up && !down) {
          throw OptionError(OptionMessage()
                                .Field(kAbscissa)
                                .Text(" " + options_.abscissa.simulated_column +
                                      ": the simulated abscissa is not monotonic and the log has no segment "
                                      "column; match by time_s"));
        }
      }
      SimSeries& out = series[static_cast<std::size_t>(s)];
      if (indices.size() >= 2) out.ascending = table.numeric[x_column][indices.back()] >= table.numeric[x_column][indices.front()];
      std::stable_sort(indices.begin(), indices.end(), [&](std::size_t a, std::size_t b) {
        return table.numeric[x_column][a] < table.numeric[x_column][b];
      });
      out.y.resize(y_columns.size());
      for (std::size_t r : indices) {
        out.x.push_back(table.numeric[x_column][r]);
        for (std::size_t m = 0; m < y_columns.size(); ++m) out.y[m].push_back(table.numeric[y_columns[m]][r]);
      }
    }
    return series;
  }

  /// Scaled residuals (simulated − data)/σ at `values`; masked points get 0 and mask = true.
  /// After the data points come one residual per data jump: (x_jump,sim − x_jump,data)/σ_J (header, rule 3);
  /// `jump_positions` (may be null) receives x_jump,sim per data jump (NaN when the simulation has none).
  bool Residuals(const std::vector<double>& values, std::vector<double>* residuals, std::vector<char>* mask,
                 std::vector<double>* simulated, std::vector<double>* jump_positions = nullptr) {
    LogTable table;
    if (!Simulate(values, &table, nullptr)) return false;
    if (!table.Find(options_.abscissa.simulated_column)) return false;
    for (const auto& m : options_.matches) {
      if (!table.Find(m.simulated_column)) return false;
    }
    const auto series = MakeSeries(table, false);
    residuals->assign(num_residuals(), 0.0);
    mask->assign(points_.size(), 0);
    if (jump_positions) jump_positions->assign(data_jumps_.size(), kNaN);
    if (simulated) simulated->assign(points_.size(), kNaN);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const DataPoint& p = points_[i];
      const SimSeries& s = series[static_cast<std::size_t>(p.series)];
      const double y = Interpolate(s.x, s.y[static_cast<std::size_t>(p.match)], p.x);
      if (!std::isfinite(y)) return false;
      if (simulated) (*simulated)[i] = y;
      (*residuals)[i] = (y - p.y) / sigma_[static_cast<std::size_t>(p.match)];
    }
    if (options_.mask_jumps) {
      for (const auto& [slot, indices] : sorted_data_) {
        const int match = slot / kNumSeries;
        const SimSeries& s = series[static_cast<std::size_t>(slot % kNumSeries)];
        MaskJumps(slot, s.x, s.y[static_cast<std::size_t>(match)], s.ascending, indices, mask, residuals, jump_positions);
      }
      for (std::size_t i = 0; i < points_.size(); ++i) {
        if ((*mask)[i]) (*residuals)[i] = 0.0;
      }
    }
    return true;
  }

  static double Interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
    if (x.empty()) return kNaN;
    if (at <= x.front()) return y.front();
    if (at >= x.back()) return y.back();
    const auto upper = std::upper_bound(x.begin(), x.end(), at);
    const std::size_t i = static_cast<std::size_t>(upper - x.begin());
    const double x0 = x[i - 1], x1 = x[i];
    if (!(x1 > x0)) return y[i];
    const double t = (at - x0) / (x1 - x0);
    return y[i - 1] + t * (y[i] - y[i - 1]);
  }

 private:
  static int Slot(int match, int series) { return match * kNumSeries + series; }

  // Header, rules 1 and 3. `ascending` = the series' abscissa grows with time (retract, or a time axis).
  void MaskJumps(int slot, const std::vector<double>& xs, const std::vector<double>& ys, bool ascending,
                 const std::vector<std::size_t>& data, std::vector<char>* mask, std::vector<double>* residuals,
                 std::vector<double>* jump_positions) const {
    if (xs.size() < 3 || data.size() < 3) return;
    const auto mask_between = [&](double from, double to) {
      for (std::size_t index : data) {
        if (points_[index].x >= from && points_[index].x <= to) (*mask)[index] = 1;
      }
    };
    // From a jump to the end of the segment in time: the two curves are on different branches there.
    const auto mask_after = [&](double lower_x, double upper_x) {
      if (ascending) {
        mask_between(lower_x, std::numeric_limits<double>::infinity());
      } else {
        mask_between(-std::numeric_limits<double>::infinity(), upper_x);
      }
    };
    const std::vector<double> sim_steps = Steps(ys);
    const double sim_threshold = JumpThreshold(ys, sim_steps);
    // Partner candidates: steps above the simulation's own threshold, or at least half as large as a data jump of
    // the slot — the simulated range, and so its threshold, changes with the keys (a teleoperated press scaled up
    // would otherwise hide the snap-in the data show). Only steps above the threshold count as unpaired jumps.
    double smallest_data_jump = std::numeric_limits<double>::infinity();
    for (const DataJump& jump : data_jumps_) {
      if (jump.slot == slot) smallest_data_jump = std::min(smallest_data_jump, std::abs(jump.step));
    }
    const double partner_threshold = std::min(sim_threshold, kDataJumpFraction * smallest_data_jump);
    std::vector<std::size_t> sim_jumps;
    for (std::size_t i = 0; i < sim_steps.size(); ++i) {
      if (std::abs(sim_steps[i]) > partner_threshold) sim_jumps.push_back(i);
    }
    std::vector<double> sim_spacing;
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) sim_spacing.push_back(xs[i + 1] - xs[i]);
    const double sim_dx = Median(sim_spacing);
    std::vector<char> sim_paired(sim_jumps.size(), 0);
    // Data jumps: pair each with the nearest simulated jump of the same sign; the position mismatch is a residual.
    for (std::size_t d = 0; d < data_jumps_.size(); ++d) {
      const DataJump& jump = data_jumps_[d];
      if (jump.slot != slot) continue;
      std::size_t partner = sim_jumps.size();
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < sim_jumps.size(); ++j) {
        const std::size_t i = sim_jumps[j];
        const double distance = std::abs(0.5 * (xs[i] + xs[i + 1]) - jump.x);
        if ((sim_steps[i] > 0.0) == (jump.step > 0.0) && distance < nearest) {
          nearest = distance;
          partner = j;
        }
      }
      const double sigma_jump = std::sqrt(sim_dx * sim_dx + jump.spacing * jump.spacing) / std::sqrt(12.0);
      double sim_x;
      if (partner < sim_jumps.size()) {
        sim_paired[partner] = 1;
        const std::size_t i = sim_jumps[partner];
        sim_x = 0.5 * (xs[i] + xs[i + 1]);
        mask_between(std::min(xs[i], points_[data[jump.k]].x), std::max(xs[i + 1], points_[data[jump.k + 1]].x));
        if (jump_positions) (*jump_positions)[d] = sim_x;
      } else {
        // The simulation has not jumped by the end of the segment: count its jump as there.
        sim_x = ascending ? xs.back() + sim_dx : xs.front() - sim_dx;
        mask_after(points_[data[jump.k]].x, points_[data[jump.k + 1]].x);
      }
      (*residuals)[points_.size() + d] = (sim_x - jump.x) / sigma_jump;
    }
    // Simulated jumps without a data jump above the threshold (a small jump-in in noisy data): mask between it and
    // the nearest data step of the same sign at least half as large, else the rest of the segment.
    for (std::size_t j = 0; j < sim_jumps.size(); ++j) {
      if (sim_paired[j] || !(std::abs(sim_steps[sim_jumps[j]]) > sim_threshold)) continue;
      const std::size_t i = sim_jumps[j];
      const double at = 0.5 * (xs[i] + xs[i + 1]);
      double nearest = std::numeric_limits<double>::infinity();
      std::size_t best_k = data.size();
      for (std::size_t k = 0; k + 1 < data.size(); ++k) {
        const double step = points_[data[k + 1]].y - points_[data[k]].y;
        if ((step > 0.0) != (sim_steps[i] > 0.0) || std::abs(step) < kDataJumpFraction * std::abs(sim_steps[i])) continue;
        const double distance = std::abs(0.5 * (points_[data[k]].x + points_[data[k + 1]].x) - at);
        if (distance < nearest) {
          nearest = distance;
          best_k = k;
        }
      }
      if (best_k < data.size()) {
        mask_between(std::min(xs[i], points_[data[best_k]].x), std::max(xs[i + 1], points_[data[best_k + 1]].x));
      } else {
        mask_after(xs[i], xs[i + 1]);
      }
    }
  }

  static std::vector<double> Steps(const std::vector<double>& y) {
    std::vector<double> steps(y.size() > 0 ? y.size() - 1 : 0);
    for (std::size_t i = 0; i + 1 < y.size(); ++i) steps[i] = y[i + 1] - y[i];
    return steps;
  }

  static double JumpThreshold(const std::vector<double>& y, const std::vector<double>& steps) {
    std::vector<double> magnitudes(steps.size());
    for (std::size_t i = 0; i < steps.size(); ++i) magnitudes[i] = std::abs(steps[i]);
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    const double threshold = std::max(kJumpMedianFactor * Median(magnitudes), kJumpRangeFraction * (*hi - *lo));
    return threshold > 0.0 ? threshold : std::numeric_limits<double>::infinity();
  }

  config::Scenario scenario_;
  const ScenarioFitOptions& options_;
  std::vector<DataPoint> points_;
  std::vector<double> sigma_;
  bool per_segment_;
  std::map<int, std::vector<std::size_t>> sorted_data_;
  std::vector<DataJump> data_jumps_;
  int simulations_ = 0;
};

// One residual block over all free parameters: residuals by simulation, Jacobian by central differences.
class ScenarioCost final : public ceres::CostFunction {
 public:
  ScenarioCost(Matcher& matcher, const std::vector<ParameterMap>& maps) : matcher_(matcher), maps_(maps) {
    for (std::size_t j = 0; j < maps.size(); ++j) mutable_parameter_block_sizes()->push_back(1);
    set_num_residuals(static_cast<int>(matcher.num_residuals()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    std::vector<double> theta(maps_.size());
    for (std::size_t j = 0; j < maps_.size(); ++j) theta[j] = parameters[j][0];
    const std::vector<double>* base = Cached(theta);
    if (!base) return false;
    const std::size_t n = base->size();
    std::copy(base->begin(), base->end(), residuals);
    if (!jacobians) return true;
    const std::vector<double> r0 = *base;
    for (std::size_t j = 0; j < maps_.size(); ++j) {
      if (!jacobians[j]) continue;
      std::vector<double> plus, minus;
      std::vector<double> shifted = theta;
      bool have_plus = false, have_minus = false;
      if (theta[j] + kThetaStep <= maps_[j].theta_upper) {
        shifted[j] = theta[j] + kThetaStep;
        have_plus = Run(shifted, &plus);
      }
      if (theta[j] - kThetaStep >= maps_[j].theta_lower) {
        shifted[j] = theta[j] - kThetaStep;
        have_minus = Run(shifted, &minus);
      }
      if (!have_plus && !have_minus) return false;
      const std::size_t n_points = matcher_.num_points();
      for (std::size_t i = n_points; i < n; ++i) jacobians[j][i] = 0.0;
      if (n > n_points) {
        // Jump positions move in sample-sized steps: their derivative needs the coarse step.
        std::vector<double> coarse_plus, coarse_minus;
        bool up = false, down = false;
        if (theta[j] + kJumpThetaStep <= maps_[j].theta_upper) {
          shifted[j] = theta[j] + kJumpThetaStep;
          up = Run(shifted, &coarse_plus);
        }
        if (theta[j] - kJumpThetaStep >= maps_[j].theta_lower) {
          shifted[j] = theta[j] - kJumpThetaStep;
          down = Run(shifted, &coarse_minus);
        }
        for (std::size_t i = n_points; i < n; ++i) {
          if (up && down) {
            jacobians[j][i] = (coarse_plus[i] - coarse_minus[i]) / (2.0 * kJumpThetaStep);
          } else if (up) {
            jacobians[j][i] = (coarse_plus[i] - r0[i]) / kJumpThetaStep;
          } else if (down) {
            jacobians[j][i] = (r0[i] - coarse_minus[i]) / kJumpThetaStep;
          }
        }
      }
      for (std::size_t i = 0; i < n_points; ++i) {
        const double forward = have_plus ? (plus[i] - r0[i]) / kThetaStep : kNaN;
        const double backward = have_minus ? (r0[i] - minus[i]) / kThetaStep : kNaN;
        double derivative;
        if (!have_plus) {
          derivative = backward;
        } else if (!have_minus) {
          derivative = forward;
        } else if (std::abs(forward - backward) > 0.5 * std::max(std::abs(forward), std::abs(backward))) {
          derivative = std::abs(forward) < std::abs(backward) ? forward : backward;  // a jump inside the step
        } else {
          derivative = 0.5 * (forward + backward);
        }
        jacobians[j][i] = derivative;
      }
    }
    return true;
  }

 private:
  std::vector<double> Values(const std::vector<double>& theta) const {
    std::vector<double> values(theta.size());
    for (std::size_t j = 0; j < theta.size(); ++j) values[j] = maps_[j].Value(theta[j]);
    return values;
  }
  bool Run(const std::vector<double>& theta, std::vector<double>* residuals) const {
    std::vector<char> mask;
    return matcher_.Residuals(Values(theta), residuals, &mask, nullptr);
  }
  // Ceres evaluates the Jacobian at the point whose residuals it just asked for: reuse them.
  const std::vector<double>* Cached(const std::vector<double>& theta) const {
    if (have_cache_ && cache_theta_ == theta) return &cache_residuals_;
    have_cache_ = Run(theta, &cache_residuals_);
    cache_theta_ = theta;
    return have_cache_ ? &cache_residuals_ : nullptr;
  }

  Matcher& matcher_;
  const std::vector<ParameterMap>& maps_;
  mutable bool have_cache_ = false;
  mutable std::vector<double> cache_theta_;
  mutable std::vector<double> cache_residuals_;
};

const config::KeySpec* FindKeySpec(const config::Scenario& scenario, const std::string& key) {
  const std::vector<config::KeySpec>& schema = scenario.schema();
  const auto spec = std::find_if(schema.begin(), schema.end(), [&](const config::KeySpec& s) { return s.key == key; });
  return spec == schema.end() ? nullptr : &*spec;
}

int ParseDataSegment(const std::string& label) {
  std::string lower;
  for (char c : label) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "approach" || lower == "extend" || lower == "0" || lower == "false") return kApproach;
  if (lower == "retract" || lower == "1" || lower == "true") return kRetract;
  return -1;
}

// Noise σ of a column from its second differences (a smooth curve's are ~0): 1.4826·MAD/√6.
double EstimateNoise(const std::vector<double>& y) {
  std::vector<double> second;
  for (std::size_t i = 2; i < y.size(); ++i) second.push_back(y[i] - 2.0 * y[i - 1] + y[i - 2]);
  double sigma = common::RobustSigma(std::move(second), common::EvenMedian::kUpperMiddle) / std::sqrt(6.0);
  double rms = 0.0;
  for (double v : y) rms += v * v;
  rms = y.empty() ? 0.0 : std::sqrt(rms / static_cast<double>(y.size()));
  // Noiseless data: any positive unit will do (the covariance is rescaled by χ²), keep it O(data).
  if (!(sigma > 1e-9 * rms)) sigma = rms > 0.0 ? 1e-6 * rms : 1.0;
  return sigma;
}

}  // namespace

config::Scenario ApplyFreeValues(const config::Scenario& scenario, const std::vector<FreeKey>& free,
                                 const std::vector<double>& values) {
  config::Scenario out = scenario;
  for (std::size_t j = 0; j < free.size(); ++j) out.ApplySet(free[j].key + "=" + FormatExact(values[j], free[j].unit));
  return out;
}

void ValidateScenarioFitOptions(const config::Scenario& scenario, const ScenarioFitOptions& options) {
  if (options.free.empty()) {
    throw OptionError(OptionMessage().Text("identify scenario: give at least one ").Field(kFree).Text(" key=initial"));
  }
  if (options.matches.empty()) {
    throw OptionError(
        OptionMessage().Text("identify scenario: give at least one ").Field(kMatches).Text(" SIMULATED=COLUMN"));
  }
  for (std::size_t a = 0; a < options.free.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      if (options.free[a].key == options.free[b].key) {
        throw OptionError(OptionMessage().Field(kFree).Text(" " + options.free[a].key + ": given twice"));
      }
    }
  }
  if (!options.segment.empty() && options.segment != "approach" && options.segment != "retract") {
    throw OptionError(OptionMessage().Field(kSegment).Text(" " + options.segment + ": must be approach or retract"));
  }
  if (options.range_low && options.range_high && !(*options.range_low < *options.range_high)) {
    throw OptionError(OptionMessage().Field(kRange).Text(": the lower end must be below the upper end"));
  }
  if (options.loss != identification::RobustLoss::kNone && !(options.loss_scale_sigmas > 0.0)) {
    throw OptionError(OptionMessage().Field(kLossScale).Text(": the scale must be > 0"));
  }
  for (const FreeKey& free : options.free) {
    const config::KeySpec* spec = FindKeySpec(scenario, free.key);
    if (spec == nullptr || spec->kind != config::ValueKind::kQuantity) {
      throw OptionError(OptionMessage().Field(kFree).Text(" " + free.key + ": not a quantity key of the scenario"));
    }
  }
}

std::vector<int> LabelDataSegments(const LogTable& data, const std::vector<double>& data_x, const LogTable& simulated,
                                   const ScenarioFitOptions& options) {
  const bool by_time = options.abscissa.simulated_column == "time_s";
  const bool sim_segments = !simulated.text.empty();
  std::vector<int> label(data.rows(), -1);
  if (!data.text.empty()) {
    for (std::size_t r = 0; r < data.rows(); ++r) {
      label[r] = ParseDataSegment(data.text[r]);
      if (label[r] < 0) {
        throw common::ValidationError(data.source + ": data row " + std::to_string(r + 1) + ": segment '" +
                                      data.text[r] + "' is not approach or retract");
      }
    }
  } else if (sim_segments && !by_time) {
    std::size_t lowest = 0;
    for (std::size_t r = 0; r < data.rows(); ++r) {
      if (std::isfinite(data_x[r]) && (!std::isfinite(data_x[lowest]) || data_x[r] < data_x[lowest])) lowest = r;
    }
    for (std::size_t r = 0; r < data.rows(); ++r) label[r] = r <= lowest ? kApproach : kRetract;
  } else if (sim_segments) {
    const std::vector<double>& t = simulated.numeric[*simulated.Find("time_s")];
    for (std::size_t r = 0; r < data.rows(); ++r) {
      const double at = data_x[r] * options.abscissa.data_factor;
      if (!std::isfinite(at) || t.empty()) continue;
      const auto upper = std::lower_bound(t.begin(), t.end(), at);
      std::size_t i = static_cast<std::size_t>(
          std::min<std::ptrdiff_t>(upper - t.begin(), static_cast<std::ptrdiff_t>(t.size()) - 1));
      if (i > 0 && std::abs(t[i - 1] - at) < std::abs(t[i] - at)) --i;
      label[r] = ParseDataSegment(simulated.text[i]);
    }
  }
  return label;
}

MatchedData SelectMatchedPoints(const LogTable& data, const std::vector<double>& data_x,
                                const std::vector<std::size_t>& data_y_columns, const std::vector<int>& label,
                                const ScenarioFitOptions& options) {
  const int wanted = options.segment == "approach" ? kApproach : options.segment == "retract" ? kRetract : -1;
  MatchedData matched;
  for (std::size_t m = 0; m < options.matches.size(); ++m) {
    const std::vector<double>& y = data.numeric[data_y_columns[m]];
    std::vector<double> used_y;
    for (std::size_t r = 0; r < data.rows(); ++r) {
      const double x = data_x[r] * options.abscissa.data_factor;
      const double value = y[r] * options.matches[m].data_factor;
      if (!std::isfinite(x) || !std::isfinite(value)) continue;
      if (wanted >= 0 && label[r] != wanted) continue;
      if (options.range_low && x < *options.range_low) continue;
      if (options.range_high && x > *options.range_high) continue;
      ResidualPoint point;
      point.match = static_cast<int>(m);
      point.abscissa = x;
      point.data = value;
      point.segment = label[r] >= 0 ? kSeriesNames[label[r]] : "";
      matched.points.push_back(point);
      used_y.push_back(value);
    }
    if (used_y.empty()) {
      throw OptionError(OptionMessage()
                            .Text(data.source + ": no finite data points in column '" + options.matches[m].data_column +
                                  "' after the ")
                            .Field(kSegment)
                            .Text(" / ")
                            .Field(kRange)
                            .Text(" selection"));
    }
    matched.sigma.push_back(options.matches[m].sigma ? *options.matches[m].sigma : EstimateNoise(used_y));
  }
  return matched;
}

ScenarioFitResult FitScenario(const config::Scenario& scenario, const ScenarioFitOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  ValidateScenarioFitOptions(scenario, options);
  std::vector<ParameterMap> maps;
  for (const FreeKey& free : options.free) maps.push_back(MakeMap(free, *FindKeySpec(scenario, free.key)));

  // Data.
  const LogTable data = ReadCsvTable(options.data_path, options.segment_column);
  const auto data_x_column = data.Find(options.abscissa.data_column);
  if (!data_x_column) {
    throw OptionError(OptionMessage()
                          .Text(data.source + ": no column '" + options.abscissa.data_column + "' for the abscissa (")
                          .Field(kAbscissa)
                          .Text("); its columns: " + data.ColumnList()));
  }
  std::vector<std::size_t> data_y_columns;
  for (const MatchSpec& m : options.matches) {
    const auto found = data.Find(m.data_column);
    if (!found) {
      throw OptionError(OptionMessage()
                            .Text(data.source + ": no column '" + m.data_column + "' for ")
                            .Field(kMatches)
                            .Text(" " + m.simulated_column + "=" + m.data_column + "; its columns: " + data.ColumnList()));
    }
    data_y_columns.push_back(*found);
  }

  // The initial simulation: the simulated columns must exist.
  std::vector<double> initial;
  for (const FreeKey& free : options.free) initial.push_back(free.initial);
  {
    const config::Scenario first = ApplyFreeValues(scenario, options.free, initial);
    runner::ValidateExperiment(first);  // a bad scenario is the user's error, reported as such
  }
  Matcher probe(scenario, options, {}, {}, false);
  LogTable simulated;
  std::string failure;
  if (!probe.Simulate(initial, &simulated, &failure)) {
    throw common::ValidationError("the simulation at the initial values failed: " + failure);
  }
  if (!simulated.Find(options.abscissa.simulated_column)) {
    throw OptionError(OptionMessage()
                          .Field(kAbscissa)
                          .Text(" " + options.abscissa.simulated_column +
                                ": the simulated log has no such column; its columns: " + simulated.ColumnList()));
  }
  for (const MatchSpec& m : options.matches) {
    if (!simulated.Find(m.simulated_column)) {
      throw OptionError(OptionMessage()
                            .Field(kMatches)
                            .Text(" " + m.simulated_column + "=" + m.data_column + ": the simulated log has no column '" +
                                  m.simulated_column + "'; its columns: " + simulated.ColumnList()));
    }
  }
  const bool by_time = options.abscissa.simulated_column == "time_s";
  const bool sim_segments = !simulated.text.empty();
  const bool per_segment = sim_segments && !by_time;
  const bool data_segments = !data.text.empty();

  const std::vector<double>& data_x = data.numeric[*data_x_column];
  const std::vector<int> label = LabelDataSegments(data, data_x, simulated, options);
  const int wanted = options.segment == "approach" ? kApproach : options.segment == "retract" ? kRetract : -1;
  if (wanted >= 0 && !sim_segments && !data_segments) {
    throw OptionError(OptionMessage()
                          .Field(kSegment)
                          .Text(" " + options.segment + ": neither the data nor the simulated log has a segment column"));
  }

  // Matched points; matched per segment, every label is approach or retract (LabelDataSegments).
  MatchedData matched = SelectMatchedPoints(data, data_x, data_y_columns, label, options);
  std::vector<ResidualPoint>& series = matched.points;
  const std::vector<double>& sigma = matched.sigma;
  std::vector<DataPoint> points;
  for (const ResidualPoint& p : series) {
    const int segment = p.segment == kSeriesNames[kRetract] ? kRetract : kApproach;
    points.push_back(DataPoint{p.match, per_segment ? segment : kWhole, p.abscissa, p.data});
  }
  if (points.size() <= options.free.size()) {
    throw common::ValidationError(data.source + ": " + std::to_string(points.size()) + " data points for " +
                                  std::to_string(options.free.size()) + " free keys; need more points than keys");
  }

  // Overlap of the abscissae (margin: one median simulated sample spacing beyond either end).
  Matcher matcher(scenario, options, points, sigma, per_segment);
  {
    const auto sim_series = matcher.MakeSeries(simulated, true);
    std::size_t outside = 0;
    for (const DataPoint& p : points) {
      const SimSeries& s = sim_series[static_cast<std::size_t>(p.series)];
      if (s.x.size() < 2) {
        ++outside;
        continue;
      }
      std::vector<double> spacing;
      for (std::size_t i = 1; i < s.x.size(); ++i) spacing.push_back(s.x[i] - s.x[i - 1]);
      const double margin = Median(spacing);
      if (p.x < s.x.front() - margin || p.x > s.x.back() + margin) ++outside;
    }
    if (outside == points.size()) {
      throw OptionError(OptionMessage()
                            .Text(data.source + ": no overlap: none of the " + std::to_string(points.size()) +
                                  " data points lies within the simulated " + options.abscissa.simulated_column +
                                  " range; check ")
                            .Field(kAbscissa)
                            .Text(" and its unit, or the scenario"));
    }
    if (outside > 0) {
      throw OptionError(OptionMessage()
                            .Text(data.source + ": " + std::to_string(outside) + " of " + std::to_string(points.size()) +
                                  " data points lie outside the simulated " + options.abscissa.simulated_column +
                                  " range (more than one sample spacing beyond it; no extrapolation); narrow ")
                            .Field(kRange)
                            .Text(" or widen the scenario"));
    }
  }

  // The problem in θ space.
  std::vector<double> theta(options.free.size(), 0.0);
  ceres::Problem problem;
  std::vector<double*> blocks;
  for (double& t : theta) blocks.push_back(&t);
  ceres::LossFunction* loss = nullptr;
  const double c = options.loss_scale_sigmas;
  switch (options.loss) {
    case identification::RobustLoss::kNone:
      break;
    case identification::RobustLoss::kHuber:
      loss = new ceres::HuberLoss(c);
      break;
    case identification::RobustLoss::kCauchy:
      loss = new ceres::CauchyLoss(c);
      break;
    case identification::RobustLoss::kSoftL1:
      loss = new ceres::SoftLOneLoss(c);
      break;
  }
  problem.AddResidualBlock(new ScenarioCost(matcher, maps), loss, blocks);
  for (std::size_t j = 0; j < maps.size(); ++j) {
    if (std::isfinite(maps[j].theta_lower)) problem.SetParameterLowerBound(&theta[j], 0, maps[j].theta_lower);
    if (std::isfinite(maps[j].theta_upper)) problem.SetParameterUpperBound(&theta[j], 0, maps[j].theta_upper);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.max_num_iterations = options.max_iterations;
  // The jump residuals are piecewise constant in θ: LM would creep along their plateaus. A relative cost change
  // below 1e-5 per step (Δχ² ≈ 0.005 at N ≈ 500, a parameter change ≪ 0.1 σ) ends the fit there.
  solver.function_tolerance = 1e-5;
  solver.parameter_tolerance = 1e-8;
  solver.gradient_tolerance = 1e-12;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  ScenarioFitResult result;
  identification::FitResult& fit = result.fit;
  fit.model = "scenario";
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.termination = summary.BriefReport();
  fit.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  fit.cost = summary.final_cost;
  fit.noise_known = std::all_of(options.matches.begin(), options.matches.end(), [](const MatchSpec& m) { return m.sigma.has_value(); });
  result.sigma = sigma;

  std::vector<double> values(theta.size());
  for (std::size_t j = 0; j < theta.size(); ++j) values[j] = maps[j].Value(theta[j]);
  std::vector<double> scaled, simulated_values, jump_positions;
  std::vector<char> mask;
  if (!matcher.Residuals(values, &scaled, &mask, &simulated_values, &jump_positions)) {
    throw common::ValidationError("the simulation at the fitted values failed");
  }
  double sum_sq = 0.0;
  int used = 0;
  std::vector<double> match_sum(options.matches.size(), 0.0);
  std::vector<int> match_count(options.matches.size(), 0);
  for (std::size_t i = 0; i < series.size(); ++i) {
    ResidualPoint& p = series[i];
    p.simulated = simulated_values[i];
    p.residual = p.simulated - p.data;
    p.used = !mask[i];
    if (!p.used) {
      ++result.masked_points;
      continue;
    }
    ++used;
    sum_sq += scaled[i] * scaled[i];
    fit.residuals.push_back(p.residual);
    match_sum[static_cast<std::size_t>(p.match)] += p.residual * p.residual;
    ++match_count[static_cast<std::size_t>(p.match)];
  }
  for (std::size_t d = 0; d < matcher.data_jumps().size(); ++d) {
    const auto& jump = matcher.data_jumps()[d];
    const double r = scaled[matcher.num_points() + d];
    sum_sq += r * r;
    ++used;
    JumpMatch out;
    out.match = jump.slot / kNumSeries;
    out.segment = kSeriesNames[jump.slot % kNumSeries];
    out.data_position = jump.x;
    out.simulated_position = jump_positions[d];
    out.data_step = jump.step;
    out.normalized_residual = r;
    if (!std::isfinite(out.simulated_position)) {
      result.warnings.push_back("the data jump at " + options.abscissa.simulated_column + " = " +
                                common::FormatQuantity(jump.x, common::SiUnitSymbol(ColumnDimension(options.abscissa.simulated_column))) +
                                (out.segment.empty() ? "" : " (" + out.segment + ")") +
                                " has no simulated partner at the solution: the simulation does not jump in that "
                                "segment, the fit may sit in a wrong basin; start closer or extend the scenario's "
                                "range (e.g. force_curve.retract_end)");
    }
    result.jumps.push_back(out);
  }
  for (std::size_t m = 0; m < options.matches.size(); ++m) {
    result.rms_residual.push_back(match_count[m] > 0 ? std::sqrt(match_sum[m] / match_count[m]) : kNaN);
  }
  fit.num_points = used;
  fit.num_free = static_cast<int>(theta.size());
  const int dof = used - fit.num_free;
  fit.reduced_chi_square = dof > 0 ? sum_sq / dof : 0.0;

  const identification::CovarianceEstimate estimate = identification::EstimateCovariance(&problem, blocks);
  fit.covariance_ok = estimate.ok;
  fit.rank_deficient = estimate.rank_deficient;
  fit.covariance_method = estimate.method;
  const double variance_scale = fit.noise_known ? 1.0 : fit.reduced_chi_square;
  const std::size_t p = theta.size();
  Eigen::MatrixXd covariance = estimate.ok ? estimate.covariance : Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  for (std::size_t j = 0; j < p; ++j) {
    identification::FittedParameter out;
    out.name = options.free[j].key;
    out.unit = options.free[j].unit;
    out.value = values[j];
    const double variance = covariance(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)) * variance_scale;
    out.stderr_ = variance > 0.0 ? std::abs(maps[j].Derivative(theta[j])) * std::sqrt(variance) : 0.0;
    out.lower = options.free[j].lower.value_or(-std::numeric_limits<double>::infinity());
    out.upper = options.free[j].upper.value_or(std::numeric_limits<double>::infinity());
    out.at_bound = (std::isfinite(maps[j].theta_lower) && theta[j] - maps[j].theta_lower <= 1e-9) ||
                   (std::isfinite(maps[j].theta_upper) && maps[j].theta_upper - theta[j] <= 1e-9);
    if (j < estimate.identifiable.size()) out.identifiable = estimate.identifiable[j];
    fit.parameters.push_back(out);
  }
  fit.correlation = estimate.ok ? identification::CorrelationFromCovariance(covariance)
                                : Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  result.series = std::move(series);
  result.fitted_yaml = ApplyFreeValues(scenario, options.free, values).ToYaml();
  result.evaluations = matcher.simulations() + probe.simulations();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace nanoteleop::calibration
