// Generic CSV/TSV with a user column mapping, and the AFM Workshop CSV export (see readers.h).

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/quantity.h"
#include "common/text.h"
#include "identification/reader_common.h"
#include "identification/readers.h"

namespace nanoteleop::identification {
namespace {

using common::ParseDouble;
using common::SplitFields;
using common::Trim;
using reader_detail::StartsWith;
using reader_detail::ToLower;

namespace dims = common::dimensions;

// Orients heights so that they decrease over the approach (upward convention).
void OrientHeights(AfmCurve& curve, HeightDirection direction) {
  bool negate = direction == HeightDirection::kTowardSample;
  if (direction == HeightDirection::kAuto) {
    const AfmSegment* approach = curve.FindSegment(SegmentKind::kApproach);
    if (approach == nullptr && !curve.segments.empty()) approach = &curve.segments.front();
    if (approach != nullptr && approach->height_m().size() >= 2) {
      negate = approach->height_m().back() > approach->height_m().front();
    }
  }
  if (!negate) return;
  for (AfmSegment& segment : curve.segments) {
    for (double& v : segment.height_piezo_m) v = -v;
    for (double& v : segment.height_measured_m) v = -v;
  }
}

char DetectDelimiter(std::string_view header_line) {
  std::size_t tabs = 0;
  std::size_t commas = 0;
  std::size_t semicolons = 0;
  for (const char c : header_line) {
    tabs += c == '\t';
    commas += c == ',';
    semicolons += c == ';';
  }
  if (tabs >= commas && tabs >= semicolons && tabs > 0) return '\t';
  if (semicolons > commas) return ';';
  return ',';
}

SegmentKind KindFromLabel(std::string_view label, std::size_t ordinal) {
  const std::string lower = ToLower(Trim(label));
  if (lower == "false" || lower == "0" || lower == "approach" || lower == "extend") return SegmentKind::kApproach;
  if (lower == "true" || lower == "1" || lower == "retract") return SegmentKind::kRetract;
  if (lower == "pause" || lower == "dwell") return SegmentKind::kPause;
  return ordinal == 0 ? SegmentKind::kApproach : ordinal == 1 ? SegmentKind::kRetract : SegmentKind::kUnknown;
}

struct QuantitySpec {
  std::string_view name;
  common::Dimension dimension;
  std::string_view example;
};

constexpr QuantitySpec kQuantities[] = {
    {"time", dims::kTime, "\"ms\""},
    {"height", dims::kLength, "\"um\""},
    {"height (piezo)", dims::kLength, "\"um\""},
    {"height (measured)", dims::kLength, "\"um\""},
    {"deflection", dims::kLength, "\"nm\" or \"V\" with a sensitivity"},
    {"force", dims::kForce, "\"nN\""},
    {"segment", dims::kDimensionless, "\"\""},
};

}  // namespace

AfmCurve ParseGenericCsv(std::string_view text, const std::string& source_path, const ReaderOptions& options) {
  options.ValidateOrThrow();
  const std::string source = FileNameOf(source_path);
  const auto fail = [&](const std::string& message) { ThrowAfmDataError(source, message); };
  if (options.csv_columns.empty()) {
    reader_detail::ThrowGiveOption(source, "a generic CSV needs a column mapping, e.g. force=F[nN], height=Z[um]",
                                   kCsvColumnsOption);
  }
  const std::vector<std::string_view> lines = reader_detail::SplitLines(text);
  std::size_t header = 0;
  while (header < lines.size() && (Trim(lines[header]).empty() || lines[header].front() == '#')) ++header;
  if (header == lines.size()) fail("no header line with column names; the file is empty");
  const char delimiter = options.delimiter ? *options.delimiter : DetectDelimiter(lines[header]);
  std::vector<std::string> names;
  for (const std::string_view f : SplitFields(lines[header], delimiter)) {
    std::string_view name = Trim(f);
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
    names.emplace_back(name);
  }
  const auto describe_names = [&]() {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
    return list;
  };

  // Resolve the mapping.
  struct Mapped {
    std::size_t column = 0;
    double factor = 1.0;
    bool volts = false;
  };
  std::map<std::string, Mapped, std::less<>> mapped;
  for (const CsvColumn& spec : options.csv_columns) {
    const QuantitySpec* quantity = nullptr;
    for (const QuantitySpec& q : kQuantities) {
      if (q.name == spec.quantity) quantity = &q;
    }
    if (quantity == nullptr) {
      fail("unknown quantity '" + spec.quantity + "' in the CSV mapping; use time, height, height (piezo), "
           "height (measured), deflection, force or segment");
    }
    std::string key(quantity->name == "height" ? "height (piezo)" : quantity->name);
    if (mapped.count(key) != 0) fail("quantity '" + spec.quantity + "' is mapped twice in the CSV mapping");
    Mapped m;
    bool found = false;
    if (StartsWith(spec.column, "#")) {
      const std::optional<double> index = ParseDouble(spec.column.substr(1));
      if (index && *index >= 1 && *index <= static_cast<double>(names.size()) && *index == std::floor(*index)) {
        m.column = static_cast<std::size_t>(*index) - 1;
        found = true;
      }
    } else {
      for (std::size_t c = 0; c < names.size(); ++c) {
        if (names[c] == spec.column) {
          m.column = c;
          found = true;
          break;
        }
      }
    }
    if (!found) {
      fail("column '" + spec.column + "' (for " + spec.quantity + ") is not in the header; the columns are " +
           describe_names());
    }
    if (quantity->dimension.IsDimensionless()) {
      if (!Trim(spec.unit).empty()) {
        fail("quantity '" + spec.quantity + "' takes no unit, but the mapping gives \"" + spec.unit + "\"");
      }
    } else if (Trim(spec.unit).empty()) {
      m.factor = 1.0;  // SI
    } else {
      common::Quantity unit;
      try {
        unit = common::ParseQuantity("1 " + spec.unit);
      } catch (const common::QuantityError& error) {
        fail("unit \"" + spec.unit + "\" of column '" + spec.column + "': " + error.what());
      }
      if (key == "deflection" && unit.dimension == dims::kVoltage) {
        m.volts = true;
      } else if (const std::string why = common::DimensionMismatch(unit, quantity->dimension); !why.empty()) {
        fail("unit \"" + spec.unit + "\" of column '" + spec.column + "' (" + spec.quantity + ") " + why);
      }
      m.factor = unit.value;
    }
    mapped.emplace(std::move(key), m);
  }
  const auto get = [&](std::string_view key) -> const Mapped* {
    const auto it = mapped.find(key);
    return it == mapped.end() ? nullptr : &it->second;
  };
  const Mapped* force = get("force");
  const Mapped* deflection = get("deflection");
  const Mapped* piezo = get("height (piezo)");
  const Mapped* measured = get("height (measured)");
  const Mapped* time = get("time");
  const Mapped* segment = get("segment");
  if (force == nullptr && deflection == nullptr) fail("the CSV mapping has neither force nor deflection; map one");
  if (piezo == nullptr && measured == nullptr) fail("the CSV mapping has no height; map height or height (measured)");
  const std::optional<double> k = options.spring_constant_N_per_m;
  if (!k) reader_detail::ThrowGiveOption(source, "spring constant missing (a CSV carries none)", kSpringConstantOption);
  if (deflection != nullptr && deflection->volts && !options.sensitivity_m_per_V) {
    reader_detail::ThrowGiveOption(source, "deflection is in volts but no sensitivity is known", kSensitivityOption);
  }

  // Rows.
  const std::size_t width = names.size();
  std::vector<std::vector<double>> columns(width);
  std::vector<std::string> segment_labels;
  for (std::size_t l = header + 1; l < lines.size(); ++l) {
    const std::string_view line = lines[l];
    if (Trim(line).empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = SplitFields(line, delimiter);
    if (fields.size() != width) {
      fail("line " + std::to_string(l + 1) + " has " + std::to_string(fields.size()) + " fields but the header has " +
           std::to_string(width) + "; all rows must have the same number of fields");
    }
    for (const auto& [key, m] : mapped) {
      if (&m == segment) {
        segment_labels.emplace_back(Trim(fields[m.column]));
        continue;
      }
      const std::optional<double> v = ParseDouble(fields[m.column]);
      if (!v) {
        fail("line " + std::to_string(l + 1) + ", column '" + names[m.column] + "': '" +
             std::string(Trim(fields[m.column])) + "' is not a number");
      }
      columns[m.column].push_back(*v * m.factor);
    }
  }
  const std::size_t rows = force != nullptr ? columns[force->column].size() : columns[deflection->column].size();

  AfmCurve curve;
  curve.metadata.format = "csv";
  curve.metadata.source_file = source_path;
  curve.metadata.spring_constant_N_per_m = k;
  curve.metadata.spring_constant_from_user = true;
  curve.metadata.sensitivity_m_per_V = options.sensitivity_m_per_V;
  curve.metadata.sensitivity_from_user = options.sensitivity_m_per_V.has_value();

  // Segment ranges: runs of equal labels, or split at the turning point of the height.
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  std::vector<SegmentKind> kinds;
  if (segment != nullptr) {
    std::size_t begin = 0;
    while (begin < rows) {
      std::size_t end = begin + 1;
      while (end < rows && segment_labels[end] == segment_labels[begin]) ++end;
      kinds.push_back(KindFromLabel(segment_labels[begin], ranges.size()));
      ranges.emplace_back(begin, end);
      begin = end;
    }
  } else {
    const std::vector<double>& h = columns[(measured != nullptr ? measured : piezo)->column];
    std::size_t turn = 0;
    for (std::size_t i = 1; i < h.size(); ++i) {
      if (std::abs(h[i] - h.front()) > std::abs(h[turn] - h.front())) turn = i;
    }
    ranges.emplace_back(0, std::min(turn + 1, rows));
    kinds.push_back(SegmentKind::kApproach);
    if (turn + 1 < rows) {
      ranges.emplace_back(turn + 1, rows);
      kinds.push_back(SegmentKind::kRetract);
    }
  }
  for (std::size_t s = 0; s < ranges.size(); ++s) {
    const auto [begin, end] = ranges[s];
    AfmSegment out;
    out.kind = kinds[s];
    out.name = segment != nullptr ? segment_labels[begin] : std::string(SegmentKindName(kinds[s]));
    const auto slice = [&](const Mapped* m) {
      if (m == nullptr) return std::vector<double>{};
      return std::vector<double>(columns[m->column].begin() + static_cast<std::ptrdiff_t>(begin),
                                 columns[m->column].begin() + static_cast<std::ptrdiff_t>(end));
    };
    out.time_s = slice(time);
    out.height_piezo_m = slice(piezo);
    out.height_measured_m = slice(measured);
    if (deflection != nullptr) {
      out.deflection_m = slice(deflection);
      if (deflection->volts) {
        for (double& v : out.deflection_m) v *= *options.sensitivity_m_per_V;
      }
      if (force != nullptr) {
        out.force_N = slice(force);
      } else {
        out.force_N.resize(out.deflection_m.size());
        for (std::size_t i = 0; i < out.force_N.size(); ++i) out.force_N[i] = *k * out.deflection_m[i];
      }
    } else {
      out.force_N = slice(force);
      out.deflection_m.resize(out.force_N.size());
      for (std::size_t i = 0; i < out.force_N.size(); ++i) out.deflection_m[i] = out.force_N[i] / *k;
    }
    curve.segments.push_back(std::move(out));
  }
  OrientHeights(curve, options.csv_height_direction);
  ComputeTipPosition(curve);
  return reader_detail::FinishCurve(std::move(curve));
}

namespace {

// "15 January 2021" → "2021-01-15".
std::optional<std::string> IsoDate(std::string_view text) {
  static constexpr std::string_view kMonths[] = {"january", "february", "march",     "april",   "may",      "june",
                                                 "july",    "august",   "september", "october", "november", "december"};
  const std::vector<std::string_view> parts = SplitFields(Trim(text), ' ');
  if (parts.size() != 3) return std::nullopt;
  const std::optional<double> day = ParseDouble(parts[0]);
  const std::optional<double> year = ParseDouble(parts[2]);
  int month = 0;
  for (int m = 0; m < 12; ++m) {
    if (ToLower(parts[1]) == kMonths[m]) month = m + 1;
  }
  if (!day || !year || month == 0) return std::nullopt;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%04d-%02d-%02d", static_cast<int>(*year) % 10000, month,
                static_cast<int>(*day) % 100);
  return std::string(buffer);
}

}  // namespace

AfmCurve ParseAfmWorkshopCsv(std::string_view text, const std::string& source_path, const ReaderOptions& options) {
  options.ValidateOrThrow();
  const std::string source = FileNameOf(source_path);
  const auto fail = [&](const std::string& message) { ThrowAfmDataError(source, message); };
  const std::vector<std::string_view> lines = reader_detail::SplitLines(text);
  std::map<std::string, std::string, std::less<>> header;
  std::size_t column_line = lines.size();
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (lines[l].find("Z-Sense") != std::string_view::npos) {
      column_line = l;
      break;
    }
    const std::size_t colon = lines[l].find(':');
    if (colon != std::string_view::npos) {
      header.emplace(std::string(Trim(lines[l].substr(0, colon))), std::string(Trim(lines[l].substr(colon + 1))));
    }
  }
  if (column_line == lines.size()) fail("no column line with 'Z-Sense'; not an AFM Workshop force-distance CSV");
  const auto value_of = [&](std::string_view key) -> std::optional<std::string> {
    const auto it = header.find(key);
    if (it == header.end() || it->second.empty()) return std::nullopt;
    return it->second;
  };

  AfmCurve curve;
  AfmMetadata& meta = curve.metadata;
  meta.format = "afm-workshop-csv";
  meta.source_file = source_path;
  meta.software = "AFM Workshop";
  meta.software_version = value_of("Software Version");
  meta.date = value_of("Date") ? IsoDate(*value_of("Date")) : std::nullopt;
  meta.time = value_of("Time");
  meta.imaging_mode = "force-distance";
  if (const auto trigger = value_of("T-B Reverse Trigger Value, mV")) {
    if (const auto v = ParseDouble(*trigger)) {
      meta.setpoint = *v * 1e-3;
      meta.setpoint_unit = "V";
    }
  }
  const auto number = [&](std::string_view key) -> std::optional<double> {
    const auto t = value_of(key);
    return t ? ParseDouble(*t) : std::nullopt;
  };
  const std::optional<double> force_constant = number("Force Constant, nN/nm");  // = N/m
  const std::optional<double> gain = number("Light Lever Gain, mV/nm");          // 1 mV/nm = 1e6 V/m
  // The software writes 1.000000 for both when neither was calibrated: that pair means "missing".
  const bool defaults = force_constant && gain && *force_constant == 1.0 && *gain == 1.0;
  std::optional<double> k = options.spring_constant_N_per_m;
  if (!k && force_constant && !defaults && *force_constant > 0.0) k = *force_constant;
  std::optional<double> sensitivity = options.sensitivity_m_per_V;
  if (!sensitivity && gain && !defaults && *gain > 0.0) sensitivity = 1e-6 / *gain;
  if (!k) {
    reader_detail::ThrowGiveOption(source,
                                   defaults ? "spring constant missing from the file (its 'Force Constant, nN/nm: "
                                              "1.000000' is the software's uncalibrated default)"
                                            : "spring constant missing from the file (no positive 'Force Constant, "
                                              "nN/nm')",
                                   kSpringConstantOption);
  }
  if (!sensitivity) {
    reader_detail::ThrowGiveOption(source,
                                   defaults ? "deflection sensitivity missing from the file (its 'Light Lever Gain, "
                                              "mV/nm: 1.000000' is the software's uncalibrated default)"
                                            : "deflection sensitivity missing from the file (no positive 'Light "
                                              "Lever Gain, mV/nm')",
                                   kSensitivityOption);
  }
  meta.spring_constant_N_per_m = k;
  meta.sensitivity_m_per_V = sensitivity;
  meta.spring_constant_from_user = options.spring_constant_N_per_m.has_value();
  meta.sensitivity_from_user = options.sensitivity_m_per_V.has_value();

  const std::vector<std::string_view> names = SplitFields(lines[column_line], ',');
  struct Pair {
    std::optional<std::size_t> z, tb;
  };
  Pair extend, retract;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string_view n = Trim(names[c]);
    if (n == "Extend Z-Sense(nm)") extend.z = c;
    if (n == "Extend T-B(V)") extend.tb = c;
    if (n == "Retract Z-Sense(nm)") retract.z = c;
    if (n == "Retract T-B(V)") retract.tb = c;
  }
  if (!extend.z || !extend.tb) {
    fail("no 'Extend Z-Sense(nm)' and 'Extend T-B(V)' columns; the approach segment is missing");
  }
  std::vector<double> z[2], tb[2];
  for (std::size_t l = column_line + 1; l < lines.size(); ++l) {
    if (Trim(lines[l]).empty()) continue;
    const std::vector<std::string_view> fields = SplitFields(lines[l], ',');
    const Pair* pairs[2] = {&extend, &retract};
    for (int s = 0; s < 2; ++s) {
      const Pair& p = *pairs[s];
      if (!p.z || !p.tb || *p.z >= fields.size() || *p.tb >= fields.size()) continue;
      const std::string_view zf = Trim(fields[*p.z]);
      const std::string_view tf = Trim(fields[*p.tb]);
      if (zf.empty() && tf.empty()) continue;  // a shorter segment ends
      const std::optional<double> zv = ParseDouble(zf);
      const std::optional<double> tv = ParseDouble(tf);
      if (!zv || !tv) {
        fail("line " + std::to_string(l + 1) + ": '" + std::string(zf) + "', '" + std::string(tf) +
             "' are not numbers");
      }
      z[s].push_back(-*zv * 1e-9);  // Z-Sense counts extension toward the sample: negate to upward
      tb[s].push_back(*tv);
    }
  }
  for (int s = 0; s < 2; ++s) {
    if (z[s].empty()) continue;
    AfmSegment segment;
    segment.kind = s == 0 ? SegmentKind::kApproach : SegmentKind::kRetract;
    segment.name = s == 0 ? "extend" : "retract";
    segment.height_measured_m = std::move(z[s]);
    segment.deflection_m.resize(tb[s].size());
    segment.force_N.resize(tb[s].size());
    for (std::size_t i = 0; i < tb[s].size(); ++i) {
      segment.deflection_m[i] = tb[s][i] * *sensitivity;
      segment.force_N[i] = *k * segment.deflection_m[i];
    }
    curve.segments.push_back(std::move(segment));
  }
  ComputeTipPosition(curve);
  return reader_detail::FinishCurve(std::move(curve));
}

}  // namespace nanoteleop::identification
