#include "ptv/plot/decimate.hpp"

#include <algorithm>
#include <cmath>

namespace ptv::plot {

namespace {

// The column of x in [x0, x1] split into `columns` equal parts (edge columns for x outside).
std::size_t column_of(double x, double x0, double x1, int columns) {
  const double c = std::floor((x - x0) / (x1 - x0) * columns);
  return static_cast<std::size_t>(std::clamp(c, 0.0, static_cast<double>(columns - 1)));
}

// Appends a column's first, lowest, highest and last samples (indices), in x order.
void keep_column(std::size_t first, std::size_t last, std::size_t lowest, std::size_t highest,
                 std::vector<std::size_t>& out) {
  std::size_t k[4] = {first, lowest, highest, last};
  std::sort(k, k + 4);
  for (std::size_t i = 0; i < 4; ++i)
    if (i == 0 || k[i] != k[i - 1]) out.push_back(k[i]);
}

}  // namespace

std::vector<std::size_t> min_max_per_column(const std::vector<double>& x, const std::vector<double>& y, double x0,
                                            double x1, int columns) {
  const std::size_t n = std::min(x.size(), y.size());
  std::vector<std::size_t> out;
  const bool whole = columns < 1 || !(x0 < x1) || !std::isfinite(x1 - x0);
  bool open = false;  // a column with samples seen and not yet kept
  std::size_t col = 0, first = 0, last = 0, lowest = 0, highest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    if (whole) {
      out.push_back(i);
      continue;
    }
    const std::size_t c = column_of(x[i], x0, x1, columns);
    if (open && c != col) keep_column(first, last, lowest, highest, out);
    if (!open || c != col) {
      open = true;
      col = c;
      first = last = lowest = highest = i;
      continue;
    }
    last = i;
    if (y[i] < y[lowest]) lowest = i;
    if (y[i] > y[highest]) highest = i;
  }
  if (open) keep_column(first, last, lowest, highest, out);
  return out;
}

}  // namespace ptv::plot
