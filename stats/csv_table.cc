#include "stats/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "text/echo.h"
#include "text/input_file.h"

namespace kickbench::stats {
namespace {

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// Splits one line into cells. Throws naming `where` ("file:line") on a quoting error.
std::vector<std::string> SplitLine(std::string_view line, const std::string& where) {
  std::vector<std::string> cells;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string cell;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            i += 2;
          } else {
            ++i;
            closed = true;
            break;
          }
        } else {
          cell += line[i++];
        }
      }
      if (!closed) throw std::invalid_argument(where + ": unterminated quoted cell");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',') {
        throw std::invalid_argument(where + ": unexpected text after the closing quote of cell " +
                                    std::to_string(cells.size() + 1));
      }
    } else {
      const std::size_t end = line.find(',', i);
      const std::string_view raw =
          line.substr(i, end == std::string_view::npos ? std::string_view::npos : end - i);
      cell = std::string(Trim(raw));
      i = end == std::string_view::npos ? line.size() : end;
    }
    cells.push_back(std::move(cell));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return cells;
}

bool IsBlank(std::string_view line) { return Trim(line).empty(); }

}  // namespace

CsvTable CsvTable::ReadFile(const std::string& path) {
  return Parse(text::ReadInputFile(path, path, path + ": cannot open the CSV file for reading"), path);
}

CsvTable CsvTable::Parse(std::string_view text, const std::string& source) {
  CsvTable table;
  table.source_ = source;
  bool have_header = false;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (IsBlank(line)) continue;
    const std::string where = source + ":" + std::to_string(line_number);
    std::vector<std::string> cells = SplitLine(line, where);
    if (!have_header) {
      for (std::size_t j = 0; j < cells.size(); ++j) {
        if (cells[j].empty()) {
          throw std::invalid_argument(where + ": header column " + std::to_string(j + 1) +
                                      " has an empty name");
        }
        for (std::size_t k = 0; k < j; ++k) {
          if (cells[k] == cells[j]) {
            throw std::invalid_argument(where + ": duplicate column name " + text::Quote(cells[j]) +
                                        " (columns " + std::to_string(k + 1) + " and " +
                                        std::to_string(j + 1) + ")");
          }
        }
      }
      table.names_ = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != table.names_.size()) {
      throw std::invalid_argument(where + ": ragged row: expected " +
                                  std::to_string(table.names_.size()) +
                                  " cells as in the header, got " + std::to_string(cells.size()));
    }
    table.rows_.push_back(std::move(cells));
    table.lines_.push_back(line_number);
  }
  if (!have_header) throw std::invalid_argument(source + ": empty file, expected a header row");
  if (table.rows_.empty()) {
    throw std::invalid_argument(source + ": no data rows after the header");
  }
  return table;
}

bool CsvTable::HasColumn(std::string_view name) const {
  for (const auto& n : names_) {
    if (n == name) return true;
  }
  return false;
}

int CsvTable::ColumnIndex(std::string_view name) const {
  for (std::size_t j = 0; j < names_.size(); ++j) {
    if (names_[j] == name) return static_cast<int>(j);
  }
  std::string available;
  for (std::size_t j = 0; j < names_.size(); ++j) available += (j ? ", " : "") + names_[j];
  throw std::invalid_argument(source_ + ": missing column " + text::Quote(name) +
                              " (columns: " + text::Echo(available) + ")");
}

const std::string& CsvTable::Cell(int row, int column) const { return rows_.at(row).at(column); }

double CsvTable::Number(int row, int column) const {
  const std::string& cell = Cell(row, column);
  const std::string where = source_ + ":" + std::to_string(lines_.at(row)) + ": column " +
                            text::Quote(names_.at(column)) + " (column " + std::to_string(column + 1) + ")";
  if (cell.empty()) throw std::invalid_argument(where + ": empty cell, expected a number");
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  if (*first == '+') ++first;  // from_chars does not take a leading '+'
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) {
    throw std::invalid_argument(where + ": number out of the range of doubles: " + text::Quote(cell));
  }
  if (ec != std::errc() || ptr != last) {
    throw std::invalid_argument(where + ": expected a number, got " + text::Quote(cell));
  }
  if (!std::isfinite(value)) {
    throw std::invalid_argument(where + ": expected a finite number, got " + text::Quote(cell));
  }
  return value;
}

Eigen::VectorXd CsvTable::NumericColumn(std::string_view name) const {
  const int j = ColumnIndex(name);
  Eigen::VectorXd values(num_rows());
  for (int i = 0; i < num_rows(); ++i) values(i) = Number(i, j);
  return values;
}

Eigen::MatrixXd CsvTable::NumericColumns(const std::vector<std::string>& names) const {
  Eigen::MatrixXd values(num_rows(), static_cast<Eigen::Index>(names.size()));
  for (std::size_t k = 0; k < names.size(); ++k) values.col(k) = NumericColumn(names[k]);
  return values;
}

std::vector<std::string> SplitNameList(std::string_view list) {
  std::vector<std::string> names;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = list.find(',', pos);
    const std::string_view item =
        Trim(list.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos));
    if (item.empty()) {
      throw std::invalid_argument("column list " + text::Quote(list) +
                                  ": expected comma-separated names, found an empty name");
    }
    names.emplace_back(item);
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return names;
}

}  // namespace kickbench::stats
