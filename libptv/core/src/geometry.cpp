#include "ptv/core/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"

namespace ptv {
namespace {

// P(x) = integral_0^x sqrt(r^2 - t^2) dt, for |x| <= r.
double half_chord_integral(double x, double r) {
  const double u = std::clamp(x / r, -1.0, 1.0);
  const double s = r * std::sqrt(std::max(0.0, 1.0 - u * u));
  return 0.5 * (r * u * s + r * r * std::asin(u));
}

// Area of the disk of radius r centred at the origin inside the quadrant
// {x <= a, y <= b}. For a column at abscissa x the disk spans y in [-s, s],
// s = sqrt(r^2 - x^2); below y = b that is a length of
//   b + s   where |x| < c = sqrt(r^2 - b^2) (the line y = b cuts the column),
//   2 s or 0 where |x| >= c (column wholly below, b >= 0, or above, b < 0).
double quadrant_area(double a, double b, double r) {
  if (b <= -r || a <= -r) return 0.0;
  const double hi = std::min(a, r);
  auto P = [r](double x) { return half_chord_integral(x, r); };
  if (b >= r) return 2.0 * (P(hi) - P(-r));
  const double c = std::sqrt(std::max(0.0, r * r - b * b));
  double area = 0.0;
  // Outer columns [-r, -c] and [c, r]: full (b >= 0) or empty (b < 0).
  if (b >= 0) {
    const double v1 = std::min(hi, -c);
    if (v1 > -r) area += 2.0 * (P(v1) - P(-r));
    if (hi > c) area += 2.0 * (P(hi) - P(c));
  }
  // Cut columns [-c, c].
  const double v2 = std::min(hi, c);
  if (v2 > -c) area += b * (v2 + c) + (P(v2) - P(-c));
  return area;
}

}  // namespace

double disk_rect_intersection_area(double cx, double cy, double r, const Rect& rect) {
  if (!std::isfinite(r) || r < 0) {
    std::ostringstream s;
    s << "disk radius must be finite and >= 0, got " << r;
    throw InputError(describe("disk_rect_intersection_area", s.str()));
  }
  if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(rect.x0) || !std::isfinite(rect.x1) ||
      !std::isfinite(rect.y0) || !std::isfinite(rect.y1))
    throw InputError(describe("disk_rect_intersection_area", "non-finite coordinate"));
  if (rect.x1 < rect.x0 || rect.y1 < rect.y0) {
    std::ostringstream s;
    s << "inverted rectangle x [" << rect.x0 << ", " << rect.x1 << "], y [" << rect.y0 << ", " << rect.y1 << "]";
    throw InputError(describe("disk_rect_intersection_area", s.str()));
  }
  if (r == 0) return 0.0;
  // Disjoint or wholly inside: exact shortcuts (also avoid cancellation).
  if (cx + r <= rect.x0 || cx - r >= rect.x1 || cy + r <= rect.y0 || cy - r >= rect.y1) return 0.0;
  if (cx - r >= rect.x0 && cx + r <= rect.x1 && cy - r >= rect.y0 && cy + r <= rect.y1) return units::pi * r * r;
  const double ax0 = rect.x0 - cx, ax1 = rect.x1 - cx, by0 = rect.y0 - cy, by1 = rect.y1 - cy;
  const double area = quadrant_area(ax1, by1, r) - quadrant_area(ax0, by1, r) - quadrant_area(ax1, by0, r) +
                      quadrant_area(ax0, by0, r);
  return std::clamp(area, 0.0, units::pi * r * r);
}

}  // namespace ptv
