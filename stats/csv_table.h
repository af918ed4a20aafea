// A small reader for numeric CSV files with a header row (RFC 4180 subset), as written by
// R's write.csv, pandas and kickbench itself (trials.csv).
//
// Format: the first non-blank line names the columns; names may be quoted ("x1"), must be
// non-empty and unique. Every further non-blank line is one row with exactly as many cells
// as the header. Cells are separated by ',', surrounding spaces and tabs are ignored, a cell
// may be quoted ("..." with "" for a quote; no line breaks inside quotes). CRLF line ends
// are accepted; blank lines are skipped. Cells are kept as text and parsed as numbers on
// demand, so a file may carry text columns (e.g. a status) next to the numeric ones.
//
// Errors (std::invalid_argument) are one line naming the file, the line (1-based, as in an
// editor) and/or the column, and the problem, e.g.
//   data.csv:7: column 'x2' (column 2): expected a number, got 'abc'
//   data.csv:7: column 'x2' (column 2): empty cell, expected a number
//   data.csv:9: ragged row: expected 2 cells as in the header, got 3
//   data.csv: missing column 'ball_rest_x_m' (columns: x1, x2)
// A CsvTable is immutable once read; const methods are thread-safe.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace kickbench::stats {

class CsvTable {
 public:
  // Reads and parses the file at `path`; errors name `path`.
  static CsvTable ReadFile(const std::string& path);
  // Parses `text`; errors name `source` (a file name or e.g. "<stdin>").
  static CsvTable Parse(std::string_view text, const std::string& source);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& column_names() const { return names_; }
  int num_columns() const { return static_cast<int>(names_.size()); }
  int num_rows() const { return static_cast<int>(rows_.size()); }

  bool HasColumn(std::string_view name) const;
  // 0-based index of the column; throws "missing column" naming the file and the columns.
  int ColumnIndex(std::string_view name) const;
  // The text of a cell (quotes removed, trimmed); row and column 0-based.
  const std::string& Cell(int row, int column) const;
  // The 1-based line of the file that holds `row` (0-based).
  int LineOfRow(int row) const { return lines_.at(row); }

  // The cell as a finite number; throws naming file, line and column otherwise.
  double Number(int row, int column) const;
  // A column as numbers, (num_rows).
  Eigen::VectorXd NumericColumn(std::string_view name) const;
  // The named columns as numbers, (num_rows x names.size()), in the order given.
  Eigen::MatrixXd NumericColumns(const std::vector<std::string>& names) const;
  // Every column as numbers, (num_rows x num_columns).
  Eigen::MatrixXd AllNumeric() const { return NumericColumns(names_); }

 private:
  std::string source_;
  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;
};

// Splits a comma-separated list such as the value of --columns ("a,b, c") into trimmed,
// non-empty names; throws std::invalid_argument for an empty name.
std::vector<std::string> SplitNameList(std::string_view list);

}  // namespace kickbench::stats
