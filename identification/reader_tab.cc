// afmformats' tab-separated export (.tab). Layout as found in the files:
//   # afmformats <version>
//   # BEGIN METADATA
//   # { ...JSON object: "spring constant", "sensitivity", "imaging mode", "point count", ... }
//   # END METADATA
//   # <column names separated by tabs>
//   <rows of tab-separated values>; "segment" is False (approach) / True (retract)
// Values are SI in the afmformats convention (heights upward, force > 0 repulsive), which is ours.

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "common/text.h"
#include "identification/reader_common.h"
#include "identification/readers.h"

namespace nanoteleop::identification {
namespace {

using common::ParseDouble;
using common::SplitFields;
using common::Trim;
using reader_detail::FormatNumber;
using reader_detail::StartsWith;

constexpr std::string_view kKnownColumns[] = {"force",       "height (measured)", "height (piezo)", "segment",
                                              "time",        "tip position",      "index",          "deflection"};

// Matches a column-name token; "time-6.77e-10" (a row glued onto the name line) matches "time" and sets `glued`.
std::optional<std::string> MatchColumn(std::string_view token, bool& glued) {
  token = Trim(token);
  for (const std::string_view name : kKnownColumns) {
    if (token == name) return std::string(name);
    if (StartsWith(token, name) && ParseDouble(token.substr(name.size()))) {
      glued = true;
      return std::string(name);
    }
  }
  return std::nullopt;
}

}  // namespace

AfmCurve ParseAfmformatsTab(std::string_view text, const std::string& source_path, const ReaderOptions& options) {
  options.ValidateOrThrow();
  const std::string source = FileNameOf(source_path);
  const auto fail = [&](const std::string& message) { ThrowAfmDataError(source, message); };
  const std::vector<std::string_view> lines = reader_detail::SplitLines(text);

  std::string json;
  bool in_metadata = false;
  bool metadata_done = false;
  std::vector<std::string> columns;
  std::size_t first_row = lines.size();
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::string_view line = lines[l];
    if (line.empty() || line.front() != '#') {
      first_row = l;
      break;
    }
    std::string_view body = line.substr(1);
    if (!body.empty() && body.front() == ' ') body.remove_prefix(1);
    if (Trim(body) == "BEGIN METADATA") {
      in_metadata = true;
      continue;
    }
    if (Trim(body) == "END METADATA") {
      in_metadata = false;
      metadata_done = true;
      continue;
    }
    if (in_metadata) {
      json.append(body).push_back('\n');
      continue;
    }
    if (metadata_done && !Trim(body).empty()) {
      columns.clear();
      bool glued = false;
      for (const std::string_view token : SplitFields(body, '\t')) {
        const std::optional<std::string> name = MatchColumn(token, glued);
        columns.push_back(name ? *name : std::string(Trim(token)));
        if (glued) break;  // the rest of the line is a data row inside the comment; ignored with it
      }
    }
  }
  if (!metadata_done) fail("no '# BEGIN METADATA' ... '# END METADATA' block; not an afmformats .tab file");
  if (columns.empty()) fail("no column-name line after the metadata; the file is incomplete");

  std::map<std::string, std::string, std::less<>> meta_json;
  try {
    meta_json = reader_detail::ParseFlatJsonObject(json);
  } catch (const common::ValidationError& error) {
    fail(std::string("metadata JSON is malformed (") + error.what() + ")");
  }
  const auto text_of = [&](std::string_view key) -> std::optional<std::string> {
    const auto it = meta_json.find(key);
    if (it == meta_json.end() || it->second == "null" || it->second.empty()) return std::nullopt;
    return it->second;
  };
  const auto number_of = [&](std::string_view key) -> std::optional<double> {
    const auto t = text_of(key);
    if (!t) return std::nullopt;
    const auto v = ParseDouble(*t);
    if (!v) fail("metadata '" + std::string(key) + "' = '" + *t + "' is not a number");
    return v;
  };

  // Columns → indices.
  const auto index_of = [&](std::string_view name) -> std::optional<std::size_t> {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c] == name) return c;
    }
    return std::nullopt;
  };
  const auto force_col = index_of("force");
  const auto measured_col = index_of("height (measured)");
  const auto piezo_col = index_of("height (piezo)");
  const auto segment_col = index_of("segment");
  const auto time_col = index_of("time");
  if (!force_col) fail("no 'force' column; the file cannot be used");
  if (!measured_col && !piezo_col) fail("no 'height (piezo)' or 'height (measured)' column; the file cannot be used");

  // Rows.
  std::vector<std::vector<double>> values(columns.size());
  std::vector<int> segment_ids;
  for (std::size_t l = first_row; l < lines.size(); ++l) {
    const std::string_view line = lines[l];
    if (Trim(line).empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = SplitFields(line, '\t');
    if (fields.size() != columns.size()) {
      fail("line " + std::to_string(l + 1) + " has " + std::to_string(fields.size()) + " fields but there are " +
           std::to_string(columns.size()) + " columns; the file is inconsistent");
    }
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (segment_col && c == *segment_col) {
        const std::string_view f = Trim(fields[c]);
        if (f == "False" || f == "false" || f == "0") {
          segment_ids.push_back(0);
        } else if (f == "True" || f == "true" || f == "1") {
          segment_ids.push_back(1);
        } else {
          fail("line " + std::to_string(l + 1) + ": segment '" + std::string(f) + "' is not False/True");
        }
        continue;
      }
      const std::optional<double> v = ParseDouble(fields[c]);
      if (!v) {
        fail("line " + std::to_string(l + 1) + ", column '" + columns[c] + "': '" + std::string(Trim(fields[c])) +
             "' is not a number");
      }
      values[c].push_back(*v);
    }
  }
  const std::size_t rows = values[*force_col].size();
  if (const auto count = number_of("point count"); count && *count != static_cast<double>(rows)) {
    fail("metadata 'point count' is " + FormatNumber(*count) + " but the file has " + std::to_string(rows) +
         " rows; the file is inconsistent");
  }

  AfmCurve curve;
  AfmMetadata& meta = curve.metadata;
  meta.format = "afmformats-tab";
  meta.source_file = source_path;
  meta.instrument = text_of("instrument");
  meta.software = text_of("software");
  meta.software_version = text_of("software version");
  meta.imaging_mode = text_of("imaging mode");
  meta.feedback_mode = text_of("feedback mode");
  meta.date = text_of("date");
  meta.time = text_of("time");
  meta.setpoint = number_of("setpoint");
  const std::optional<double> file_k = number_of("spring constant");
  const std::optional<double> file_s = number_of("sensitivity");

  // Deflection from force / k_file; user values rescale.
  double k_file = 0.0;
  if (file_k && *file_k > 0.0) {
    k_file = *file_k;
  } else if (options.spring_constant_N_per_m) {
    k_file = *options.spring_constant_N_per_m;
  } else {
    reader_detail::ThrowGiveOption(source, "spring constant missing from the metadata (needed for deflection and tip "
                                   "position)", kSpringConstantOption);
  }
  const double k = options.spring_constant_N_per_m.value_or(k_file);
  double deflection_scale = 1.0;
  if (options.sensitivity_m_per_V) {
    if (!file_s || !(*file_s > 0.0)) {
      ThrowAfmDataError(source, OptionMessage()
                                    .Text("cannot apply ")
                                    .Field(kSensitivityOption)
                                    .Text(": the metadata has no positive 'sensitivity' to undo"));
    }
    deflection_scale = *options.sensitivity_m_per_V / *file_s;
  }
  meta.spring_constant_N_per_m = k;
  meta.sensitivity_m_per_V = options.sensitivity_m_per_V ? options.sensitivity_m_per_V : file_s;
  meta.spring_constant_from_user = options.spring_constant_N_per_m.has_value();
  meta.sensitivity_from_user = options.sensitivity_m_per_V.has_value();

  // Segments: consecutive runs of the segment column (or one approach segment without it).
  std::size_t begin = 0;
  while (begin < rows) {
    std::size_t end = rows;
    int id = 0;
    if (segment_col) {
      id = segment_ids[begin];
      end = begin + 1;
      while (end < rows && segment_ids[end] == id) ++end;
    }
    AfmSegment segment;
    segment.kind = id == 0 ? SegmentKind::kApproach : SegmentKind::kRetract;
    segment.name = std::string(SegmentKindName(segment.kind));
    const auto slice = [&](std::optional<std::size_t> c) {
      if (!c) return std::vector<double>{};
      return std::vector<double>(values[*c].begin() + static_cast<std::ptrdiff_t>(begin),
                                 values[*c].begin() + static_cast<std::ptrdiff_t>(end));
    };
    segment.force_N = slice(force_col);
    segment.height_measured_m = slice(measured_col);
    segment.height_piezo_m = slice(piezo_col);
    segment.time_s = slice(time_col);
    segment.deflection_m.resize(segment.force_N.size());
    for (std::size_t i = 0; i < segment.force_N.size(); ++i) {
      segment.deflection_m[i] = segment.force_N[i] / k_file * deflection_scale;
      if (options.spring_constant_N_per_m || options.sensitivity_m_per_V) {
        segment.force_N[i] = k * segment.deflection_m[i];
      }
    }
    curve.segments.push_back(std::move(segment));
    begin = end;
  }
  ComputeTipPosition(curve);
  return reader_detail::FinishCurve(std::move(curve));
}

}  // namespace nanoteleop::identification
