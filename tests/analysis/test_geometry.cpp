// Exact disk/rectangle intersection area against hand-computable cases and an
// independent numerical integration (composite rule over x of the clipped
// chord length; no antiderivative involved).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/core/geometry.hpp"
#include "ptv/core/units.hpp"

using ptv::disk_rect_intersection_area;
using ptv::Rect;
constexpr double pi = ptv::units::pi;

namespace {

// Circular segment cut off by a chord at distance d from the centre (|d| <= r).
double segment(double r, double d) { return r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d); }

double numeric_area(double cx, double cy, double r, const Rect& R, int n = 200000) {
  const double a = std::max(R.x0, cx - r), b = std::min(R.x1, cx + r);
  if (b <= a) return 0;
  const double h = (b - a) / n;
  double sum = 0;
  for (int i = 0; i < n; ++i) {  // midpoint rule
    const double x = a + (i + 0.5) * h;
    const double s = std::sqrt(std::max(0.0, r * r - (x - cx) * (x - cx)));
    const double lo = std::max(R.y0, cy - s), hi = std::min(R.y1, cy + s);
    if (hi > lo) sum += (hi - lo) * h;
  }
  return sum;
}

}  // namespace

TEST(DiskRectArea, WhollyInsideAndOutside) {
  const Rect R{-10, 10, -10, 10};
  EXPECT_DOUBLE_EQ(disk_rect_intersection_area(0, 0, 2, R), pi * 4);
  EXPECT_DOUBLE_EQ(disk_rect_intersection_area(20, 0, 2, R), 0.0);
  EXPECT_DOUBLE_EQ(disk_rect_intersection_area(0, 0, 0, R), 0.0);
}

TEST(DiskRectArea, TangentInsideAndOutside) {
  const Rect R{-10, 10, -10, 10};
  EXPECT_DOUBLE_EQ(disk_rect_intersection_area(8, 0, 2, R), pi * 4);    // touches x1 from inside
  EXPECT_DOUBLE_EQ(disk_rect_intersection_area(12, 0, 2, R), 0.0);      // touches x1 from outside
  EXPECT_DOUBLE_EQ(disk_rect_intersection_area(8, -8, 2, R), pi * 4);   // touches a corner's two edges
  EXPECT_DOUBLE_EQ(disk_rect_intersection_area(0, -12, 2, R), 0.0);
}

TEST(DiskRectArea, StraddlingAnEdge) {
  const Rect R{-10, 10, -10, 10};
  const double r = 3;
  EXPECT_NEAR(disk_rect_intersection_area(10, 0, r, R), pi * r * r / 2, 1e-13);
  EXPECT_NEAR(disk_rect_intersection_area(0, -10, r, R), pi * r * r / 2, 1e-13);
  // Centre inside at distance d from the edge: the disk minus a segment.
  for (double d : {0.1, 1.0, 2.5, 2.999}) {
    EXPECT_NEAR(disk_rect_intersection_area(10 - d, 0, r, R), pi * r * r - segment(r, d), 1e-12) << d;
    EXPECT_NEAR(disk_rect_intersection_area(0, 10 + d, r, R), segment(r, d), 1e-12) << d;  // centre outside
    EXPECT_NEAR(disk_rect_intersection_area(-10 - d, 0, r, R), segment(r, d), 1e-12) << d;
  }
}

TEST(DiskRectArea, CorneredByTheRegion) {
  const Rect R{-10, 10, -10, 10};
  const double r = 3;
  EXPECT_NEAR(disk_rect_intersection_area(10, 10, r, R), pi * r * r / 4, 1e-13);
  EXPECT_NEAR(disk_rect_intersection_area(-10, -10, r, R), pi * r * r / 4, 1e-13);
  EXPECT_NEAR(disk_rect_intersection_area(-10, 10, r, R), pi * r * r / 4, 1e-13);
  // Centre inside near a corner, both edges cutting the disk: no short closed
  // form, so against the independent numeric integration.
  EXPECT_NEAR(disk_rect_intersection_area(9, 9, r, R), numeric_area(9, 9, r, R), 1e-6);
  // A rectangle smaller than the disk, disk centred: the rectangle's area.
  EXPECT_NEAR(disk_rect_intersection_area(0, 0, 5, Rect{-1, 2, -0.5, 1.5}), 3.0 * 2.0, 1e-12);
  // A rectangle cutting a central band |y| <= h: pi r^2 - 2 seg(h).
  EXPECT_NEAR(disk_rect_intersection_area(0, 0, r, Rect{-10, 10, -1, 1}), pi * r * r - 2 * segment(r, 1), 1e-12);
}

TEST(DiskRectArea, RandomCasesMatchNumericIntegration) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int i = 0; i < 300; ++i) {
    const double r = 0.5 + 3 * std::abs(u(rng));
    Rect R{u(rng) * 4, 0, u(rng) * 4, 0};
    R.x1 = R.x0 + 0.2 + 6 * std::abs(u(rng));
    R.y1 = R.y0 + 0.2 + 6 * std::abs(u(rng));
    const double cx = u(rng) * 6, cy = u(rng) * 6;
    const double exact = disk_rect_intersection_area(cx, cy, r, R);
    const double ref = numeric_area(cx, cy, r, R, 20000);
    worst = std::max(worst, std::abs(exact - ref) / (r * r));
    ASSERT_NEAR(exact, ref, 1e-6 * r * r) << "case " << i;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(DiskRectArea, AreasOfAGridOfCellsAddUpToTheDisk) {
  // Four quadrant cells around an off-centre disk sum to the whole disk.
  const double cx = 0.3, cy = -0.7, r = 2;
  double sum = 0;
  for (int ix = -3; ix < 3; ++ix)
    for (int iy = -3; iy < 3; ++iy) sum += disk_rect_intersection_area(cx, cy, r, Rect{ix * 1.0, ix + 1.0, iy * 1.0, iy + 1.0});
  EXPECT_NEAR(sum, pi * r * r, 1e-12);
}

TEST(DiskRectArea, HexagonalPackingInACommensurateRegion) {
  // Touching disks of diameter d on a triangular lattice: rows d sqrt(3)/2
  // apart, alternate rows shifted by d/2. Any rectangle n d wide and
  // m sqrt(3) d high covers whole periods: phi = pi / (2 sqrt 3).
  const double d = 6.35, r = d / 2, row = d * std::sqrt(3.0) / 2;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const double ox = u(rng) * d, oy = u(rng) * 2 * row;
    const Rect R{-4 * d, 4 * d, -2 * std::sqrt(3.0) * d, 0};
    double area = 0;
    for (int j = -12; j <= 12; ++j)
      for (int i = -12; i <= 12; ++i) {
        const double x = ox + i * d + ((j % 2 + 2) % 2) * d / 2, y = oy + j * row;
        area += disk_rect_intersection_area(x, y, r, R);
      }
    EXPECT_NEAR(area / R.area(), pi / (2 * std::sqrt(3.0)), 1e-12) << trial;
  }
}

TEST(DiskRectArea, RejectsBadInput) {
  const Rect R{0, 1, 0, 1};
  EXPECT_THROW(disk_rect_intersection_area(0, 0, -1, R), ptv::InputError);
  EXPECT_THROW(disk_rect_intersection_area(NAN, 0, 1, R), ptv::InputError);
  EXPECT_THROW(disk_rect_intersection_area(0, 0, 1, Rect{1, 0, 0, 1}), ptv::InputError);
}
