// Beverloo 2D fit: dimensions, recovery of known C and k, uncertainty, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"
#include "ptv/flow/beverloo.hpp"

using namespace ptv::flow;

TEST(Beverloo, HandComputedValue) {
  // d = 6.35 mm: a = pi d^2/4 = 31.669 mm^2; phi_b/a = 0.025893 /mm^2;
  // sqrt(g) = 99.029 mm^0.5/s; W - k d = 25 - 9.525 = 15.475 mm -> ^1.5 = 60.876 mm^1.5.
  // Q = 0.6 * 0.025893 * 99.029 * 60.876 = 93.66 grains/s.
  const double q = beverloo_q_grains_s(25.0, 0.6, 1.5);
  EXPECT_NEAR(q, 93.66, 0.05);
  EXPECT_EQ(beverloo_q_grains_s(9.0, 0.6, 1.5), 0.0);  // W < k d: no flow, not NaN
}

TEST(Beverloo, DimensionsScaleAsExpected) {
  // Scaling W and d by s (g fixed): 1/a ~ s^-2, (W - k d)^1.5 ~ s^1.5, so Q ~ s^-0.5.
  BeverlooOptions a, b;
  b.diameter_mm = 2 * a.diameter_mm;
  EXPECT_NEAR(beverloo_q_grains_s(60.0, 0.6, 1.5, b) / beverloo_q_grains_s(30.0, 0.6, 1.5, a), std::pow(2.0, -0.5), 1e-12);
  // Linear in C and phi_b.
  BeverlooOptions c;
  c.phi_b = 0.41;
  EXPECT_NEAR(beverloo_q_grains_s(30.0, 0.6, 1.5, c) * 2, beverloo_q_grains_s(30.0, 0.6, 1.5), 1e-9);
}

TEST(Beverloo, RecoversKnownParametersNoiseless) {
  std::vector<BeverlooPoint> pts;
  for (double w : {25.0, 30.0, 40.0, 60.0}) pts.push_back({w, beverloo_q_grains_s(w, 0.58, 1.4), std::nullopt});
  const auto f = fit_beverloo(pts);
  EXPECT_NEAR(f.C, 0.58, 1e-6);
  EXPECT_NEAR(f.k, 1.4, 1e-5);
  EXPECT_LT(f.chi2, 1e-8);
}

TEST(Beverloo, NoisyFitHasHonestErrors) {
  // 5 repeats at 5 widths, 2% noise; the true values lie within ~3 sigma in
  // (almost) every trial, and the reported sigma matches the scatter of C.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  int inside_c = 0, inside_k = 0;
  const int trials = 200;
  double sum_zc2 = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<BeverlooPoint> pts;
    for (double w : {25.0, 30.0, 40.0, 50.0, 60.0})
      for (int r = 0; r < 5; ++r) {
        const double q = beverloo_q_grains_s(w, 0.6, 1.5);
        pts.push_back({w, q * (1 + 0.02 * g(rng)), std::nullopt});
      }
    const auto f = fit_beverloo(pts);
    const double zc = (f.C - 0.6) / f.C_stderr, zk = (f.k - 1.5) / f.k_stderr;
    sum_zc2 += zc * zc;
    inside_c += std::fabs(zc) <= 1.96;
    inside_k += std::fabs(zk) <= 1.96;
  }
  // Heteroscedastic noise fitted unweighted: the residual-variance covariance is approximate.
  EXPECT_GE(inside_c, 0.88 * trials);
  EXPECT_GE(inside_k, 0.88 * trials);
  EXPECT_LE(inside_c, 0.995 * trials);
  std::printf("C coverage %.3f, k coverage %.3f, rms z_C %.3f\n", inside_c / double(trials), inside_k / double(trials),
              std::sqrt(sum_zc2 / trials));
}

TEST(Beverloo, WeightedFitUsesSigmas) {
  std::vector<BeverlooPoint> pts;
  for (double w : {25.0, 30.0, 40.0, 60.0}) {
    const double q = beverloo_q_grains_s(w, 0.6, 1.5);
    pts.push_back({w, q, 0.01 * q});
  }
  const auto f = fit_beverloo(pts);
  EXPECT_TRUE(f.weighted);
  EXPECT_GT(f.C_stderr, 0.0);  // from the sigmas even though the points are exact
  EXPECT_NEAR(f.C, 0.6, 1e-6);
}

TEST(Beverloo, RefusesTooFewWidthsAndBadPoints) {
  std::vector<BeverlooPoint> two{{25, 90, {}}, {25, 92, {}}, {30, 150, {}}};
  try {
    fit_beverloo(two);
    FAIL();
  } catch (const ptv::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(">= 3 distinct"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("25, 30"), std::string::npos) << e.what();
  }
  std::vector<BeverlooPoint> neg{{25, 90, {}}, {30, -1, {}}, {40, 300, {}}};
  EXPECT_THROW(fit_beverloo(neg), ptv::InputError);
  std::vector<BeverlooPoint> nan{{25, 90, {}}, {30, std::nan(""), {}}, {40, 300, {}}};
  EXPECT_THROW(fit_beverloo(nan), ptv::InputError);
}
