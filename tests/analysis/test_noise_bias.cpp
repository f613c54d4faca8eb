// The "bias on noisy footage": independent position noise sigma (mm) adds
// G sigma^2 / dt^2 to Tgx (G = 1/2 for central differences, 0.1 for
// Savitzky-Golay window 5 order 2). Ground truth: ballistic particles with a
// Gaussian Vx spread inside region A, measured clean and with noise.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "ptv/analysis/region_stats.hpp"

using namespace ptv::analysis;

namespace {
ptv::Trajectories ballistic(double sigma_noise_mm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> v(0.0, 40.0), noise(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ptv::Trajectories t;
  const double dt = 0.002;
  t.frame_interval_s = dt;
  const int frames = 12, per_frame = 1000;
  // Each "generation" of 1000 particles lives 12 frames (ids distinct); 10 generations.
  for (int gen = 0; gen < 10; ++gen) {
    std::vector<std::array<double, 4>> p(per_frame);
    for (auto& q : p) q = {-20 + 40 * u(rng), -25 + 20 * u(rng), v(rng), 150 + 30 * noise(rng)};
    for (int f = 0; f < frames; ++f)
      for (int i = 0; i < per_frame; ++i) {
        const double s = f * dt;
        t.points.push_back({gen * frames + f, (gen * frames + f) * dt, gen * per_frame + i,
                            p[i][0] + p[i][2] * s + sigma_noise_mm * noise(rng),
                            p[i][1] + p[i][3] * s + sigma_noise_mm * noise(rng), 3.175});
      }
  }
  return t;
}
}  // namespace

TEST(NoiseBias, TgxGrowsByGainSigmaSquaredOverDtSquared) {
  const double sigma = 0.05, dt = 0.002;  // 0.05 mm ~ 0.2 px at 0.26 mm/px
  const auto clean = ballistic(0.0, 9), noisy = ballistic(sigma, 9);  // same particles, same seed
  for (auto sg : {std::optional<SavitzkyGolay>{}, std::optional<SavitzkyGolay>{SavitzkyGolay{5, 2}}}) {
    StatsParams p;
    p.velocity.smoothing = sg;
    const auto a = region_stats(clean, p), b = region_stats(noisy, p);
    const double bias = *b.tgx_mm2_s2 - *a.tgx_mm2_s2;
    const double predicted = velocity_noise_gain(p.velocity) * sigma * sigma / (dt * dt);
    std::printf("%s: Tgx clean %.1f, noisy %.1f mm^2/s^2, bias %.1f, predicted %.1f (ratio %.3f)\n",
                sg ? "SG(5,2)" : "central", *a.tgx_mm2_s2, *b.tgx_mm2_s2, bias, predicted, bias / predicted);
    EXPECT_NEAR(bias / predicted, 1.0, 0.1);
  }
}
