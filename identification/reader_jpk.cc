// JPK reader: .jpk-force (one curve), .jpk-qi-series (one QI curve), .jpk-force-map and .jpk-qi-data (one curve
// per map pixel under index/<n>/, every path below prefixed with it). Structure as found in the files (see
// readers.h for the summary):
//   header.properties                      type = force-scan-series / quantitative-imaging-series: <type>.*
//                                          (description.instrument, source-software, header.position.x, ...);
//                                          maps: type = force-scan-map / quantitative-imaging-map with
//                                          <type>.position-pattern.grid.*, each index/<n>/header.properties then
//                                          being the series header of pixel n
//   shared-data/header.properties          lcd-info.<i>.* channel descriptions shared by all segments (optional;
//                                          older files keep them per channel in the segment header)
//   segments/<n>/segment-header.properties force-segment-header.* (duration, num-points, time-stamp,
//                                          settings.style = extend/retract/pause, or force-segment-header-info.*
//                                          = <i> naming shared force-segment-header-info.<i>.*), channels.list,
//                                          channel.<name>.lcd-info.* = <i>, channel.<name>.data.file.name
//   segments/<n>/channels/<name>.dat       raw big-endian samples
// The lcd-info of a channel describes its data type (type = integer-data/short-data/float-data/double-data,
// encoder.type = signedinteger/unsignedinteger/signedshort/unsignedshort), the encoder scaling raw → base
// slot, and a conversion set whose members each name a base-calibration-slot and a linear
// offset/multiplier scaling; `defined=false` means the conversion is absent from the file.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/text.h"
#include "identification/binary_io.h"
#include "identification/reader_common.h"
#include "identification/readers.h"
#include "identification/zip_archive.h"

namespace nanoteleop::identification {
namespace {

using common::ParseDouble;
using common::SplitFields;
using common::Trim;
using reader_detail::FindProperty;
using reader_detail::FormatNumber;
using reader_detail::Properties;
using reader_detail::StartsWith;

// A property group: a Properties map plus a key prefix ("lcd-info.1." or "channel.vDeflection.").
struct Group {
  const Properties* properties = nullptr;
  std::string prefix;

  const std::string* Find(std::string_view key) const {
    return FindProperty(*properties, prefix + std::string(key));
  }
};

struct Linear {
  double multiplier = 1.0;
  double offset = 0.0;
};

class JpkReader {
 public:
  JpkReader(std::string_view bytes, const std::string& path, const ReaderOptions& options)
      : source_(FileNameOf(path)), path_(path), options_(options), zip_(bytes, source_) {}

  /// Every curve; with `single_curve_only` a map is refused before any curve is decoded.
  AfmFile Read(bool single_curve_only);

 private:
  [[noreturn]] void Fail(const std::string& message) const { ThrowAfmDataError(source_, context_ + message); }
  /// `<what>; give <option>` (a ReaderOptions member, kSpringConstantOption / kSensitivityOption).
  [[noreturn]] void FailGive(const std::string& what, std::string_view option) const {
    reader_detail::ThrowGiveOption(source_, context_ + what, option);
  }

  // Member `name` into buffer_; a missing member is refused naming the map pixel being read.
  const std::string& ReadMember(const std::string& name) const {
    if (!zip_.Contains(name)) Fail("the archive has no member '" + name + "'; the file is incomplete");
    zip_.ReadInto(name, buffer_);
    return buffer_;
  }

  Properties ReadProperties(const std::string& member) const {
    return reader_detail::ParseProperties(ReadMember(member));
  }

  double Number(const Group& group, std::string_view key, const std::string& what) const {
    const std::string* text = group.Find(key);
    if (text == nullptr) Fail(what + " missing ('" + group.prefix + std::string(key) + "'); the file is incomplete");
    const std::optional<double> value = ParseDouble(*text);
    if (!value) Fail(what + ": '" + *text + "' is not a number");
    return *value;
  }

  Linear Scaling(const Group& group, const std::string& scaling_prefix, const std::string& what) const {
    const std::string* type = group.Find(scaling_prefix + "type");
    const std::string* style = group.Find(scaling_prefix + "style");
    if (type != nullptr && *type != "linear") {
      Fail(what + " uses scaling type '" + *type + "'; only linear scalings are supported");
    }
    if (style != nullptr && *style != "offsetmultiplier") {
      Fail(what + " uses scaling style '" + *style + "'; only offsetmultiplier is supported");
    }
    return Linear{Number(group, scaling_prefix + "multiplier", what + " multiplier"),
                  Number(group, scaling_prefix + "offset", what + " offset")};
  }

  // The chain of linear maps from the base slot to `slot` (applied first to last). Throws MissingSlot when a
  // slot on the way is declared but not defined (defined=false).
  void ConversionChain(const Group& lcd, const std::string& channel, const std::string& slot, int depth,
                       std::vector<Linear>& chain) const {
    if (depth > 16) Fail("channel '" + channel + "': conversion chain is cyclic at slot '" + slot + "'");
    const std::string* base = lcd.Find("conversion-set.conversions.base");
    if (base != nullptr && *base == slot) return;
    const std::string prefix = "conversion-set.conversion." + slot + ".";
    const std::string* defined = lcd.Find(prefix + "defined");
    if (defined == nullptr) {
      Fail("channel '" + channel + "' has no conversion to '" + slot + "'; the file is incomplete");
    }
    if (*defined != "true") throw MissingSlot{slot};
    const std::string* parent = lcd.Find(prefix + "base-calibration-slot");
    if (parent == nullptr) Fail("channel '" + channel + "' conversion '" + slot + "' names no base slot");
    ConversionChain(lcd, channel, *parent, depth + 1, chain);
    Linear step = Scaling(lcd, prefix + "scaling.", "channel '" + channel + "' conversion '" + slot + "'");
    chain.push_back(step);
  }

  struct MissingSlot {
    std::string slot;
  };

  // The lcd-info group of `channel` in segment header `segment`.
  Group LcdGroup(const Properties& segment, const std::string& channel) const {
    const std::string* index = FindProperty(segment, "channel." + channel + ".lcd-info.*");
    if (index != nullptr) {
      if (!shared_) Fail("channel '" + channel + "' refers to shared-data, which the archive lacks");
      return Group{&*shared_, "lcd-info." + std::string(Trim(*index)) + "."};
    }
    return Group{&segment, "channel." + channel + "."};
  }

  std::vector<double> RawSamples(const Properties& segment, const Group& lcd, const std::string& channel,
                                 const std::string& directory, std::size_t num_points) const;

  /// The series (one curve) whose header.properties is `root` + "header.properties" ("" or "index/<n>/").
  AfmCurve ReadSeries(const std::string& root, const Properties& header, const std::string& format);

  /// The style and name of segment `s`: its own header, else the shared segment-header-info it names, else the
  /// series header's force-settings.segment.<s> (2015 software).
  void SegmentStyle(const Properties& segment, const Group& series, std::size_t s, AfmSegment& out) const;

  std::string source_;
  std::string context_;  // "curve 3 (index/3/): " while reading a map pixel
  std::string path_;
  const ReaderOptions& options_;
  ZipArchive zip_;
  std::optional<Properties> shared_;
  mutable std::string buffer_;  // member contents, reused across members (no reallocation once large enough)
};

std::vector<double> JpkReader::RawSamples(const Properties& segment, const Group& lcd, const std::string& channel,
                                          const std::string& directory, std::size_t num_points) const {
  const std::string* file = FindProperty(segment, "channel." + channel + ".data.file.name");
  const std::string member = directory + (file != nullptr ? *file : "channels/" + channel + ".dat");
  const std::string* format = FindProperty(segment, "channel." + channel + ".data.file.format");
  if (format != nullptr && *format != "raw") {
    Fail("channel '" + channel + "' is stored as '" + *format + "'; only raw data files are supported");
  }
  const std::string& data = ReadMember(member);
  const std::string* type = lcd.Find("type");
  const std::string* encoder = lcd.Find("encoder.type");
  const std::string type_text = type != nullptr ? *type : "";
  const std::string encoder_text = encoder != nullptr ? *encoder : "";
  std::size_t width = 0;
  enum class Kind { kInt, kUInt, kFloat } kind = Kind::kInt;
  if (type_text == "float-data" || type_text == "float") {
    width = 4, kind = Kind::kFloat;
  } else if (type_text == "double-data" || type_text == "double") {
    width = 8, kind = Kind::kFloat;
  } else if (type_text == "integer-data" || type_text == "memory-integer-data") {
    width = 4, kind = encoder_text == "unsignedinteger" ? Kind::kUInt : Kind::kInt;
  } else if (type_text == "short-data" || type_text == "short" || type_text == "memory-short-data") {
    width = 2, kind = encoder_text == "unsignedshort" ? Kind::kUInt : Kind::kInt;
  } else {
    Fail("channel '" + channel + "' has data type '" + type_text +
         "'; supported: integer-data, short-data, float-data, double-data");
  }
  if (data.size() != width * num_points) {
    Fail("channel '" + channel + "' data file '" + member + "' has " + std::to_string(data.size()) +
         " bytes but the segment header says " + std::to_string(num_points) + " points of " +
         std::to_string(width) + " bytes; the file is inconsistent");
  }
  std::vector<double> values;
  values.reserve(num_points);
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  for (std::size_t i = 0; i < num_points; ++i, p += width) {
    double v = 0.0;
    if (width == 4) {
      v = kind == Kind::kFloat ? static_cast<double>(LoadValue<float>(p, ByteOrder::kBig))
          : kind == Kind::kInt ? static_cast<double>(LoadValue<std::int32_t>(p, ByteOrder::kBig))
                               : static_cast<double>(LoadValue<std::uint32_t>(p, ByteOrder::kBig));
    } else if (width == 2) {
      v = kind == Kind::kInt ? static_cast<double>(LoadValue<std::int16_t>(p, ByteOrder::kBig))
                             : static_cast<double>(LoadValue<std::uint16_t>(p, ByteOrder::kBig));
    } else {
      v = LoadValue<double>(p, ByteOrder::kBig);
    }
    values.push_back(v);
  }
  // Encoder: raw → base slot (absent for float data, which are stored in base units).
  if (lcd.Find("encoder.scaling.multiplier") != nullptr) {
    const Linear encoder_scaling = Scaling(lcd, "encoder.scaling.", "channel '" + channel + "' encoder");
    for (double& v : values) v = encoder_scaling.multiplier * v + encoder_scaling.offset;
  }
  return values;
}

SegmentKind KindFromStyle(const std::string& style) {
  if (style == "extend") return SegmentKind::kApproach;
  if (style == "retract") return SegmentKind::kRetract;
  if (style == "pause") return SegmentKind::kPause;
  return SegmentKind::kUnknown;
}

void JpkReader::SegmentStyle(const Properties& segment, const Group& series, std::size_t s,
                             AfmSegment& out) const {
  const std::string* style = FindProperty(segment, "force-segment-header.settings.style");
  const std::string* name = FindProperty(segment, "force-segment-header.name.name");
  const std::string* info = FindProperty(segment, "force-segment-header.force-segment-header-info.*");
  if (info != nullptr && shared_) {
    const std::string prefix = "force-segment-header-info." + std::string(Trim(*info)) + ".";
    if (style == nullptr) style = FindProperty(*shared_, prefix + "settings.style");
    if (name == nullptr) name = FindProperty(*shared_, prefix + "name.name");
  }
  const std::string settings = "header.force-settings.segment." + std::to_string(s) + ".";
  if (style == nullptr) style = series.Find(settings + "style");
  if (name == nullptr) name = series.Find(settings + "identifier.name");
  out.kind = style != nullptr ? KindFromStyle(*style) : SegmentKind::kUnknown;
  out.name = name != nullptr ? *name : (style != nullptr ? *style : "segment " + std::to_string(s));
}

AfmFile JpkReader::Read(bool single_curve_only) {
  if (!zip_.Contains("header.properties")) {
    Fail("no header.properties in the archive; this is not a JPK force file");
  }
  const Properties header = ReadProperties("header.properties");
  if (zip_.Contains("shared-data/header.properties")) shared_ = ReadProperties("shared-data/header.properties");
  const std::string* type_value = FindProperty(header, "type");
  const std::string type = type_value != nullptr ? std::string(Trim(*type_value)) : "force-scan-series";
  AfmFile file;
  file.source_file = path_;
  if (type == "force-scan-series" || type == "quantitative-imaging-series") {
    file.format = type == "force-scan-series" ? "jpk-force" : "jpk-qi-series";
    file.curves.push_back(ReadSeries("", header, file.format));
    return file;
  }
  if (type != "force-scan-map" && type != "quantitative-imaging-map") {
    Fail("file type '" + type +
         "' is not a JPK force curve or map (supported: force-scan-series, quantitative-imaging-series, "
         "force-scan-map, quantitative-imaging-map)");
  }
  file.format = type == "force-scan-map" ? "jpk-force-map" : "jpk-qi-data";

  // The pixels present, in index order (an extracted map holds a subset of the grid's indexes).
  std::vector<std::size_t> indexes;
  for (const std::string& name : zip_.Names()) {
    if (!StartsWith(name, "index/") || name.size() <= 6 + 18) continue;
    const std::string_view rest = std::string_view(name).substr(6);
    const std::size_t slash = rest.find('/');
    if (slash == std::string_view::npos || slash == 0 || rest.substr(slash) != "/header.properties") continue;
    const std::string_view digits = rest.substr(0, slash);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    indexes.push_back(static_cast<std::size_t>(std::stoull(std::string(digits))));
  }
  std::sort(indexes.begin(), indexes.end());
  if (indexes.empty()) Fail("the " + type + " holds no curves (no index/<n>/header.properties)");
  if (single_curve_only && indexes.size() > 1) {
    Fail("the file holds " + std::to_string(indexes.size()) + " curves (a " + file.format +
         "); read them with ReadAfmFile");
  }

  const Group map{&header, type + "."};
  std::optional<AfmGrid> grid;
  bool back_and_forth = false;
  if (map.Find("position-pattern.grid.ilength") != nullptr) {
    const auto count = [&](std::string_view key) {
      const double value = Number(map, key, "map grid");
      if (!(value >= 1.0) || value != std::floor(value)) {
        Fail("map grid '" + map.prefix + std::string(key) + "' (" + FormatNumber(value) + ") is not a count");
      }
      return static_cast<std::size_t>(value);
    };
    grid = AfmGrid{count("position-pattern.grid.ilength"),
                   count("position-pattern.grid.jlength"),
                   Number(map, "position-pattern.grid.ulength", "map grid"),
                   Number(map, "position-pattern.grid.vlength", "map grid"),
                   Number(map, "position-pattern.grid.xcenter", "map grid"),
                   Number(map, "position-pattern.grid.ycenter", "map grid")};
    const std::string* zigzag = map.Find("position-pattern.back-and-forth");
    back_and_forth = zigzag != nullptr && Trim(*zigzag) == "true";
  }

  file.curves.reserve(indexes.size());
  for (const std::size_t n : indexes) {
    const std::string root = "index/" + std::to_string(n) + "/";
    context_ = "curve " + std::to_string(file.curves.size()) + " (" + root + "): ";
    const Properties series = ReadProperties(root + "header.properties");
    AfmCurve curve = ReadSeries(root, series, file.format);
    AfmMetadata& meta = curve.metadata;
    meta.index = file.curves.size();
    meta.curve_id = meta.session_id + ":" + std::to_string(meta.index);
    if (grid) {
      meta.grid = grid;
      const std::string* series_type = FindProperty(series, "type");
      const Group pixel{&series, (series_type != nullptr ? std::string(Trim(*series_type)) : "force-scan-series") + "."};
      const double position = Number(pixel, "header.position-index", "position index");
      const auto p = static_cast<std::size_t>(position);
      if (!(position >= 0.0) || position != std::floor(position) || p >= grid->shape_x * grid->shape_y) {
        Fail("position index " + FormatNumber(position) + " lies outside the " + std::to_string(grid->shape_x) +
             " x " + std::to_string(grid->shape_y) + " grid");
      }
      const std::size_t y = p / grid->shape_x;
      const std::size_t x = p % grid->shape_x;
      meta.grid_index_x = back_and_forth && y % 2 == 1 ? grid->shape_x - 1 - x : x;
      meta.grid_index_y = y;
    }
    file.curves.push_back(std::move(curve));
  }
  context_.clear();
  return file;
}

AfmCurve JpkReader::ReadSeries(const std::string& root, const Properties& header, const std::string& format) {
  const std::string* type_value = FindProperty(header, "type");
  const std::string type = type_value != nullptr ? std::string(Trim(*type_value)) : "force-scan-series";
  if (type != "force-scan-series" && type != "quantitative-imaging-series") {
    Fail("series type '" + type + "' is not a force curve (force-scan-series, quantitative-imaging-series)");
  }
  const Group series{&header, type + "."};

  AfmCurve curve;
  AfmMetadata& meta = curve.metadata;
  meta.format = format;
  meta.source_file = path_;
  meta.session_id = source_;
  meta.curve_id = source_ + ":0";
  meta.software = "JPK";
  meta.imaging_mode = "force-distance";
  const auto header_value = [&](const std::string& key) -> std::optional<std::string> {
    const std::string* v = series.Find(key);
    if (v == nullptr || Trim(*v).empty()) return std::nullopt;
    return std::string(Trim(*v));
  };
  meta.instrument = header_value("description.instrument");
  meta.software_version = header_value("description.source-software");
  if (const auto setpoint = header_value("header.force-settings.relative-setpoint")) {
    meta.setpoint = ParseDouble(*setpoint);
    meta.setpoint_unit = "V";  // relative setpoint on vDeflection, volts above the baseline
  } else if (const auto absolute = header_value("header.force-settings.setpoint")) {
    meta.setpoint = ParseDouble(*absolute);
    meta.setpoint_unit = "V";
  }
  if (header_value("header.position.x") && header_value("header.position.y")) {
    meta.position_x_m = Number(series, "header.position.x", "position x");
    meta.position_y_m = Number(series, "header.position.y", "position y");
  }

  // Segments: the count from the header (reading those present when the archive holds fewer), else the listing.
  const auto present = [&](std::size_t s) {
    return zip_.Contains(root + "segments/" + std::to_string(s) + "/segment-header.properties");
  };
  std::size_t count = 0;
  while (present(count)) ++count;
  if (const auto text = header_value("force-segments.count")) {
    const std::optional<double> value = ParseDouble(*text);
    if (!value || *value < 0 || *value != std::floor(*value)) {
      Fail("force-segments.count '" + *text + "' is not a count");
    }
    const auto declared = static_cast<std::size_t>(*value);
    if (declared > count) {
      meta.warnings.push_back("the header declares " + std::to_string(declared) + " segments, the archive holds " +
                              std::to_string(count) + "; read the " + std::to_string(count) + " present");
    } else {
      count = declared;
    }
  }
  if (count == 0) Fail("the file holds no force segments");

  double time_offset = 0.0;
  std::optional<double> sensitivity;
  std::optional<double> spring_constant;
  for (std::size_t s = 0; s < count; ++s) {
    const std::string directory = root + "segments/" + std::to_string(s) + "/";
    const Properties segment = ReadProperties(directory + "segment-header.properties");
    const auto seg_value = [&](const std::string& key) -> const std::string* {
      return FindProperty(segment, "force-segment-header." + key);
    };
    AfmSegment out;
    SegmentStyle(segment, series, s, out);
    const std::string* points_text = seg_value("num-points");
    const std::optional<double> points = points_text != nullptr ? ParseDouble(*points_text) : std::nullopt;
    if (!points || *points < 0) Fail("segment " + std::to_string(s) + " has no num-points; the file is incomplete");
    const auto n = static_cast<std::size_t>(*points);
    if (s == 0) {
      if (const std::string* stamp = seg_value("time-stamp"); stamp != nullptr && stamp->size() >= 19) {
        meta.date = stamp->substr(0, 10);
        meta.time = stamp->substr(11, 8);
      }
      if (const std::string* feedback = seg_value("settings.feedback-mode.name")) meta.feedback_mode = *feedback;
    }

    const std::string* list = FindProperty(segment, "channels.list");
    if (list == nullptr) Fail("segment " + std::to_string(s) + " lists no channels; the file is incomplete");
    // The channels read: vDeflection, the piezo height and the first measured height the segment lists.
    std::vector<std::string> channels;
    for (const std::string_view channel_view : SplitFields(Trim(*list), ' ')) {
      const std::string channel(Trim(channel_view));
      if (!channel.empty()) channels.push_back(channel);
    }
    const auto first_of = [&](std::initializer_list<std::string_view> names) -> std::string {
      for (const std::string_view name : names) {
        if (std::find(channels.begin(), channels.end(), name) != channels.end()) return std::string(name);
      }
      return "";
    };
    const std::string piezo_channel = first_of({"height", "strainGaugeHeight"});
    const std::string measured_channel = first_of({"capacitiveSensorHeight", "measuredHeight"});
    bool have_deflection = false;
    for (const std::string& channel : channels) {
      const bool is_deflection = channel == "vDeflection";
      const bool is_height = channel == piezo_channel;
      const bool is_measured = channel == measured_channel;
      if (!is_deflection && !is_height && !is_measured) continue;
      const Group lcd = LcdGroup(segment, channel);
      std::vector<double> values = RawSamples(segment, lcd, channel, directory, n);
      std::vector<Linear> chain;
      if (is_deflection) {
        // volts → distance (sensitivity) → force (spring constant).
        if (options_.sensitivity_m_per_V) {
          const std::string* base = lcd.Find("conversion-set.conversions.base");
          if (base != nullptr && *base != "volts") {
            Fail("vDeflection base slot is '" + *base + "', not 'volts'; a sensitivity in m/V cannot be applied");
          }
          chain.push_back(Linear{*options_.sensitivity_m_per_V, 0.0});
          sensitivity = *options_.sensitivity_m_per_V;
        } else {
          try {
            ConversionChain(lcd, channel, "distance", 0, chain);
          } catch (const MissingSlot&) {
            FailGive("deflection sensitivity missing from the file (vDeflection has no 'distance' conversion)",
                     kSensitivityOption);
          }
          sensitivity = Number(lcd, "conversion-set.conversion.distance.scaling.multiplier", "sensitivity");
        }
        for (const Linear& step : chain) {
          for (double& v : values) v = step.multiplier * v + step.offset;
        }
        out.deflection_m = values;
        // distance → force: the force conversion's own step (its base slot must be distance).
        const std::string force_prefix = "conversion-set.conversion.force.";
        const std::string* defined = lcd.Find(force_prefix + "defined");
        double k = 0.0;
        if (options_.spring_constant_N_per_m) {
          k = *options_.spring_constant_N_per_m;
        } else {
          if (defined == nullptr || *defined != "true") {
            FailGive("spring constant missing from the file (vDeflection has no 'force' conversion)",
                     kSpringConstantOption);
          }
          const std::string* base = lcd.Find(force_prefix + "base-calibration-slot");
          if (base != nullptr && *base != "distance") {
            Fail("vDeflection 'force' conversion is based on slot '" + *base +
                 "', expected 'distance'; the file's conversion chain is not the usual volts → distance → force");
          }
          const Linear step = Scaling(lcd, force_prefix + "scaling.", "channel 'vDeflection' conversion 'force'");
          if (step.offset != 0.0) {
            Fail("vDeflection 'force' conversion has offset " + FormatNumber(step.offset) +
                 " N; force = spring constant × deflection needs offset 0");
          }
          k = step.multiplier;
        }
        if (!(k > 0.0) || !std::isfinite(k)) {
          FailGive("spring constant in the file (" + FormatNumber(k) + " N/m) is not positive", kSpringConstantOption);
        }
        if (spring_constant && *spring_constant != k) {
          FailGive("segments disagree on the spring constant (" + FormatNumber(*spring_constant) + " vs " +
                       FormatNumber(k) + " N/m)",
                   kSpringConstantOption);
        }
        spring_constant = k;
        out.force_N.resize(n);
        for (std::size_t i = 0; i < n; ++i) out.force_N[i] = k * out.deflection_m[i];
        have_deflection = true;
      } else {
        const std::string* default_slot = lcd.Find("conversion-set.conversions.default");
        const std::string slot = default_slot != nullptr ? *default_slot : "nominal";
        try {
          ConversionChain(lcd, channel, slot, 0, chain);
        } catch (const MissingSlot& missing) {
          Fail("channel '" + channel + "' default conversion '" + missing.slot + "' is not defined in the file");
        }
        for (const Linear& step : chain) {
          for (double& v : values) v = step.multiplier * v + step.offset;
        }
        (is_height ? out.height_piezo_m : out.height_measured_m) = std::move(values);
      }
    }
    if (!have_deflection) Fail("segment " + std::to_string(s) + " has no vDeflection channel");
    if (out.height_piezo_m.empty() && out.height_measured_m.empty()) {
      Fail("segment " + std::to_string(s) + " has no height channel (height, capacitiveSensorHeight)");
    }
    // Time: uniform sampling over the segment duration, segments back to back.
    const std::string* duration_text = seg_value("duration");
    const std::optional<double> duration = duration_text != nullptr ? ParseDouble(*duration_text) : std::nullopt;
    if (duration && *duration > 0.0 && n > 0) {
      out.time_s.resize(n);
      const double dt = *duration / static_cast<double>(n);
      for (std::size_t i = 0; i < n; ++i) out.time_s[i] = time_offset + dt * static_cast<double>(i);
      time_offset += *duration;
      meta.duration_s = time_offset;
    }
    curve.segments.push_back(std::move(out));
  }
  meta.spring_constant_N_per_m = spring_constant;
  meta.sensitivity_m_per_V = sensitivity;
  meta.spring_constant_from_user = options_.spring_constant_N_per_m.has_value();
  meta.sensitivity_from_user = options_.sensitivity_m_per_V.has_value();
  ComputeTipPosition(curve);
  return reader_detail::FinishCurve(std::move(curve));
}

}  // namespace

AfmCurve ParseJpkForce(std::string_view bytes, const std::string& source_path, const ReaderOptions& options) {
  options.ValidateOrThrow();
  JpkReader reader(bytes, source_path, options);
  return std::move(reader.Read(true).curves.front());
}

AfmFile ParseJpkFile(std::string_view bytes, const std::string& source_path, const ReaderOptions& options) {
  options.ValidateOrThrow();
  JpkReader reader(bytes, source_path, options);
  return reader.Read(false);
}

}  // namespace nanoteleop::identification
