// Reader checks against the real instrument files of tests/data/afm (facts from SOURCES.md, as asserted by the
// afmformats test suite). Tolerances: SOURCES.md gives force[0] values to 16 digits (they are the same IEEE
// arithmetic chain, raw·multiplier + offset, ·sensitivity, ·k), so 1e-12 relative allows only a few roundings
// of reordered arithmetic; values printed with 7-8 digits are checked at rtol 1e-7 as SOURCES.md states; values
// written in the files as text (IBW note, AFM Workshop header) are compared exactly.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "identification/readers.h"

namespace nanoteleop::identification {
namespace {

std::string AfmData(const std::string& name) {
  return std::string(NANOTELEOP_AFM_DATA_DIR) + "/" + name;
}

std::string ErrorOf(const std::string& path, const ReaderOptions& options) {
  try {
    ReadAfmCurve(path, options);
  } catch (const AfmDataError& error) {
    return error.what();
  }
  return "";
}

constexpr char kJpk[] = "fmt-jpk-fd_single-modified_2023.jpk-force";
constexpr char kIbw[] = "fmt-igor-fd_U3_3_p10004.ibw";
constexpr char kAfmWorkshop[] = "fmt-afm-workshop-fd_single_2021-01-15.csv";
constexpr char kTab[] = "fmt-tab-fd_version_0.13.3.tab";

// The library names the option to give by its ReaderOptions member, kept as a field of the error's message so
// that a front end can print its own name for it (`nanoteleop identify` prints --spring-constant).
TEST(JpkReader, RefusesWithoutSpringConstant) {
  try {
    ReadAfmCurve(AfmData(kJpk), {});
    FAIL() << "no refusal";
  } catch (const AfmDataError& error) {
    EXPECT_STREQ(error.what(),
                 (std::string(kJpk) + ": spring constant missing from the file (vDeflection has no 'force' "
                                      "conversion); give ReaderOptions.spring_constant_N_per_m")
                     .c_str());
    const std::string flagged =
        error.message().Render([](const std::string& field) { return "<" + field + ">"; });
    EXPECT_THAT(flagged, ::testing::EndsWith("; give <ReaderOptions.spring_constant_N_per_m>"));
  }
}

TEST(JpkReader, ForceWithUserSpringConstantAndFileSensitivity) {
  ReaderOptions options;
  options.spring_constant_N_per_m = 12.0;
  const AfmCurve curve = ReadAfmCurve(AfmData(kJpk), options);
  const std::vector<double> force = ConcatenateChannel(curve, AfmChannel::kForce);
  EXPECT_NEAR(force[0], -5.261711536426128e-07, 1e-12 * 5.261711536426128e-07);
  ASSERT_EQ(curve.segments.size(), 2u);
  EXPECT_EQ(curve.segments[0].kind, SegmentKind::kApproach);
  EXPECT_EQ(curve.segments[1].kind, SegmentKind::kRetract);
  EXPECT_EQ(curve.num_points(), 20000u);
  EXPECT_DOUBLE_EQ(*curve.metadata.sensitivity_m_per_V, 8.932268680909602E-8);  // file's distance multiplier
  EXPECT_EQ(*curve.metadata.spring_constant_N_per_m, 12.0);
  EXPECT_TRUE(curve.metadata.spring_constant_from_user);
  EXPECT_EQ(curve.metadata.instrument.value_or(""), "JPK00758-CellHesion-200");
  EXPECT_EQ(curve.metadata.software_version.value_or(""), "4.3.48");
  EXPECT_EQ(curve.metadata.date.value_or(""), "2050-01-01");
  EXPECT_EQ(curve.metadata.time.value_or(""), "10:00:00");
  // Heights upward: the approach moves the piezo down by z-start − z-end = 50 um (nominal·0.7 calibration).
  const AfmSegment& approach = curve.segments[0];
  EXPECT_GT(approach.height_piezo_m.front(), approach.height_piezo_m.back());
  EXPECT_GT(approach.height_measured_m.front(), approach.height_measured_m.back());
  EXPECT_NEAR(approach.time_s[1] - approach.time_s[0], 5.0 / 10000, 1e-15);
  EXPECT_NEAR(curve.segments[1].time_s[0], 5.0, 1e-12);
}

TEST(JpkReader, ForceWithUserSpringConstantAndSensitivity) {
  ReaderOptions options;
  options.spring_constant_N_per_m = 10.0;
  options.sensitivity_m_per_V = 0.05;
  const AfmCurve curve = ReadAfmCurve(AfmData(kJpk), options);
  const std::vector<double> force = ConcatenateChannel(curve, AfmChannel::kForce);
  EXPECT_NEAR(force[0], -0.2454449015321114, 1e-12 * 0.2454449015321114);
  EXPECT_EQ(*curve.metadata.sensitivity_m_per_V, 0.05);
}

TEST(JpkReader, RefusesCorruptArchive) {
  const std::string message = [] {
    try {
      ParseJpkForce("PK\x03\x04 not really a zip", "broken.jpk-force", {});
    } catch (const AfmDataError& error) {
      return std::string(error.what());
    }
    return std::string();
  }();
  EXPECT_EQ(message.rfind("broken.jpk-force: ", 0), 0u) << message;
}

TEST(IbwReader, SourcesFacts) {
  const AfmCurve curve = ReadAfmCurve(AfmData(kIbw), {});
  const AfmMetadata& meta = curve.metadata;
  EXPECT_EQ(*meta.sensitivity_m_per_V, 2.0364e-07);
  EXPECT_EQ(*meta.spring_constant_N_per_m, 0.31451);
  EXPECT_EQ(*meta.setpoint, 1.8e-07);
  EXPECT_EQ(meta.setpoint_unit, "N");
  EXPECT_EQ(curve.num_points(), 10097u);
  const std::vector<double> force = ConcatenateChannel(curve, AfmChannel::kForce);
  EXPECT_NEAR(*std::max_element(force.begin(), force.end()), 1.778407e-07, 1e-7 * 1.778407e-07);
  const std::vector<double> measured = ConcatenateChannel(curve, AfmChannel::kHeightMeasured);
  EXPECT_NEAR(*std::min_element(measured.begin(), measured.end()), -1.0322237e-06, 1e-7 * 1.0322237e-06);
  EXPECT_EQ(meta.time.value_or(""), "18:18:49");
  EXPECT_EQ(meta.date.value_or(""), "2018-05-01");
  EXPECT_EQ(meta.software_version.value_or(""), "15.00.78");
  ASSERT_EQ(curve.segments.size(), 2u);
  EXPECT_EQ(curve.segments[0].kind, SegmentKind::kApproach);
  EXPECT_EQ(curve.segments[0].size(), 5058u);  // Indexes: 0,5057,10096 (last index of each segment)
  EXPECT_EQ(curve.segments[1].kind, SegmentKind::kRetract);
  // Normalised: the approach is where the force rises, with heights decreasing.
  const AfmSegment& approach = curve.segments[0];
  EXPECT_GT(approach.force_N.back(), approach.force_N.front() + 1e-7);
  EXPECT_GT(approach.height_m().front(), approach.height_m().back());
  EXPECT_NEAR(approach.time_s[1] - approach.time_s[0], 0.0005, 1e-15);
}

TEST(IbwReader, UserSensitivityRescalesDeflection) {
  const AfmCurve file = ReadAfmCurve(AfmData(kIbw), {});
  ReaderOptions options;
  options.sensitivity_m_per_V = 2 * 2.0364e-07;
  options.spring_constant_N_per_m = 0.5;
  const AfmCurve user = ReadAfmCurve(AfmData(kIbw), options);
  const double d_file = file.segments[0].deflection_m[4000];
  EXPECT_NEAR(user.segments[0].deflection_m[4000], 2 * d_file, 1e-15 * std::abs(d_file));
  EXPECT_NEAR(user.segments[0].force_N[4000], 0.5 * 2 * d_file, 1e-15 * std::abs(d_file));
}

TEST(IbwReader, RefusesTruncatedAndCorrupt) {
  std::string bytes;
  {
    std::FILE* f = std::fopen(AfmData(kIbw).c_str(), "rb");
    ASSERT_NE(f, nullptr);
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes.append(buffer, n);
    std::fclose(f);
  }
  const auto error = [](const std::string& data) {
    try {
      ParseIgorIbw(data, "x.ibw", {});
    } catch (const AfmDataError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(bytes.substr(0, 1000)).find("truncated"), std::string::npos);
  std::string corrupt = bytes;
  corrupt[100] = static_cast<char>(corrupt[100] ^ 0x55);
  EXPECT_NE(error(corrupt).find("checksum"), std::string::npos);
}

TEST(AfmWorkshopReader, RefusesWithoutCalibration) {
  const std::string no_k = ErrorOf(AfmData(kAfmWorkshop), {});
  EXPECT_NE(no_k.find("spring constant missing"), std::string::npos) << no_k;
  ReaderOptions only_k;
  only_k.spring_constant_N_per_m = 20.0;
  const std::string no_s = ErrorOf(AfmData(kAfmWorkshop), only_k);
  EXPECT_NE(no_s.find("sensitivity missing"), std::string::npos) << no_s;
  EXPECT_THAT(no_s, ::testing::EndsWith("; give ReaderOptions.sensitivity_m_per_V")) << no_s;
  EXPECT_EQ(no_s.find("--"), std::string::npos) << no_s;
}

TEST(AfmWorkshopReader, SourcesFacts) {
  ReaderOptions options;
  options.spring_constant_N_per_m = 20.0;
  options.sensitivity_m_per_V = 1e-8;
  const AfmCurve curve = ReadAfmCurve(AfmData(kAfmWorkshop), options);
  const std::vector<double> force = ConcatenateChannel(curve, AfmChannel::kForce);
  EXPECT_NEAR(force[0], 1.6524e-07, 1e-12 * 1.6524e-07);  // 0.8262 V · 1e-8 m/V · 20 N/m
  EXPECT_EQ(curve.metadata.software_version.value_or(""), "4.0.0.62");
  EXPECT_EQ(curve.metadata.date.value_or(""), "2021-01-15");
  EXPECT_EQ(curve.metadata.time.value_or(""), "13:11:45");
  ASSERT_EQ(curve.segments.size(), 2u);
  EXPECT_EQ(curve.segments[0].kind, SegmentKind::kApproach);
  // Z-Sense grows toward the sample in the file; normalised heights decrease over the approach.
  EXPECT_GT(curve.segments[0].height_m().front(), curve.segments[0].height_m().back());
  EXPECT_NEAR(curve.segments[0].height_measured_m[0], -4112.6514e-9, 1e-15);
}

TEST(TabReader, SourcesFacts) {
  const AfmCurve curve = ReadAfmCurve(AfmData(kTab), {});
  EXPECT_EQ(curve.metadata.imaging_mode.value_or(""), "force-distance");
  const std::vector<double> force = ConcatenateChannel(curve, AfmChannel::kForce);
  EXPECT_EQ(force[2000], -6.7762282e-10);  // read from the text as written
  EXPECT_EQ(curve.num_points(), 4028u);     // = metadata "point count"
  EXPECT_EQ(curve.metadata.spring_constant_N_per_m.value_or(0), 0.02230065831827453);
  EXPECT_EQ(curve.metadata.software_version.value_or(""), "5.0.76");
  ASSERT_EQ(curve.segments.size(), 2u);
  EXPECT_EQ(curve.segments[0].kind, SegmentKind::kApproach);
  EXPECT_EQ(curve.segments[1].kind, SegmentKind::kRetract);
  EXPECT_EQ(curve.segments[1].size(), 882u);
}

// The metadata block of an afmformats .tab file is JSON (nlohmann::json): a malformed one is refused naming the
// file, where the parser stopped and why.
TEST(TabReader, RefusesMalformedMetadata) {
  const auto message = [](const std::string& metadata) {
    const std::string text = "# afmformats 0.13.3\n# BEGIN METADATA\n" + metadata +
                             "# END METADATA\n# force\theight (piezo)\tsegment\n1\t2\tFalse\n";
    try {
      ParseAfmformatsTab(text, "/data/bad.tab", {});
    } catch (const AfmDataError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("# {\n#   \"spring constant\": 0.1,\n#   \"point count\" 3\n# }\n"),
            "bad.tab: metadata JSON is malformed (parse error at line 3, column 0: syntax error while parsing object "
            "separator - unexpected number literal; expected ':')");
  EXPECT_EQ(message("# {\"a\": 1} x\n"),
            "bad.tab: metadata JSON is malformed (parse error at line 1, column 10: syntax error while parsing value - "
            "invalid literal; last read: '1} x'; expected end of input)");
  EXPECT_EQ(message("# [1, 2]\n"), "bad.tab: metadata JSON is malformed (expected a JSON object, not array)");
}

// A calibration the .tab metadata lacks is asked for by its ReaderOptions member.
TEST(TabReader, AsksForMissingCalibrationByOptionName) {
  const auto message = [](const std::string& metadata, const ReaderOptions& options) {
    const std::string text = "# afmformats 0.13.3\n# BEGIN METADATA\n# " + metadata +
                             "\n# END METADATA\n# force\theight (piezo)\tsegment\n1\t2\tFalse\n0\t1\tFalse\n";
    try {
      ParseAfmformatsTab(text, "/data/cal.tab", options);
    } catch (const AfmDataError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("{}", {}),
            "cal.tab: spring constant missing from the metadata (needed for deflection and tip position); give "
            "ReaderOptions.spring_constant_N_per_m");
  ReaderOptions sensitivity;
  sensitivity.sensitivity_m_per_V = 1e-8;
  EXPECT_EQ(message("{\"spring constant\": 0.1}", sensitivity),
            "cal.tab: cannot apply ReaderOptions.sensitivity_m_per_V: the metadata has no positive 'sensitivity' to "
            "undo");
}

TEST(Readers, DetectsFormatByContentThenExtension) {
  EXPECT_EQ(DetectAfmFileFormat("a.bin", std::string_view("PK\x03\x04", 4)), AfmFileFormat::kJpkForce);
  EXPECT_EQ(DetectAfmFileFormat("a.bin", std::string_view("\x05\x00\x12\x34", 4)), AfmFileFormat::kIgorIbw);
  EXPECT_EQ(DetectAfmFileFormat("a.txt", "# afmformats 0.13.3\n"), AfmFileFormat::kAfmformatsTab);
  EXPECT_EQ(DetectAfmFileFormat("a.csv", "Force-Distance Curve\r\n"), AfmFileFormat::kAfmWorkshopCsv);
  EXPECT_EQ(DetectAfmFileFormat("a.CSV", "t,F\n"), AfmFileFormat::kCsv);
  EXPECT_EQ(DetectAfmFileFormat("a.xyz", "t,F\n"), AfmFileFormat::kUnknown);
}

TEST(Readers, RefusesMissingFileAndBadOptions) {
  const std::string missing = ErrorOf("/nonexistent/dir/curve.ibw", {});
  EXPECT_EQ(missing.rfind("curve.ibw: cannot open the file", 0), 0u) << missing;
  ReaderOptions bad;
  bad.spring_constant_N_per_m = -1.0;
  try {
    ReadAfmCurve("/nonexistent/curve.ibw", bad);
    FAIL();
  } catch (const common::ValidationError& error) {
    EXPECT_NE(std::string(error.what()).find("ReaderOptions.spring_constant"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace nanoteleop::identification
