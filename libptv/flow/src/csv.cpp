#include "csv.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::flow::detail {

namespace {
std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();  // trailing empty cell
  return cells;
}
}  // namespace

std::optional<std::size_t> Csv::find(const std::string& name) const {
  auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) return std::nullopt;
  return static_cast<std::size_t>(it - columns.begin());
}

std::size_t Csv::require(const std::string& name) const {
  if (auto i = find(name)) return *i;
  std::string header;
  for (const auto& c : columns) header += (header.empty() ? "" : ",") + c;
  throw InputError(describe(where, "missing column '" + name + "' (header is: " + header + ")"));
}

std::string Csv::at(std::size_t row) const { return where + " line " + std::to_string(lines.at(row)); }

Csv parse_csv(const std::string& text, const std::string& where) {
  Csv csv;
  csv.where = where;
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (t.find('"') != std::string::npos)
      throw InputError(describe(where + " line " + std::to_string(lineno), "quoted cells are not supported"));
    auto cells = split(t);
    if (!have_header) {
      for (const auto& c : cells)
        if (c.empty()) throw InputError(describe(where + " line " + std::to_string(lineno), "empty column name in header"));
      csv.columns = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != csv.columns.size())
      throw InputError(describe(where + " line " + std::to_string(lineno),
                                "has " + std::to_string(cells.size()) + " cells, header has " +
                                    std::to_string(csv.columns.size())));
    csv.rows.push_back(std::move(cells));
    csv.lines.push_back(lineno);
  }
  if (!have_header) throw InputError(describe(where, "no header line (empty file?)"));
  return csv;
}

Csv read_csv(const std::filesystem::path& path) { return parse_csv(read_text(path), path.string()); }

Cell parse_number(const std::string& cell, double& out) {
  if (cell.empty()) return Cell::empty;
  std::string lower = cell;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "nan" || lower == "-nan") return Cell::nan;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size() || errno == ERANGE || !std::isfinite(v)) return Cell::bad;
  out = v;
  return Cell::number;
}

}  // namespace ptv::flow::detail
