// Alternate flow (alternation.hpp) on synthetic flows that switch side at known times.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "ptv/analysis/alternation.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/error.hpp"

using namespace ptv;
using namespace ptv::analysis;

namespace {

constexpr double kDt = 0.002;      // s, 500 fps
constexpr double kV = 200;         // mm/s downward
constexpr double kLine = -30;      // mm: obstacle at L = 30 mm

// One grain per crossing, falling at kV through y = kLine at time tc, at x:
// samples every frame within +-0.02 s of tc. A grain at rest far away holds
// frames 0..n_frames (the series starts at t = 0).
Trajectories falling(const std::vector<std::pair<double, double>>& crossings, int n_frames) {
  Trajectories t;
  t.frame_interval_s = kDt;
  for (int f = 0; f <= n_frames; ++f) t.points.push_back({f, f * kDt, 0, 90.0, -150.0, 3.175});
  std::int64_t id = 1;
  for (const auto& [tc, x] : crossings) {
    for (int f = static_cast<int>(std::ceil((tc - 0.02) / kDt)); f * kDt <= tc + 0.02; ++f)
      if (f >= 0) t.points.push_back({f, f * kDt, id, x, kLine + kV * (f * kDt - tc), 3.175});
    ++id;
  }
  std::stable_sort(t.points.begin(), t.points.end(),
                   [](const TrajectoryPoint& a, const TrajectoryPoint& b) { return a.frame < b.frame; });
  return t;
}

// Ten crossings per 0.1 s bin (at 0.005 + 0.01 j s); in a bin whose side is left,
// 8 of 10 pass left of the axis, else 2 of 10.
std::vector<std::pair<double, double>> schedule(const std::function<bool(double)>& left_side, double t_end) {
  std::vector<std::pair<double, double>> c;
  for (int j = 0; 0.005 + 0.01 * j < t_end; ++j) {
    const double tc = 0.005 + 0.01 * j;
    const bool majority = (j % 10) < 8;
    const bool left = left_side(tc) ? majority : !majority;
    c.push_back({tc, left ? -20.0 : 20.0});
  }
  return c;
}

}  // namespace

TEST(Alternation, SwitchesAtKnownTimes) {
  // Left until 1.0 s, right until 2.5 s, left until 3.0 s, right until 4.0 s.
  const auto side = [](double t) { return t < 1.0 || (t >= 2.5 && t < 3.0); };
  const auto t = falling(schedule(side, 4.0), 2050);
  AlternationParams p;
  p.line_y_mm = kLine;
  const auto a = alternation(t, p);
  EXPECT_EQ(a.n_left + a.n_right, 400);
  EXPECT_EQ(a.n_left, 8 * 15 + 2 * 25);
  ASSERT_EQ(a.bin_start_s.size(), 40u);
  EXPECT_NEAR(a.bin_start_s[0], 0.0, 1e-12);
  for (std::size_t k = 0; k < 40; ++k) {
    EXPECT_EQ(a.left[k] + a.right[k], 10) << k;
    EXPECT_NEAR(a.share_left[k], side(0.1 * k + 0.05) ? 0.8 : 0.2, 1e-12) << k;
  }
  ASSERT_EQ(a.switch_times_s.size(), 3u);
  EXPECT_NEAR(a.switch_times_s[0], 1.05, 1e-9);  // centre of the bin that switched
  EXPECT_NEAR(a.switch_times_s[1], 2.55, 1e-9);
  EXPECT_NEAR(a.switch_times_s[2], 3.05, 1e-9);
  EXPECT_EQ(a.switch_to_left, (std::vector<int>{0, 1, 0}));
  ASSERT_EQ(a.dwell_s.size(), 2u);
  EXPECT_NEAR(a.dwell_s[0], 1.5, 1e-9);
  EXPECT_NEAR(a.dwell_s[1], 0.5, 1e-9);
  EXPECT_NEAR(*a.dwell_mean_s, 1.0, 1e-9);
  EXPECT_NEAR(*a.dwell_stderr_s, 0.5, 1e-9);  // sd of {1.5, 0.5} / sqrt(2)
}

TEST(Alternation, HysteresisIgnoresAnEvenBin) {
  // A bin at 50/50 between two left bins is no switch; a 0.45 share inside the band neither.
  const auto side = [](double t) { return t < 2.0; };
  auto c = schedule(side, 3.0);
  for (auto& [tc, x] : c)
    if (tc > 0.5 && tc < 0.6) x = (static_cast<int>(std::lround((tc - 0.005) / 0.01)) % 2) ? -20.0 : 20.0;
  AlternationParams p;
  p.line_y_mm = kLine;
  const auto a = alternation(falling(c, 1550), p);
  EXPECT_NEAR(a.share_left[5], 0.5, 1e-12);
  ASSERT_EQ(a.switch_times_s.size(), 1u);
  EXPECT_NEAR(a.switch_times_s[0], 2.05, 1e-9);
  EXPECT_TRUE(a.dwell_s.empty());
  EXPECT_FALSE(a.dwell_mean_s);
}

TEST(Alternation, OnlyDownwardCrossingsWithinTheGapCount) {
  Trajectories t;
  t.frame_interval_s = kDt;
  // id 1 crosses upward; id 2 jumps across the line over a 10-frame gap; id 3 crosses down at x = 5.
  t.points = {{0, 0.0, 1, -5.0, -29.0, 3}, {0, 0.0, 2, -5.0, -35.0, 3}, {0, 0.0, 3, 5.0, -30.5, 3},
              {1, kDt, 1, -5.0, -31.0, 3}, {1, kDt, 3, 5.0, -29.5, 3}, {10, 10 * kDt, 2, -5.0, -25.0, 3}};
  AlternationParams p;
  p.line_y_mm = kLine;
  const auto a = alternation(t, p);
  EXPECT_EQ(a.n_left, 0);
  EXPECT_EQ(a.n_right, 1);
  p.hysteresis = 0.5;
  EXPECT_THROW(alternation(t, p), ConfigError);
}

TEST(Alternation, InRegionStatsForRunsWithAnObstacle) {
  const auto side = [](double t) { return t < 1.0; };
  auto t = falling(schedule(side, 2.0), 1050);
  t.info.obstacle_shape = "circle";
  t.info.obstacle_height_mm = 30.0;
  const auto sp = stats_params(Config::parse("", "c.toml"), t.info);
  ASSERT_TRUE(sp.alternation);
  EXPECT_DOUBLE_EQ(sp.alternation->line_y_mm, -30.0);
  const auto s = region_stats(t, sp);
  ASSERT_TRUE(s.alternation);
  EXPECT_EQ(s.alternation->switch_times_s.size(), 1u);
  const auto j = stats_json(s, sp, t.info);
  EXPECT_EQ(j["alternation"]["n_switches"].get<int>(), 1);
  t.info.obstacle_shape = "none";
  t.info.obstacle_height_mm.reset();
  EXPECT_FALSE(stats_params(Config::parse("", "c.toml"), t.info).alternation);
}

TEST(Alternation, ChanceSwitchesOfAStationaryFlowAgreeWithTheNullModel) {
  // 4 s of 25 crossings per 0.1 s bin, each left with p = 1/2 (seeded): no
  // alternation, only counting noise. The observed switches lie within 3 null sd.
  std::mt19937_64 rng(11);
  std::bernoulli_distribution left(0.5);
  std::vector<std::pair<double, double>> c;
  for (int j = 0; 0.002 + 0.004 * j < 4.0; ++j) c.push_back({0.002 + 0.004 * j, left(rng) ? -20.0 : 20.0});
  AlternationParams p;
  p.line_y_mm = kLine;
  const auto a = alternation(falling(c, 2050), p);
  ASSERT_TRUE(a.null_switches_mean && a.null_switches_sd && a.switches_z);
  EXPECT_GT(*a.null_switches_mean, 2.0);  // noise alone switches the side several times
  EXPECT_LT(std::fabs(*a.switches_z), 3.0) << a.switch_times_s.size() << " vs " << *a.null_switches_mean;
}

TEST(Alternation, RealAlternationStandsAboveTheNullModel) {
  // 100 crossings per bin, 80/20 alternating every 0.5 s: 7 switches; by chance
  // (share sd 0.05 about the overall 1/2) the 0.4/0.6 thresholds are rarely passed.
  std::vector<std::pair<double, double>> c;
  for (int j = 0; 0.0005 + 0.001 * j < 4.0; ++j) {
    const double tc = 0.0005 + 0.001 * j;
    const bool left_side = static_cast<int>(tc / 0.5) % 2 == 0, majority = (j % 10) < 8;
    c.push_back({tc, (left_side ? majority : !majority) ? -20.0 : 20.0});
  }
  AlternationParams p;
  p.line_y_mm = kLine;
  const auto a = alternation(falling(c, 2050), p);
  EXPECT_EQ(a.switch_times_s.size(), 7u);
  ASSERT_TRUE(a.switches_z);
  EXPECT_GT(*a.switches_z, 5.0) << *a.null_switches_mean << " +- " << *a.null_switches_sd;
}
