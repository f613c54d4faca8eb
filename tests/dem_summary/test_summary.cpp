// The DEM summary (summary.json) carries every observable of the analysis
// module's table (observables.hpp), with the same keys as stats.json, from a
// short discharge of the tiny campaign silo (150 grains, 1 s of discharge,
// ~1 s of CPU).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ptv/analysis/accumulate.hpp"
#include "ptv/analysis/observables.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/dem_summary/summary.hpp"

namespace fs = std::filesystem;
using namespace ptv;

namespace {

// One discharge per test process (ctest runs this file's tests in parallel
// processes, each in a folder of its own).
const dem::SiloRun& tiny_run() {
  static const auto run = [] {
    const fs::path work =
        fs::path(PTV_TEST_TMP) / "dem_summary" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(work);
    fs::create_directories(work.parent_path());
    const auto scene = dem::load_scene(std::string(PTV_SOURCE_DIR) + "/sample_data/scenes/campaign_tiny.toml",
                                       {"discharge.max_time_s=1.0"});
    dem::RunControl c;
    c.work_dir = work;
    c.progress = false;
    auto r = std::make_unique<dem::SiloRun>(scene, c);
    r->run();
    return r;
  }();
  return *run;
}

}  // namespace

TEST(DemSummary, CarriesEveryObservableOfTheTable) {
  const auto s = dem::summarise(tiny_run());
  for (const auto& o : analysis::kObservables) {
    ASSERT_TRUE(s.contains(std::string(o.key))) << o.key;
    EXPECT_TRUE(s[std::string(o.key)].is_number()) << o.key << " = " << s[std::string(o.key)];
    if (o.stderr_) {
      ASSERT_TRUE(s.contains(std::string(o.stderr_key))) << o.stderr_key;
      EXPECT_TRUE(s[std::string(o.stderr_key)].is_number()) << o.stderr_key;
    }
  }
  // Read back as a stats.json is (series, compare): the same rows.
  const auto back = analysis::observables_from_json(s, "summary.json");
  EXPECT_EQ(back.tgy_mm2_s2, s["tgy_mm2_s2"].get<double>());
}

// The position-derived mean vertical velocity in region A against the DEM's
// own instantaneous velocities in the same region and windows (an
// independent measurement: the velocities the integrator moved the grains with).
TEST(DemSummary, MeanVelocityAgreesWithTheInstantaneousOne) {
  const auto& run = tiny_run();
  const auto s = dem::summarise(run);
  const auto& r = run.result();
  const auto reg = s["region_mm"];
  const Rect region{reg[0].get<double>(), reg[1].get<double>(), reg[2].get<double>(), reg[3].get<double>()};
  analysis::Welford vy;
  dem::FrameLogReader log(run.frame_log_path());
  dem::PhysicalFrame f;
  while (log.next(f)) {
    bool in = false;
    for (const auto& w : r.windows) in = in || (f.time_s >= w.t0_s && f.time_s <= w.t1_s);
    if (!in) continue;
    for (std::size_t k = 0; k < f.points.size(); ++k)
      if (region.contains(f.points[k].x_mm, f.points[k].y_mm)) vy.add(f.vy_mm_s[k]);
  }
  ASSERT_GT(vy.count(), 100);
  const double inst = *vy.mean(), from_positions = s["mean_vy_mm_s"].get<double>();
  std::printf("<Vy> in region A: %.4g mm/s from positions, %.4g mm/s instantaneous (n = %lld samples)\n",
              from_positions, inst, static_cast<long long>(vy.count()));
  EXPECT_GT(inst, 0);  // y down: grains fall towards the exit
  // Measured 83.33 against 83.24 mm/s (0.1 %, seed 1, 15791 samples, one run):
  // 2 % leaves room for the finite-difference velocities, not for a wrong key.
  EXPECT_NEAR(from_positions, inst, 0.02 * inst);
  EXPECT_GT(s["tgy_mm2_s2"].get<double>(), 0);
}
