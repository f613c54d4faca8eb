// Exact disk/pixel coverage against closed forms and brute-force counting.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "ptv/core/units.hpp"
#include "ptv/synth/coverage.hpp"

using namespace ptv::synth;

TEST(Coverage, RectangleContainingDiskGivesPiR2) {
  EXPECT_NEAR(disk_rect_area(0.3, -0.2, 5.0, -10, 10, -10, 10), ptv::units::pi * 25.0, 1e-10);
}

TEST(Coverage, HalfAndQuarterDisk) {
  const double r = 3.7, full = ptv::units::pi * r * r;
  EXPECT_NEAR(disk_rect_area(1, 2, r, 1, 50, -50, 50), full / 2, 1e-10);
  EXPECT_NEAR(disk_rect_area(1, 2, r, 1, 50, 2, 50), full / 4, 1e-10);
  EXPECT_NEAR(disk_rect_area(1, 2, r, -50, 1, -50, 2), full / 4, 1e-10);
}

TEST(Coverage, CircularSegmentClosedForm) {
  // Segment beyond the line x = h: r^2 acos(h/r) - h sqrt(r^2 - h^2).
  const double r = 2.0, h = 0.7;
  const double segment = r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
  EXPECT_NEAR(disk_rect_area(0, 0, r, h, 10, -10, 10), segment, 1e-12);
}

TEST(Coverage, SquareInsideDiskIsItsArea) {
  EXPECT_NEAR(disk_rect_area(0, 0, 10, -1, 2, -3, 0.5), 3.0 * 3.5, 1e-12);
  EXPECT_EQ(disk_rect_area(0, 0, 1, 5, 6, 5, 6), 0.0);
}

TEST(Coverage, PixelBlockSumsToDiskAreaAndMatchesFineSampling) {
  const double cx = 10.37, cy = 8.81, r = 6.2;
  auto exact = disk_coverage(cx, cy, r, 0, 0, 24, 20, 0);
  EXPECT_NEAR(std::accumulate(exact.begin(), exact.end(), 0.0), ptv::units::pi * r * r, 1e-9);
  // Independent estimate: 64 x 64 subpixel counting per pixel.
  auto fine = disk_coverage(cx, cy, r, 0, 0, 24, 20, 64);
  double worst = 0;
  for (std::size_t k = 0; k < exact.size(); ++k) worst = std::max(worst, std::abs(exact[k] - fine[k]));
  EXPECT_LT(worst, 0.01);  // 64^2 samples per pixel: edge discretisation ~ 1/64 of the edge length
}
