// Flow rate, clogs and the honesty of the uncertainty, on synthetic series
// with known truth (flow::synthetic_series).
#include <gtest/gtest.h>

#include <algorithm>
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

namespace {
// A flowing run, 20 s, no clogs (for the edge cases below). No zero drift:
// with only 1 s of baseline there is no plateau long enough to measure it
// (that case has its own test).
SyntheticSeriesParams plain() {
  SyntheticSeriesParams p;
  p.duration_s = 20;
  p.q_g_s = 80;
  p.drift_g_s = 0;
  return p;
}

// nlohmann::json would write a NaN as null silently: check every number.
void expect_finite_numbers(const nlohmann::json& j, const std::string& path = "") {
  if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << path;
  }
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) expect_finite_numbers(it.value(), path + "." + it.key());
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) expect_finite_numbers(j[i], path + "[" + std::to_string(i) + "]");
  }
}

void expect_no_nan_json(const FlowResult& r) {
  const auto j = to_json(r);
  expect_finite_numbers(j);
  for (const char* k : {"q_g_s", "q_g_s_stderr", "q_grains_s", "window_start_s", "window_end_s", "clogged"})
    EXPECT_TRUE(j.contains(k)) << k;
  if (r.status != "ok") {
    EXPECT_TRUE(j["q_g_s"].is_null());
  }
}
}  // namespace

TEST(FlowRate, JsonHasTheRequiredKeys) {
  const auto r = analyse_flow(synthetic_series(realistic(), 2).series);
  const auto j = to_json(r);
  for (const char* k : {"q_g_s", "q_g_s_stderr", "q_grains_s", "window_start_s", "window_end_s", "clogged", "clog_times_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["q_grains_s"].get<double>() * ptv::units::sphere_mass_g(6.35), j["q_g_s"].get<double>(), 1e-9);
  expect_no_nan_json(r);
}

TEST(FlowRate, WindowSkipsTransientAndEnd) {
  const auto s = synthetic_series(realistic(), 3);
  const auto r = analyse_flow(s.series);
  ASSERT_TRUE(r.window_start_s && r.flow_start_s);
  EXPECT_NEAR(*r.flow_start_s, 1.0, 0.3);
  EXPECT_GE(*r.window_start_s, 12.0 + 1.0 - 0.3);  // longest episode: restart at 12 s, transient 1 s
  EXPECT_LE(*r.window_end_s, 24.0 - 0.5 + 0.3);
}

TEST(FlowRate, SpikesAndStrongRingingDoNotMoveQ) {
  auto p = plain();
  p.spike_probability = 0.02;  // 2% of samples are +-20 g spikes
  p.ringing_g = 1.0;           // 1 g persistent ringing at 12 Hz
  p.onset_ringing_g = 10.0;
  int ok = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto r = analyse_flow(synthetic_series(p, seed).series);
    ASSERT_TRUE(r.q_g_s);
    ok += std::fabs(*r.q_g_s - 80.0) <= 1.96 * *r.q_g_s_stderr;
    EXPECT_LT(std::fabs(*r.q_g_s - 80.0), 0.5);  // absolute: 0.6% of Q
  }
  EXPECT_GE(ok, 16);
}

TEST(FlowRate, ClogAtOnceIsAClearResult) {
  auto p = plain();
  p.clogs = {{1.4, -1}};  // 0.4 s of flow, then a clog for the rest of the record
  FlowOptions o;
  o.total_mass_g = 2000;
  const auto r = analyse_flow(synthetic_series(p, 5).series, o);
  EXPECT_EQ(r.status, "too_short");
  EXPECT_FALSE(r.q_g_s);
  ASSERT_TRUE(r.clogged);
  EXPECT_TRUE(*r.clogged);
  ASSERT_EQ(r.clogs.size(), 1u);
  EXPECT_NEAR(r.clogs[0].time_s, 1.4, 0.3);
  expect_no_nan_json(r);
}

TEST(FlowRate, NoFlowConstantAndDecreasing) {
  auto p = plain();
  p.q_g_s = 0;
  auto r = analyse_flow(synthetic_series(p, 1).series);
  EXPECT_EQ(r.status, "no_flow");
  EXPECT_FALSE(r.q_g_s);
  expect_no_nan_json(r);

  std::vector<double> t(500), m(500, 12.5), down(500);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = 0.01 * static_cast<double>(i);
    down[i] = 500 - 50 * t[i];
  }
  r = analyse_flow(make_series(t, m));
  EXPECT_EQ(r.status, "no_flow");
  expect_no_nan_json(r);
  r = analyse_flow(make_series(t, down));
  EXPECT_EQ(r.status, "decreasing");
  EXPECT_FALSE(r.q_g_s);
  EXPECT_NE(r.notes.back().find("gain"), std::string::npos);
  expect_no_nan_json(r);
}

TEST(FlowRate, TooShortSeries) {
  auto p = plain();
  p.duration_s = 0.15;
  auto r = analyse_flow(synthetic_series(p, 1).series);
  EXPECT_EQ(r.status, "too_short");
  expect_no_nan_json(r);
  p.duration_s = 2.0;  // flows from 1 s to 2 s: shorter than transient + window
  r = analyse_flow(synthetic_series(p, 1).series);
  EXPECT_EQ(r.status, "too_short");
  EXPECT_FALSE(r.q_g_s);
  expect_no_nan_json(r);
}

TEST(FlowRate, NanRowsAndGaps) {
  auto s = synthetic_series(plain(), 7);
  std::vector<double> t, m;
  for (std::size_t i = 0; i < s.series.size(); ++i) {
    const double ti = s.series.time_s[i];
    if (ti > 8.0 && ti < 10.0) continue;  // a 2 s gap while flowing
    t.push_back(ti);
    m.push_back(i % 97 == 0 ? std::nan("") : s.series.mass_g[i]);  // and some NaN rows
  }
  const auto r = analyse_flow(make_series(t, m));
  ASSERT_TRUE(r.q_g_s);
  EXPECT_GT(r.dropped_nan, 0u);
  ASSERT_EQ(r.gaps_s.size(), 1u);
  EXPECT_NEAR(r.gaps_s[0].first, 8.0, 0.02);
  EXPECT_NEAR(r.gaps_s[0].second, 10.0, 0.02);
  EXPECT_TRUE(r.clogs.empty());
  EXPECT_LE(std::fabs(*r.q_g_s - 80.0), 3 * *r.q_g_s_stderr);
  expect_no_nan_json(r);
}

TEST(FlowRate, SaturatedLoadCell) {
  auto p = plain();
  p.saturation_g = 1000;  // reached at ~13.5 s
  // Flagged by the reader (configured level) ...
  const auto r = analyse_flow(synthetic_series(p, 9).series);
  EXPECT_TRUE(r.saturated);
  ASSERT_TRUE(r.saturation_time_s && r.q_g_s);
  EXPECT_NEAR(*r.saturation_time_s, 1.0 + 1000.0 / 80.0, 0.3);
  EXPECT_LE(*r.window_end_s, *r.saturation_time_s);
  EXPECT_TRUE(r.clogs.empty());  // the flat top is not a clog
  EXPECT_LE(std::fabs(*r.q_g_s - 80.0), 3 * *r.q_g_s_stderr);
  EXPECT_FALSE(r.drift_corrected);  // no plateau: said so in the notes
  EXPECT_TRUE(std::any_of(r.notes.begin(), r.notes.end(), [](const auto& n) { return n.find("drift") != std::string::npos; }));
  // ... or found as a clipped top when the level is unknown.
  auto s = synthetic_series(p, 9).series;
  const auto unflagged = make_series(s.time_s, s.mass_g);
  const auto r2 = analyse_flow(unflagged);
  EXPECT_TRUE(r2.saturated);
  EXPECT_TRUE(r2.clogs.empty());
  ASSERT_TRUE(r2.q_g_s);
  EXPECT_NEAR(*r2.q_g_s, *r.q_g_s, 1e-9);
}

TEST(FlowRate, FinalStopNeedsTotalMassToClassify) {
  auto p = plain();
  p.duration_s = 25;
  p.total_mass_g = 1500;  // empties at ~1 + 1500/80 = 19.75 s
  const auto s = synthetic_series(p, 4);
  ASSERT_GT(s.empty_time_s, 0);
  auto r = analyse_flow(s.series);
  EXPECT_FALSE(r.clogged);  // unknown: null in JSON
  EXPECT_EQ(r.episodes.back().end_reason, "final_stop");
  FlowOptions o;
  o.total_mass_g = 1500;
  r = analyse_flow(s.series, o);
  ASSERT_TRUE(r.clogged);
  EXPECT_FALSE(*r.clogged);
  EXPECT_EQ(r.episodes.back().end_reason, "emptied");
  o.total_mass_g = 2500;  // more grains than came out: the stop was a clog
  r = analyse_flow(s.series, o);
  ASSERT_TRUE(r.clogged);
  EXPECT_TRUE(*r.clogged);
  ASSERT_EQ(r.clogs.size(), 1u);
  EXPECT_NEAR(r.clogs[0].time_s, s.empty_time_s, 0.3);
}

TEST(FlowRate, ClogTimesOverSeeds) {
  // The clog detector within a few tenths of a second, every seed.
  double worst = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto s = synthetic_series(realistic(), seed);
    FlowOptions o;
    o.total_mass_g = 2500;
    const auto r = analyse_flow(s.series, o);
    ASSERT_EQ(r.clogs.size(), 2u) << "seed " << seed;
    for (std::size_t k = 0; k < 2; ++k) worst = std::max(worst, std::fabs(r.clogs[k].time_s - s.clog_times_s[k]));
  }
  std::printf("worst clog-time error %.3f s\n", worst);
  EXPECT_LT(worst, 0.3);
}

TEST(FlowRate, OptionsFromConfigAndErrors) {
  const auto c = ptv::Config::parse("[flow]\ntransient_s = 2.0\ntotal_grains = 1900\n", "f.toml");
  const auto o = flow_options_from_config(c);
  EXPECT_DOUBLE_EQ(o.transient_s, 2.0);
  ASSERT_TRUE(o.total_mass_g);
  EXPECT_NEAR(*o.total_mass_g, 1900 * ptv::units::sphere_mass_g(6.35), 1e-9);
  FlowOptions bad;
  bad.stop_fraction = 1.5;
  EXPECT_THROW(analyse_flow(synthetic_series(plain(), 1).series, bad), ptv::ConfigError);
  EXPECT_THROW(flow_options_from_config(ptv::Config::parse("[flow]\nclog_min_duration_s = 'x'\n", "f.toml")),
               ptv::ConfigError);
}
