// nanoteleop replay: re-run DIR/scenario.resolved.yaml in memory and compare its run log with DIR/log.csv field by
// field, each replayed field as the RunLog formats it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "common/csv_table.h"
#include "common/error.h"
#include "common/validation.h"
#include "config/scenario_schema.h"
#include "runner/experiment_kinds.h"
#include "runner/runner.h"

namespace nanoteleop::runner {
namespace fs = std::filesystem;
namespace {

// The logged log.csv as lines of fields (common::SplitCsvRow), the header first.
std::vector<std::vector<std::string>> ReadLoggedRows(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::IoError(path.string() + ": cannot open");
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(common::SplitCsvRow(line, ','));
  return rows;
}

// A run is complete when its summary.json exists and does not say interrupted.
bool LoggedRunComplete(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return false;
  try {
    const nlohmann::json summary = nlohmann::json::parse(in);
    return !summary.value("interrupted", false);
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

// The teleoperation replay input: the logged operator drive force of every tick, when the log has it for every
// tick (logging.every = 1). Empty otherwise (the operator model is re-simulated from the script). A field that is
// not a finite number throws common::ValidationError naming the row and the column.
std::vector<std::array<double, 3>> ReadOperatorInput(const std::vector<std::vector<std::string>>& lines) {
  std::vector<std::array<double, 3>> drive;
  if (lines.empty()) return drive;
  const std::vector<std::string>& header = lines[0];
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int sequence = column("sequence");
  const int columns[3] = {column("operator_drive_force_x_N"), column("operator_drive_force_y_N"),
                          column("operator_drive_force_z_N")};
  if (sequence < 0 || columns[0] < 0 || columns[1] < 0 || columns[2] < 0) return drive;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string>& fields = lines[i];
    const int needed = std::max({sequence, columns[0], columns[1], columns[2]});
    if (static_cast<int>(fields.size()) <= needed) break;
    if (fields[static_cast<std::size_t>(sequence)] != std::to_string(i - 1)) return {};  // not every tick
    std::array<double, 3> force{};
    for (int axis = 0; axis < 3; ++axis) {
      const std::string& text = fields[static_cast<std::size_t>(columns[axis])];
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !std::isfinite(value)) {
        throw common::ValidationError("log.csv row " + std::to_string(i) + ": " + header[static_cast<std::size_t>(columns[axis])] +
                                 " (\"" + text + "\") must be a finite number: it is the replay input");
      }
      force[static_cast<std::size_t>(axis)] = value;
    }
    drive.push_back(force);
  }
  return drive;
}

}  // namespace

ReplayReport ReplayExperiment(const std::string& dir, const std::function<void(double)>& progress) {
  const fs::path base(dir);
  config::Scenario scenario(config::ScenarioSchema());
  scenario.LoadYamlFile((base / "scenario.resolved.yaml").string());
  const std::vector<std::vector<std::string>> logged = ReadLoggedRows(base / "log.csv");
  const bool complete = LoggedRunComplete(base);

  RunOptions options;
  options.progress = progress;
  // The kinds whose operator drives a session/ loop (their logs carry the per-tick operator input).
  const bool teleoperation = FindExperimentKind(scenario).replays_operator_input;
  if (teleoperation) options.replay_operator_drive_force = ReadOperatorInput(logged);
  const std::string input = !teleoperation ? "re-simulated from the scenario"
                            : options.replay_operator_drive_force.empty()
                                ? "re-simulated from the scenario's operator script (the log has no per-tick "
                                  "operator input)"
                                : "re-simulated from the logged operator input";
  const RunResult run = RunExperimentInMemory(scenario, options);
  const RunLog& replayed = run.log;

  ReplayReport report;
  const auto mismatch = [&](long row, std::string column, std::string was, std::string now) {
    report.match = false;
    report.first_mismatch_row = row;
    report.column = std::move(column);
    report.logged = std::move(was);
    report.replayed = std::move(now);
    report.input = input;
    report.message = "mismatch at row " + std::to_string(row) + ", column " + report.column + ": logged " +
                     report.logged + ", replayed " + report.replayed + " (" + input + ")";
    return report;
  };
  const std::size_t columns = replayed.columns().size();
  std::string field;
  const auto replayed_field = [&](std::size_t row, std::size_t column) -> const std::string& {
    field.clear();
    replayed.AppendField(field, column, row);
    return field;
  };
  if (logged.empty() || logged[0] != common::SplitCsvRow(replayed.Header(), ',')) {
    std::string header;
    for (std::size_t c = 0; !logged.empty() && c < logged[0].size(); ++c) header += (c ? "," : "") + logged[0][c];
    return mismatch(0, "header", logged.empty() ? "<missing>" : header, replayed.Header());
  }
  const std::size_t rows = std::min(logged.size() - 1, replayed.rows());
  for (std::size_t i = 0; i < rows; ++i) {
    const std::vector<std::string>& was = logged[i + 1];
    for (std::size_t c = 0; c < std::max(was.size(), columns); ++c) {
      if (c < was.size() && c < columns && was[c] == replayed_field(i, c)) continue;
      return mismatch(static_cast<long>(i + 1),
                      c < columns ? std::string(replayed.columns()[c].name) : std::to_string(c),
                      c < was.size() ? was[c] : "<missing>", c < columns ? replayed_field(i, c) : "<missing>");
    }
  }
  report.rows_compared = static_cast<long>(rows);
  if (logged.size() - 1 > replayed.rows()) {
    return mismatch(static_cast<long>(rows + 1), "sequence", logged[rows + 1][0], "<missing>");
  }
  if (complete && replayed.rows() > logged.size() - 1) {
    return mismatch(static_cast<long>(rows + 1), "sequence", "<missing>", replayed_field(rows, 0));
  }
  report.match = true;
  report.input = input;
  report.message = "replay matches: " + std::to_string(report.rows_compared) + " rows × " +
                   std::to_string(columns) + " columns identical, " + input +
                   (complete ? "" : " (the logged run was interrupted: its prefix was compared)");
  return report;
}

}  // namespace nanoteleop::runner
