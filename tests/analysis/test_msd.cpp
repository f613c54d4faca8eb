// Mean squared displacement and drift (msd.hpp): hand-computed small cases,
// ballistic motion (MSD = v^2 t^2), a random walk of known D (MSD = 4 D t, and
// the standard error against its analytic value), and a constant drift removed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "ptv/analysis/msd.hpp"
#include "ptv/core/error.hpp"

using namespace ptv::analysis;

namespace {

MsdOptions options(std::int64_t max_lag, double dt = 0.002) {
  MsdOptions o;
  o.max_lag_frames = max_lag;
  o.frame_interval_s = dt;
  return o;
}

// K random-walk tracks of T frames: Gaussian steps of sigma per axis, plus a drift (ux, uy) per frame.
std::vector<TrackPosition> random_walks(int K, int T, double sigma, std::uint32_t seed, double ux = 0, double uy = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, sigma);
  std::vector<TrackPosition> p;
  for (int k = 0; k < K; ++k) {
    double x = 10.0 * k, y = -5.0 * k;
    for (int f = 0; f < T; ++f) {
      p.push_back({f, k, x, y});
      x += ux + step(rng), y += uy + step(rng);
    }
  }
  return p;
}

const EnsembleLag& at_lag(const std::vector<EnsembleLag>& e, std::int64_t lag) {
  for (const auto& row : e)
    if (row.moments.lag_frames == lag) return row;
  throw std::runtime_error("no lag " + std::to_string(lag));
}

}  // namespace

TEST(Msd, GapsCountOnlyPairsPresentInTheTrack) {
  // Frames 0, 1, 3, 4 at x = 0, 1, 3, 6: lag 1 pairs (0,1), (3,4); lag 2 (1,3); lag 3 (0,3), (1,4).
  std::vector<TrackPosition> p = {{3, 7, 3, 0}, {0, 7, 0, 0}, {4, 7, 6, 0}, {1, 7, 1, 0}};
  const auto m = individual_msd(p, options(3, 0.5), "t");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].id, 7);
  ASSERT_EQ(m[0].lags.size(), 3u);  // lag 4 exists but max_lag is 3
  const auto &l1 = m[0].lags[0], &l2 = m[0].lags[1], &l3 = m[0].lags[2];
  EXPECT_EQ(l1.n_pairs, 2);
  EXPECT_DOUBLE_EQ(l1.mean_dx, 2.0);
  EXPECT_DOUBLE_EQ(l1.mean_dx2, 5.0);
  EXPECT_DOUBLE_EQ(l1.lag_s, 0.5);
  EXPECT_EQ(l2.n_pairs, 1);
  EXPECT_DOUBLE_EQ(l2.msd(), 4.0);
  EXPECT_EQ(l3.n_pairs, 2);
  EXPECT_DOUBLE_EQ(l3.mean_dx, 4.0);
  EXPECT_DOUBLE_EQ(l3.msd(), 17.0);
  EXPECT_DOUBLE_EQ(l3.lag_s, 1.5);
}

TEST(Msd, LengthScaleMultipliesPositions) {
  std::vector<TrackPosition> p = {{0, 1, 0, 0}, {1, 1, 3, 4}};
  auto o = options(5);
  o.length_scale = 0.26;
  const auto m = individual_msd(p, o, "t");
  ASSERT_EQ(m[0].lags.size(), 1u);  // one pair: only lag 1
  EXPECT_NEAR(m[0].lags[0].msd(), 25 * 0.26 * 0.26, 1e-12);
}

TEST(Msd, EnsemblePoolsPairsAndGivesTheTrackStandardError) {
  // Track 7 as above (lag 1: dx 1, 3), track 2 at x = 0, 2, 4 (lag 1: dx 2, 2; lag 2: 4).
  std::vector<TrackPosition> p = {{0, 7, 0, 0}, {1, 7, 1, 0}, {3, 7, 3, 0}, {4, 7, 6, 0},
                                  {0, 2, 0, 0}, {1, 2, 2, 0}, {2, 2, 4, 0}};
  const auto e = ensemble_msd(individual_msd(p, options(3), "t"));
  ASSERT_EQ(e.size(), 3u);
  const auto& l1 = at_lag(e, 1);
  EXPECT_EQ(l1.moments.n_pairs, 4);
  EXPECT_EQ(l1.n_tracks, 2);
  EXPECT_DOUBLE_EQ(l1.moments.mean_dx, 2.0);
  EXPECT_DOUBLE_EQ(l1.moments.msd(), 4.5);  // (1 + 9 + 4 + 4) / 4
  // Track means 5 and 4, weights 1/2: SE^2 = 2/1 * (1/4 * 1/4 + 1/4 * 1/4) = 1/4.
  ASSERT_TRUE(l1.msd_stderr);
  EXPECT_DOUBLE_EQ(*l1.msd_stderr, 0.5);
  const auto& l2 = at_lag(e, 2);  // one pair each: 4 and 16
  EXPECT_DOUBLE_EQ(l2.moments.msd(), 10.0);
  EXPECT_DOUBLE_EQ(*l2.msd_stderr, 6.0);
  const auto& l3 = at_lag(e, 3);  // only track 7: no standard error
  EXPECT_EQ(l3.n_tracks, 1);
  EXPECT_FALSE(l3.msd_stderr);
}

TEST(Msd, BallisticMotionGivesVSquaredTSquared) {
  const double vx = 30.0, vy = -40.0, dt = 0.002;  // mm/s: |v|^2 = 2500 mm^2/s^2
  std::vector<TrackPosition> p;
  for (int k = 0; k < 5; ++k)
    for (int f = 3; f < 60; ++f) p.push_back({f, k, 1.0 * k + vx * f * dt, -2.0 * k + vy * f * dt});
  const auto e = ensemble_msd(individual_msd(p, options(40, dt), "t"));
  ASSERT_EQ(e.size(), 40u);
  for (const auto& row : e) {
    const double t = row.moments.lag_s;
    EXPECT_NEAR(row.moments.msd(), 2500.0 * t * t, 1e-9 * 2500.0 * t * t) << "lag " << row.moments.lag_frames;
    EXPECT_NEAR(row.moments.mean_dx, vx * t, 1e-9);
    EXPECT_NEAR(*row.msd_stderr, 0.0, 1e-9 * 2500.0 * t * t);  // every track the same
  }
}

TEST(Msd, RandomWalkGivesFourDtWithinItsStandardError) {
  // sigma per axis per frame: D = sigma^2 / (2 dt), MSD(t) = 4 D t = 2 sigma^2 lag.
  const int K = 300, T = 200;
  const double sigma = 0.1, dt = 0.002, D = sigma * sigma / (2 * dt);
  const auto e = ensemble_msd(individual_msd(random_walks(K, T, sigma, 11), options(60, dt), "t"));
  for (std::int64_t lag : {1, 5, 20, 60}) {
    const auto& row = at_lag(e, lag);
    EXPECT_EQ(row.n_tracks, K);
    EXPECT_EQ(row.moments.n_pairs, K * (T - lag));
    const double expected = 4 * D * row.moments.lag_s;
    EXPECT_LT(std::abs(row.moments.msd() - expected), 4 * *row.msd_stderr) << "lag " << lag;
  }
  // At lag 1 the pairs are independent: dx^2 + dy^2 = sigma^2 chi^2_2 has variance 4 sigma^4,
  // so SE = 2 sigma^2 / sqrt(K (T - 1)). The estimate from K = 300 tracks is good to ~4 %.
  const double se1 = 2 * sigma * sigma / std::sqrt(double(K) * (T - 1));
  std::printf("lag 1: SE %.4g mm^2, analytic %.4g mm^2\n", *at_lag(e, 1).msd_stderr, se1);
  EXPECT_NEAR(*at_lag(e, 1).msd_stderr, se1, 0.2 * se1);
}

TEST(Msd, StandardErrorIsCalibratedOverRepetitions) {
  // 60 independent ensembles of 40 tracks: the z-scores (msd - 4 D t) / SE at
  // lag 20 should have a standard deviation near 1 (its sampling sd is ~0.09).
  const int R = 60, K = 40, T = 100;
  const double sigma = 0.1;
  double sum = 0, sum2 = 0;
  for (int r = 0; r < R; ++r) {
    const auto e = ensemble_msd(individual_msd(random_walks(K, T, sigma, 1000 + r), options(20), "t"));
    const auto& row = at_lag(e, 20);
    const double z = (row.moments.msd() - 2 * sigma * sigma * 20) / *row.msd_stderr;
    sum += z, sum2 += z * z;
  }
  const double sd = std::sqrt(sum2 / R - (sum / R) * (sum / R));
  std::printf("z-scores of %d ensembles at lag 20: mean %.3f, sd %.3f\n", R, sum / R, sd);
  EXPECT_GT(sd, 0.7);
  EXPECT_LT(sd, 1.35);
}

TEST(Drift, HandComputedRowsAndSmoothing) {
  // A at frames 0, 1, 2 (x 0, 1, 3); B at 1, 2 (x 10, 12); C alone at frame 5.
  std::vector<TrackPosition> p = {{0, 1, 0, 0}, {1, 1, 1, 0}, {2, 1, 3, 0}, {1, 2, 10, 1}, {2, 2, 12, 1}, {5, 3, 7, 2}};
  const auto d = compute_drift(p, 0, "t");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].frame, 1);
  EXPECT_DOUBLE_EQ(d[0].x, 1.0);
  EXPECT_EQ(d[0].n_pairs, 1);
  EXPECT_EQ(d[1].frame, 2);
  EXPECT_DOUBLE_EQ(d[1].x, 3.0);  // 1 + mean(2, 2)
  EXPECT_DOUBLE_EQ(d[1].y, 0.0);
  EXPECT_EQ(d[1].n_pairs, 2);
  const auto s = compute_drift(p, 2, "t");  // increments 1, then mean(1, 2) = 1.5
  EXPECT_DOUBLE_EQ(s[0].x, 1.0);
  EXPECT_DOUBLE_EQ(s[1].x, 2.5);
  const auto q = subtract_drift(p, d);
  EXPECT_DOUBLE_EQ(q[0].x, 0.0);  // frame 0: before the first row
  EXPECT_DOUBLE_EQ(q[1].x, 0.0);
  EXPECT_DOUBLE_EQ(q[2].x, 0.0);
  EXPECT_DOUBLE_EQ(q[4].x, 9.0);
  EXPECT_DOUBLE_EQ(q[5].x, 4.0);  // frame 5 takes frame 2's drift
}

TEST(Drift, ConstantDriftIsFoundAndRemoved) {
  const int K = 200, T = 100;
  const double sigma = 0.1, ux = 0.5, uy = 0.2;  // mm per frame
  const auto p = random_walks(K, T, sigma, 5, ux, uy);
  const auto d = compute_drift(p, 0, "t");
  ASSERT_EQ(d.size(), std::size_t(T - 1));
  for (const auto& row : d) {
    const double sd = sigma * std::sqrt(row.frame / double(K));  // the mean of K walks
    EXPECT_LT(std::abs(row.x - ux * row.frame), 5 * sd + 1e-12) << row.frame;
    EXPECT_LT(std::abs(row.y - uy * row.frame), 5 * sd + 1e-12) << row.frame;
  }
  const auto o = options(50);
  const double expected = 2 * sigma * sigma * 50;
  const auto raw = at_lag(ensemble_msd(individual_msd(p, o, "t")), 50);
  EXPECT_GT(raw.moments.msd() - expected, 20 * *raw.msd_stderr);  // the drift is there: u^2 t^2 = 725 mm^2
  const auto q = subtract_drift(p, d);
  const auto fixed = at_lag(ensemble_msd(individual_msd(q, o, "t")), 50);
  EXPECT_LT(std::abs(fixed.moments.msd() - expected), 4 * *fixed.msd_stderr);
  for (const auto& row : compute_drift(q, 0, "t")) {  // what is left has no mean displacement
    EXPECT_NEAR(row.x, 0.0, 1e-9);
    EXPECT_NEAR(row.y, 0.0, 1e-9);
  }
}

TEST(Msd, BadInputIsRefusedWithItsTrackAndFrame) {
  std::vector<TrackPosition> dup = {{4, 9, 0, 0}, {4, 9, 1, 1}};
  try {
    individual_msd(dup, options(3), "tracks.csv");
    FAIL();
  } catch (const ptv::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tracks.csv: track 9 has two positions at frame 4"), std::string::npos)
        << e.what();
  }
  std::vector<TrackPosition> nan = {{4, 9, std::nan(""), 0}};
  EXPECT_THROW(compute_drift(nan, 0, "t"), ptv::InputError);
  EXPECT_THROW(individual_msd({}, options(0), "t"), ptv::ConfigError);
  EXPECT_THROW(individual_msd({}, options(3, 0.0), "t"), ptv::ConfigError);
  EXPECT_THROW(compute_drift({}, -1, "t"), ptv::ConfigError);
  EXPECT_TRUE(individual_msd({}, options(3), "t").empty());
  EXPECT_TRUE(ensemble_msd({}).empty());
  EXPECT_TRUE(compute_drift({}, 0, "t").empty());
  // One point: a track with no lag.
  const auto one = individual_msd({{0, 1, 0, 0}}, options(3), "t");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_TRUE(one[0].lags.empty());
}
