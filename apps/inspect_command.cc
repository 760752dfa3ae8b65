// `nanoteleop inspect FILE...`: what the AFM readers found in each file (identification/readers.h ReadAfmFile),
// so a user can check a file before fitting it (docs/identify.md "Inspecting a file"). The names of the JSON
// output (index, grid_index_x, grid_index_y, position_x_m, position_y_m, spring_constant_N_per_m,
// sensitivity_m_per_V, force_N, height_measured_m, height_piezo_m, time_s, segment) are a contract.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "apps/commands.h"
#include "common/quantity.h"
#include "common/validation.h"
#include "identification/readers.h"

namespace nanoteleop::apps {
namespace {

namespace id = identification;

template <typename T>
nlohmann::json OrNull(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

std::string Text(const std::optional<std::string>& value) { return value.value_or("-"); }

std::string Quantity(const std::optional<double>& value, const char* unit) {
  return value ? common::FormatQuantity(*value, unit) : "-";
}

std::string Count(const std::optional<std::size_t>& value) { return value ? std::to_string(*value) : "-"; }

// The option a reader refusal asks for, by its flag here.
std::string FlagOf(const std::string& field) {
  if (field == id::kSpringConstantOption) return "--spring-constant";
  if (field == id::kSensitivityOption) return "--sensitivity";
  return field;
}

nlohmann::json CurveJson(const id::AfmCurve& curve) {
  const id::AfmMetadata& m = curve.metadata;
  nlohmann::json j;
  j["index"] = m.index;
  j["grid_index_x"] = OrNull(m.grid_index_x);
  j["grid_index_y"] = OrNull(m.grid_index_y);
  j["position_x_m"] = OrNull(m.position_x_m);
  j["position_y_m"] = OrNull(m.position_y_m);
  j["curve_id"] = m.curve_id;
  j["segments"] = nlohmann::json::array();
  for (const id::AfmSegment& segment : curve.segments) {
    j["segments"].push_back(
        {{"kind", id::SegmentKindName(segment.kind)}, {"name", segment.name}, {"points", segment.size()}});
  }
  j["metadata"] = {{"spring_constant_N_per_m", OrNull(m.spring_constant_N_per_m)},
                   {"spring_constant_from_user", m.spring_constant_from_user},
                   {"sensitivity_m_per_V", OrNull(m.sensitivity_m_per_V)},
                   {"sensitivity_from_user", m.sensitivity_from_user},
                   {"instrument", OrNull(m.instrument)},
                   {"software", OrNull(m.software)},
                   {"software_version", OrNull(m.software_version)},
                   {"date", OrNull(m.date)},
                   {"time", OrNull(m.time)},
                   {"imaging_mode", OrNull(m.imaging_mode)},
                   {"duration_s", OrNull(m.duration_s)}};
  j["warnings"] = m.warnings;
  // Columns over the concatenated segments (the afmformats indexing); a channel a segment lacks is null there.
  nlohmann::json columns;
  const auto column = [&](const char* name, id::AfmChannel channel) {
    nlohmann::json values = nlohmann::json::array();
    for (const id::AfmSegment& segment : curve.segments) {
      const std::vector<double>& data = segment.Channel(channel);
      for (std::size_t i = 0; i < segment.size(); ++i) {
        values.push_back(data.empty() ? nlohmann::json(nullptr) : nlohmann::json(data[i]));
      }
    }
    columns[name] = std::move(values);
  };
  column("force_N", id::AfmChannel::kForce);
  column("height_measured_m", id::AfmChannel::kHeightMeasured);
  column("height_piezo_m", id::AfmChannel::kHeightPiezo);
  column("time_s", id::AfmChannel::kTime);
  nlohmann::json segment_of_point = nlohmann::json::array();
  for (std::size_t s = 0; s < curve.segments.size(); ++s) {
    for (std::size_t i = 0; i < curve.segments[s].size(); ++i) segment_of_point.push_back(s);
  }
  columns["segment"] = std::move(segment_of_point);
  j["columns"] = std::move(columns);
  return j;
}

void PrintFile(const id::AfmFile& file) {
  std::cout << file.source_file << ": " << file.format << ", " << file.curves.size()
            << (file.curves.size() == 1 ? " curve\n" : " curves\n");
  const id::AfmMetadata& first = file.curves.front().metadata;
  std::cout << "  instrument " << Text(first.instrument) << ", software " << Text(first.software) << " "
            << Text(first.software_version) << ", imaging mode " << Text(first.imaging_mode) << "\n";
  if (first.grid) {
    const id::AfmGrid& g = *first.grid;
    std::cout << "  grid " << g.shape_x << " x " << g.shape_y << " pixels, "
              << common::FormatQuantity(g.size_x_m, "m") << " x " << common::FormatQuantity(g.size_y_m, "m")
              << ", centre (" << common::FormatQuantity(g.center_x_m, "m") << ", "
              << common::FormatQuantity(g.center_y_m, "m") << ")\n";
  }
  char line[512];
  std::snprintf(line, sizeof line, "  %-5s %-6s %-6s %-14s %-14s %-12s %-14s %-10s %-8s %s\n", "index", "grid_x",
                "grid_y", "position_x", "position_y", "k", "sensitivity", "date", "time", "segments (points)");
  std::cout << line;
  for (const id::AfmCurve& curve : file.curves) {
    const id::AfmMetadata& m = curve.metadata;
    std::string segments;
    for (const id::AfmSegment& segment : curve.segments) {
      segments += (segments.empty() ? "" : ", ") + std::string(id::SegmentKindName(segment.kind)) + " " +
                  std::to_string(segment.size());
    }
    std::snprintf(line, sizeof line, "  %-5zu %-6s %-6s %-14s %-14s %-12s %-14s %-10s %-8s %s\n", m.index,
                  Count(m.grid_index_x).c_str(), Count(m.grid_index_y).c_str(),
                  Quantity(m.position_x_m, "m").c_str(), Quantity(m.position_y_m, "m").c_str(),
                  Quantity(m.spring_constant_N_per_m, "N/m").c_str(), Quantity(m.sensitivity_m_per_V, "m/V").c_str(),
                  Text(m.date).c_str(), Text(m.time).c_str(), segments.c_str());
    std::cout << line;
    for (const std::string& warning : m.warnings) std::cout << "  warning: curve " << m.index << ": " << warning << "\n";
  }
}

}  // namespace

CLI::App* AddInspectCommand(CLI::App& app, InspectOptions& options) {
  CLI::App* command = app.add_subcommand(
      "inspect", "Show what the AFM readers find in force-curve files: per curve its index, grid index and "
                 "position (force and QI maps), segments with point counts and metadata; with --json also the "
                 "full columns in SI units.");
  command->add_option("files", options.files, "AFM files (JPK, Asylum .ibw, afmformats .tab, AFM Workshop CSV).")
      ->required();
  command->add_flag("--json", options.json,
                    "Print one JSON object {\"files\": [...]} with every curve's columns (force_N, "
                    "height_measured_m, height_piezo_m, time_s, segment).");
  command->add_option("--spring-constant", options.spring_constant,
                      "Cantilever spring constant, e.g. \"0.2 N/m\" (replaces the file's).");
  command->add_option("--sensitivity", options.sensitivity,
                      "Deflection sensitivity (InvOLS), e.g. \"50 nm/V\" (replaces the file's).");
  SetExamples(command, {
                          "nanoteleop inspect tests/data/afm/fmt-jpk-fd_map2x2_extracted.jpk-force-map",
                          "nanoteleop inspect tests/data/afm/fmt-jpk-fd_2020.02.07-16.29.05.036.jpk-qi-data --json",
                          "nanoteleop inspect tests/data/afm/fmt-jpk-fd_single-modified_2023.jpk-force "
                          "--spring-constant \"0.1 N/m\""});
  return command;
}

int RunInspectCommand(const InspectOptions& options) {
  id::ReaderOptions reader;
  if (!options.spring_constant.empty()) {
    reader.spring_constant_N_per_m =
        common::ParseQuantityAs(options.spring_constant, common::dimensions::kStiffness, "--spring-constant");
  }
  if (!options.sensitivity.empty()) {
    reader.sensitivity_m_per_V = common::ParseQuantityAs(
        options.sensitivity, common::dimensions::kLength / common::dimensions::kVoltage, "--sensitivity");
  }
  nlohmann::json files = nlohmann::json::array();
  for (const std::string& path : options.files) {
    id::AfmFile file;
    try {
      file = id::ReadAfmFile(path, reader);
    } catch (const id::AfmDataError& error) {
      throw id::AfmDataError(error.message().Render(FlagOf));
    }
    if (!options.json) {
      PrintFile(file);
      continue;
    }
    nlohmann::json curves = nlohmann::json::array();
    for (const id::AfmCurve& curve : file.curves) curves.push_back(CurveJson(curve));
    files.push_back({{"file", file.source_file}, {"format", file.format}, {"curves", std::move(curves)}});
  }
  if (options.json) std::cout << nlohmann::json{{"files", std::move(files)}}.dump() << "\n";
  return 0;
}

}  // namespace nanoteleop::apps
