// Generic CSV/TSV reading with a column mapping and units (ParseGenericCsv / ReadAfmCurve). Values written as
// short decimals and scaled by a unit factor: compared at 1e-15 relative (one rounding of the factor product).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "identification/readers.h"

namespace nanoteleop::identification {
namespace {

// Approach from Z = 3 um down to 1 um (toward the sample, Z upward) then retract; force in nN rises at contact.
constexpr char kCsv[] =
    "t,Z,F,seg\n"
    "0,3,0.0,approach\n"
    "1,2.5,0.01,approach\n"
    "2,2,-0.01,approach\n"
    "3,1.5,0.5,approach\n"
    "4,1,2.0,approach\n"
    "5,1.5,0.4,retract\n"
    "6,2,-0.2,retract\n"
    "7,3,0.0,retract\n";

ReaderOptions Mapping() {
  ReaderOptions options;
  options.spring_constant_N_per_m = 0.1;
  options.csv_columns = {MakeCsvColumn("time", "t", "ms"), MakeCsvColumn("height", "Z", "um"),
                         MakeCsvColumn("force", "F", "nN"), MakeCsvColumn("segment", "seg", "")};
  return options;
}

std::string ErrorOf(std::string_view text, const ReaderOptions& options) {
  try {
    ParseGenericCsv(text, "/data/curve.csv", options);
  } catch (const AfmDataError& error) {
    return error.what();
  }
  return "";
}

TEST(CsvReader, MapsColumnsWithUnits) {
  const AfmCurve curve = ParseGenericCsv(kCsv, "/data/curve.csv", Mapping());
  ASSERT_EQ(curve.segments.size(), 2u);
  const AfmSegment& approach = curve.segments[0];
  EXPECT_EQ(approach.kind, SegmentKind::kApproach);
  EXPECT_EQ(curve.segments[1].kind, SegmentKind::kRetract);
  ASSERT_EQ(approach.size(), 5u);
  EXPECT_NEAR(approach.height_piezo_m[1], 2.5e-6, 1e-15 * 2.5e-6);
  EXPECT_NEAR(approach.force_N[4], 2.0e-9, 1e-15 * 2e-9);
  EXPECT_NEAR(approach.time_s[3], 3e-3, 1e-15 * 3e-3);
  EXPECT_NEAR(approach.deflection_m[4], 2.0e-9 / 0.1, 1e-15 * 2e-8);
  EXPECT_NEAR(approach.tip_position_m[4], 1e-6 + 2e-8, 1e-15 * 1e-6);
  EXPECT_EQ(curve.metadata.format, "csv");
}

TEST(CsvReader, TabDelimiterAndTowardSampleHeights) {
  // Heights counted toward the sample (extension) are negated by the auto direction.
  std::string tsv = "Z\tF\n0\t0\n1\t0\n2\t1\n3\t5\n2\t1\n1\t0\n";
  ReaderOptions options;
  options.spring_constant_N_per_m = 1.0;
  options.csv_columns = {MakeCsvColumn("height", "Z", "nm"), MakeCsvColumn("force", "F", "pN")};
  const AfmCurve curve = ParseGenericCsv(tsv, "x.tsv", options);
  ASSERT_EQ(curve.segments.size(), 2u);  // split at the turning point
  EXPECT_EQ(curve.segments[0].size(), 4u);
  EXPECT_GT(curve.segments[0].height_m().front(), curve.segments[0].height_m().back());
  EXPECT_NEAR(curve.segments[0].height_piezo_m[3], -3e-9, 1e-24);
  options.delimiter = ',';
  EXPECT_NE(ErrorOf(tsv, options).find("not in the header"), std::string::npos);
}

TEST(CsvReader, ColumnByIndexAndDeflectionInVolts) {
  ReaderOptions options;
  options.spring_constant_N_per_m = 0.1;
  options.sensitivity_m_per_V = 50e-9;
  options.csv_columns = {MakeCsvColumn("height", "#2", "um"), MakeCsvColumn("deflection", "#3", "V"),
                         MakeCsvColumn("segment", "#4", "")};
  const AfmCurve curve = ParseGenericCsv(kCsv, "c.csv", options);
  EXPECT_NEAR(curve.segments[0].deflection_m[4], 2.0 * 50e-9, 1e-15 * 1e-7);
  EXPECT_NEAR(curve.segments[0].force_N[4], 0.1 * 2.0 * 50e-9, 1e-15 * 1e-8);
}

TEST(CsvReader, Refusals) {
  ReaderOptions options = Mapping();
  options.csv_columns[2].column = "Force";
  const std::string unknown_column = ErrorOf(kCsv, options);
  EXPECT_EQ(unknown_column.rfind("curve.csv: column 'Force' (for force) is not in the header; the columns are 't', "
                                 "'Z', 'F', 'seg'",
                                 0),
            0u)
      << unknown_column;

  options = Mapping();
  options.csv_columns[2].unit = "um";
  const std::string mismatch = ErrorOf(kCsv, options);
  EXPECT_NE(mismatch.find("unit \"um\" of column 'F' (force)"), std::string::npos) << mismatch;
  EXPECT_NE(mismatch.find("expected a force"), std::string::npos) << mismatch;

  options = Mapping();
  options.csv_columns[0].quantity = "temperature";
  EXPECT_NE(ErrorOf(kCsv, options).find("unknown quantity 'temperature'"), std::string::npos);

  options = Mapping();
  options.csv_columns[1].unit = "furlong";
  EXPECT_NE(ErrorOf(kCsv, options).find("unit \"furlong\""), std::string::npos);

  options = Mapping();
  options.spring_constant_N_per_m.reset();
  EXPECT_THAT(ErrorOf(kCsv, options),
              ::testing::EndsWith("spring constant missing (a CSV carries none); give ReaderOptions.spring_constant_N_per_m"));

  options = Mapping();
  EXPECT_NE(ErrorOf("t,Z,F,seg\n0,3,0,approach\n1,2\n", options).find("line 3 has 2 fields"), std::string::npos);
  EXPECT_NE(ErrorOf("t,Z,F,seg\n0,3,nan,approach\n1,2,1,approach\n", options).find("non-finite"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,Z,F,seg\n0,3,x,approach\n", options).find("'x' is not a number"), std::string::npos);
  EXPECT_NE(ErrorOf("t,Z,F,seg\n0,3,1,approach\n", options).find("at least 2 are needed"), std::string::npos);

  options.csv_columns.clear();
  EXPECT_THAT(ErrorOf(kCsv, options),
              ::testing::EndsWith("needs a column mapping, e.g. force=F[nN], height=Z[um]; give ReaderOptions.csv_columns"));
}

}  // namespace
}  // namespace nanoteleop::identification
