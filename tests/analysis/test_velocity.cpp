// Velocities from positions: central differences, gaps, Savitzky-Golay, noise gain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "helpers.hpp"
#include "ptv/analysis/accumulate.hpp"
#include "ptv/analysis/velocity.hpp"
#include "ptv/core/error.hpp"

using namespace ptv::analysis;
using ptv::Trajectories;

TEST(Velocity, LinearMotionIsExactAndEndsHaveNoSample) {
  auto t = ptv::test::make_tracks(2, 5, 0.002, [](int i, double s) {
    return std::pair{10.0 * i + 100.0 * s, -20.0 + 300.0 * s};
  });
  const auto v = compute_velocities(t, {});
  ASSERT_EQ(v.size(), 2u * 3u);  // frames 1..3 of each track
  for (const auto& s : v) {
    EXPECT_NEAR(s.vx_mm_s, 100.0, 1e-9);
    EXPECT_NEAR(s.vy_mm_s, 300.0, 1e-9);
    EXPECT_GE(s.frame, 1);
    EXPECT_LE(s.frame, 3);
  }
  EXPECT_EQ(v[0].frame, 1);  // sorted by (frame, id)
  EXPECT_EQ(v[1].id, 1);
}

TEST(Velocity, UsesTimeNotFrameCountAcrossGaps) {
  // Frames 0, 1, 3 (one missed frame, bridged by linking memory): v = dx / dt.
  Trajectories t;
  t.frame_interval_s = 0.002;
  for (int f : {0, 1, 3}) t.points.push_back({f, f * 0.002, 7, 50.0 * f * 0.002, 0.0, 3.0});
  const auto v = compute_velocities(t, {});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0].vx_mm_s, 50.0, 1e-9);
  // A gap longer than max_gap_frames ends the stretch: no sample.
  VelocityParams p;
  p.max_gap_frames = 1.5;
  EXPECT_TRUE(compute_velocities(t, p).empty());
}

TEST(Velocity, NeverMixesTracks) {
  Trajectories t;
  t.frame_interval_s = 0.002;
  t.points = {{0, 0.000, 1, 0, 0, 3}, {1, 0.002, 2, 100, 0, 3}, {2, 0.004, 1, 1, 0, 3}};
  EXPECT_TRUE(compute_velocities(t, {}).empty());
}

TEST(Velocity, NaNPositionIsAnError) {
  auto t = ptv::test::make_tracks(1, 3, 0.002, [](int, double) { return std::pair{0.0, 0.0}; });
  t.points[1].x_mm = NAN;
  EXPECT_THROW(compute_velocities(t, {}), ptv::InputError);
}

TEST(SavitzkyGolay, ExactForPolynomialsUpToItsOrder) {
  // x(t) = 1 + 2 t + 30 t^2 - 400 t^3 (mm, s): order 3 reproduces x' exactly.
  const double dt = 0.002;
  auto t = ptv::test::make_tracks(1, 40, dt, [](int, double s) {
    return std::pair{1 + 2 * s + 30 * s * s - 400 * s * s * s, -5.0 + 7 * s * s};
  });
  VelocityParams p;
  p.smoothing = SavitzkyGolay{7, 3};
  const auto v = compute_velocities(t, p);
  ASSERT_EQ(v.size(), 40u - 6u);
  for (const auto& s : v) {
    EXPECT_NEAR(s.vx_mm_s, 2 + 60 * s.time_s - 1200 * s.time_s * s.time_s, 1e-8);
    EXPECT_NEAR(s.vy_mm_s, 14 * s.time_s, 1e-8);
  }
  // Order 2 is exact for the quadratic y and biased for the cubic x.
  p.smoothing = SavitzkyGolay{7, 2};
  const auto v2 = compute_velocities(t, p);
  EXPECT_NEAR(v2[5].vy_mm_s, 14 * v2[5].time_s, 1e-8);
  EXPECT_GT(std::abs(v2[5].vx_mm_s - (2 + 60 * v2[5].time_s - 1200 * v2[5].time_s * v2[5].time_s)), 1e-6);
}

TEST(SavitzkyGolay, ClassicalCoefficientsAndNoiseGain) {
  VelocityParams p;
  EXPECT_DOUBLE_EQ(velocity_noise_gain(p), 0.5);  // central differences: 2 * (1/2)^2
  p.smoothing = SavitzkyGolay{5, 2};
  const auto w = derivative_weights(p);  // (-2, -1, 0, 1, 2) / 10
  ASSERT_EQ(w.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w[i], (i - 2) / 10.0, 1e-14);
  EXPECT_NEAR(velocity_noise_gain(p), 0.1, 1e-14);
  p.smoothing = SavitzkyGolay{4, 2};
  EXPECT_THROW(p.validate(), ptv::ConfigError);
  p.smoothing = SavitzkyGolay{5, 5};
  EXPECT_THROW(p.validate(), ptv::ConfigError);
}

TEST(Velocity, PositionNoiseInflatesVarianceBySigmaSquaredGainOverDtSquared) {
  // Still particles with Gaussian position noise sigma: var(vx) = G sigma^2 / dt^2.
  const double dt = 0.002, sigma = 0.05;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, sigma);
  auto t = ptv::test::make_tracks(50, 400, dt, [&](int i, double) { return std::pair{i + g(rng), -10 + g(rng)}; });
  for (auto sg : {std::optional<SavitzkyGolay>{}, std::optional<SavitzkyGolay>{SavitzkyGolay{5, 2}}}) {
    VelocityParams p;
    p.smoothing = sg;
    Welford w;
    for (const auto& s : compute_velocities(t, p)) w.add(s.vx_mm_s);
    const double expected = velocity_noise_gain(p) * sigma * sigma / (dt * dt);
    std::printf("%s: var(vx) / (G sigma^2 / dt^2) = %.4f\n", sg ? "SG(5,2)" : "central", *w.variance_population() / expected);
    // ~20000 correlated samples: a few percent of statistical spread.
    EXPECT_NEAR(*w.variance_population() / expected, 1.0, 0.05) << (sg ? "SG" : "CD");
  }
}
