#include "runner/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "common/quantity.h"
#include "common/text.h"
#include "common/unit_suffix.h"
#include "runner/runner.h"

namespace nanoteleop::runner {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void Refuse(std::string_view spec, const std::string& rule) {
  throw config::ScenarioError("--vary: " + std::string(spec) + ": " + rule);
}

std::string FormatNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.12g", value);
  return buffer;
}

}  // namespace

SweepAxis ParseVary(const std::vector<config::KeySpec>& schema, std::string_view spec) {
  const auto equals = spec.find('=');
  if (equals == std::string_view::npos) Refuse(spec, "must be key=start:stop:count[:log], e.g. tip.radius=\"10 nm:50 nm:5\"");
  SweepAxis axis;
  axis.key = common::Trim(spec.substr(0, equals), common::kWhitespaceAndQuotes);
  const auto found = std::find_if(schema.begin(), schema.end(), [&](const auto& s) { return s.key == axis.key; });
  if (found == schema.end()) {
    const std::string suggestion = config::SuggestKey(schema, axis.key);
    Refuse(spec, "unknown key" + (suggestion.empty() ? std::string() : " (did you mean " + suggestion + "?)"));
  }
  const config::KeySpec& key = *found;
  if (key.kind != config::ValueKind::kQuantity && key.kind != config::ValueKind::kInteger) {
    Refuse(spec, "only quantity and integer keys can be varied");
  }
  std::vector<std::string> parts;
  for (const std::string_view part : common::SplitFields(spec.substr(equals + 1), ':')) {
    parts.emplace_back(common::Trim(part, common::kWhitespaceAndQuotes));
  }
  const bool log_spacing = parts.size() == 4 && parts[3] == "log";
  if (!(parts.size() == 3 || log_spacing)) Refuse(spec, "must be key=start:stop:count or key=start:stop:count:log");
  const auto parse = [&](const std::string& text) {
    if (key.kind == config::ValueKind::kInteger) {
      const std::optional<long> value = common::ParseInteger(text);
      if (!value) Refuse(spec, "\"" + text + "\" must be an integer");
      return static_cast<double>(*value);
    }
    common::Quantity quantity;
    try {
      quantity = common::ParseQuantity(text);
    } catch (const common::QuantityError& error) {
      Refuse(spec, error.what());
    }
    const std::string mismatch = common::DimensionMismatch(quantity, key.dimension);
    if (!mismatch.empty()) Refuse(spec, "\"" + text + "\" " + mismatch);
    return quantity.value;
  };
  const double start = parse(parts[0]);
  const double stop = parse(parts[1]);
  const long count = common::ParseInteger(parts[2]).value_or(0);
  if (count < 1 || count > 100000) Refuse(spec, "count \"" + parts[2] + "\" must be an integer in [1, 100000]");
  if (log_spacing && !(start * stop > 0)) Refuse(spec, "log spacing needs start and stop of the same sign, non-zero");

  // docs/run.md: a dimensionless or integer key's column ends in `_1`, so no column repeats a key's bare name.
  const std::string suffix =
      key.kind == config::ValueKind::kInteger ? "" : common::UnitSuffix(common::SiUnitSymbol(key.dimension));
  axis.column = axis.key + (suffix.empty() ? "_1" : suffix);
  const std::string unit = key.kind == config::ValueKind::kQuantity ? common::SiUnitSymbol(key.dimension) : "";
  for (long i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    double value = log_spacing ? start * std::pow(stop / start, t) : start + (stop - start) * t;
    if (i == count - 1 && count > 1) value = stop;
    if (key.kind == config::ValueKind::kInteger) value = std::round(value);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    std::string text = buffer;
    if (!unit.empty()) text += " " + unit;
    axis.values.push_back(value);
    axis.texts.push_back(std::move(text));
  }
  return axis;
}

SweepResult RunSweep(const config::Scenario& scenario, const std::vector<SweepAxis>& axes,
                     const SweepOptions& options) {
  if (axes.empty()) throw config::ScenarioError("--vary: at least one key to vary is needed");
  std::size_t total = 1;
  for (const auto& axis : axes) total *= axis.values.size();
  if (total > 100000) throw config::ScenarioError("--vary: the sweep has " + std::to_string(total) + " points; at most 100000");

  // Every point's scenario, checked before anything runs.
  std::vector<config::Scenario> points;
  points.reserve(total);
  for (std::size_t index = 0; index < total; ++index) {
    config::Scenario point = scenario;
    std::size_t rest = index;
    for (std::size_t a = axes.size(); a-- > 0;) {
      const std::size_t i = rest % axes[a].values.size();
      rest /= axes[a].values.size();
      try {
        point.ApplySet(axes[a].key + "=" + axes[a].texts[i]);
      } catch (const config::ScenarioError& error) {
        throw config::ScenarioError(std::string("--vary: ") + error.what());
      }
    }
    ValidateExperiment(point);
    points.push_back(std::move(point));
  }

  std::error_code error;
  if (fs::exists(options.out_dir, error) && !fs::is_empty(options.out_dir, error) && !options.force) {
    throw common::IoError(options.out_dir + ": exists and is not empty; nothing was written (choose another --out, "
                                               "or --force to replace the sweep in it)");
  }
  fs::create_directories(options.out_dir, error);

  std::vector<RunResult> results(total);
  std::vector<std::string> run_errors(total);
  std::vector<char> started(total, 0);  // one byte per run: no shared words between threads
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::mutex progress_mutex;
  const auto worker = [&] {
    for (;;) {
      if (options.stop && options.stop->load()) return;
      const std::size_t index = next.fetch_add(1);
      if (index >= total) return;
      started[index] = 1;
      char name[32];
      std::snprintf(name, sizeof name, "run_%04zu", index);
      RunOptions run_options;
      run_options.out_dir = (fs::path(options.out_dir) / name).string();
      run_options.keep_log_rows = false;  // the results table reads the summaries; the rows stay in the files
      run_options.force = options.force;
      run_options.stop = options.stop;
      run_options.scenario_file = options.scenario_file;
      try {
        results[index] = RunExperiment(points[index], run_options);
        if (!results[index].ok) run_errors[index] = results[index].message;
      } catch (const std::exception& e) {
        run_errors[index] = e.what();
      }
      const std::size_t done = ++finished;
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(static_cast<double>(done) / static_cast<double>(total));
      }
    }
  };
  const int jobs = std::clamp(options.jobs, 1, 256);
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(total)); ++j) threads.emplace_back(worker);
  for (auto& thread : threads) thread.join();

  SweepResult sweep;
  for (const auto& axis : axes) sweep.columns.push_back(axis.column);
  std::vector<std::string> value_names;
  for (const auto& result : results) {
    if (!result.summary.empty()) {
      for (const auto& value : result.summary) value_names.push_back(value.name);
      break;
    }
  }
  sweep.columns.insert(sweep.columns.end(), value_names.begin(), value_names.end());
  sweep.columns.push_back("interrupted");
  sweep.columns.push_back("ok");

  std::string csv;
  for (std::size_t c = 0; c < sweep.columns.size(); ++c) csv += (c ? "," : "") + sweep.columns[c];
  csv += "\n";
  for (std::size_t index = 0; index < total; ++index) {
    const RunResult& result = results[index];
    if (!started[index]) {
      sweep.interrupted = true;
      continue;  // never started: not in the table
    }
    std::vector<std::optional<double>> row;
    std::size_t rest = index;
    std::vector<double> axis_values(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
      axis_values[a] = axes[a].values[rest % axes[a].values.size()];
      rest /= axes[a].values.size();
    }
    for (double v : axis_values) row.emplace_back(v);
    for (std::size_t v = 0; v < value_names.size(); ++v) {
      row.push_back(v < result.summary.size() ? result.summary[v].value : std::nullopt);
    }
    const bool ok = run_errors[index].empty() && result.ok;
    if (!ok) {
      ++sweep.failed;
      char name[32];
      std::snprintf(name, sizeof name, "run_%04zu", index);
      sweep.errors.push_back(std::string(name) + ": " + run_errors[index]);
    }
    if (result.interrupted) sweep.interrupted = true;
    row.emplace_back(result.interrupted ? 1.0 : 0.0);
    row.emplace_back(ok ? 1.0 : 0.0);
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) csv += ",";
      if (row[c]) csv += FormatNumber(*row[c]);
    }
    csv += "\n";
    sweep.rows.push_back(std::move(row));
  }
  WriteFileAtomically((fs::path(options.out_dir) / "sweep.csv").string(), csv);
  return sweep;
}

}  // namespace nanoteleop::runner
