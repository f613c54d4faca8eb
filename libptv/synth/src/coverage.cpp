#include "ptv/synth/coverage.hpp"

#include <algorithm>
#include <cmath>

namespace ptv::synth {
namespace {

/// Signed area of {disk of radius r at the origin} ∩ [0, x] x [0, y]: the 2D
/// antiderivative of the disk's indicator, so a rectangle's area is the
/// inclusion-exclusion of its four corners. Odd in x and in y by symmetry.
double quadrant_area(double x, double y, double r) {
  const double sign = (x < 0) != (y < 0) ? -1.0 : 1.0;
  x = std::min(std::abs(x), r);
  y = std::min(std::abs(y), r);
  if (x * x + y * y <= r * r) return sign * x * y;
  // Beyond the arc: integrate min(y, sqrt(r^2 - t^2)) for t in [0, x]; the
  // arc crosses height y at t = t_star.
  const double t_star = std::sqrt(std::max(0.0, r * r - y * y));
  auto circle_integral = [r](double t) {  // ∫_0^t sqrt(r^2 - s^2) ds
    const double u = std::clamp(t / r, -1.0, 1.0);
    return 0.5 * (t * std::sqrt(std::max(0.0, r * r - t * t)) + r * r * std::asin(u));
  };
  return sign * (y * t_star + circle_integral(x) - circle_integral(t_star));
}

}  // namespace

double disk_rect_area(double cx, double cy, double r, double x0, double x1, double y0, double y1) {
  if (!(r > 0) || !(x1 > x0) || !(y1 > y0)) return 0.0;
  x0 -= cx, x1 -= cx, y0 -= cy, y1 -= cy;
  const double a = quadrant_area(x1, y1, r) - quadrant_area(x0, y1, r) - quadrant_area(x1, y0, r) +
                   quadrant_area(x0, y0, r);
  return std::max(0.0, a);
}

std::vector<double> disk_coverage(double cx, double cy, double r, int col0, int row0, int cols, int rows,
                                  int supersample) {
  std::vector<double> out(static_cast<std::size_t>(std::max(0, cols)) * std::max(0, rows), 0.0);
  if (cols <= 0 || rows <= 0 || !(r > 0)) return out;
  if (supersample <= 0) {
    // Quadrant areas at the (cols+1) x (rows+1) pixel corners, shared by neighbours.
    std::vector<double> q(static_cast<std::size_t>(cols + 1) * (rows + 1));
    for (int i = 0; i <= rows; ++i)
      for (int j = 0; j <= cols; ++j)
        q[static_cast<std::size_t>(i) * (cols + 1) + j] =
            quadrant_area(col0 + j - 0.5 - cx, row0 + i - 0.5 - cy, r);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) {
        const std::size_t k = static_cast<std::size_t>(i) * (cols + 1) + j;
        const double a = q[k + cols + 2] - q[k + 1] - q[k + cols + 1] + q[k];
        out[static_cast<std::size_t>(i) * cols + j] = std::clamp(a, 0.0, 1.0);
      }
    return out;
  }
  const double step = 1.0 / supersample, r2 = r * r;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      int inside = 0;
      for (int a = 0; a < supersample; ++a) {
        const double dy = row0 + i - 0.5 + (a + 0.5) * step - cy;
        for (int b = 0; b < supersample; ++b) {
          const double dx = col0 + j - 0.5 + (b + 0.5) * step - cx;
          inside += dx * dx + dy * dy <= r2;
        }
      }
      out[static_cast<std::size_t>(i) * cols + j] = inside * step * step;
    }
  return out;
}

}  // namespace ptv::synth
