#pragma once
// The one strict CSV reader of the project (tracks tables, load-cell series,
// runs tables, LAMMPS-derived tables).
//
// Format: the first non-blank, non-'#' line is the header (a UTF-8 BOM is
// ignored); cells are separated by ',' and trimmed of spaces, tabs and CR;
// blank lines and lines starting with '#' are skipped; quotes are refused.
// Header cells must be non-empty and distinct, except the first, which may be
// empty: the unnamed index column that pandas' DataFrame.to_csv writes. A row with a different number
// of cells than the header is an InputError. Every message starts with
// "FILE:LINE" (as compilers write it) and names the column and the value
// (quoted to at most 200 bytes). A line may hold at most 1 MiB; a file must be
// a regular file (not /dev/zero, a FIFO) and is noted as an input of the run.
#include <cstdint>
#include <filesystem>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ptv::csv {

/// What a cell holds, for readers that treat empty or NaN cells as gaps.
enum class Cell { number, empty, nan, bad };

/// Classifies a whole cell: "" -> empty, "nan"/"NaN"/"-nan" -> nan, a finite
/// double filling the cell (a leading '+' allowed) -> number (`out` set),
/// anything else (trailing junk, inf, out of range) -> bad.
Cell classify(std::string_view cell, double& out);

/// Streams the data rows of a CSV file or text, one row at a time: memory
/// stays flat for tables of millions of rows.
class Reader {
 public:
  /// The longest line read (bytes): longer is an InputError, before it is held.
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

  /// Opens `path` and reads its header; InputError if it cannot be opened or is empty.
  explicit Reader(const std::filesystem::path& path);
  /// Reads CSV `text`; `where` names it in messages.
  Reader(const std::string& text, std::string where);

  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& where() const { return where_; }
  /// 1-based file line of the current row (of the header before next()).
  std::size_t line() const { return line_; }
  /// "FILE:LINE" of the current row, the prefix of every message about it.
  std::string at() const;

  /// Index of column `name`, or nullopt.
  std::optional<std::size_t> find(const std::string& name) const;
  /// Index of column `name`; InputError naming the file and listing the header otherwise.
  std::size_t require(const std::string& name) const;

  /// Advances to the next data row; false at the end.
  bool next();
  /// Cells of the current row (views valid until the next call to next()).
  const std::vector<std::string_view>& cells() const { return cells_; }
  /// Cell `col` as a finite double; InputError naming file, line, column and value otherwise.
  double number(std::size_t col) const;
  /// Cell `col` as an integer ("3.0" accepted, as pandas writes integer columns).
  std::int64_t integer(std::size_t col) const;

 private:
  void read_header();
  bool read_line();
  bool getline_bounded();

  std::unique_ptr<std::istream> in_;
  std::string where_, text_;
  std::size_t line_ = 0;
  std::vector<std::string> columns_;
  std::vector<std::string_view> cells_;
};

/// A whole table in memory, for small files (runs tables, load-cell series).
struct Table {
  std::string where;                           ///< file name, for messages
  std::vector<std::string> columns;            ///< header cells
  std::vector<std::vector<std::string>> rows;  ///< data cells, each columns.size() long
  std::vector<std::size_t> lines;              ///< 1-based file line of each row

  std::optional<std::size_t> find(const std::string& name) const;
  std::size_t require(const std::string& name) const;
  /// "FILE:LINE" of data row `row`.
  std::string at(std::size_t row) const;
  /// Cell (row, col) as a finite double; InputError naming file, line, column, value otherwise.
  double number(std::size_t row, std::size_t col) const;
};

/// Reads a whole table (format above).
Table read_table(const std::filesystem::path& path);
/// The same from text; `where` names it in messages.
Table parse_table(const std::string& text, const std::string& where);

}  // namespace ptv::csv
