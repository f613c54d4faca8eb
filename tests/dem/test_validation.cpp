// Full 1900-grain discharges of the sample scenes (minutes each; opt-in:
// ctest -L validation). Checks the paper's sizes: phi in region A ~ 0.75
// without obstacle; the bar at L = 45 mm lowers phi and raises Tgx.
#include <gtest/gtest.h>

#include <filesystem>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/dem/run.hpp"

using namespace ptv;
namespace fs = std::filesystem;

namespace {

struct Measured {
  double q_grains_s = 0, phi = 0, tgx = 0;
};

Measured run_scene(const std::string& name) {
  dem::Scene s = dem::load_scene(fs::path(PTV_SOURCE_DIR) / "sample_data/scenes" / name);
  dem::RunControl c;
  c.work_dir = fs::path(PTV_TEST_TMP) / ("validation_" + name);
  fs::remove_all(c.work_dir);
  c.progress = false;
  dem::SiloRun run(s, c);
  run.run();
  const auto& r = run.result();
  Measured m;
  double wt = 0;
  std::int64_t ex = 0;
  for (const auto& w : r.windows) { wt += w.t1_s - w.t0_s; ex += w.exits; }
  m.q_grains_s = wt > 0 ? static_cast<double>(ex) / wt : 0;
  RunInfo info;
  info.obstacle_height_mm = s.obstacle == dem::ObstacleShape::none ? std::optional<double>() : s.obstacle_height_mm;
  analysis::StatsParams p = analysis::stats_params(Config(), info);
  dem::RecordedSelection around_a;  // region A with a margin
  around_a.flow_windows_only = true;
  around_a.crop_mm = Rect{-45, 45, -50, 20};
  const Trajectories t = dem::recorded_trajectories(run, around_a);
  const auto st = analysis::region_stats(t, p);
  m.phi = st.phi.value_or(0);
  m.tgx = st.tgx_mm2_s2.value_or(0);
  std::printf("%s: q = %.4g grains/s, phi = %.4g, Tgx = %.4g mm^2/s^2, %zu clogs, %.3g grain-steps/s\n",
              name.c_str(), m.q_grains_s, m.phi, m.tgx, r.clogs.size(), r.grain_steps / r.wall_s);
  return m;
}

}  // namespace

// Two tiers (docs/dem.md, "Test tolerances").
// Target, from outside our code: the flow rate within 3 seed-to-seed sd of
// LAMMPS's mean on the same scene (docs/lammps_seeds.md: no obstacle 213.7
// grains/s over 8 seeds, sd ~4.5; bar 183.8 over 18 seeds, sd 5.5), phi ~ 0.75
// without obstacle, and the paper's direction: the bar lowers phi and raises Tgx.
// Regression guard: the values measured with seed 1 (docs/dem.md, "Full
// discharges": q 211 / 180 grains/s, phi 0.753 / 0.640, Tgx 9950 / 24800
// mm^2/s^2), margin 2 seed-to-seed sd (q 9 / 11 grains/s, phi 0.01 / 0.047,
// Tgx 800 / 4800 mm^2/s^2): a change of the code that moves a seed's result by
// more than the seed-to-seed spread is flagged.
TEST(DemValidation, W25NoObstacleAndBar45) {
  const Measured none = run_scene("silo_W25_none.toml");
  EXPECT_NEAR(none.q_grains_s, 213.7, 3 * 4.5) << "target";
  EXPECT_NEAR(none.phi, 0.75, 0.05) << "target";
  EXPECT_NEAR(none.q_grains_s, 211, 9) << "regression guard";
  EXPECT_NEAR(none.phi, 0.753, 0.01) << "regression guard";
  EXPECT_NEAR(none.tgx, 9950, 800) << "regression guard";
  const Measured bar = run_scene("silo_W25_bar45.toml");
  EXPECT_NEAR(bar.q_grains_s, 183.8, 3 * 5.5) << "target";
  EXPECT_LT(bar.phi, none.phi) << "target";
  EXPECT_GT(bar.tgx, none.tgx) << "target";
  EXPECT_NEAR(bar.q_grains_s, 180, 11) << "regression guard";
  EXPECT_NEAR(bar.phi, 0.640, 0.047) << "regression guard";
  EXPECT_NEAR(bar.tgx, 24800, 4800) << "regression guard";
}
