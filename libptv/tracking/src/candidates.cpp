#include "candidates.hpp"

#include <algorithm>
#include <cmath>

namespace ptv::tracking::detail {

std::vector<Candidate> brute_force_candidates(const std::vector<Point>& queries,
                                              const std::vector<Point>& detections, double radius) {
  std::vector<Candidate> out;
  const double r2 = radius * radius;
  for (int t = 0; t < static_cast<int>(queries.size()); ++t)
    for (int d = 0; d < static_cast<int>(detections.size()); ++d) {
      const double dx = detections[d].x - queries[t].x, dy = detections[d].y - queries[t].y;
      const double d2 = dx * dx + dy * dy;
      if (d2 <= r2) out.push_back({d2, t, d});
    }
  return out;
}

std::vector<Candidate> grid_candidates(const std::vector<Point>& queries, const std::vector<Point>& detections,
                                       double radius) {
  std::vector<Candidate> out;
  if (queries.empty() || detections.empty()) return out;
  double x0 = detections[0].x, x1 = x0, y0 = detections[0].y, y1 = y0;
  for (const Point& p : detections) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  // Cell = radius, unless that would make far more cells than detections
  // (sparse or outlying detections): then grow the cell, which stays correct
  // because queries cover [p - radius, p + radius] whatever the cell size.
  const double max_cells = 4.0 * static_cast<double>(detections.size()) + 1024.0;
  double cell = radius;
  if ((x1 - x0) / cell * ((y1 - y0) / cell) > max_cells) cell = std::sqrt((x1 - x0) * (y1 - y0) / max_cells) * 1.01;
  const auto nx = static_cast<std::int64_t>((x1 - x0) / cell) + 1;
  const auto ny = static_cast<std::int64_t>((y1 - y0) / cell) + 1;
  auto cell_of = [&](double v, double v0, std::int64_t n) {
    return std::clamp(static_cast<std::int64_t>(std::floor((v - v0) / cell)), std::int64_t{0}, n - 1);
  };

  // Counting sort of detections by cell (compressed rows: start[c]..start[c+1]).
  std::vector<std::int64_t> start(static_cast<std::size_t>(nx * ny + 1), 0);
  std::vector<std::int64_t> cell_index(detections.size());
  for (std::size_t i = 0; i < detections.size(); ++i) {
    cell_index[i] = cell_of(detections[i].y, y0, ny) * nx + cell_of(detections[i].x, x0, nx);
    ++start[static_cast<std::size_t>(cell_index[i] + 1)];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<int> sorted(detections.size());
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < detections.size(); ++i)
      sorted[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_index[i])]++)] = static_cast<int>(i);
  }

  const double r2 = radius * radius;
  for (int t = 0; t < static_cast<int>(queries.size()); ++t) {
    const Point q = queries[t];
    if (q.x + radius < x0 || q.x - radius > x1 || q.y + radius < y0 || q.y - radius > y1) continue;
    const std::int64_t cx0 = cell_of(q.x - radius, x0, nx), cx1 = cell_of(q.x + radius, x0, nx);
    const std::int64_t cy0 = cell_of(q.y - radius, y0, ny), cy1 = cell_of(q.y + radius, y0, ny);
    for (std::int64_t cy = cy0; cy <= cy1; ++cy)
      for (std::int64_t cx = cx0; cx <= cx1; ++cx) {
        const auto c = static_cast<std::size_t>(cy * nx + cx);
        for (std::int64_t k = start[c]; k < start[c + 1]; ++k) {
          const int d = sorted[static_cast<std::size_t>(k)];
          const double dx = detections[d].x - q.x, dy = detections[d].y - q.y;
          const double d2 = dx * dx + dy * dy;
          if (d2 <= r2) out.push_back({d2, t, d});
        }
      }
  }
  return out;
}

}  // namespace ptv::tracking::detail
