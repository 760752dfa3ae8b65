// nanoteleop replay: re-run DIR/scenario.resolved.yaml and compare the new log with DIR/log.csv field by field.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/error.h"
#include "common/validation.h"
#include "config/scenario_schema.h"
#include "runner/experiment_kinds.h"
#include "runner/runner.h"

namespace nanoteleop::runner {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> ReadLines(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw common::IoError(path.string() + ": cannot open");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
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

struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "nanoteleop-replay-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw common::IoError("cannot create a temporary directory for the replay");
    path = pattern;
  }
  ~TempDir() {
    std::error_code error;
    fs::remove_all(path, error);
  }
};

// The teleoperation replay input: the logged operator drive force of every tick, when the log has it for every
// tick (logging.every = 1). Empty otherwise (the operator model is re-simulated from the script). A field that is
// not a finite number throws common::ValidationError naming the row and the column.
std::vector<std::array<double, 3>> ReadOperatorInput(const std::vector<std::string>& lines) {
  std::vector<std::array<double, 3>> drive;
  if (lines.empty()) return drive;
  const std::vector<std::string> header = Split(lines[0]);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int sequence = column("sequence");
  const int columns[3] = {column("operator_drive_force_x_N"), column("operator_drive_force_y_N"),
                          column("operator_drive_force_z_N")};
  if (sequence < 0 || columns[0] < 0 || columns[1] < 0 || columns[2] < 0) return drive;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = Split(lines[i]);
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
  const std::vector<std::string> logged = ReadLines(base / "log.csv");
  const bool complete = LoggedRunComplete(base);

  TempDir temp;
  RunOptions options;
  options.out_dir = (temp.path / "run").string();
  options.progress = progress;
  // The kinds whose operator drives a session/ loop (their logs carry the per-tick operator input).
  const bool teleoperation = FindExperimentKind(scenario).replays_operator_input;
  if (teleoperation) options.replay_operator_drive_force = ReadOperatorInput(logged);
  const std::string input = !teleoperation ? "re-simulated from the scenario"
                            : options.replay_operator_drive_force.empty()
                                ? "re-simulated from the scenario's operator script (the log has no per-tick "
                                  "operator input)"
                                : "re-simulated from the logged operator input";
  RunExperiment(scenario, options);
  const std::vector<std::string> replayed = ReadLines(temp.path / "run" / "log.csv");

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
  if (logged.empty() || replayed.empty() || logged[0] != replayed[0]) {
    return mismatch(0, "header", logged.empty() ? "<missing>" : logged[0], replayed.empty() ? "<missing>" : replayed[0]);
  }
  const std::vector<std::string> columns = Split(logged[0]);
  const std::size_t rows = std::min(logged.size(), replayed.size());
  for (std::size_t i = 1; i < rows; ++i) {
    if (logged[i] == replayed[i]) continue;
    const auto a = Split(logged[i]);
    const auto b = Split(replayed[i]);
    for (std::size_t c = 0; c < std::max(a.size(), b.size()); ++c) {
      const std::string was = c < a.size() ? a[c] : "<missing>";
      const std::string now = c < b.size() ? b[c] : "<missing>";
      if (was != now) return mismatch(static_cast<long>(i), c < columns.size() ? columns[c] : std::to_string(c), was, now);
    }
  }
  report.rows_compared = static_cast<long>(rows) - 1;
  if (logged.size() > replayed.size()) {
    return mismatch(static_cast<long>(rows), "sequence", Split(logged[rows])[0], "<missing>");
  }
  if (complete && replayed.size() > logged.size()) {
    return mismatch(static_cast<long>(rows), "sequence", "<missing>", Split(replayed[rows])[0]);
  }
  report.match = true;
  report.input = input;
  report.message = "replay matches: " + std::to_string(report.rows_compared) + " rows × " +
                   std::to_string(columns.size()) + " columns identical, " + input +
                   (complete ? "" : " (the logged run was interrupted: its prefix was compared)");
  return report;
}

}  // namespace nanoteleop::runner
