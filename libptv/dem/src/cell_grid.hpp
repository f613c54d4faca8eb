#pragma once
// Uniform cell grid over a set of points (private to the dem module).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace ptv::dem::detail {

struct CellGrid {
  double x0 = 0, y0 = 0, inv_cell = 1;
  int nx = 1, ny = 1;
  std::vector<std::int32_t> start;  ///< CSR: items of cell c are items[start[c] .. start[c+1])
  std::vector<std::int32_t> items;  ///< point indices, increasing within a cell

  /// Points with active[k] == 0 (when active is given) are left out.
  void build(const std::vector<double>& x, const std::vector<double>& y, double cell,
             const std::vector<std::uint8_t>* active = nullptr) {
    const std::size_t n = x.size();
    double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
    bool first = true;
    for (std::size_t k = 0; k < n; ++k) {
      if (active && !(*active)[k]) continue;
      if (first) { xmin = xmax = x[k]; ymin = ymax = y[k]; first = false; }
      xmin = std::min(xmin, x[k]); xmax = std::max(xmax, x[k]);
      ymin = std::min(ymin, y[k]); ymax = std::max(ymax, y[k]);
    }
    // Cap the number of cells (a grain flying far away must not allocate a huge grid).
    const double max_cells = 4.0 * static_cast<double>(n) + 1024.0;
    while (((xmax - xmin) / cell + 1) * ((ymax - ymin) / cell + 1) > max_cells) cell *= 2;
    x0 = xmin; y0 = ymin; inv_cell = 1.0 / cell;
    nx = static_cast<int>((xmax - xmin) * inv_cell) + 1;
    ny = static_cast<int>((ymax - ymin) * inv_cell) + 1;
    start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
    std::vector<std::int32_t> cell_of(n, -1);
    for (std::size_t k = 0; k < n; ++k) {
      if (active && !(*active)[k]) continue;
      const int c = cell_index(x[k], y[k]);
      cell_of[k] = c;
      ++start[c + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    items.resize(start.back());
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      if (cell_of[k] >= 0) items[fill[cell_of[k]]++] = static_cast<std::int32_t>(k);
  }
  int clamp_x(double x) const { return std::clamp(static_cast<int>(std::floor((x - x0) * inv_cell)), 0, nx - 1); }
  int clamp_y(double y) const { return std::clamp(static_cast<int>(std::floor((y - y0) * inv_cell)), 0, ny - 1); }
  int cell_index(double x, double y) const { return clamp_y(y) * nx + clamp_x(x); }
  /// Calls f(k) for every point in the 3x3 cells around (x, y). Points
  /// farther than one cell outside the grid are still visited through the
  /// clamped border cells, which is conservative, never lossy, as long as
  /// the query is within one cell of the grid's bounding box (callers check distance).
  template <class F>
  void for_each_near(double x, double y, F&& f) const {
    const double fx = std::floor((x - x0) * inv_cell), fy = std::floor((y - y0) * inv_cell);
    if (fx < -1 || fy < -1 || fx > nx || fy > ny) return;  // farther than one cell: nothing within reach
    const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
    for (int iy = std::max(cy - 1, 0); iy <= std::min(cy + 1, ny - 1); ++iy)
      for (int ix = std::max(cx - 1, 0); ix <= std::min(cx + 1, nx - 1); ++ix) {
        const int c = iy * nx + ix;
        for (std::int32_t s = start[c]; s < start[c + 1]; ++s) f(items[s]);
      }
  }
};

}  // namespace ptv::dem::detail
