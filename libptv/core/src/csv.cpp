#include "ptv/core/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/inputs.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::csv {
namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string located(const std::string& where, std::size_t line) { return where + ":" + std::to_string(line); }

std::string cell_where(const std::string& where, std::size_t line, const std::string& column) {
  return located(where, line) + ": column '" + column + "'";
}

std::optional<std::size_t> index_of(const std::vector<std::string>& columns, const std::string& name) {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  return std::nullopt;
}

std::size_t require_column(const std::vector<std::string>& columns, const std::string& name, const std::string& where) {
  if (auto i = index_of(columns, name)) return *i;
  std::string have;
  for (const auto& c : columns) have += (have.empty() ? "" : ",") + c;
  throw InputError(describe(where, "missing column '" + name + "' (columns: " + shortened(have) + ")"));
}

/// A finite double from the whole cell, or InputError naming the cell.
double parse_number(std::string_view s, const std::string& where, std::size_t line, const std::string& column) {
  double v = 0;
  switch (classify(s, v)) {
    case Cell::number:
      return v;
    case Cell::empty:
      throw InputError(cell_where(where, line, column) + ": empty cell (a number is required)");
    case Cell::nan:
    case Cell::bad:
      break;
  }
  throw InputError(cell_where(where, line, column) + ": not a finite number: " + quoted_text(s));
}

}  // namespace

Cell classify(std::string_view s, double& out) {
  if (s.empty()) return Cell::empty;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;  // from_chars does not take a leading '+'
  double v = 0;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (ec == std::errc() && end == last) {
    if (std::isnan(v)) return Cell::nan;  // from_chars reads "nan" and "-nan"
    if (!std::isfinite(v)) return Cell::bad;
    out = v;
    return Cell::number;
  }
  return Cell::bad;
}

Reader::Reader(const std::filesystem::path& path)
    : where_(path.string()) {
  if (const auto why = unreadable_reason(path); !why.empty()) throw InputError(describe(where_, "cannot open file: " + why));
  if (const auto why = not_regular_reason(path); !why.empty()) throw InputError(describe(where_, why));
  note_input(path);
  in_ = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*in_) throw InputError(describe(where_, "cannot open file"));
  read_header();
}

Reader::Reader(const std::string& text, std::string where)
    : in_(std::make_unique<std::istringstream>(text)), where_(std::move(where)) {
  read_header();
}

void Reader::read_header() {
  if (!read_line()) throw InputError(describe(where_, "empty file (no header row)"));
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    // pandas' DataFrame.to_csv writes its index as an unnamed first column.
    if (cells_[i].empty() && i == 0 && cells_.size() > 1) {
      columns_.emplace_back("");
      continue;
    }
    if (cells_[i].empty()) throw InputError(at() + ": header column " + std::to_string(i + 1) + " is empty");
    if (index_of(columns_, std::string(cells_[i])))
      throw InputError(at() + ": duplicate column " + quoted_text(cells_[i]));
    columns_.emplace_back(cells_[i]);
  }
}

std::string Reader::at() const { return located(where_, line_); }

std::optional<std::size_t> Reader::find(const std::string& name) const { return index_of(columns_, name); }

std::size_t Reader::require(const std::string& name) const { return require_column(columns_, name, where_); }

bool Reader::next() {
  if (!read_line()) return false;
  if (cells_.size() != columns_.size())
    throw InputError(at() + ": " + std::to_string(cells_.size()) + " cells but the header has " +
                     std::to_string(columns_.size()) + " columns");
  return true;
}

double Reader::number(std::size_t col) const { return parse_number(cells_.at(col), where_, line_, columns_.at(col)); }

std::int64_t Reader::integer(std::size_t col) const {
  const std::string_view s = cells_.at(col);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc() && end == s.data() + s.size() && !s.empty()) return v;
  // pandas writes integer columns holding NaN as floats ("3.0"): accept integral values.
  const double d = number(col);
  if (d != std::floor(d) || std::fabs(d) > 9.0e15)
    throw InputError(cell_where(where_, line_, columns_.at(col)) + ": expected an integer, got " + quoted_text(s));
  return static_cast<std::int64_t>(d);
}

// std::getline with a bound: a 2 GB file of NUL bytes (no newline) is one line
// that getline would hold whole in memory before the reader saw it.
bool Reader::getline_bounded() {
  text_.clear();
  auto* buf = in_->rdbuf();
  bool any = false;
  for (int c = buf->sbumpc(); c != std::char_traits<char>::eof(); c = buf->sbumpc()) {
    any = true;
    if (c == '\n') return true;
    if (text_.size() == kMaxLineBytes)
      throw InputError(located(where_, line_ + 1) + ": line longer than " + std::to_string(kMaxLineBytes) +
                       " bytes (not a CSV table of numbers?)");
    text_.push_back(static_cast<char>(c));
  }
  in_->setstate(std::ios::eofbit);
  return any;
}

bool Reader::read_line() {
  while (getline_bounded()) {
    ++line_;
    std::string_view content(text_);
    if (line_ == 1 && content.substr(0, 3) == "\xEF\xBB\xBF") content.remove_prefix(3);  // UTF-8 BOM (spreadsheets)
    content = trim(content);
    if (content.empty() || content[0] == '#') continue;
    if (content.find('"') != std::string_view::npos) throw InputError(at() + ": quoted cells are not supported");
    cells_.clear();
    for (;;) {
      const auto comma = content.find(',');
      cells_.push_back(trim(content.substr(0, comma)));
      if (comma == std::string_view::npos) break;
      content.remove_prefix(comma + 1);
    }
    return true;
  }
  if (in_->bad()) throw InputError(describe(where_, "read error"));
  return false;
}

std::optional<std::size_t> Table::find(const std::string& name) const { return index_of(columns, name); }

std::size_t Table::require(const std::string& name) const { return require_column(columns, name, where); }

std::string Table::at(std::size_t row) const { return located(where, lines.at(row)); }

double Table::number(std::size_t row, std::size_t col) const {
  return parse_number(rows.at(row).at(col), where, lines.at(row), columns.at(col));
}

namespace {
Table drain(Reader& in) {
  Table t;
  t.where = in.where();
  t.columns = in.columns();
  while (in.next()) {
    t.rows.emplace_back(in.cells().begin(), in.cells().end());
    t.lines.push_back(in.line());
  }
  return t;
}
}  // namespace

Table read_table(const std::filesystem::path& path) {
  Reader in(path);
  return drain(in);
}

Table parse_table(const std::string& text, const std::string& where) {
  Reader in(text, where);
  return drain(in);
}

}  // namespace ptv::csv
