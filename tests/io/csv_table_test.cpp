// CsvTable: columns found by header name. Catches: reading by position (a
// reordered or extended header would give the wrong column), a cut-off last
// line taken as data, non-numbers read as 0, and silent missing columns.
#include "capsflow/io/csv_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "capsflow/core/error.hpp"

using capsflow::io::CsvTable;

TEST(CsvTable, ColumnsByName) {
  const auto t = CsvTable::parse("t,capsule,theta\n0,0,0.5\n0,1,-0.25\n0.5,0,1e-3\n", "x.csv");
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_TRUE(t.has("theta"));
  EXPECT_FALSE(t.has("phase"));
  EXPECT_EQ(t.column("capsule"), (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(t.column("theta"), (std::vector<double>{0.5, -0.25, 1e-3}));
  // The same data with the columns in another order reads the same.
  const auto u = CsvTable::parse("theta,t,capsule\n0.5,0,0\n-0.25,0,1\n1e-3,0.5,0\n", "y.csv");
  EXPECT_EQ(u.column("theta"), t.column("theta"));
  EXPECT_EQ(u.names(), (std::vector<std::string>{"theta", "t", "capsule"}));
}

TEST(CsvTable, CutLinesSkippedBlankLinesIgnoredNonNumbersNaN) {
  const auto t = CsvTable::parse("a, b\r\n1, 2\r\n\r\n3,x\n4,nan\n5", "z.csv");
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.skipped_rows(), 1u);  // "5": a line cut short
  EXPECT_EQ(t.column("a"), (std::vector<double>{1, 3, 4}));
  EXPECT_EQ(t.column("b")[0], 2.0);
  EXPECT_TRUE(std::isnan(t.column("b")[1]));
  EXPECT_TRUE(std::isnan(t.column("b")[2]));
}

TEST(CsvTable, ErrorsNameTheProblem) {
  try {
    (void)CsvTable::parse("t,theta\n0,1\n", "caps.csv").column("phase");
    FAIL() << "a missing column was not reported";
  } catch (const capsflow::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'phase' (columns: t, theta)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvTable::parse("", "e.csv"), capsflow::IoError);
  EXPECT_THROW(CsvTable::parse("a,a\n1,2\n", "d.csv"), capsflow::IoError);
  EXPECT_THROW(CsvTable::parse("a,,b\n1,2,3\n", "d.csv"), capsflow::IoError);
  EXPECT_THROW(CsvTable::read("/nonexistent/dir/file.csv"), capsflow::IoError);
}

TEST(CsvTable, ReadsAFile) {
  const auto p = std::filesystem::temp_directory_path() / "capsflow_csv_table_test.csv";
  std::ofstream(p) << "x,y\n1.5,2.5\n";
  const auto t = CsvTable::read(p);
  EXPECT_EQ(t.column("y"), (std::vector<double>{2.5}));
  std::filesystem::remove(p);
}
