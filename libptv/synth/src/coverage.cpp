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
    // Pixels wholly inside or outside need no arithmetic beyond distances;
    // only those crossed by the outline get the closed-form area.
    const double r2 = r * r;
    for (int i = 0; i < rows; ++i) {
      const double y0 = row0 + i - 0.5 - cy, y1 = y0 + 1.0;
      const double near_y = y0 > 0 ? y0 : (y1 < 0 ? y1 : 0.0), far_y = std::max(std::abs(y0), std::abs(y1));
      for (int j = 0; j < cols; ++j) {
        const double x0 = col0 + j - 0.5 - cx, x1 = x0 + 1.0;
        const double near_x = x0 > 0 ? x0 : (x1 < 0 ? x1 : 0.0), far_x = std::max(std::abs(x0), std::abs(x1));
        double& out_px = out[static_cast<std::size_t>(i) * cols + j];
        if (near_x * near_x + near_y * near_y >= r2) out_px = 0.0;
        else if (far_x * far_x + far_y * far_y <= r2) out_px = 1.0;
        else out_px = std::clamp(disk_rect_area(0, 0, r, x0, x1, y0, y1), 0.0, 1.0);
      }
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
