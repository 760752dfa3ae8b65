// Asylum Research force curves in Igor Pro binary wave files, version 5 (the layout below is as found in the
// files: a 64-byte BinHeader5, a 320-byte WaveHeader5, the wave data, then the optional blocks whose sizes the
// BinHeader lists, in this order: formula, note, extended data units, 4 × extended dimension units,
// 4 × dimension labels, string indices, options).
//   BinHeader5: int16 version (= 5), int16 checksum, int32 wfmSize (= 320 + data bytes), int32 formulaSize,
//     int32 noteSize, int32 dataEUnitsSize, int32 dimEUnitsSize[4], int32 dimLabelsSize[4], int32 sIndicesSize,
//     int32 optionsSize1, int32 optionsSize2. The int16 sum over BinHeader5 + WaveHeader5 is 0 (mod 2^16).
//   WaveHeader5 offsets: 12 int32 npnts; 16 int16 type (2 = float32, 4 = float64, 8/16/32 = int8/16/32,
//     |0x40 = unsigned, |1 = complex); 28 char[32] name; 68 int32 nDim[4]; 84 double sfA[4]; 116 double sfB[4];
//     148 char[4] data units.
//   Dimension labels: 32-byte NUL-padded names, nDim[d] + 1 per dimension (the first names the dimension itself).
// Byte order: the version field reads 5 in the file's order.
// Data are column-major: column c (one channel) is samples [c·nDim[0], (c+1)·nDim[0]).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/text.h"
#include "identification/binary_io.h"
#include "identification/reader_common.h"
#include "identification/readers.h"

namespace nanoteleop::identification {
namespace {

using common::ParseDouble;
using common::SplitFields;
using common::Trim;
using reader_detail::FormatNumber;
using reader_detail::ToLower;

constexpr std::size_t kBinHeaderSize = 64;
constexpr std::size_t kWaveHeaderSize = 320;

std::string CString(std::string_view bytes) {
  const std::size_t end = bytes.find('\0');
  return std::string(bytes.substr(0, end));
}

// "6:18:49 PM" → "18:18:49"; "18:18:49" unchanged.
std::optional<std::string> NormaliseTime(std::string_view text) {
  text = Trim(text);
  bool pm = false;
  bool am = false;
  if (text.size() > 3 && (text.substr(text.size() - 2) == "PM" || text.substr(text.size() - 2) == "pm")) pm = true;
  if (text.size() > 3 && (text.substr(text.size() - 2) == "AM" || text.substr(text.size() - 2) == "am")) am = true;
  if (pm || am) text = Trim(text.substr(0, text.size() - 2));
  const std::vector<std::string_view> parts = SplitFields(text, ':');
  if (parts.size() < 2 || parts.size() > 3) return std::nullopt;
  int values[3] = {0, 0, 0};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::optional<double> v = ParseDouble(parts[i]);
    if (!v || *v < 0 || *v != std::floor(*v)) return std::nullopt;
    values[i] = static_cast<int>(*v);
  }
  if (pm && values[0] < 12) values[0] += 12;
  if (am && values[0] == 12) values[0] = 0;
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "%02d:%02d:%02d", values[0] % 100, values[1] % 100, values[2] % 100);
  return std::string(buffer);
}

}  // namespace

AfmCurve ParseIgorIbw(std::string_view bytes, const std::string& source_path, const ReaderOptions& options) {
  options.ValidateOrThrow();
  const std::string source = FileNameOf(source_path);
  const auto fail = [&](const std::string& message) { ThrowAfmDataError(source, message); };
  if (bytes.size() < kBinHeaderSize + kWaveHeaderSize) {
    fail("only " + std::to_string(bytes.size()) + " bytes; an Igor binary wave needs at least " +
         std::to_string(kBinHeaderSize + kWaveHeaderSize));
  }
  const auto* raw = reinterpret_cast<const unsigned char*>(bytes.data());
  ByteOrder order = ByteOrder::kLittle;
  if (LoadValue<std::int16_t>(raw, ByteOrder::kLittle) != 5) {
    if (LoadValue<std::int16_t>(raw, ByteOrder::kBig) != 5) {
      fail("Igor binary wave version " + std::to_string(LoadValue<std::int16_t>(raw, ByteOrder::kLittle)) +
           " is not supported; save the wave as version 5 (Igor Pro 5 or later)");
    }
    order = ByteOrder::kBig;
  }
  std::uint16_t checksum = 0;
  for (std::size_t i = 0; i < kBinHeaderSize + kWaveHeaderSize; i += 2) {
    checksum = static_cast<std::uint16_t>(checksum + LoadValue<std::uint16_t>(raw + i, order));
  }
  if (checksum != 0) fail("header checksum mismatch; the file is corrupt or truncated");

  ByteReader header(bytes, order);
  header.Skip(4);
  const auto wfm_size = header.Read<std::int32_t>();
  const auto formula_size = header.Read<std::int32_t>();
  const auto note_size = header.Read<std::int32_t>();
  const auto data_eunits_size = header.Read<std::int32_t>();
  std::int32_t dim_eunits_size[4];
  std::int32_t dim_labels_size[4];
  for (std::int32_t& v : dim_eunits_size) v = header.Read<std::int32_t>();
  for (std::int32_t& v : dim_labels_size) v = header.Read<std::int32_t>();

  const std::string_view wave = bytes.substr(kBinHeaderSize, kWaveHeaderSize);
  const auto* w = reinterpret_cast<const unsigned char*>(wave.data());
  const auto npnts = LoadValue<std::int32_t>(w + 12, order);
  const auto type = LoadValue<std::int16_t>(w + 16, order);
  std::int32_t dims[4];
  for (int d = 0; d < 4; ++d) dims[d] = LoadValue<std::int32_t>(w + 68 + 4 * d, order);
  const double x_step = LoadValue<double>(w + 84, order);
  const double x_start = LoadValue<double>(w + 116, order);
  const std::string data_units = CString(wave.substr(148, 4));

  std::size_t element = 0;
  switch (type) {
    case 2: element = 4; break;
    case 4: element = 8; break;
    default:
      fail("wave data type " + std::to_string(type) + " is not supported; force curves are float32 or float64");
  }
  if (npnts <= 0 || dims[0] <= 0) fail("the wave is empty");
  const std::int64_t rows = dims[0];
  const std::int64_t columns = dims[1] > 0 ? dims[1] : 1;
  if (dims[2] > 1 || dims[3] > 1) fail("the wave has more than 2 dimensions; expected one column per channel");
  if (rows * columns != npnts) {
    fail("wave header says " + std::to_string(npnts) + " points but the dimensions are " + std::to_string(rows) +
         " x " + std::to_string(columns) + "; the file is inconsistent");
  }
  const std::size_t data_bytes = static_cast<std::size_t>(npnts) * element;
  if (static_cast<std::size_t>(wfm_size) != kWaveHeaderSize + data_bytes) {
    fail("wave size " + std::to_string(wfm_size) + " does not match " + std::to_string(npnts) +
         " points; the file is inconsistent");
  }
  std::size_t offset = kBinHeaderSize + kWaveHeaderSize;
  if (offset + data_bytes > bytes.size()) fail("the wave data are truncated");
  const unsigned char* data = raw + offset;
  offset += data_bytes;
  const auto take = [&](std::int32_t size, const char* what) {
    if (size < 0 || offset + static_cast<std::size_t>(size) > bytes.size()) {
      fail(std::string("the ") + what + " block is truncated");
    }
    const std::string_view block = bytes.substr(offset, static_cast<std::size_t>(size));
    offset += static_cast<std::size_t>(size);
    return block;
  };
  take(formula_size, "formula");
  const std::string_view note = take(note_size, "note");
  take(data_eunits_size, "data units");
  for (const std::int32_t size : dim_eunits_size) take(size, "dimension units");
  std::string_view labels[4];
  for (int d = 0; d < 4; ++d) labels[d] = take(dim_labels_size[d], "dimension labels");

  // Note: "Key: value" lines separated by CR (Igor), LF or CRLF.
  std::vector<std::pair<std::string_view, std::string_view>> meta_note;  // views into `bytes`, file order
  meta_note.reserve(1024);
  {
    std::size_t start = 0;
    while (start < note.size()) {
      std::size_t end = start;
      while (end < note.size() && note[end] != '\r' && note[end] != '\n') ++end;
      const std::string_view line = note.substr(start, end - start);
      const std::size_t colon = line.find(':');
      if (colon != std::string_view::npos) {
        meta_note.emplace_back(Trim(line.substr(0, colon)), Trim(line.substr(colon + 1)));
      }
      start = end + 1;
    }
  }
  const auto note_text = [&](std::string_view key) -> std::optional<std::string> {
    for (const auto& [k, v] : meta_note) {
      if (k == key) return v.empty() ? std::nullopt : std::optional<std::string>(std::string(v));
    }
    return std::nullopt;
  };
  const auto note_number = [&](std::string_view key) -> std::optional<double> {
    const auto text = note_text(key);
    return text ? ParseDouble(*text) : std::nullopt;
  };

  // Column names from the labels of dimension 1 (label 0 names the dimension itself).
  std::vector<std::string> names(static_cast<std::size_t>(columns));
  if (!labels[1].empty()) {
    if (labels[1].size() != 32 * static_cast<std::size_t>(columns + 1)) {
      fail("column labels block has " + std::to_string(labels[1].size()) + " bytes, expected " +
           std::to_string(32 * (columns + 1)) + "; the file is inconsistent");
    }
    for (std::int64_t c = 0; c < columns; ++c) {
      names[static_cast<std::size_t>(c)] = CString(labels[1].substr(32 * static_cast<std::size_t>(c + 1), 32));
    }
  }
  const auto column = [&](std::string_view name) -> std::optional<std::vector<double>> {
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (names[c] != name) continue;
      std::vector<double> values(static_cast<std::size_t>(rows));
      const unsigned char* p = data + c * static_cast<std::size_t>(rows) * element;
      if (element == 4) {
        LoadValuesAsDouble<float>(p, values.size(), order, values.data());
      } else {
        LoadValuesAsDouble<double>(p, values.size(), order, values.data());
      }
      return values;
    }
    return std::nullopt;
  };

  AfmCurve curve;
  AfmMetadata& meta = curve.metadata;
  meta.format = "igor-ibw";
  meta.source_file = source_path;
  meta.software = "Asylum Research";
  meta.software_version = note_text("Version");
  meta.instrument = note_text("MicroscopeModel");
  meta.imaging_mode = "force-distance";
  if (const auto mode = note_text("ImagingMode")) meta.feedback_mode = ToLower(*mode);
  meta.date = note_text("Date");
  if (const auto time = note_text("Time")) meta.time = NormaliseTime(*time);
  if (const auto trigger = note_number("TriggerPoint")) {
    meta.setpoint = *trigger;
    const auto channel = note_text("TriggerChannel");
    meta.setpoint_unit = !channel ? "" : *channel == "Force" ? "N" : *channel == "Deflection" ? "m" : "";
  }

  // Calibration.
  const std::optional<double> file_k = note_number("SpringConstant");
  const std::optional<double> file_invols = note_number("InvOLS");
  double k = 0.0;
  if (options.spring_constant_N_per_m) {
    k = *options.spring_constant_N_per_m;
  } else if (file_k && *file_k > 0.0 && std::isfinite(*file_k)) {
    k = *file_k;
  } else {
    reader_detail::ThrowGiveOption(source,
                                   file_k ? "spring constant in the note (SpringConstant: " + FormatNumber(*file_k) +
                                                ") is not positive"
                                          : "spring constant missing from the file (no SpringConstant in the wave "
                                            "note)",
                                   kSpringConstantOption);
  }
  std::vector<double> deflection;
  if (auto defl = column("Defl")) {
    deflection = std::move(*defl);
    if (options.sensitivity_m_per_V) {
      if (!file_invols || !(*file_invols > 0.0)) {
        ThrowAfmDataError(source, OptionMessage()
                                      .Text("cannot apply ")
                                      .Field(kSensitivityOption)
                                      .Text(": the note has no positive InvOLS to undo in the Defl column"));
      }
      const double scale = *options.sensitivity_m_per_V / *file_invols;
      for (double& v : deflection) v *= scale;
    }
  } else if (auto volts = column("DeflV")) {
    const std::optional<double> s = options.sensitivity_m_per_V ? options.sensitivity_m_per_V : file_invols;
    if (!s || !(*s > 0.0)) {
      reader_detail::ThrowGiveOption(source, "deflection sensitivity missing from the file (no InvOLS in the note)",
                                     kSensitivityOption);
    }
    deflection = std::move(*volts);
    for (double& v : deflection) v *= *s;
  } else {
    fail("no deflection column (Defl or DeflV) among the wave's columns; the curve cannot be read");
  }
  meta.spring_constant_N_per_m = k;
  meta.sensitivity_m_per_V = options.sensitivity_m_per_V ? options.sensitivity_m_per_V : file_invols;
  meta.spring_constant_from_user = options.spring_constant_N_per_m.has_value();
  meta.sensitivity_from_user = options.sensitivity_m_per_V.has_value();

  // Heights: Asylum counts extension toward the sample; negate to the upward convention.
  std::vector<double> piezo;
  std::vector<double> measured;
  if (auto raw_z = column("Raw")) piezo = std::move(*raw_z);
  if (auto sensor = column("ZSnsr")) measured = std::move(*sensor);
  if (piezo.empty() && measured.empty()) {
    fail("no height column (Raw or ZSnsr) among the wave's columns; the curve cannot be read");
  }
  if (data_units != "m" && !data_units.empty()) {
    fail("wave data unit is '" + data_units + "', expected 'm' for Raw/ZSnsr/Defl columns");
  }
  for (double& v : piezo) v = -v;
  for (double& v : measured) v = -v;

  // Segments from "Indexes: 0,5057,10096" (last index of each segment) and "Direction: NaN,1,-1,".
  std::vector<std::size_t> ends;
  std::vector<double> directions;
  if (const auto indexes = note_text("Indexes")) {
    for (const std::string_view field : SplitFields(*indexes, ',')) {
      if (Trim(field).empty()) continue;
      const std::optional<double> v = ParseDouble(field);
      if (!v || *v < 0 || *v >= static_cast<double>(rows)) {
        fail("note 'Indexes: " + *indexes + "' has an index outside the " + std::to_string(rows) +
             " points; the file is inconsistent");
      }
      ends.push_back(static_cast<std::size_t>(*v));
    }
  }
  if (const auto direction = note_text("Direction")) {
    for (const std::string_view field : SplitFields(*direction, ',')) {
      if (Trim(field).empty()) continue;
      const std::optional<double> v = ParseDouble(field);
      directions.push_back(v ? *v : std::nan(""));
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> ranges;  // [begin, end)
  std::vector<SegmentKind> kinds;
  if (ends.size() >= 2 && ends.back() == static_cast<std::size_t>(rows - 1)) {
    std::size_t begin = 0;
    for (std::size_t s = 1; s < ends.size(); ++s) {
      if (ends[s] < ends[s - 1]) fail("note 'Indexes' are not increasing; the file is inconsistent");
      const std::size_t end = ends[s] + 1;
      if (end <= begin) continue;
      ranges.emplace_back(begin, end);
      const double d = s < directions.size() ? directions[s] : std::nan("");
      kinds.push_back(d > 0 ? SegmentKind::kApproach : d < 0 ? SegmentKind::kRetract : SegmentKind::kPause);
      begin = end;
    }
  } else {
    // No usable segment table: split at the closest approach (maximum extension = minimum height).
    const std::vector<double>& h = measured.empty() ? piezo : measured;
    std::size_t turn = 0;
    for (std::size_t i = 1; i < h.size(); ++i) {
      if (h[i] < h[turn]) turn = i;
    }
    ranges.emplace_back(0, turn + 1);
    kinds.push_back(SegmentKind::kApproach);
    if (turn + 1 < h.size()) {
      ranges.emplace_back(turn + 1, h.size());
      kinds.push_back(SegmentKind::kRetract);
    }
  }
  for (std::size_t s = 0; s < ranges.size(); ++s) {
    const auto [begin, end] = ranges[s];
    AfmSegment segment;
    segment.kind = kinds[s];
    segment.name = std::string(SegmentKindName(kinds[s]));
    const auto slice = [&](const std::vector<double>& v) {
      return v.empty() ? std::vector<double>{}
                       : std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(begin),
                                             v.begin() + static_cast<std::ptrdiff_t>(end));
    };
    segment.height_piezo_m = slice(piezo);
    segment.height_measured_m = slice(measured);
    segment.deflection_m = slice(deflection);
    segment.force_N.resize(end - begin);
    for (std::size_t i = 0; i < segment.force_N.size(); ++i) segment.force_N[i] = k * segment.deflection_m[i];
    segment.time_s.resize(end - begin);
    for (std::size_t i = begin; i < end; ++i) segment.time_s[i - begin] = x_start + x_step * static_cast<double>(i);
    curve.segments.push_back(std::move(segment));
  }
  ComputeTipPosition(curve);
  return reader_detail::FinishCurve(std::move(curve));
}

}  // namespace nanoteleop::identification
