#include "common/csv_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "common/error.h"

namespace nanoteleop::common {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(CsvTableTest, SplitCsvRowGroupsQuotesAndTrims) {
  EXPECT_THAT(SplitCsvRow(" a , \"b,c\" ,,d\r", ','), ElementsAre("a", "b,c", "", "d"));
  EXPECT_THAT(SplitCsvRow("x\ty z\t", '\t'), ElementsAre("x", "y z", ""));
  EXPECT_THAT(SplitCsvRow("", ';'), ElementsAre(""));
}

TEST(CsvTableTest, ReadsCommentsHeaderNumbersAndOneTextColumn) {
  const CsvTable table = ParseCsvTable(
      "# written by a test\n\nsequence,time_s,\"force, N\",segment\r\n0,0.5,-1e-9,approach\n# mid-file comment\n"
      "1,1.5,text,retract\n2,,+2,retract",
      "log.csv", "segment");
  EXPECT_EQ(table.source, "log.csv");
  EXPECT_THAT(table.columns, ElementsAre("sequence", "time_s", "force, N", "segment"));
  ASSERT_EQ(table.rows(), 3u);
  EXPECT_THAT(table.numeric[0], ElementsAre(0.0, 1.0, 2.0));
  EXPECT_EQ(table.numeric[1][0], 0.5);
  EXPECT_TRUE(std::isnan(table.numeric[1][2]));  // empty
  EXPECT_EQ(table.numeric[2][0], -1e-9);
  EXPECT_TRUE(std::isnan(table.numeric[2][1]));  // text
  EXPECT_EQ(table.numeric[2][2], 2.0);
  EXPECT_TRUE(std::isnan(table.numeric[3][0]));
  EXPECT_THAT(table.text, ElementsAre("approach", "retract", "retract"));
  EXPECT_EQ(table.ColumnList(), "sequence, time_s, force, N, segment");
}

TEST(CsvTableTest, DetectsTheDelimiterOnTheHeader) {
  const CsvTable tabs = ParseCsvTable("a\tb\n1\t2\n", "t");
  EXPECT_THAT(tabs.numeric[1], ElementsAre(2.0));
  const CsvTable semicolons = ParseCsvTable("a;b\n1;2,5\n", "s");  // ',' is a field's character here
  EXPECT_THAT(semicolons.numeric[0], ElementsAre(1.0));
  EXPECT_TRUE(std::isnan(semicolons.numeric[1][0]));
  EXPECT_TRUE(semicolons.text.empty());  // no text column asked for
}

TEST(CsvTableTest, FindsColumnsByNameOrPosition) {
  const CsvTable table = ParseCsvTable("Z,F,seg\n1,2,approach\n", "lab");
  EXPECT_EQ(table.Find("F"), 1u);
  EXPECT_EQ(table.Find("#1"), 0u);
  EXPECT_EQ(table.Find("#3"), 2u);
  EXPECT_EQ(table.Find("#4"), std::nullopt);
  EXPECT_EQ(table.Find("#0"), std::nullopt);
  EXPECT_EQ(table.Find("#x"), std::nullopt);
  EXPECT_EQ(table.Find("f"), std::nullopt);
}

std::string Message(const std::function<void()>& read) {
  try {
    read();
  } catch (const ValidationError& error) {
    return std::string("ValidationError: ") + error.what();
  } catch (const IoError& error) {
    return std::string("IoError: ") + error.what();
  }
  return "no error";
}

TEST(CsvTableTest, RefusalsNameTheSourceAndTheFix) {
  EXPECT_EQ(Message([] { ParseCsvTable("a,b\n1,2\n# note\n3\n", "lab.csv"); }),
            "ValidationError: lab.csv: line 4 has 1 fields, the header 2; fix the file");
  EXPECT_EQ(Message([] { ParseCsvTable("# only a comment\n\n", "lab.csv"); }),
            "ValidationError: lab.csv: no header line; the first line that is not a comment must name the columns");
  const std::string missing = (std::filesystem::temp_directory_path() / "nanoteleop-no-such-table.csv").string();
  EXPECT_EQ(Message([&] { ReadCsvTable(missing); }),
            "IoError: nanoteleop-no-such-table.csv: cannot open the file; check the path");
}

TEST(CsvTableTest, ReadsAFileUnderItsFileName) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "nanoteleop-csv-table-test.csv";
  std::ofstream(path) << "x,label\n1,a\n2,b\n";
  const CsvTable table = ReadCsvTable(path.string(), "label");
  std::filesystem::remove(path);
  EXPECT_EQ(table.source, "nanoteleop-csv-table-test.csv");
  EXPECT_THAT(table.numeric[0], ElementsAre(1.0, 2.0));
  EXPECT_THAT(table.text, ElementsAre("a", "b"));
}

}  // namespace
}  // namespace nanoteleop::common
