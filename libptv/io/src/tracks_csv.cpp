#include "ptv/io/tracks_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::io {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

/// %.17g: enough digits that reading the text back gives the same double.
void append_number(std::string& out, double v) {
  char buffer[40];
  const int n = std::snprintf(buffer, sizeof buffer, "%.17g", v);
  out.append(buffer, static_cast<std::size_t>(n));
}

void append_integer(std::string& out, std::int64_t v) { out += std::to_string(v); }

std::string cell_where(const CsvTable& t, std::size_t row, std::size_t col) {
  return t.where + ":" + std::to_string(t.line_of(row)) + ": column '" + t.columns[col] + "'";
}

std::int64_t integer_cell(const CsvTable& t, std::size_t row, std::size_t col) {
  const std::string& s = t.rows[row][col];
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc() && end == s.data() + s.size() && !s.empty()) return v;
  // pandas writes integer columns holding NaN as floats ("3.0"): accept integral values.
  const double d = t.number(row, col);
  if (d != std::floor(d) || std::fabs(d) > 9.0e15)
    throw InputError(cell_where(t, row, col) + ": expected an integer, got '" + s + "'");
  return static_cast<std::int64_t>(d);
}

}  // namespace

std::size_t CsvTable::line_of(std::size_t row) const { return row < lines.size() ? lines[row] : 0; }

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  std::string have;
  for (const auto& c : columns) have += (have.empty() ? "" : ",") + c;
  throw InputError(describe(where, "missing column '" + name + "' (columns: " + have + ")"));
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  if (row >= rows.size() || col >= columns.size())
    throw InputError(describe(where, "cell (" + std::to_string(row) + ", " + std::to_string(col) + ") out of range"));
  const std::string& s = rows[row][col];
  if (s.empty()) throw InputError(cell_where(*this, row, col) + ": empty cell (a number is required)");
  double v = 0;
  const char* first = s.data();
  if (*first == '+') ++first;  // from_chars does not take a leading '+'
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    throw InputError(cell_where(*this, row, col) + ": not a number: '" + s + "'");
  if (!std::isfinite(v)) throw InputError(cell_where(*this, row, col) + ": not a finite number: '" + s + "'");
  return v;
}

CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(describe(path.string(), "cannot open file"));
  CsvTable t;
  t.where = path.string();
  std::string line;
  std::size_t line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM (spreadsheets)
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    if (content.find('"') != std::string::npos)
      throw InputError(t.where + ":" + std::to_string(line_number) + ": quoted cells are not supported");
    auto cells = split(content);
    if (!have_header) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty())
          throw InputError(t.where + ":" + std::to_string(line_number) + ": header column " + std::to_string(i + 1) + " is empty");
        for (std::size_t j = 0; j < i; ++j)
          if (cells[j] == cells[i])
            throw InputError(t.where + ":" + std::to_string(line_number) + ": duplicate column '" + cells[i] + "'");
      }
      t.columns = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError(t.where + ":" + std::to_string(line_number) + ": " + std::to_string(cells.size()) +
                       " cells but the header has " + std::to_string(t.columns.size()) + " columns");
    t.rows.push_back(std::move(cells));
    t.lines.push_back(line_number);
  }
  if (in.bad()) throw InputError(describe(t.where, "read error"));
  if (!have_header) throw InputError(describe(t.where, "empty file (no header row)"));
  return t;
}

void write_tracks_csv(const std::filesystem::path& path, const PixelTracks& tracks, const Trajectories* physical) {
  const std::string where = path.string();
  if (physical && physical->points.size() != tracks.size())
    throw InputError(describe(where, "physical table has " + std::to_string(physical->points.size()) +
                                         " rows but the pixel table has " + std::to_string(tracks.size())));
  std::string out = physical ? "frame,particle,x,y,r,time_s,x_mm,y_mm\n" : "frame,particle,x,y,r\n";
  out.reserve(out.size() + tracks.size() * (physical ? 120 : 70));
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const auto& p = tracks[i];
    auto bad = [&](const std::string& what) {
      throw InputError(describe(where, "row " + std::to_string(i) + " (frame " + std::to_string(p.frame) + ", particle " +
                                           std::to_string(p.particle) + "): " + what));
    };
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.r)) bad("pixel position or radius is not finite");
    append_integer(out, p.frame);
    out += ',';
    append_integer(out, p.particle);
    out += ',';
    append_number(out, p.x);
    out += ',';
    append_number(out, p.y);
    out += ',';
    append_number(out, p.r);
    if (physical) {
      const auto& q = physical->points[i];
      if (q.frame != p.frame || q.id != p.particle)
        bad("physical row is frame " + std::to_string(q.frame) + ", id " + std::to_string(q.id) +
            " (tables not parallel)");
      if (!std::isfinite(q.time_s) || !std::isfinite(q.x_mm) || !std::isfinite(q.y_mm)) bad("physical value is not finite");
      out += ',';
      append_number(out, q.time_s);
      out += ',';
      append_number(out, q.x_mm);
      out += ',';
      append_number(out, q.y_mm);
    }
    out += '\n';
  }
  write_text_atomic(path, out);
}

TracksCsv read_tracks_csv(const std::filesystem::path& path) {
  const CsvTable t = read_csv(path);
  const std::size_t c_frame = t.column("frame"), c_particle = t.column("particle"), c_x = t.column("x"),
                    c_y = t.column("y"), c_r = t.column("r");
  auto optional_column = [&](const char* name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < t.columns.size(); ++i)
      if (t.columns[i] == name) return i;
    return std::nullopt;
  };
  const auto c_quality = optional_column("quality");
  const auto c_time = optional_column("time_s"), c_xmm = optional_column("x_mm"), c_ymm = optional_column("y_mm");
  const bool physical = c_time || c_xmm || c_ymm;
  if (physical && !(c_time && c_xmm && c_ymm)) {
    // One physical column without the others is a broken file, not a pixel-only one.
    t.column(c_time ? (c_xmm ? "y_mm" : "x_mm") : "time_s");
  }
  TracksCsv result;
  result.pixels.reserve(t.rows.size());
  if (physical) result.physical.emplace();
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    PixelTrackPoint p;
    p.frame = integer_cell(t, i, c_frame);
    p.particle = integer_cell(t, i, c_particle);
    if (p.particle < 0) throw InputError(cell_where(t, i, c_particle) + ": negative particle id " + std::to_string(p.particle));
    p.x = t.number(i, c_x);
    p.y = t.number(i, c_y);
    p.r = t.number(i, c_r);
    if (c_quality) p.quality = t.number(i, *c_quality);
    result.pixels.push_back(p);
    if (physical) {
      TrajectoryPoint q;
      q.frame = p.frame;
      q.id = p.particle;
      q.time_s = t.number(i, *c_time);
      q.x_mm = t.number(i, *c_xmm);
      q.y_mm = t.number(i, *c_ymm);
      result.physical->points.push_back(q);
    }
  }
  if (physical) {
    // Mean interval per frame step over the table (the CSV has no nominal value).
    const auto& pts = result.physical->points;
    if (pts.size() >= 2 && pts.back().frame != pts.front().frame)
      result.physical->frame_interval_s =
          (pts.back().time_s - pts.front().time_s) / static_cast<double>(pts.back().frame - pts.front().frame);
  }
  return result;
}

}  // namespace ptv::io
