#pragma once
// A comma-separated table read by column name: the time series a run writes
// (capsules.csv, fluid.csv) are read through the names in their header line,
// never by position, so adding a column does not break a reader.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace capsflow::io {

class CsvTable {
 public:
  // The first line names the columns; every later non-empty line is a row
  // of as many cells. A cell that is not a number reads as NaN; a row with
  // another cell count (a line cut short by a crash) is skipped and counted.
  // Throws IoError for an unreadable file or an empty or repeated header.
  static CsvTable read(const std::filesystem::path& file);
  static CsvTable parse(std::string_view text, const std::string& source);

  const std::vector<std::string>& names() const { return names_; }
  bool has(const std::string& name) const;
  // The column's values; IoError naming the source and the columns there are.
  const std::vector<double>& column(const std::string& name) const;
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  std::size_t skipped_rows() const { return skipped_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::size_t skipped_ = 0;
};

}  // namespace capsflow::io
