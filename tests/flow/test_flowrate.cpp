// Flow rate, clogs and the honesty of the uncertainty, on synthetic series
// with known truth (flow::synthetic_series).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/synthetic.hpp"

using namespace ptv::flow;

namespace {

// A realistic run: gate opens at 1 s, 100 g/s, all disturbances on, a clog
// at 9 s with a 3 s plateau, a restart, a final clog at 24 s.
SyntheticSeriesParams realistic() {
  SyntheticSeriesParams p;
  p.duration_s = 27;
  p.q_g_s = 100;
  p.clogs = {{9.0, 3.0}, {24.0, -1.0}};
  p.spike_probability = 0.002;
  return p;
}

}  // namespace

TEST(FlowRate, RecoversKnownRateAndClogs) {
  const auto s = synthetic_series(realistic(), 1);
  FlowOptions o;
  o.total_mass_g = 2500;  // more than discharged: the final stop is a clog
  const auto r = analyse_flow(s.series, o);
  ASSERT_EQ(r.status, "ok");
  ASSERT_TRUE(r.q_g_s && r.q_g_s_stderr);
  std::printf("Q = %.4f +- %.4f g/s (raw %.4f, drift %.4f)\n", *r.q_g_s, *r.q_g_s_stderr, *r.q_raw_g_s,
              r.drift_g_s.value_or(-1));
  EXPECT_LE(std::fabs(*r.q_g_s - 100.0), 3 * *r.q_g_s_stderr);
  ASSERT_EQ(r.clogs.size(), 2u);
  EXPECT_NEAR(r.clogs[0].time_s, 9.0, 0.3);
  EXPECT_NEAR(r.clogs[1].time_s, 24.0, 0.3);
  ASSERT_TRUE(r.clogs[0].restart_s);
  EXPECT_NEAR(*r.clogs[0].restart_s, 12.0, 0.3);
  ASSERT_TRUE(r.clogged);
  EXPECT_TRUE(*r.clogged);
  ASSERT_EQ(r.avalanches_g.size(), 1u);
  EXPECT_NEAR(r.avalanches_g[0], 100.0 * 12.0, 100.0 * 0.3);
}

// Coverage of the reported uncertainty over many seeds: the fraction of runs
// with |Q_fit - Q_true| <= 1.96 SE must be close to 95%.
TEST(FlowRate, UncertaintyCoverageOverSeeds) {
  int covered = 0, n = 0;
  double sum_z2 = 0;
  for (std::uint64_t seed = 100; seed < 300; ++seed) {
    const auto s = synthetic_series(realistic(), seed);
    const auto r = analyse_flow(s.series);
    ASSERT_TRUE(r.q_g_s) << "seed " << seed;
    const double z = (*r.q_g_s - 100.0) / *r.q_g_s_stderr;
    sum_z2 += z * z;
    covered += std::fabs(z) <= 1.96;
    ++n;
  }
  const double coverage = static_cast<double>(covered) / n;
  std::printf("coverage %.3f over %d seeds, rms z %.3f\n", coverage, n, std::sqrt(sum_z2 / n));
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.99);
}
