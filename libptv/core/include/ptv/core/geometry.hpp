#pragma once
// Plane geometry shared by analysis and the DEM: axis-aligned rectangles and
// the exact area of a disk inside one (the packing fraction counts the part of
// each disk inside region A, so disks on its edges count partially).
//
// Units are whatever the caller uses (mm in analysis); only ratios matter.

namespace ptv {

/// Axis-aligned rectangle [x0, x1] x [y0, y1]; requires x0 <= x1 and y0 <= y1.
struct Rect {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  double area() const { return width() * height(); }
  /// Closed rectangle: points on the edge are inside.
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

/// Exact area of the disk (centre (cx, cy), radius r >= 0) inside `rect`,
/// from the antiderivative of sqrt(r^2 - x^2) combined over the four
/// quadrants at the rectangle's corners (inclusion-exclusion). Absolute error
/// ~1e-15 r^2. Throws InputError on a negative or non-finite radius, an
/// inverted rectangle or non-finite coordinates.
double disk_rect_intersection_area(double cx, double cy, double r, const Rect& rect);

}  // namespace ptv
