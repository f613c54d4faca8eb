#include "ptv/io/tracks_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <string_view>

#include "ptv/core/error.hpp"

namespace ptv::io {
namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// %.17g (general format, 17 significant digits): enough that reading the
/// text back gives the same double. to_chars gives printf's text, faster.
void append_number(std::string& out, double v) {
  char buffer[40];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 17);
  out.append(buffer, r.ptr);
}

void append_integer(std::string& out, std::int64_t v) {
  char buffer[24];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, r.ptr);
}

/// "file:line: column 'name'"
std::string cell_where(const std::string& file, std::size_t line, const std::string& column) {
  return file + ":" + std::to_string(line) + ": column '" + column + "'";
}

/// A finite double from the whole cell, or InputError naming the cell.
double parse_number(std::string_view s, const std::string& file, std::size_t line, const std::string& column) {
  if (s.empty()) throw InputError(cell_where(file, line, column) + ": empty cell (a number is required)");
  double v = 0;
  const char* first = s.data();
  if (*first == '+') ++first;  // from_chars does not take a leading '+'
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    throw InputError(cell_where(file, line, column) + ": not a number: '" + std::string(s) + "'");
  if (!std::isfinite(v)) throw InputError(cell_where(file, line, column) + ": not a finite number: '" + std::string(s) + "'");
  return v;
}

std::int64_t parse_integer(std::string_view s, const std::string& file, std::size_t line, const std::string& column) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc() && end == s.data() + s.size() && !s.empty()) return v;
  // pandas writes integer columns holding NaN as floats ("3.0"): accept integral values.
  const double d = parse_number(s, file, line, column);
  if (d != std::floor(d) || std::fabs(d) > 9.0e15)
    throw InputError(cell_where(file, line, column) + ": expected an integer, got '" + std::string(s) + "'");
  return static_cast<std::int64_t>(d);
}

/// Streams the data rows of a CSV file: header first; blank lines and lines
/// starting with '#' skipped; cells trimmed; quotes refused.
class CsvLines {
 public:
  explicit CsvLines(const std::filesystem::path& path) : in_(path, std::ios::binary), where_(path.string()) {
    if (!in_) throw InputError(describe(where_, "cannot open file"));
    if (!read_line()) throw InputError(describe(where_, "empty file (no header row)"));
    for (std::size_t i = 0; i < cells_.size(); ++i) {
      if (cells_[i].empty())
        throw InputError(where_ + ":" + std::to_string(line_) + ": header column " + std::to_string(i + 1) + " is empty");
      for (std::size_t j = 0; j < i; ++j)
        if (cells_[j] == cells_[i])
          throw InputError(where_ + ":" + std::to_string(line_) + ": duplicate column '" + std::string(cells_[i]) + "'");
      columns_.emplace_back(cells_[i]);
    }
  }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& where() const { return where_; }
  std::size_t line() const { return line_; }
  const std::vector<std::string_view>& cells() const { return cells_; }
  std::optional<std::size_t> find(const std::string& name) const {
    for (std::size_t i = 0; i < columns_.size(); ++i)
      if (columns_[i] == name) return i;
    return std::nullopt;
  }
  std::size_t require(const std::string& name) const {
    if (auto i = find(name)) return *i;
    std::string have;
    for (const auto& c : columns_) have += (have.empty() ? "" : ",") + c;
    throw InputError(describe(where_, "missing column '" + name + "' (columns: " + have + ")"));
  }
  /// Next data row into cells(); false at the end of the file.
  bool next() {
    if (!read_line()) return false;
    if (cells_.size() != columns_.size())
      throw InputError(where_ + ":" + std::to_string(line_) + ": " + std::to_string(cells_.size()) +
                       " cells but the header has " + std::to_string(columns_.size()) + " columns");
    return true;
  }
  double number(std::size_t col) const { return parse_number(cells_[col], where_, line_, columns_[col]); }
  std::int64_t integer(std::size_t col) const { return parse_integer(cells_[col], where_, line_, columns_[col]); }

 private:
  bool read_line() {
    while (std::getline(in_, text_)) {
      ++line_;
      std::string_view content(text_);
      if (line_ == 1 && content.substr(0, 3) == "\xEF\xBB\xBF") content.remove_prefix(3);  // UTF-8 BOM (spreadsheets)
      content = trim(content);
      if (content.empty() || content[0] == '#') continue;
      if (content.find('"') != std::string_view::npos)
        throw InputError(where_ + ":" + std::to_string(line_) + ": quoted cells are not supported");
      cells_.clear();
      for (;;) {
        const auto comma = content.find(',');
        cells_.push_back(trim(content.substr(0, comma)));
        if (comma == std::string_view::npos) break;
        content.remove_prefix(comma + 1);
      }
      return true;
    }
    if (in_.bad()) throw InputError(describe(where_, "read error"));
    return false;
  }

  std::ifstream in_;
  std::string where_, text_;
  std::size_t line_ = 0;
  std::vector<std::string> columns_;
  std::vector<std::string_view> cells_;
};

/// A text file written to PATH.tmp-* and renamed into place by commit();
/// removed if destroyed before (an exception on the way).
class AtomicTextFile {
 public:
  explicit AtomicTextFile(const std::filesystem::path& path)
      : final_(path), temp_(path.string() + ".tmp-" + std::to_string(std::random_device{}() % 1000000000u)) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw InputError(describe(final_.string(), "cannot create file (" + temp_.string() + ")"));
  }
  ~AtomicTextFile() {
    if (committed_) return;
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
  AtomicTextFile(const AtomicTextFile&) = delete;
  AtomicTextFile& operator=(const AtomicTextFile&) = delete;
  void write(const std::string& text) {
    out_.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out_) throw InputError(describe(final_.string(), "write failed (disk full?)"));
  }
  void commit() {
    out_.close();
    if (!out_) throw InputError(describe(final_.string(), "write failed on close"));
    std::error_code ec;
    std::filesystem::rename(temp_, final_, ec);
    if (ec) throw InputError(describe(final_.string(), "cannot move the finished file into place: " + ec.message()));
    committed_ = true;
  }

 private:
  std::filesystem::path final_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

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
  return parse_number(rows[row][col], where, line_of(row), columns[col]);
}

CsvTable read_csv(const std::filesystem::path& path) {
  CsvLines lines(path);
  CsvTable t;
  t.where = lines.where();
  t.columns = lines.columns();
  while (lines.next()) {
    t.rows.emplace_back(lines.cells().begin(), lines.cells().end());
    t.lines.push_back(lines.line());
  }
  return t;
}

void write_tracks_csv(const std::filesystem::path& path, const PixelTracks& tracks, const Trajectories* physical) {
  const std::string where = path.string();
  if (physical && physical->points.size() != tracks.size())
    throw InputError(describe(where, "physical table has " + std::to_string(physical->points.size()) +
                                         " rows but the pixel table has " + std::to_string(tracks.size())));
  // Streamed through a 1 MB buffer into a temporary beside the target, renamed
  // at the end: memory stays flat and readers never see half a file.
  AtomicTextFile file(path);
  std::string out = physical ? "frame,particle,x,y,r,time_s,x_mm,y_mm\n" : "frame,particle,x,y,r\n";
  constexpr std::size_t kFlushBytes = 1 << 20;
  out.reserve(kFlushBytes + 256);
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
    if (out.size() >= kFlushBytes) {
      file.write(out);
      out.clear();
    }
  }
  file.write(out);
  file.commit();
}

TracksCsv read_tracks_csv(const std::filesystem::path& path) {
  // Streamed row by row: a tracks file can hold millions of rows.
  CsvLines in(path);
  const std::size_t c_frame = in.require("frame"), c_particle = in.require("particle"), c_x = in.require("x"),
                    c_y = in.require("y"), c_r = in.require("r");
  const auto c_quality = in.find("quality");
  const auto c_time = in.find("time_s"), c_xmm = in.find("x_mm"), c_ymm = in.find("y_mm");
  const bool physical = c_time || c_xmm || c_ymm;
  if (physical && !(c_time && c_xmm && c_ymm)) {
    // One physical column without the others is a broken file, not a pixel-only one.
    in.require(c_time ? (c_xmm ? "y_mm" : "x_mm") : "time_s");
  }
  TracksCsv result;
  if (physical) result.physical.emplace();
  while (in.next()) {
    PixelTrackPoint p;
    p.frame = in.integer(c_frame);
    p.particle = in.integer(c_particle);
    if (p.particle < 0)
      throw InputError(cell_where(in.where(), in.line(), "particle") + ": negative particle id " + std::to_string(p.particle));
    p.x = in.number(c_x);
    p.y = in.number(c_y);
    p.r = in.number(c_r);
    if (c_quality) p.quality = in.number(*c_quality);
    result.pixels.push_back(p);
    if (physical) {
      TrajectoryPoint q;
      q.frame = p.frame;
      q.id = p.particle;
      q.time_s = in.number(*c_time);
      q.x_mm = in.number(*c_xmm);
      q.y_mm = in.number(*c_ymm);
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
