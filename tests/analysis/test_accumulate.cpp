// Welford accumulator and block standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "ptv/analysis/accumulate.hpp"

using namespace ptv::analysis;

TEST(Welford, EmptyAndSingleAreAbsent) {
  Welford w;
  EXPECT_FALSE(w.mean());
  EXPECT_FALSE(w.variance_population());
  w.add(3.0);
  EXPECT_EQ(*w.mean(), 3.0);
  EXPECT_FALSE(w.variance_population());
}

TEST(Welford, ConstantValuesHaveZeroVarianceExactly) {
  Welford w;
  for (int i = 0; i < 1000; ++i) w.add(123.456);
  EXPECT_EQ(*w.variance_population(), 0.0);
  EXPECT_EQ(*w.mean(), 123.456);
}

TEST(Welford, LargeOffsetSmallSpreadKeepsVariance) {
  // 1e6 mm/s +- 1e-3 mm/s. Reference: two-pass variance of the offsets
  // x - 1e6, which are exact in double (Sterbenz) for these magnitudes.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 1e-3);
  Welford w;
  std::vector<double> dev;
  for (int i = 0; i < 100000; ++i) {
    const double x = 1e6 + g(rng);
    w.add(x);
    dev.push_back(x - 1e6);
  }
  double m = 0;
  for (double d : dev) m += d;
  m /= dev.size();
  double v = 0;
  for (double d : dev) v += (d - m) * (d - m);
  v /= dev.size();
  EXPECT_NEAR(*w.variance_population() / v, 1.0, 1e-6);
}

TEST(BlockStandardError, EqualBlocksGiveStdOfMeansOverRootB) {
  // Blocks means 1, 2, 3, 4 with 10 values each: SE = std(means, ddof=1)/sqrt(4).
  std::vector<double> sums{10, 20, 30, 40}, counts{10, 10, 10, 10};
  const double sd = std::sqrt((2.25 + 0.25 + 0.25 + 2.25) / 3.0);
  EXPECT_NEAR(*block_standard_error(sums, counts), sd / 2.0, 1e-14);
  EXPECT_FALSE(block_standard_error({5}, {2}));
  EXPECT_FALSE(block_standard_error({5, 0}, {2, 0}));  // one non-empty block
}

TEST(BlockStandardError, Ar1SeriesMatchesAnalyticStandardError) {
  // x_t = rho x_{t-1} + e_t, var x = 1: var(mean) -> (1 + rho) / ((1 - rho) N).
  const double rho = 0.8;
  const std::size_t N = 20000;
  const double analytic = std::sqrt((1 + rho) / (1 - rho) / N);
  std::normal_distribution<double> g(0.0, std::sqrt(1 - rho * rho));
  double mean_se = 0, naive_se = 0, sum_m = 0, sum_m2 = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<double> x(N);
    double v = std::normal_distribution<double>(0, 1)(rng);
    for (auto& xi : x) xi = v = rho * v + g(rng);
    mean_se += *block_standard_error_series(x, block_length_for(N, 16));
    double m = 0;
    for (double xi : x) m += xi;
    m /= N;
    sum_m += m;
    sum_m2 += m * m;
    double var = 0;
    for (double xi : x) var += (xi - m) * (xi - m);
    naive_se += std::sqrt(var / (N - 1) / N);
  }
  mean_se /= seeds;
  naive_se /= seeds;
  const double empirical = std::sqrt(sum_m2 / seeds - (sum_m / seeds) * (sum_m / seeds));
  std::printf("AR(1) rho=%.2f: block SE / analytic = %.4f, empirical / analytic = %.4f, naive / analytic = %.4f\n",
              rho, mean_se / analytic, empirical / analytic, naive_se / analytic);
  EXPECT_NEAR(mean_se / analytic, 1.0, 0.1);
  EXPECT_NEAR(empirical / analytic, 1.0, 0.15);  // the analytic value itself, checked by the spread of means
  EXPECT_LT(naive_se / analytic, 0.5);           // ignoring correlation would be 3x too small
}

TEST(BlockStandardError, BlockLength) {
  EXPECT_EQ(block_length_for(100, 16), 7u);
  EXPECT_EQ(block_length_for(3, 16), 1u);
  EXPECT_EQ(block_length_for(0, 16), 1u);
}
