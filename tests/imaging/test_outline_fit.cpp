// White-box tests of the outline's circle fit (libptv/imaging/src/internal.hpp):
// exact points give the exact circle; degenerate point sets are failures,
// whatever the start says (a start with ok = true once leaked through).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../../libptv/imaging/src/internal.hpp"
#include "ptv/core/units.hpp"

using ptv::imaging::detail::CircleFit;
using ptv::imaging::detail::fit_circle;

namespace {

struct Points {
  std::vector<Eigen::Vector2d> p;
  std::vector<double> w;
  std::vector<char> use;
  void add(double x, double y) {
    p.emplace_back(x, y);
    w.push_back(1.0);
    use.push_back(1);
  }
};

Points on_arc(double cx, double cy, double r, double from_rad, double to_rad, int n) {
  Points s;
  for (int k = 0; k < n; ++k) {
    const double a = from_rad + (to_rad - from_rad) * k / (n - 1);
    s.add(cx + r * std::cos(a), cy + r * std::sin(a));
  }
  return s;
}

const CircleFit kConfidentStart{100, 100, 12, true};

}  // namespace

TEST(OutlineCircleFit, ExactPointsOnAFullCircle) {
  const Points s = on_arc(101.3, 98.6, 12.2, 0, 2 * ptv::units::pi * 63 / 64, 64);
  const CircleFit f = fit_circle(s.p, s.w, s.use, kConfidentStart);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.x, 101.3, 1e-9);
  EXPECT_NEAR(f.y, 98.6, 1e-9);
  EXPECT_NEAR(f.r, 12.2, 1e-9);
}

TEST(OutlineCircleFit, ExactPointsOnAShortArcStillDetermineTheCircle) {
  // 40 degrees of arc: poorly conditioned but exact, so the circle is recovered.
  const Points s = on_arc(100, 100, 12.2, 0.3, 0.3 + 40 * ptv::units::pi / 180, 10);
  const CircleFit f = fit_circle(s.p, s.w, s.use, kConfidentStart);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.r, 12.2, 1e-6);
}

TEST(OutlineCircleFit, FewerThanSixPointsFail) {
  const Points s = on_arc(100, 100, 12, 0, 4, 5);
  EXPECT_FALSE(fit_circle(s.p, s.w, s.use, kConfidentStart).ok);
  Points six = on_arc(100, 100, 12, 0, 5, 8);
  six.use[0] = six.use[1] = six.use[2] = 0;  // 5 used of 8
  EXPECT_FALSE(fit_circle(six.p, six.w, six.use, kConfidentStart).ok);
  Points zero_weight = on_arc(100, 100, 12, 0, 5, 8);
  zero_weight.w[0] = zero_weight.w[1] = zero_weight.w[2] = 0;  // zero weight = not used
  EXPECT_FALSE(fit_circle(zero_weight.p, zero_weight.w, zero_weight.use, kConfidentStart).ok);
}

TEST(OutlineCircleFit, CollinearPointsFail) {
  Points s;
  for (int k = 0; k < 10; ++k) s.add(90 + 2.0 * k, 95 + 0.5 * k);  // once: ok with r = 214 px
  EXPECT_FALSE(fit_circle(s.p, s.w, s.use, kConfidentStart).ok);
}

TEST(OutlineCircleFit, CoincidentPointsFail) {
  Points s;
  for (int k = 0; k < 10; ++k) s.add(104, 97);
  EXPECT_FALSE(fit_circle(s.p, s.w, s.use, kConfidentStart).ok);
}
