#include "ptv/analysis/field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "ptv/analysis/accumulate.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/order_stats.hpp"

namespace ptv::analysis {

Rect VelocityField::extent_mm() const {
  return Rect{x0_mm, x0_mm + static_cast<double>(nx) * bin_mm, y0_mm, y0_mm + static_cast<double>(ny) * bin_mm};
}

double field_bin_mm(const Trajectories& t, const StatsParams& p) {
  if (p.field_bin_mm) return *p.field_bin_mm;
  if (p.disk_diameter_mm) return *p.disk_diameter_mm;
  std::vector<double> r;
  for (const auto& q : t.points)
    if (q.r_mm > 0) r.push_back(q.r_mm);
  if (r.empty())
    throw InputError(describe("velocity_field", "no radii in the table and no nominal diameter: set stats.field_bin_mm"));
  return 2.0 * median(std::move(r));
}

VelocityField velocity_field(const Trajectories& t, const StatsParams& p) {
  return velocity_field(t, compute_velocities(t, p.velocity), p);
}

namespace {

// The field's extent: the one asked for, else the points' bounding box; none without points.
std::optional<Rect> field_extent(const Trajectories& t, const StatsParams& p) {
  if (p.field_extent_mm) {
    const Rect ext = *p.field_extent_mm;
    if (!(ext.x1 > ext.x0) || !(ext.y1 > ext.y0))
      throw ConfigError(describe("stats.field_extent_mm", "needs x0 < x1 and y0 < y1"));
    return ext;
  }
  if (t.points.empty()) return std::nullopt;
  Rect ext{t.points[0].x_mm, t.points[0].x_mm, t.points[0].y_mm, t.points[0].y_mm};
  for (const auto& q : t.points) {
    ext.x0 = std::min(ext.x0, q.x_mm);
    ext.x1 = std::max(ext.x1, q.x_mm);
    ext.y0 = std::min(ext.y0, q.y_mm);
    ext.y1 = std::max(ext.y1, q.y_mm);
  }
  return ext;
}

// The grid of f.bin_mm cells aligned on multiples of the bin that covers `ext`
// (at least one cell each way, at most 1e7 cells).
void lay_out_cells(VelocityField& f, const Rect& ext) {
  const double b = f.bin_mm;
  const double ix0 = std::floor(ext.x0 / b), ix1 = std::max(ix0 + 1, std::ceil(ext.x1 / b));
  const double iy0 = std::floor(ext.y0 / b), iy1 = std::max(iy0 + 1, std::ceil(ext.y1 / b));
  if ((ix1 - ix0) * (iy1 - iy0) > 1e7)
    throw ConfigError(describe("stats.field_bin_mm", "bin " + std::to_string(b) + " mm gives more than 1e7 cells"));
  f.x0_mm = ix0 * b;
  f.y0_mm = iy0 * b;
  f.nx = static_cast<std::size_t>(ix1 - ix0);
  f.ny = static_cast<std::size_t>(iy1 - iy0);
}

// Cell index of a point, or -1 outside; the far edges belong to the last cell.
std::ptrdiff_t cell_of(const VelocityField& f, double x, double y) {
  const double b = f.bin_mm;
  const double fx = std::floor((x - f.x0_mm) / b), fy = std::floor((y - f.y0_mm) / b);
  auto ix = static_cast<std::ptrdiff_t>(fx), iy = static_cast<std::ptrdiff_t>(fy);
  if (ix == static_cast<std::ptrdiff_t>(f.nx) && x <= f.x0_mm + static_cast<double>(f.nx) * b) --ix;
  if (iy == static_cast<std::ptrdiff_t>(f.ny) && y <= f.y0_mm + static_cast<double>(f.ny) * b) --iy;
  if (ix < 0 || iy < 0 || ix >= static_cast<std::ptrdiff_t>(f.nx) || iy >= static_cast<std::ptrdiff_t>(f.ny))
    return -1;
  return iy * static_cast<std::ptrdiff_t>(f.nx) + ix;
}

// Per cell: the count, mean and (population) variance of the samples' Vx and
// Vy (Welford); NaN where a cell has none.
void add_velocity_moments(VelocityField& f, const std::vector<VelocitySample>& samples) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = f.nx * f.ny;
  std::vector<Welford> wx(n), wy(n);
  for (const auto& s : samples) {
    const auto c = cell_of(f, s.x_mm, s.y_mm);
    if (c < 0) continue;
    wx[static_cast<std::size_t>(c)].add(s.vx_mm_s);
    wy[static_cast<std::size_t>(c)].add(s.vy_mm_s);
  }
  f.count.resize(n);
  f.mean_vx_mm_s.resize(n);
  f.mean_vy_mm_s.resize(n);
  f.tgx_mm2_s2.resize(n);
  f.tgy_mm2_s2.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    f.count[c] = wx[c].count();
    f.mean_vx_mm_s[c] = wx[c].mean().value_or(nan);
    f.mean_vy_mm_s[c] = wy[c].mean().value_or(nan);
    f.tgx_mm2_s2[c] = wx[c].variance_population().value_or(nan);
    f.tgy_mm2_s2[c] = wy[c].variance_population().value_or(nan);
  }
}

// Local phi: each disk's exact area in each cell its bounding box touches,
// over the frames' total cell area (NaN without frames).
void add_local_phi(VelocityField& f, const Trajectories& t, const StatsParams& p) {
  const double b = f.bin_mm;
  const std::size_t n = f.nx * f.ny;
  std::vector<double> area(n, 0.0);
  std::int64_t frames = 0;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const auto& q = t.points[i];
    if (i == 0 || q.frame != t.points[i - 1].frame) ++frames;
    const double r = p.disk_diameter_mm ? 0.5 * *p.disk_diameter_mm : q.r_mm;
    if (!(r > 0)) continue;
    const auto cx0 = static_cast<std::ptrdiff_t>(std::floor((q.x_mm - r - f.x0_mm) / b));
    const auto cx1 = static_cast<std::ptrdiff_t>(std::floor((q.x_mm + r - f.x0_mm) / b));
    const auto cy0 = static_cast<std::ptrdiff_t>(std::floor((q.y_mm - r - f.y0_mm) / b));
    const auto cy1 = static_cast<std::ptrdiff_t>(std::floor((q.y_mm + r - f.y0_mm) / b));
    for (auto iy = std::max<std::ptrdiff_t>(cy0, 0); iy <= std::min<std::ptrdiff_t>(cy1, f.ny - 1); ++iy)
      for (auto ix = std::max<std::ptrdiff_t>(cx0, 0); ix <= std::min<std::ptrdiff_t>(cx1, f.nx - 1); ++ix) {
        const Rect cell{f.x0_mm + static_cast<double>(ix) * b, f.x0_mm + static_cast<double>(ix + 1) * b,
                        f.y0_mm + static_cast<double>(iy) * b, f.y0_mm + static_cast<double>(iy + 1) * b};
        area[static_cast<std::size_t>(iy) * f.nx + static_cast<std::size_t>(ix)] +=
            disk_rect_intersection_area(q.x_mm, q.y_mm, r, cell);
      }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.n_frames = frames;
  f.phi.resize(n);
  for (std::size_t c = 0; c < n; ++c) f.phi[c] = frames > 0 ? area[c] / (static_cast<double>(frames) * b * b) : nan;
}

}  // namespace

VelocityField velocity_field(const Trajectories& t, const std::vector<VelocitySample>& samples,
                             const StatsParams& p) {
  validate(t, "velocity_field");
  p.validate();
  VelocityField f;
  f.bin_mm = field_bin_mm(t, p);
  const std::optional<Rect> ext = field_extent(t, p);
  if (!ext) return f;  // no data: an empty grid
  lay_out_cells(f, *ext);
  add_velocity_moments(f, samples);
  add_local_phi(f, t, p);
  return f;
}

}  // namespace ptv::analysis
