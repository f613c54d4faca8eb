// Region A statistics on hand-computable cases and edge cases.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "helpers.hpp"
#include "ptv/analysis/named_arrays.hpp"
#include "ptv/analysis/observables.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"

using namespace ptv::analysis;
using ptv::Trajectories;

namespace {
// A row of particles inside region A moving with velocity (vx_i, vy) each.
Trajectories moving(const std::vector<double>& vx, double vy, int frames, double dt = 0.002) {
  return ptv::test::make_tracks(static_cast<int>(vx.size()), frames, dt, [&](int i, double s) {
    return std::pair{-20.0 + 40.0 * i / std::max<double>(1, vx.size() - 1) + vx[i] * s, -15.0 + vy * s};
  });
}
}  // namespace

TEST(RegionStats, UniformFlowHasZeroTemperatureExactly) {
  // Same velocity everywhere; positions chosen so differences are exact in binary.
  Trajectories t;
  t.frame_interval_s = 0.0625;
  for (int f = 0; f < 20; ++f)
    for (int i = 0; i < 10; ++i) t.points.push_back({f, f * 0.0625, i, -20.0 + 3 * i + 0.25 * f, -20.0 + 0.25 * f, 3});
  const auto s = region_stats(t, StatsParams{});
  ASSERT_TRUE(s.tgx_mm2_s2 && s.tgy_mm2_s2);
  EXPECT_EQ(*s.tgx_mm2_s2, 0.0);
  EXPECT_EQ(*s.tgy_mm2_s2, 0.0);
  EXPECT_EQ(*s.mean_vx_mm_s, 4.0);
  EXPECT_EQ(*s.mean_vy_mm_s, 4.0);
  EXPECT_EQ(s.n_samples, 10 * 18);
  EXPECT_EQ(*s.tgx_stderr_mm2_s2, 0.0);
}

TEST(RegionStats, GaussianSpreadGivesItsVariance) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(5.0, 40.0);
  std::vector<double> vx(4000);
  for (auto& v : vx) v = g(rng);
  // Short tracks so that particles stay inside A: 3 frames -> one sample each.
  const auto t = moving(vx, 100.0, 3, 0.001);
  const auto s = region_stats(t, StatsParams{});
  ASSERT_EQ(s.n_samples, 4000);
  const double m = std::accumulate(vx.begin(), vx.end(), 0.0) / vx.size();
  double var = 0;
  for (double v : vx) var += (v - m) * (v - m);
  var /= vx.size();
  EXPECT_NEAR(*s.tgx_mm2_s2 / var, 1.0, 1e-9);          // the sample variance of the drawn velocities
  EXPECT_NEAR(*s.tgx_mm2_s2 / 1600.0, 1.0, 0.06);       // and the Gaussian's, within sampling error
  EXPECT_NEAR(*s.tgy_mm2_s2, 0.0, 1e-12);
  // The PDF integrates to one over its bins.
  double area = 0;
  for (std::size_t i = 0; i < s.pdf_vx.density.size(); ++i)
    area += s.pdf_vx.density[i] * (s.pdf_vx.edges_mm_s[i + 1] - s.pdf_vx.edges_mm_s[i]);
  EXPECT_NEAR(area, 1.0, 1e-12);
  EXPECT_EQ(std::accumulate(s.pdf_vx.counts.begin(), s.pdf_vx.counts.end(), std::int64_t{0}), 4000);
}

TEST(RegionStats, LargeOffsetSmallSpreadKeepsVariance) {
  // Velocity samples given directly: 1e6 mm/s +- 1e-3 mm/s (positions cannot
  // carry that through a finite difference, so the statistics are fed samples).
  Trajectories t;
  t.frame_interval_s = 0.002;
  std::vector<VelocitySample> samples;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1e-3);
  std::vector<double> dev;
  for (int f = 0; f < 200; ++f)
    for (int i = 0; i < 50; ++i) {
      t.points.push_back({f, f * 0.002, i, -20.0 + 0.8 * i, -10.0, 3.175});
      const double v = 1e6 + g(rng);
      dev.push_back(v - 1e6);  // exact
      samples.push_back({f, f * 0.002, i, -20.0 + 0.8 * i, -10.0, v, -1e6 + (v - 1e6)});
    }
  const double m = std::accumulate(dev.begin(), dev.end(), 0.0) / dev.size();
  double var = 0;
  for (double d : dev) var += (d - m) * (d - m);
  var /= dev.size();
  StatsParams p;
  p.pdf_bin_mm_s = 1e-4;
  const auto s = region_stats(t, samples, p);
  EXPECT_NEAR(*s.tgx_mm2_s2 / var, 1.0, 1e-6);
  EXPECT_NEAR(*s.tgy_mm2_s2 / var, 1.0, 1e-6);
}

TEST(RegionStats, HexagonalPackingPhi) {
  const double d = 6.35, row = d * std::sqrt(3.0) / 2;
  Trajectories t;
  t.frame_interval_s = 0.002;
  for (int f = 0; f < 3; ++f) {
    std::int64_t id = 0;
    const double ox = 0.37 * f, oy = 0.11 * f;  // the lattice moves; phi must not
    for (int j = -14; j <= 2; ++j)
      for (int i = -8; i <= 8; ++i)
        t.points.push_back({f, f * 0.002, id++, ox + i * d + ((j % 2 + 2) % 2) * d / 2, oy + j * row, d / 2});
  }
  StatsParams p;
  p.region_mm = ptv::Rect{-3 * d, 3 * d, -2 * std::sqrt(3.0) * d, 0};
  const auto s = region_stats(t, p);
  EXPECT_NEAR(*s.phi, ptv::units::pi / (2 * std::sqrt(3.0)), 1e-12);
  EXPECT_NEAR(*s.phi_stderr, 0.0, 1e-12);
  // Measured radii give the same (they equal the nominal ones here).
  p.disk_diameter_mm.reset();
  EXPECT_NEAR(*region_stats(t, p).phi, ptv::units::pi / (2 * std::sqrt(3.0)), 1e-12);
}

TEST(RegionStats, PhiCountsPartialDisksExactly) {
  // One frame, three disks of r = 3: centred on the top edge (half), on a
  // corner (quarter), wholly inside (full). A = 50 x 30 mm^2.
  Trajectories t;
  t.frame_interval_s = 0.002;
  t.points = {{0, 0, 0, 0.0, -30.0, 3}, {0, 0, 1, 25.0, 0.0, 3}, {0, 0, 2, -10.0, -10.0, 3}};
  StatsParams p;
  p.disk_diameter_mm = 6.0;
  const auto s = region_stats(t, p);
  const double pi = ptv::units::pi;
  EXPECT_NEAR(*s.phi, (9 * pi / 2 + 9 * pi / 4 + 9 * pi) / (50.0 * 30.0), 1e-14);
  EXPECT_FALSE(s.phi_stderr);  // one frame: one block
}

TEST(RegionStats, EmptyRegionGivesNullsAndWarnings) {
  // Particles far above A: no samples in A, phi = 0 (a real value), Tgx undefined.
  auto t = ptv::test::make_tracks(5, 10, 0.002, [](int i, double s) { return std::pair{i * 8.0, -100.0 + 10 * s}; });
  const auto s = region_stats(t, StatsParams{});
  EXPECT_EQ(s.n_samples, 0);
  EXPECT_FALSE(s.tgx_mm2_s2);
  EXPECT_FALSE(s.tgx_stderr_mm2_s2);
  EXPECT_FALSE(s.mean_vx_mm_s);
  EXPECT_EQ(*s.phi, 0.0);
  EXPECT_TRUE(s.pdf_vx.density.empty());
  EXPECT_FALSE(s.warnings.empty());
  const auto j = stats_json(s, StatsParams{}, t.info);
  EXPECT_TRUE(j["tgx_mm2_s2"].is_null());
  EXPECT_TRUE(j["tgx_stderr_mm2_s2"].is_null());
  EXPECT_EQ(j["phi"].get<double>(), 0.0);
  EXPECT_FALSE(j.dump().find("NaN") != std::string::npos || j.dump().find("nan") != std::string::npos);
}

TEST(RegionStats, EmptyTableHasNoPhi) {
  Trajectories t;
  t.frame_interval_s = 0.002;
  const auto s = region_stats(t, StatsParams{});
  EXPECT_FALSE(s.phi);
  EXPECT_EQ(s.n_frames, 0);
  EXPECT_TRUE(stats_json(s, StatsParams{}, t.info)["phi"].is_null());
}

TEST(RegionStats, SingleSampleHasMeanButNoTemperature) {
  auto t = ptv::test::make_tracks(1, 3, 0.002, [](int, double s) { return std::pair{0.0 + 50 * s, -10.0}; });
  const auto s = region_stats(t, StatsParams{});
  EXPECT_EQ(s.n_samples, 1);
  EXPECT_NEAR(*s.mean_vx_mm_s, 50.0, 1e-9);
  EXPECT_FALSE(s.tgx_mm2_s2);
  EXPECT_FALSE(s.warnings.empty());
}

TEST(RegionStats, NoMovingParticles) {
  // A jammed (clogged) run: everything still. Tgx = 0, the PDF is one bin at 0.
  auto t = ptv::test::make_tracks(10, 50, 0.002, [](int i, double) { return std::pair{-20.0 + 4 * i, -5.0}; });
  const auto s = region_stats(t, StatsParams{});
  EXPECT_EQ(*s.tgx_mm2_s2, 0.0);
  EXPECT_EQ(*s.mean_vx_mm_s, 0.0);
  ASSERT_EQ(s.pdf_vx.counts.size(), 1u);
  EXPECT_NEAR(s.pdf_vx.edges_mm_s[0], -5.0, 1e-12);
  EXPECT_NEAR(s.pdf_vx.density[0], 1.0 / 10.0, 1e-15);
  // Tracks too short for any velocity: no samples at all, said so.
  auto one = ptv::test::make_tracks(10, 1, 0.002, [](int i, double) { return std::pair{-20.0 + 4 * i, -5.0}; });
  const auto s1 = region_stats(one, StatsParams{});
  EXPECT_EQ(s1.n_velocity_samples_total, 0);
  EXPECT_FALSE(s1.tgx_mm2_s2);
  EXPECT_TRUE(s1.phi);
}

TEST(RegionStats, NaNPositionsAreRejected) {
  auto t = ptv::test::make_tracks(3, 4, 0.002, [](int i, double) { return std::pair{1.0 * i, -5.0}; });
  t.points[4].y_mm = NAN;
  EXPECT_THROW(region_stats(t, StatsParams{}), ptv::InputError);
}

TEST(RegionStats, SampleBelongsToRegionByItsPosition) {
  // Two particles: one inside A (y = -10), one above (y = -40).
  Trajectories t;
  t.frame_interval_s = 0.002;
  for (int f = 0; f < 3; ++f) {
    t.points.push_back({f, f * 0.002, 0, 0.0 + f * 0.2, -10.0, 3});
    t.points.push_back({f, f * 0.002, 1, 0.0 - f * 0.2, -40.0, 3});
  }
  const auto s = region_stats(t, StatsParams{});
  EXPECT_EQ(s.n_samples, 1);
  EXPECT_NEAR(*s.mean_vx_mm_s, 100.0, 1e-9);
}

TEST(RegionStats, HistogramBinsAreCentredOnZero) {
  const auto h = histogram({-4.9, 0.0, 4.9, 5.0, 14.0}, 10.0, std::nullopt);
  ASSERT_EQ(h.edges_mm_s.size(), 3u);
  EXPECT_DOUBLE_EQ(h.edges_mm_s[0], -5.0);
  EXPECT_DOUBLE_EQ(h.edges_mm_s[2], 15.0);
  EXPECT_EQ(h.counts[0], 3);
  EXPECT_EQ(h.counts[1], 2);
  const auto r = histogram({-100.0, 0.0, 3.0}, 10.0, std::array<double, 2>{-20, 20});
  EXPECT_EQ(r.n_outside_range, 1);
  EXPECT_NEAR(r.density[2], 2.0 / (2 * 10.0), 1e-15);
}

TEST(StatsParams, FromConfigAndRun) {
  ptv::RunInfo run;
  run.obstacle_height_mm = 20.0;
  auto p = stats_params(ptv::Config(), run);
  EXPECT_EQ(p.region_mm.y0, -20.0);  // h = L when L < 30 mm
  EXPECT_EQ(p.region_mm.x1, 25.0);
  EXPECT_FALSE(p.notes.empty());
  run.obstacle_height_mm = 50.0;
  EXPECT_EQ(stats_params(ptv::Config(), run).region_mm.y0, -30.0);
  const auto c = ptv::Config::parse(
      "[stats]\nregion_height_mm = 25\nsmoothing = \"savitzky_golay\"\nsg_window = 7\nn_blocks = 8\n"
      "pdf_range_mm_s = [-500, 500]\n[particles]\ndiameter_mm = 6.0\n",
      "t.toml");
  p = stats_params(c, run);
  EXPECT_EQ(p.region_mm.y0, -25.0);
  ASSERT_TRUE(p.velocity.smoothing);
  EXPECT_EQ(p.velocity.smoothing->window, 7);
  EXPECT_EQ(p.n_blocks, 8);
  EXPECT_EQ(*p.disk_diameter_mm, 6.0);
  EXPECT_THROW(stats_params(ptv::Config::parse("[stats]\nregion_hieght_mm = 3\n", "t.toml"), run), ptv::ConfigError);
  // Other modules' sections of a shared config are not ours to judge.
  EXPECT_EQ(stats_params(ptv::Config::parse("[render]\nblur = 1\n[stats]\nn_blocks = 4\n", "t.toml"), run).n_blocks, 4);
  EXPECT_THROW(stats_params(ptv::Config::parse("[stats]\nsmoothing = \"gauss\"\n", "t.toml"), run), ptv::ConfigError);
  EXPECT_THROW(stats_params(ptv::Config::parse("[stats]\nsg_window = 4\nsmoothing = \"savitzky_golay\"\n", "t.toml"), run),
               ptv::ConfigError);
}

TEST(RegionStats, JsonHasTheDocumentedKeys) {
  auto t = ptv::test::make_tracks(5, 40, 0.002, [](int i, double s) { return std::pair{-10.0 + 4 * i + 20 * s * i, -5.0}; });
  const auto j = stats_json(region_stats(t, StatsParams{}), StatsParams{}, t.info);
  for (const char* k : {"phi", "phi_stderr", "tgx_mm2_s2", "tgx_stderr_mm2_s2", "tgy_mm2_s2", "tgy_stderr_mm2_s2",
                        "n_samples", "n_frames", "region_mm", "pdf_vx", "pdf_vy", "warnings", "run", "method"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"x0", "x1", "y0", "y1"}) EXPECT_TRUE(j["region_mm"].contains(k)) << k;
  for (const char* k : {"edges_mm_s", "density", "density_stderr", "counts"}) EXPECT_TRUE(j["pdf_vx"].contains(k)) << k;
  EXPECT_TRUE(j["tgx_stderr_mm2_s2"].is_number());
}

// One table of observables: stats.json keys, stats.h5 names and units, and
// the values read back, for every row.
TEST(Observables, JsonH5AndReadBackAgree) {
  auto t = ptv::test::make_tracks(5, 40, 0.002, [](int i, double s) { return std::pair{-10.0 + 4 * i + 20 * s * i, -5.0}; });
  const auto s = region_stats(t, StatsParams{});
  const auto j = stats_json(s, StatsParams{}, t.info);
  const auto arrays = region_arrays(s);
  const auto back = observables_from_json(j, "test");
  auto unit_of = [&](const std::string& key) {
    for (const auto& a : arrays)
      if (a.path == "observables/" + key) return a.unit;
    return std::string("(missing)");
  };
  for (const auto& o : kObservables) {
    const std::string key(o.key);
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(unit_of(key), std::string(o.unit)) << key;
    EXPECT_EQ(back.*o.value, s.*o.value) << key;
    if (o.stderr_) {
      EXPECT_EQ(unit_of(std::string(o.stderr_key)), std::string(o.unit)) << o.stderr_key;
      EXPECT_EQ(back.*o.stderr_, s.*o.stderr_) << o.stderr_key;
    }
  }
  EXPECT_EQ(unit_of("tgx_mm2_s2"), "mm+2 s-2");  // the one spelling (H5MD units notation)
  EXPECT_THROW(observables_from_json(nlohmann::json{{"phi", "high"}}, "x"), ptv::InputError);
  EXPECT_EQ(describe_observables(s).substr(0, 6), "phi = ");
}

// Block standard errors of the PDF densities, worked by hand: 8 samples, bins
// of 10 mm/s, block 0 holds 0, 0, 0, 0 and block 1 holds 0, 0, 10, 10. Bin 0:
// Q = 6/8, Q_b = 1 and 1/2 with n_b/N = 1/2, so SE^2 = 2 (2 (1/4)^2 (1/4)^2) =
// 1/16 and SE(density) = 0.25 / 10 = 0.025 s/mm; bin 1 (Q_b = 0, 1/2) the same.
TEST(Histogram, DensityStandardErrorsFromBlocks) {
  const std::vector<double> v{0, 0, 0, 0, 0, 0, 10, 10};
  const std::vector<std::size_t> block_of{0, 0, 0, 0, 1, 1, 1, 1};
  const auto h = histogram(v, 10.0, std::nullopt, &block_of, 2);
  ASSERT_EQ(h.density.size(), 2u);
  EXPECT_NEAR(h.density[0], 0.075, 1e-15);
  ASSERT_EQ(h.density_stderr.size(), 2u);
  EXPECT_NEAR(h.density_stderr[0], 0.025, 1e-15);
  EXPECT_NEAR(h.density_stderr[1], 0.025, 1e-15);
  // One block: no standard error (NaN, null in stats.json); none asked: none given.
  const std::vector<std::size_t> one(8, 0);
  EXPECT_TRUE(std::isnan(histogram(v, 10.0, std::nullopt, &one, 1).density_stderr[0]));
  EXPECT_TRUE(histogram(v, 10.0, std::nullopt).density_stderr.empty());
}
