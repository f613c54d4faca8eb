#pragma once
// Exact area coverage of a disk over pixels (the renderer's anti-aliasing).
#include <vector>

namespace ptv::synth {

/// Exact area (px^2) of the intersection of the disk centred (cx, cy) with
/// radius r and the axis-aligned rectangle [x0, x1] x [y0, y1] (px).
/// Closed form (inclusion-exclusion of signed quadrant areas); 0 when r <= 0
/// or the rectangle is empty.
double disk_rect_area(double cx, double cy, double r, double x0, double x1, double y0, double y1);

/// Fraction of each pixel covered by the disk, over the pixel block with
/// columns [col0, col0 + cols) and rows [row0, row0 + rows). Pixel (i, j)
/// covers [j - 0.5, j + 0.5] x [i - 0.5, i + 0.5]. Row-major, rows*cols values in [0, 1].
/// `supersample` = 0 uses the exact area; n > 0 counts n x n subpixel centres instead.
std::vector<double> disk_coverage(double cx, double cy, double r, int col0, int row0, int cols, int rows,
                                  int supersample = 0);

}  // namespace ptv::synth
