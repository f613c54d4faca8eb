// psi6 (order.hpp) on lattices with known values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>

#include "ptv/analysis/observables.hpp"
#include "ptv/analysis/order.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/error.hpp"

using namespace ptv;
using namespace ptv::analysis;

namespace {

constexpr double kD = 6.35;  // nominal diameter, mm
const double kPi = std::acos(-1.0);

// Triangular lattice of spacing a (rows along x), x stretched by (1 + strain),
// then rotated by `angle`; rows * cols grains centred on the origin.
std::vector<TrajectoryPoint> triangular(double a, int rows, int cols, double strain = 0, double angle = 0) {
  std::vector<TrajectoryPoint> pts;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x0 = (c - cols / 2 + 0.5 * (r % 2)) * a * (1 + strain), y0 = (r - rows / 2) * a * std::sqrt(3.0) / 2;
      pts.push_back({0, 0.0, static_cast<std::int64_t>(pts.size()), x0 * std::cos(angle) - y0 * std::sin(angle),
                     x0 * std::sin(angle) + y0 * std::cos(angle), kD / 2});
    }
  return pts;
}

std::vector<TrajectoryPoint> square(double a, int n) {
  std::vector<TrajectoryPoint> pts;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      pts.push_back({0, 0.0, static_cast<std::int64_t>(pts.size()), (c - n / 2) * a, (r - n / 2) * a, kD / 2});
  return pts;
}

const Rect kInner{-15, 15, -15, 15};  // lattices reach >= 3 spacings beyond it

// Independent reference: every other grain sorted by distance, the first six
// kept if within 1.2 d, real and imaginary parts summed separately.
std::complex<double> psi6_brute_force(const std::vector<TrajectoryPoint>& pts, std::size_t j) {
  std::vector<std::pair<double, double>> by_distance;  // (distance, angle)
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (k != j) {
      const double dx = pts[k].x_mm - pts[j].x_mm, dy = pts[k].y_mm - pts[j].y_mm;
      by_distance.push_back({std::hypot(dx, dy), std::atan2(dy, dx)});
    }
  std::sort(by_distance.begin(), by_distance.end());
  double re = 0, im = 0;
  for (std::size_t i = 0; i < 6 && by_distance[i].first <= 1.2 * kD; ++i) {
    re += std::cos(6 * by_distance[i].second);
    im += std::sin(6 * by_distance[i].second);
  }
  return {re / 6, im / 6};
}

}  // namespace

TEST(Psi6, TriangularLatticeIsOne) {
  const auto pts = triangular(kD, 14, 14);
  const auto g = psi6_in_region(pts, kInner, kD);
  ASSERT_GT(g.size(), 20u);
  for (const auto& o : g) {
    EXPECT_EQ(o.n_neighbours, 6);
    EXPECT_NEAR(std::abs(o.psi6), 1.0, 1e-12);
  }
}

TEST(Psi6, RotatedLatticeKeepsModulusAndTurnsPhaseBySixTimesTheAngle) {
  const double angle = 0.1;  // rad
  for (const auto& o : psi6_in_region(triangular(kD, 16, 16, 0, angle), kInner, kD)) {
    EXPECT_NEAR(std::abs(o.psi6), 1.0, 1e-12);
    EXPECT_NEAR(std::arg(o.psi6), 6 * angle, 1e-12);
  }
}

TEST(Psi6, SquareLatticeIsZero) {
  // The LAMMPS fill's 1.1 d square lattice: 4 neighbours at 1.1 d, diagonals at 1.56 d > 1.2 d.
  const auto g = psi6_in_region(square(1.1 * kD, 12), kInner, kD);
  ASSERT_GT(g.size(), 10u);
  for (const auto& o : g) {
    EXPECT_EQ(o.n_neighbours, 4);
    EXPECT_NEAR(std::abs(o.psi6), 0.0, 1e-12);
  }
}

TEST(Psi6, StretchedLatticeHasItsAnalyticValue) {
  // x stretched by 1 + e: bonds at 0 and pi (length 1.15 a < 1.2 d) and at +-t, pi +- t with
  // t = atan2(sqrt(3)/2, (1 + e)/2); psi6 = (2 + 4 cos 6t) / 6 for every grain.
  const double e = 0.15, t = std::atan2(std::sqrt(3.0) / 2, (1 + e) / 2);
  const double expected = std::abs(2 + 4 * std::cos(6 * t)) / 6;
  ASSERT_LT(expected, 0.96);  // 0.953: a clear departure from 1
  for (const auto& o : psi6_in_region(triangular(kD, 14, 14, e), kInner, kD)) {
    EXPECT_EQ(o.n_neighbours, 6);
    EXPECT_NEAR(std::abs(o.psi6), expected, 1e-12);
  }
}

TEST(Psi6, PerturbedLatticeMatchesBruteForceAndSecondOrderTheory) {
  // Independent Gaussian displacements sigma per axis: a bond's angle moves by
  // dtheta ~ (perpendicular relative displacement) / a, variance 2 sigma^2 / a^2, so
  // E[psi6] = E[exp(6 i dtheta)] = 1 - 36 sigma^2 / a^2 + O(sigma^4).
  const double sigma = 0.02 * kD;
  auto pts = triangular(kD, 30, 30);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, sigma);
  for (auto& p : pts) {
    p.x_mm += n(rng);
    p.y_mm += n(rng);
  }
  const Rect wide{-70, 70, -60, 60};
  const auto g = psi6_in_region(pts, wide, kD);
  ASSERT_GT(g.size(), 400u);
  double sum = 0, sum2 = 0;
  for (const auto& o : g) {
    const auto ref = psi6_brute_force(pts, o.index);
    EXPECT_NEAR(o.psi6.real(), ref.real(), 1e-12);
    EXPECT_NEAR(o.psi6.imag(), ref.imag(), 1e-12);
    EXPECT_EQ(o.n_neighbours, 6);
    sum += o.psi6.real();
    sum2 += o.psi6.real() * o.psi6.real();
  }
  const double m = sum / static_cast<double>(g.size());
  const double se = std::sqrt((sum2 / static_cast<double>(g.size()) - m * m) / static_cast<double>(g.size()));
  const double theory = 1 - 36 * sigma * sigma / (kD * kD);  // 0.9856
  EXPECT_NEAR(m, theory, 4 * se + 3e-4) << "se " << se;
  EXPECT_LT(m, 0.995);  // the perturbation is seen
}

TEST(Psi6, MissingNeighboursCountAsDisorder) {
  // Two grains touching: one neighbour each, |psi6| = 1/6; a lone grain has 0.
  const std::vector<TrajectoryPoint> pair{{0, 0.0, 0, 0.0, 0.0, kD / 2}, {0, 0.0, 1, kD, 0.0, kD / 2},
                                          {0, 0.0, 2, 40.0, 0.0, kD / 2}};
  const auto g = psi6_in_region(pair, Rect{-50, 50, -10, 10}, kD);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_NEAR(std::abs(g[0].psi6), 1.0 / 6, 1e-15);
  EXPECT_NEAR(std::abs(g[1].psi6), 1.0 / 6, 1e-15);
  EXPECT_EQ(g[2].n_neighbours, 0);
  EXPECT_EQ(std::abs(g[2].psi6), 0.0);
}

TEST(Psi6, MeasuredRadiiSetTheCutoffPerPair) {
  // Small grains (r = 1 mm) 2.3 mm apart: within 1.2 (r_j + r_k) = 2.4 mm, neighbours;
  // with the nominal 6.35 mm diameter they would be too.  At 2.5 mm they are not.
  std::vector<TrajectoryPoint> pts{{0, 0.0, 0, 0.0, 0.0, 1.0}, {0, 0.0, 1, 2.3, 0.0, 1.0}};
  EXPECT_EQ(psi6_in_region(pts, Rect{-1, 1, -1, 1}, std::nullopt)[0].n_neighbours, 1);
  pts[1].x_mm = 2.5;
  EXPECT_EQ(psi6_in_region(pts, Rect{-1, 1, -1, 1}, std::nullopt)[0].n_neighbours, 0);
  pts[1].r_mm = 0;
  EXPECT_THROW(psi6_in_region(pts, Rect{-1, 1, -1, 1}, std::nullopt), InputError);
}

TEST(Psi6, RegionStatsReportsTheRegionMeanAndHistogram) {
  // Three frames of a triangular lattice in region A (y in [-30, 0]): every grain 1.
  Trajectories t;
  t.frame_interval_s = 0.002;
  for (int f = 0; f < 3; ++f)
    for (auto p : triangular(kD, 20, 20)) {
      p.frame = f;
      p.time_s = f * 0.002;
      p.y_mm -= 15;
      t.points.push_back(p);
    }
  StatsParams sp;
  sp.region_mm = Rect{-25, 25, -30, 0};
  sp.n_blocks = 3;
  const auto s = region_stats(t, sp);
  ASSERT_TRUE(s.psi6_abs);
  EXPECT_NEAR(*s.psi6_abs, 1.0, 1e-12);
  ASSERT_TRUE(s.psi6_abs_stderr);
  EXPECT_NEAR(*s.psi6_abs_stderr, 0.0, 1e-12);
  EXPECT_NEAR(*s.psi6_neighbours_mean, 6.0, 1e-12);
  EXPECT_GT(s.n_psi6_grains, 60);
  ASSERT_EQ(s.psi6_hist.counts.size(), 21u);  // bins centred on 0, 0.05, ..., 1
  EXPECT_EQ(s.psi6_hist.counts.back(), s.n_psi6_grains);
  const auto j = stats_json(s, sp, t.info);
  EXPECT_NEAR(j["psi6_abs"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["psi6_hist"]["counts"].back().get<std::int64_t>(), s.n_psi6_grains);
  EXPECT_NE(describe_observables(s).find("|psi6| = 1"), std::string::npos) << describe_observables(s);
}
