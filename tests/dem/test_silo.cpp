// Small silo runs: scene validation, pour/settle/discharge/clog, determinism,
// checkpoint/resume. Units as in the scene files (lengths in d).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "ptv/core/error.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/dem/silo.hpp"

using namespace ptv::dem;
namespace fs = std::filesystem;

namespace {

const char* kSmallScene = R"(
seed = 3
[box]
width = 12.0
height = 30.0
[grains]
count = 150
[exit]
spheres_removed = 3
[contact]
law = "hertz"
kn = 2e5
gn = 29.32
[time]
dt = 4e-4
[fill]
min_time = 5.0
max_time = 40.0
settle_ke_per_grain = 1e-3
[discharge]
max_time_s = 10.0
skip_initial_s = 0.1
[output]
checkpoint_every_steps = 0
)";

Scene small_scene(const std::string& extra = "") {
  return scene_from_config(ptv::Config::parse(std::string(kSmallScene) + extra, "small.toml"));
}

fs::path tmp(const std::string& name) {
  fs::path p = fs::path(PTV_TEST_TMP) / name;
  fs::remove_all(p);
  return p;
}

}  // namespace

TEST(DemScene, RefusesMoreGrainsThanTheBoxHolds) {
  try {
    scene_from_config(ptv::Config::parse("[grains]\ncount = 1900\n[box]\nheight = 48.0\n", "paper48.toml"));
    FAIL() << "accepted 1900 grains in a 48 d box";
  } catch (const ptv::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("paper48.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("grains.count"), std::string::npos) << m;
    EXPECT_NE(m.find("box.height"), std::string::npos) << m;
  }
  // The default 76 d box holds them.
  EXPECT_NO_THROW(scene_from_config(ptv::Config::parse("[grains]\ncount = 1900\n", "ok.toml")));
}

TEST(DemScene, RejectsBadKeysAndValues) {
  EXPECT_THROW(scene_from_config(ptv::Config::parse("[contact]\nlaw = \"jkr\"\n", "s.toml")), ptv::ConfigError);
  EXPECT_THROW(scene_from_config(ptv::Config::parse("[contact]\nkn_typo = 1.0\n", "s.toml")), ptv::ConfigError);
  EXPECT_THROW(scene_from_config(ptv::Config::parse("[obstacle]\nshape = \"star\"\n", "s.toml")), ptv::ConfigError);
  EXPECT_THROW(scene_from_config(ptv::Config::parse("[time]\ndt = 0.1\n", "s.toml")), ptv::ConfigError);
}

TEST(DemScene, DerivedValuesFollowTheRules) {
  const Scene s = scene_from_config(ptv::Config::parse("[contact]\nkn = 2e5\n", "soft.toml"));
  EXPECT_NEAR(s.contact.gn, 29.32, 0.01);  // 1850 (1e-3)^0.6
  EXPECT_EQ(s.exit_spheres, 4);            // round(25 / 6.35)
  EXPECT_NEAR(s.dt_sqrt_d_g, s.t_c_sqrt_d_g / 50, 1e-15);    // dt = t_c / N
  EXPECT_NEAR(s.t_unit_s(), 0.025446, 1e-5);
  EXPECT_NEAR(s.grain_mass_g(), 1.0725, 1e-3);
}

TEST(DemSilo, GeometryOfFloorExitAndObstacles) {
  Scene s = small_scene();
  std::mt19937_64 rng(1);
  World w = build_silo(s, rng);
  int plug = 0;
  for (std::size_t k = 0; k < w.fixed.size(); ++k) plug += w.fixed.kind[k] == FixedSpheres::plug;
  EXPECT_EQ(plug, 3);
  auto count = [](ObstacleShape shape) {
    Scene sc = scene_from_config(ptv::Config::parse("", "d.toml"));
    sc.obstacle = shape;
    return obstacle_centres(sc, silo_geometry(sc)).size();
  };
  EXPECT_EQ(count(ObstacleShape::circle), 22u);  // the paper's ~22 on the outline
  EXPECT_EQ(count(ObstacleShape::triangle), 36u);
  EXPECT_EQ(count(ObstacleShape::inverted_triangle), 36u);
  EXPECT_EQ(count(ObstacleShape::bar), 8u);
  // The obstacle's lowest point is L above the floor surface.
  Scene sb = scene_from_config(ptv::Config::parse("[obstacle]\nshape = \"bar\"\nheight_mm = 45.0\n", "b.toml"));
  const SiloGeometry g = silo_geometry(sb);
  EXPECT_NEAR((g.obstacle_bottom - g.y_floor_surface) * 6.35, 45.0, 1e-9);
}

TEST(DemSilo, SmallSiloPoursSettlesDischargesAndClogs) {
  RunControl c;
  c.work_dir = tmp("small_run");
  c.progress = false;
  SiloRun run(small_scene(), c);
  ASSERT_TRUE(run.run());
  const RunResult& r = run.result();
  EXPECT_TRUE(r.settled);
  EXPECT_GT(r.exit_times_s.size(), 10u);
  EXPECT_TRUE(std::is_sorted(r.exit_times_s.begin(), r.exit_times_s.end()));
  ASSERT_FALSE(r.loadcell.empty());
  // Load cell: 100 samples/s, non-decreasing, mass = grains out x 1.0725 g.
  EXPECT_NEAR(r.loadcell[1][0] - r.loadcell[0][0], 0.01, 1e-12);
  for (std::size_t k = 1; k < r.loadcell.size(); ++k) EXPECT_GE(r.loadcell[k][1], r.loadcell[k - 1][1]);
  EXPECT_LE(r.loadcell.back()[1], static_cast<double>(r.exit_times_s.size()) * 1.0726);
  // A 3 d exit clogs (run ends at the first clog), or the silo empties down
  // to the heaps beside the exit.
  if (r.clogs.empty()) {
    EXPECT_NE(r.end_reason.find("discharged"), std::string::npos) << r.end_reason;
  } else {
    ASSERT_EQ(r.clogs.size(), 1u) << r.end_reason;
    EXPECT_EQ(r.clogs[0].type, "exit_arch");
  }
  std::printf("small silo: %zu out, %zu clogs, end: %s, frames %lld, %.3g grain-steps/s\n", r.exit_times_s.size(),
              r.clogs.size(), r.end_reason.c_str(), static_cast<long long>(r.frames), r.grain_steps / r.wall_s);
}

namespace {
/// Exact equality of two worlds' grain state (bitwise on doubles).
void expect_same_state(const World& a, const World& b) {
  ASSERT_EQ(a.grains.size(), b.grains.size());
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.grains.id, b.grains.id);
  EXPECT_EQ(a.grains.x, b.grains.x);
  EXPECT_EQ(a.grains.y, b.grains.y);
  EXPECT_EQ(a.grains.vx, b.grains.vx);
  EXPECT_EQ(a.grains.vy, b.grains.vy);
  EXPECT_EQ(a.grains.omega, b.grains.omega);
}
const char* kShortRun = "\n[unclog]\nenabled = true\nspeed = 1.5\nmax_kicks = 3\n";
}  // namespace

TEST(DemSilo, NarrowExitClogsWithAnArch) {
  RunControl c;
  c.work_dir = tmp("narrow_run");
  c.progress = false;
  Scene s = small_scene();
  s.exit_spheres = 2;
  finalize_scene(s, "narrow");
  SiloRun run(s, c);
  ASSERT_TRUE(run.run());
  const RunResult& r = run.result();
  // A 2 d exit under a settled bed jams at once (the paper's "no flow from
  // the start"); the jammed state is an arch spanning the exit.
  ASSERT_EQ(r.clogs.size(), 1u) << r.end_reason;
  EXPECT_TRUE(r.clogs[0].type == "exit_arch" || r.clogs[0].type == "no_initial_flow") << r.clogs[0].type;
  EXPECT_GT(r.clogs[0].grains_left, 100);
  EXPECT_EQ(run.classify_clog(), "exit_arch");
  for (const auto& w : r.windows) EXPECT_LE(w.t1_s, r.clogs[0].last_exit_s + 1e-12);
}

TEST(DemSilo, SameSeedSameResult) {
  RunControl c1, c2;
  c1.work_dir = tmp("det_a");
  c2.work_dir = tmp("det_b");
  c1.progress = c2.progress = false;
  c1.stop_after_steps = c2.stop_after_steps = 40000;  // fill + some discharge
  SiloRun a(small_scene(), c1), b(small_scene(), c2);
  a.run();
  b.run();
  expect_same_state(a.world(), b.world());
  EXPECT_EQ(a.result().exit_times_s, b.result().exit_times_s);
  // A different seed gives a different packing.
  Scene s = small_scene();
  s.seed = 4;
  RunControl c3 = c1;
  c3.work_dir = tmp("det_c");
  SiloRun d(s, c3);
  d.run();
  EXPECT_NE(a.world().grains.x, d.world().grains.x);
}

TEST(DemSilo, CheckpointResumeIsBitIdentical) {
  const Scene s = small_scene(kShortRun);
  RunControl whole;
  whole.work_dir = tmp("ck_whole");
  whole.progress = false;
  whole.stop_after_steps = 45000;
  SiloRun ref(s, whole);
  ref.run();

  RunControl first = whole;
  first.work_dir = tmp("ck_split");
  first.stop_after_steps = 30000;  // during the discharge (the fill ends near 28000 steps)
  {
    SiloRun part(s, first);
    EXPECT_FALSE(part.run());
  }
  RunControl second = first;
  second.stop_after_steps = 45000;
  auto resumed = SiloRun::resume(s, second);
  resumed->run();
  expect_same_state(ref.world(), resumed->world());
  EXPECT_EQ(ref.result().exit_times_s, resumed->result().exit_times_s);
  EXPECT_EQ(ref.result().loadcell, resumed->result().loadcell);
  EXPECT_EQ(ref.result().frames, resumed->result().frames);
  EXPECT_EQ(fs::file_size(ref.frame_log_path()), fs::file_size(resumed->frame_log_path()));
}

// The same with the force loop on 2 threads: the partition depends only on the
// (saved) neighbour list, so a resumed 2-thread run equals an uninterrupted one.
TEST(DemSilo, TwoThreadCheckpointResumeIsBitIdentical) {
  const Scene s = small_scene(kShortRun);
  RunControl whole;
  whole.work_dir = tmp("ck2_whole");
  whole.progress = false;
  whole.stop_after_steps = 36000;
  whole.threads = 2;
  SiloRun ref(s, whole);
  ref.run();

  RunControl first = whole;
  first.work_dir = tmp("ck2_split");
  first.stop_after_steps = 30000;
  {
    SiloRun part(s, first);
    EXPECT_FALSE(part.run());
  }
  RunControl second = first;
  second.stop_after_steps = 36000;
  auto resumed = SiloRun::resume(s, second);
  resumed->run();
  expect_same_state(ref.world(), resumed->world());
  EXPECT_EQ(ref.result().exit_times_s, resumed->result().exit_times_s);
  EXPECT_EQ(ref.result().frames, resumed->result().frames);
}

// A checkpoint belongs to its scene: resuming with another (e.g. another
// --set obstacle.height_mm) is refused, naming the key that differs.
TEST(DemSilo, ResumeWithAnotherSceneIsRefused) {
  const Scene s = small_scene(kShortRun);
  RunControl first;
  first.work_dir = tmp("ck_other");
  first.progress = false;
  first.stop_after_steps = 2000;
  {
    SiloRun part(s, first);
    EXPECT_FALSE(part.run());
  }
  const Scene other = scene_from_config(ptv::Config::parse(std::string(kSmallScene) + kShortRun +
                                                               "\n[obstacle]\nshape = \"bar\"\nsize = 4.0\n",
                                                           "small.toml"));
  try {
    SiloRun::resume(other, first);
    FAIL() << "resumed a checkpoint of another scene";
  } catch (const ptv::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/obstacle"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(SiloRun::resume(s, first));
}

Scene lattice_scene(std::vector<std::string> sets) {
  sets.insert(sets.begin(), {"obstacle.shape=bar", "obstacle.height_mm=19.05", "obstacle.size=4.0"});
  return scene_from_config(with_overrides(ptv::Config::parse(kSmallScene, "small.toml"), sets));
}

TEST(DemFill, LatticeFillsFromTheFloorAroundTheObstacleWithoutOverlap) {
  // fill.method = "lattice": a 1.1 d square lattice from just above the floor,
  // around and below a bar at L = 3 d; every grain clear of the floor, walls,
  // obstacle and the other grains; pour stays the default.
  const Scene pour = lattice_scene({});
  EXPECT_EQ(pour.fill_method, FillMethod::pour);
  const Scene s = lattice_scene({"fill.method=lattice"});
  ASSERT_EQ(s.fill_method, FillMethod::lattice);
  EXPECT_DOUBLE_EQ(s.lattice_spacing_d, 1.1);
  std::mt19937_64 rng(s.seed);
  const World w = build_silo(s, rng);
  ASSERT_EQ(static_cast<int>(w.grains.size()), s.n_grains);
  const SiloGeometry g = silo_geometry(s);
  ASSERT_NEAR(g.obstacle_bottom, 4.0, 1e-12);
  double y_min = 1e9;
  int below_obstacle = 0, beside_obstacle = 0;
  for (std::size_t i = 0; i < w.grains.size(); ++i) {
    const double x = w.grains.x[i], y = w.grains.y[i];
    y_min = std::min(y_min, y);
    EXPECT_GE(x, 0.5) << i;
    EXPECT_LE(x, s.box_width_d - 0.5) << i;
    for (std::size_t k = 0; k < w.fixed.size(); ++k)
      EXPECT_GE(std::hypot(x - w.fixed.x[k], y - w.fixed.y[k]), 1.0) << "grain " << i << " overlaps fixed sphere " << k;
    for (std::size_t j = i + 1; j < w.grains.size(); ++j)
      EXPECT_GE(std::hypot(x - w.grains.x[j], y - w.grains.y[j]), 1.0) << i << " " << j;
    below_obstacle += y < g.obstacle_bottom - 0.5;
    beside_obstacle += y > g.obstacle_bottom && y < g.obstacle_top && std::fabs(x - g.x_axis) > g.obstacle_half_width;
  }
  EXPECT_NEAR(y_min, g.y_floor_surface + 0.6, s.jitter_d + 1e-12);  // first row 0.1 d above the floor
  // Rows at y = 1.6 and 2.7 d lie wholly below the bar's lowest point (4 d): 2 full rows of 10.
  EXPECT_EQ(below_obstacle, 20);
  EXPECT_GT(beside_obstacle, 0);
  // Pour: every grain starts above the obstacle.
  std::mt19937_64 rng2(pour.seed);
  const World wp = build_silo(pour, rng2);
  for (std::size_t i = 0; i < wp.grains.size(); ++i) EXPECT_GT(wp.grains.y[i], g.obstacle_top + 0.5);
  EXPECT_THROW(lattice_scene({"fill.method=rain"}), ptv::ConfigError);
}

TEST(DemFill, LatticeFillSettlesThenOpens) {
  const Scene s = lattice_scene({"fill.method=lattice", "discharge.max_time_s=0.05"});
  RunControl c;
  c.work_dir = tmp("lattice_fill");
  c.progress = false;
  SiloRun run(s, c);
  ASSERT_TRUE(run.run());
  EXPECT_TRUE(run.result().settled);
  EXPECT_LT(run.result().fill_time, s.fill_max_time_sqrt_d_g);
  EXPECT_LT(run.result().settle_ke_per_grain, s.settle_ke_per_grain_mgd);
}
