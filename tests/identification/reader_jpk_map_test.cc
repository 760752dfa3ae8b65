// JPK multi-curve files (force maps, QI maps, QI series) and header variants, against the facts SOURCES.md lists
// for the files of tests/data/afm (as asserted by the afmformats test suite); tolerances as in readers_test.cc
// (16-digit values: rtol 1e-12). Variants without a sample file are built from a real file by rewriting one
// header member into a new (stored) ZIP.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "identification/readers.h"
#include "identification/zip_archive.h"

namespace nanoteleop::identification {
namespace {

std::string AfmData(const std::string& name) {
  return std::string(NANOTELEOP_AFM_DATA_DIR) + "/" + name;
}

std::string FileContents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

constexpr char kMap0d[] = "fmt-jpk-fd_map0d_extracted.jpk-force-map";
constexpr char kMap2x2[] = "fmt-jpk-fd_map2x2_extracted.jpk-force-map";
constexpr char kQiData[] = "fmt-jpk-fd_2020.02.07-16.29.05.036.jpk-qi-data";
constexpr char kQiSeries[] = "fmt-jpk-fd_qi-data-2021.04.13.jpk-qi-series";
constexpr char k2015[] = "fmt-jpk-fd_flipsign_2015.05.22-15.31.49.352.jpk-force";

void ExpectRelative(double actual, double expected, double rtol = 1e-12) {
  EXPECT_NEAR(actual, expected, rtol * std::abs(expected));
}

TEST(JpkMapReader, Map0dCurve0Facts) {
  const AfmFile file = ReadAfmFile(AfmData(kMap0d));
  ASSERT_EQ(file.curves.size(), 1u);
  EXPECT_EQ(file.format, "jpk-force-map");
  const AfmCurve& curve = file.curves[0];
  ExpectRelative(ConcatenateChannel(curve, AfmChannel::kForce)[0], -4.7426862623854873e-10);
  ExpectRelative(ConcatenateChannel(curve, AfmChannel::kHeightMeasured)[0], 7.0554296897149161e-05);
  EXPECT_EQ(curve.metadata.index, 0u);
}

TEST(JpkMapReader, Map2x2Facts) {
  const AfmFile file = ReadAfmFile(AfmData(kMap2x2));
  ASSERT_EQ(file.curves.size(), 4u);
  const std::array<std::size_t, 4> grid_x = {0, 9, 9, 0};
  const std::array<std::size_t, 4> grid_y = {0, 0, 9, 9};  // position indexes 0, 9, 90, 99 on the 10 x 10 grid
  for (std::size_t i = 0; i < 4; ++i) {
    const AfmMetadata& meta = file.curves[i].metadata;
    EXPECT_EQ(meta.index, i);
    EXPECT_EQ(meta.grid_index_x, grid_x[i]) << i;
    EXPECT_EQ(meta.grid_index_y, grid_y[i]) << i;
    EXPECT_EQ(meta.session_id, file.curves[0].metadata.session_id);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(meta.curve_id, file.curves[j].metadata.curve_id);
    ASSERT_TRUE(meta.grid.has_value());
    EXPECT_EQ(meta.grid->shape_x, 10u);
    EXPECT_EQ(meta.grid->shape_y, 10u);
    EXPECT_EQ(meta.grid->size_x_m, 6.0E-4);  // values written in the header as text: exact
    EXPECT_EQ(meta.grid->size_y_m, 6.0E-4);
    EXPECT_EQ(meta.grid->center_x_m, 3.0197265625E-4);
    EXPECT_EQ(meta.grid->center_y_m, -4.835351562500001E-4);
  }
  const AfmCurve& curve2 = file.curves[2];
  ExpectRelative(ConcatenateChannel(curve2, AfmChannel::kForce)[0], -5.8540192943834714e-10);
  ExpectRelative(ConcatenateChannel(curve2, AfmChannel::kHeightMeasured)[0], 1.001727719556085e-04);
  ExpectRelative(curve2.metadata.duration_s.value_or(0.0), 1.6089775561097257);
  EXPECT_EQ(curve2.metadata.position_x_m, 5.718359375000001E-4);
  EXPECT_EQ(curve2.metadata.position_y_m, -2.1373046875000003E-4);
  ASSERT_EQ(curve2.segments.size(), 2u);
  EXPECT_EQ(curve2.segments[0].kind, SegmentKind::kApproach);  // style from shared-data segment-header-info
  EXPECT_EQ(curve2.segments[1].kind, SegmentKind::kRetract);
  EXPECT_EQ(curve2.segments[0].name, "extend-cellhesion200");
}

TEST(JpkMapReader, QiDataFacts) {
  const AfmFile file = ReadAfmFile(AfmData(kQiData));
  EXPECT_EQ(file.format, "jpk-qi-data");
  ASSERT_EQ(file.curves.size(), 4u);
  const AfmCurve& curve0 = file.curves[0];
  ExpectRelative(ConcatenateChannel(curve0, AfmChannel::kForce)[0], -1.269014596090597e-10);
  ExpectRelative(ConcatenateChannel(curve0, AfmChannel::kHeightMeasured)[0], 4.716154783699957e-06);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(file.curves[i].metadata.grid_index_x, i);
    EXPECT_EQ(file.curves[i].metadata.instrument.value_or(""), "JPK01496-H-18-0132");
    EXPECT_EQ(file.curves[i].metadata.software_version.value_or(""), "6.1.157");
  }
  EXPECT_EQ(file.curves[1].metadata.grid_index_y, 0u);
  EXPECT_EQ(file.curves[1].metadata.position_x_m, -4.882812499999999E-6);
  ASSERT_TRUE(curve0.metadata.grid.has_value());
  EXPECT_EQ(curve0.metadata.grid->shape_x, 128u);
  EXPECT_EQ(curve0.metadata.grid->shape_y, 128u);
}

TEST(JpkMapReader, QiSeriesReads) {
  const AfmFile file = ReadAfmFile(AfmData(kQiSeries));
  EXPECT_EQ(file.format, "jpk-qi-series");
  ASSERT_EQ(file.curves.size(), 1u);
  const AfmCurve& curve = file.curves[0];
  ASSERT_EQ(curve.segments.size(), 2u);
  EXPECT_EQ(curve.segments[0].kind, SegmentKind::kApproach);
  EXPECT_EQ(curve.segments[1].kind, SegmentKind::kRetract);
  EXPECT_EQ(curve.segments[0].size(), 1000u);
  EXPECT_EQ(curve.metadata.instrument.value_or(""), "JPK00506");
  EXPECT_EQ(curve.metadata.position_x_m, -1.1636744120584917E-5);
  EXPECT_FALSE(curve.metadata.grid_index_x.has_value());  // a series alone has no grid shape
  EXPECT_EQ(ReadAfmCurve(AfmData(kQiSeries)).num_points(), curve.num_points());
}

TEST(JpkMapReader, Software2015SegmentStylesAndGroup) {
  const AfmCurve curve = ReadAfmCurve(AfmData(k2015));
  ASSERT_EQ(curve.segments.size(), 2u);
  EXPECT_EQ(curve.segments[0].kind, SegmentKind::kApproach);
  EXPECT_EQ(curve.segments[1].kind, SegmentKind::kRetract);
  EXPECT_EQ(curve.segments[0].size(), 10000u);
  EXPECT_EQ(curve.segments[1].size(), 4000u);
  // SOURCES.md: this file, the 2 x 2 map and the reference-points map (not in this copy, 3 curves) group to 8.
  EXPECT_EQ(ReadAfmFile(AfmData(k2015)).curves.size() + ReadAfmFile(AfmData(kMap2x2)).curves.size() + 3, 8u);
}

TEST(JpkMapReader, EveryFormatReadsAsAFile) {
  const AfmFile file = ReadAfmFile(AfmData("fmt-tab-fd_version_0.13.3.tab"));
  ASSERT_EQ(file.curves.size(), 1u);
  EXPECT_EQ(file.format, "afmformats-tab");
  const AfmMetadata& meta = file.curves[0].metadata;
  EXPECT_EQ(meta.index, 0u);
  EXPECT_EQ(meta.session_id, "fmt-tab-fd_version_0.13.3.tab");
  EXPECT_EQ(meta.curve_id, "fmt-tab-fd_version_0.13.3.tab:0");
  EXPECT_FALSE(meta.grid_index_x.has_value());
  EXPECT_FALSE(meta.grid.has_value());
}

TEST(JpkMapReader, SingleCurveReaderRefusesAMap) {
  try {
    ReadAfmCurve(AfmData(kMap2x2));
    FAIL() << "no refusal";
  } catch (const AfmDataError& error) {
    EXPECT_EQ(std::string(error.what()), std::string(kMap2x2) +
                                             ": the file holds 4 curves (a jpk-force-map); read them with ReadAfmFile");
  }
}

// --- Synthetic variants: a real file with one member rewritten, repacked as a stored ZIP. ---

std::uint32_t Crc32(std::string_view data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char c : data) {
    crc ^= static_cast<unsigned char>(c);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void Put(std::string& out, std::uint32_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xFFu));
}

// A stored (uncompressed) ZIP of `members` (name, contents), in order.
std::string StoredZip(const std::vector<std::pair<std::string, std::string>>& members) {
  std::string out;
  std::string directory;
  for (const auto& [name, data] : members) {
    const auto offset = static_cast<std::uint32_t>(out.size());
    const std::uint32_t crc = Crc32(data);
    const auto size = static_cast<std::uint32_t>(data.size());
    const auto name_size = static_cast<std::uint32_t>(name.size());
    Put(out, 0x04034b50u, 4), Put(out, 20, 2), Put(out, 0, 2), Put(out, 0, 2), Put(out, 0, 4);
    Put(out, crc, 4), Put(out, size, 4), Put(out, size, 4), Put(out, name_size, 2), Put(out, 0, 2);
    out += name;
    out += data;
    Put(directory, 0x02014b50u, 4), Put(directory, 20, 2), Put(directory, 20, 2), Put(directory, 0, 2);
    Put(directory, 0, 2), Put(directory, 0, 4), Put(directory, crc, 4), Put(directory, size, 4);
    Put(directory, size, 4), Put(directory, name_size, 2), Put(directory, 0, 2), Put(directory, 0, 2);
    Put(directory, 0, 2), Put(directory, 0, 2), Put(directory, 0, 4), Put(directory, offset, 4);
    directory += name;
  }
  const auto directory_offset = static_cast<std::uint32_t>(out.size());
  out += directory;
  Put(out, 0x06054b50u, 4), Put(out, 0, 2), Put(out, 0, 2);
  Put(out, static_cast<std::uint32_t>(members.size()), 2), Put(out, static_cast<std::uint32_t>(members.size()), 2);
  Put(out, static_cast<std::uint32_t>(directory.size()), 4), Put(out, directory_offset, 4), Put(out, 0, 2);
  return out;
}

// The members of the real file `name`, each passed through `edit(member name, contents)`; members for which
// `keep` is false are left out.
template <typename Edit, typename Keep>
std::string Rewritten(const std::string& name, Edit edit, Keep keep) {
  const std::string bytes = FileContents(AfmData(name));
  const ZipArchive zip(bytes, name);
  std::vector<std::pair<std::string, std::string>> members;
  for (const std::string& member : zip.Names()) {
    if (member.empty() || member.back() == '/' || !keep(member)) continue;
    members.emplace_back(member, edit(member, zip.Read(member)));
  }
  return StoredZip(members);
}

std::string WithoutLine(std::string text, std::string_view key) {
  const std::size_t start = text.find(key);
  if (start == std::string::npos) return text;
  const std::size_t end = text.find('\n', start);
  return text.erase(start, end == std::string::npos ? std::string::npos : end + 1 - start);
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

const auto kKeepAll = [](const std::string&) { return true; };

// The real file `name` with the first `from` in `member` replaced by `to`.
std::string WithReplaced(const std::string& name, const std::string& member, const std::string& from,
                         const std::string& to) {
  return Rewritten(
      name,
      [&](const std::string& each, std::string text) {
        return each == member ? Replaced(std::move(text), from, to) : text;
      },
      kKeepAll);
}

TEST(JpkMapReader, StylesOnlyInTheMainHeader) {
  // The 2015 variant proper: segment headers without style or segment-header-info reference, so only
  // header.properties' force-scan-series.header.force-settings.segment.N.style names the segments.
  const std::string bytes = Rewritten(
      k2015,
      [](const std::string& member, std::string text) {
        return member.find("segment-header.properties") == std::string::npos
                   ? text
                   : WithoutLine(std::move(text), "force-segment-header.force-segment-header-info.*");
      },
      kKeepAll);
  EXPECT_THAT(bytes, ::testing::Not(::testing::HasSubstr("force-segment-header.force-segment-header-info.*")));
  const AfmCurve curve = ParseJpkForce(bytes, "styles-in-main-header.jpk-force", {});
  ASSERT_EQ(curve.segments.size(), 2u);
  EXPECT_EQ(curve.segments[0].kind, SegmentKind::kApproach);
  EXPECT_EQ(curve.segments[1].kind, SegmentKind::kRetract);
  EXPECT_EQ(curve.segments[0].name, "extend-spm");
  EXPECT_EQ(curve.segments[1].name, "retract-spm");
  EXPECT_EQ(curve.segments[0].size(), 10000u);
}

TEST(JpkMapReader, HeaderDeclaresMoreSegmentsThanTheArchiveHolds) {
  const std::string bytes =
      WithReplaced(k2015, "header.properties", "force-segments.count=2", "force-segments.count=3");
  const AfmFile file = ParseJpkFile(bytes, "three-declared.jpk-force", {});
  ASSERT_EQ(file.curves.size(), 1u);
  EXPECT_EQ(file.curves[0].segments.size(), 2u);
  EXPECT_THAT(file.curves[0].metadata.warnings,
              ::testing::ElementsAre("the header declares 3 segments, the archive holds 2; read the 2 present"));
  EXPECT_TRUE(ReadAfmFile(AfmData(k2015)).curves[0].metadata.warnings.empty());
}

std::string ErrorOfParse(const std::string& bytes, const std::string& name) {
  try {
    ParseJpkFile(bytes, name, {});
  } catch (const AfmDataError& error) {
    return error.what();
  }
  return "";
}

TEST(JpkMapReader, RefusesDamagedMapsInOneLine) {
  // A map pixel whose data file is missing: the message names the file, the pixel and the member.
  const std::string missing_data = Rewritten(
      kMap2x2, [](const std::string&, std::string text) { return text; },
      [](const std::string& member) { return member != "index/1/segments/0/channels/vDeflection.dat"; });
  EXPECT_EQ(ErrorOfParse(missing_data, "map.jpk-force-map"),
            "map.jpk-force-map: curve 1 (index/1/): the archive has no member "
            "'index/1/segments/0/channels/vDeflection.dat'; the file is incomplete");
  const std::string no_pixels =
      Rewritten(kMap2x2, [](const std::string&, std::string text) { return text; },
                [](const std::string& member) { return member.rfind("index/", 0) != 0; });
  EXPECT_EQ(ErrorOfParse(no_pixels, "map.jpk-force-map"),
            "map.jpk-force-map: the force-scan-map holds no curves (no index/<n>/header.properties)");
  const std::string unknown_type =
      WithReplaced(kMap2x2, "header.properties", "type=force-scan-map", "type=spm-image");
  EXPECT_THAT(ErrorOfParse(unknown_type, "image.jpk-force-map"),
              ::testing::StartsWith("image.jpk-force-map: file type 'spm-image' is not a JPK force curve or map"));
  const std::string outside =
      WithReplaced(kMap2x2, "index/3/header.properties", "position-index=99", "position-index=100");
  EXPECT_EQ(ErrorOfParse(outside, "map.jpk-force-map"),
            "map.jpk-force-map: curve 3 (index/3/): position index 100 lies outside the 10 x 10 grid");
}

TEST(JpkMapReader, DetectsMapsByContentAndExtension) {
  const std::string bytes = FileContents(AfmData(kQiData));
  EXPECT_EQ(DetectAfmFileFormat("renamed.bin", std::string_view(bytes).substr(0, 64)), AfmFileFormat::kJpkForce);
  EXPECT_EQ(DetectAfmFileFormat("a.jpk-qi-data", ""), AfmFileFormat::kJpkForce);
  EXPECT_EQ(DetectAfmFileFormat("a.JPK-FORCE-MAP", ""), AfmFileFormat::kJpkForce);
  EXPECT_EQ(DetectAfmFileFormat("a.jpk-qi-series", ""), AfmFileFormat::kJpkForce);
}

}  // namespace
}  // namespace nanoteleop::identification
