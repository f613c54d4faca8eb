#include "ptv/dem/recorder.hpp"

#include <algorithm>
#include <numeric>

#include "ptv/core/error.hpp"
#include "serialize.hpp"

namespace ptv::dem {

Recorder::Recorder(const Scene& s, const SiloGeometry& g)
    : x_axis_(g.x_axis), y_floor_(g.y_floor_surface), d_mm_(s.diameter_mm), t_unit_(s.t_unit_s()),
      v_unit_(s.v_unit_mm_s()),
      y_view_max_(s.view_height_mm > 0 ? g.y_floor_surface + s.view_height_mm / s.diameter_mm : 1e300) {}

PhysicalFrame Recorder::frame(const World& w, std::int64_t index, double t_open) const {
  PhysicalFrame f;
  f.frame = index;
  f.time_s = time_s(w.time, t_open);
  const auto& g = w.grains;
  std::vector<std::size_t> order(g.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return g.id[a] < g.id[b]; });
  for (std::size_t i : order) {
    if (g.y[i] > y_view_max_) continue;
    f.points.push_back({index, f.time_s, g.id[i], x_mm(g.x[i]), y_mm(g.y[i]), g.radius[i] * d_mm_});
    f.vx_mm_s.push_back(g.vx[i] * v_unit_);
    f.vy_mm_s.push_back(-g.vy[i] * v_unit_);
  }
  return f;
}

FrameLogWriter::FrameLogWriter(const std::filesystem::path& path, std::uint64_t offset) : path_(path), offset_(offset) {
  if (offset == 0) {
    out_.open(path, std::ios::binary | std::ios::trunc);
  } else {
    std::error_code ec;
    std::filesystem::resize_file(path, offset, ec);
    if (ec) throw InputError(describe(path.string(), "cannot truncate the frame log for resume: " + ec.message()));
    out_.open(path, std::ios::binary | std::ios::app);
  }
  if (!out_) throw InputError(describe(path.string(), "cannot open the frame log for writing"));
}

void FrameLogWriter::append(const PhysicalFrame& f) {
  write_pod(out_, f.frame);
  write_pod(out_, f.time_s);
  write_pod(out_, static_cast<std::uint64_t>(f.points.size()));
  for (std::size_t k = 0; k < f.points.size(); ++k) {
    const auto& p = f.points[k];
    write_pod(out_, p.id);
    const double row[5] = {p.x_mm, p.y_mm, p.r_mm, f.vx_mm_s[k], f.vy_mm_s[k]};
    out_.write(reinterpret_cast<const char*>(row), sizeof row);
  }
  offset_ += 8 + 8 + 8 + f.points.size() * (8 + 40);
  if (!out_) throw InputError(describe(path_.string(), "write failed (disk full?)"));
}

void FrameLogWriter::flush() { out_.flush(); }

FrameLogReader::FrameLogReader(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw InputError(describe(path.string(), "cannot open the frame log"));
}

bool FrameLogReader::next(PhysicalFrame& f) {
  std::int64_t frame = 0;
  in_.read(reinterpret_cast<char*>(&frame), sizeof frame);
  if (in_.gcount() == 0) return false;
  f.frame = frame;
  f.time_s = read_pod<double>(in_);
  const auto n = read_pod<std::uint64_t>(in_);
  f.points.resize(n);
  f.vx_mm_s.resize(n);
  f.vy_mm_s.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& p = f.points[k];
    p.frame = frame;
    p.time_s = f.time_s;
    p.id = read_pod<std::int64_t>(in_);
    double row[5];
    in_.read(reinterpret_cast<char*>(row), sizeof row);
    if (!in_) throw InputError(describe(path_.string(), "truncated frame log"));
    p.x_mm = row[0]; p.y_mm = row[1]; p.r_mm = row[2];
    f.vx_mm_s[k] = row[3]; f.vy_mm_s[k] = row[4];
  }
  return true;
}

}  // namespace ptv::dem
