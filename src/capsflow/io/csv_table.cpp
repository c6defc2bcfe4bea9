#include "capsflow/io/csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "capsflow/core/error.hpp"

namespace capsflow::io {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      cells.push_back(trim(line.substr(start, i - start)));
      start = i + 1;
    }
  return cells;
}

// The cell as a number, NaN if it is not one (strtod also reads "nan", "inf").
double to_number(std::string_view cell) {
  if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::string s(cell);
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() ? x : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

CsvTable CsvTable::parse(std::string_view text, const std::string& source) {
  CsvTable t;
  t.source_ = source;
  std::size_t pos = 0;
  bool header = true;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    if (line.empty()) continue;
    const auto cells = split_cells(line);
    if (header) {
      for (const auto c : cells) {
        if (c.empty()) throw IoError(fmt::format("{}: the header line has an empty column name", source));
        if (std::find(t.names_.begin(), t.names_.end(), c) != t.names_.end())
          throw IoError(fmt::format("{}: column '{}' appears twice in the header", source, c));
        t.names_.emplace_back(c);
      }
      t.columns_.resize(t.names_.size());
      header = false;
      continue;
    }
    if (cells.size() != t.names_.size()) {
      ++t.skipped_;
      continue;
    }
    for (std::size_t i = 0; i < cells.size(); ++i) t.columns_[i].push_back(to_number(cells[i]));
  }
  if (header) throw IoError(fmt::format("{}: empty, no header line", source));
  return t;
}

CsvTable CsvTable::read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot read '{}': {}", file.string(), std::strerror(errno)));
  std::stringstream buf;
  buf << in.rdbuf();
  return parse(buf.str(), file.string());
}

bool CsvTable::has(const std::string& name) const {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) {
    std::string list;
    for (const auto& n : names_) {
      if (!list.empty()) list += ", ";
      list += n;
    }
    throw IoError(fmt::format("{}: no column '{}' (columns: {})", source_, name, list));
  }
  return columns_[static_cast<std::size_t>(it - names_.begin())];
}

}  // namespace capsflow::io
