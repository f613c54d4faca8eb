#include "ptv/io/tracks_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <string_view>

#include "ptv/core/csv.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::io {
namespace {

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

/// A text file written to PATH.tmp-* and renamed into place by commit();
/// removed if destroyed before (an exception on the way).
class AtomicTextFile {
 public:
  explicit AtomicTextFile(const std::filesystem::path& path)
      : final_(path), shown_(display_path(path).string()),
        temp_(path.string() + ".tmp-" + std::to_string(std::random_device{}() % 1000000000u)) {
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw InputError(describe(shown_, "cannot create file"));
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
    if (!out_) throw InputError(describe(shown_, "write failed (disk full?)" + errno_text()));
  }
  void commit() {
    out_.close();
    if (!out_) throw InputError(describe(shown_, "write failed on close (disk full?)" + errno_text()));
    std::error_code ec;
    std::filesystem::rename(temp_, final_, ec);
    if (ec) throw InputError(describe(shown_, "cannot move the finished file into place: " + ec.message()));
    committed_ = true;
  }

 private:
  std::filesystem::path final_;
  std::string shown_;  // the path as the user will see it (not the staging folder)
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace

struct TracksCsvWriter::Impl {
  // Rows go out in blocks of about this many bytes: memory stays flat.
  static constexpr std::size_t kFlushBytes = 1 << 20;
  Impl(const std::filesystem::path& path, bool physical) : where(path.string()), physical(physical), file(path) {
    out = physical ? "frame,particle,x,y,r,time_s,x_mm,y_mm\n" : "frame,particle,x,y,r\n";
    out.reserve(kFlushBytes + 256);
  }
  std::string where;
  bool physical;
  AtomicTextFile file;
  std::string out;
  std::size_t rows = 0;
};

TracksCsvWriter::TracksCsvWriter(const std::filesystem::path& path, bool physical)
    : impl_(std::make_unique<Impl>(path, physical)) {}
TracksCsvWriter::~TracksCsvWriter() = default;

std::size_t TracksCsvWriter::rows() const { return impl_->rows; }

void TracksCsvWriter::append(const PixelTrackPoint* points, std::size_t n, const TrajectoryPoint* physical) {
  Impl& m = *impl_;
  if ((physical != nullptr) != m.physical)
    throw InputError(describe(m.where, m.physical ? "physical rows missing (the file has time_s,x_mm,y_mm columns)"
                                                  : "physical rows given to a file without physical columns"));
  std::string& out = m.out;
  for (std::size_t k = 0; k < n; ++k, ++m.rows) {
    const auto& p = points[k];
    auto bad = [&](const std::string& what) {
      throw InputError(describe(m.where, "row " + std::to_string(m.rows) + " (frame " + std::to_string(p.frame) +
                                             ", particle " + std::to_string(p.particle) + "): " + what));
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
      const auto& q = physical[k];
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
    if (out.size() >= Impl::kFlushBytes) {
      m.file.write(out);
      out.clear();
    }
  }
}

void TracksCsvWriter::append(const PixelTracks& points, const std::vector<TrajectoryPoint>* physical) {
  if (physical && physical->size() != points.size())
    throw InputError(describe(impl_->where, std::to_string(physical->size()) + " physical rows for " +
                                                std::to_string(points.size()) + " pixel rows"));
  append(points.data(), points.size(), physical ? physical->data() : nullptr);
}

void TracksCsvWriter::commit() {
  Impl& m = *impl_;
  m.file.write(m.out);
  m.out.clear();
  m.file.commit();
}

void write_tracks_csv(const std::filesystem::path& path, const PixelTracks& tracks, const Trajectories* physical) {
  if (physical && physical->points.size() != tracks.size())
    throw InputError(describe(path.string(), "physical table has " + std::to_string(physical->points.size()) +
                                                 " rows but the pixel table has " + std::to_string(tracks.size())));
  TracksCsvWriter writer(path, physical != nullptr);
  writer.append(tracks.data(), tracks.size(), physical ? physical->points.data() : nullptr);
  writer.commit();
}

TracksCsv read_tracks_csv(const std::filesystem::path& path) {
  // Streamed row by row: a tracks file can hold millions of rows.
  csv::Reader in(path);
  const std::size_t c_frame = in.require("frame"), c_particle = in.require("particle"), c_x = in.require("x"),
                    c_y = in.require("y");
  const auto c_r = in.find("r");  // trackpy's tables have none
  const auto c_quality = in.find("quality");
  const auto c_time = in.find("time_s"), c_xmm = in.find("x_mm"), c_ymm = in.find("y_mm");
  const bool physical = c_time || c_xmm || c_ymm;
  if (physical && !(c_time && c_xmm && c_ymm)) {
    // One physical column without the others is a broken file, not a pixel-only one.
    in.require(c_time ? (c_xmm ? "y_mm" : "x_mm") : "time_s");
  }
  TracksCsv result;
  result.columns = in.columns();
  result.has_radius = c_r.has_value();
  if (physical) result.physical.emplace();
  while (in.next()) {
    PixelTrackPoint p;
    p.frame = in.integer(c_frame);
    p.particle = in.integer(c_particle);
    if (p.particle < 0)
      throw InputError(in.at() + ": column 'particle': negative particle id " + std::to_string(p.particle));
    p.x = in.number(c_x);
    p.y = in.number(c_y);
    if (c_r) p.r = in.number(*c_r);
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
      result.physical->frame_interval_s =  // frames in double: their difference may not fit in int64
          (pts.back().time_s - pts.front().time_s) /
          (static_cast<double>(pts.back().frame) - static_cast<double>(pts.front().frame));
  }
  return result;
}

}  // namespace ptv::io
