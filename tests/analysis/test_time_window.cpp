// select_time_window / TimeWindow: inclusive bounds on time_s, aligned
// instantaneous columns, and errors that name the bound.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/analysis/time_window.hpp"
#include "ptv/core/error.hpp"

using namespace ptv::analysis;

namespace {

// Frames 0..4 at t = 0, 0.5, 1.0, 1.5, 2.0 s (exact in binary), 2 points each.
ptv::Trajectories five_frames() {
  ptv::Trajectories t;
  t.frame_interval_s = 0.5;
  for (int f = 0; f < 5; ++f)
    for (int id = 0; id < 2; ++id) {
      t.points.push_back({f, 0.5 * f, id, 1.0 * id, -10.0, 3.0});
      t.vx_instantaneous_mm_s.push_back(10.0 * f + id);
      t.vy_instantaneous_mm_s.push_back(-10.0 * f - id);
    }
  return t;
}

}  // namespace

TEST(TimeWindow, BoundsAreInclusiveAndColumnsStayAligned) {
  TimeWindow w;
  w.t_min_s = 0.5;
  w.t_max_s = 1.5;
  const auto kept = select_time_window(five_frames(), w, "test");
  ASSERT_EQ(kept.points.size(), 6u);  // frames 1, 2, 3
  EXPECT_EQ(kept.points.front().frame, 1);
  EXPECT_EQ(kept.points.back().frame, 3);
  ASSERT_EQ(kept.vx_instantaneous_mm_s.size(), 6u);
  for (std::size_t k = 0; k < kept.points.size(); ++k) {
    EXPECT_DOUBLE_EQ(kept.vx_instantaneous_mm_s[k], 10.0 * kept.points[k].frame + kept.points[k].id);
    EXPECT_DOUBLE_EQ(kept.vy_instantaneous_mm_s[k], -10.0 * kept.points[k].frame - kept.points[k].id);
  }
  EXPECT_DOUBLE_EQ(kept.frame_interval_s, 0.5);
  const auto j = time_window_json(w, five_frames(), kept);
  EXPECT_EQ(j["frames_total"].get<int>(), 5);
  EXPECT_EQ(j["frames_kept"].get<int>(), 3);
  EXPECT_EQ(j["points_kept"].get<int>(), 6);

  TimeWindow lower_only;
  lower_only.t_min_s = 1.25;
  EXPECT_EQ(select_time_window(five_frames(), lower_only, "test").points.size(), 4u);  // frames 3, 4
}

TEST(TimeWindow, EmptyResultNamesTheWindowAndTheRange) {
  TimeWindow w;
  w.t_min_s = 3.0;
  try {
    select_time_window(five_frames(), w, "run/tracks.h5");
    FAIL() << "no throw";
  } catch (const ptv::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("run/tracks.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("[3, inf]"), std::string::npos) << m;
    EXPECT_NE(m.find("0 ... 2 s"), std::string::npos) << m;
  }
}

TEST(TimeWindow, ValidationNamesTheBound) {
  TimeWindow w;
  w.t_min_s = 2.0;
  w.t_max_s = 1.0;
  try {
    w.validate("--t-min-s", "--t-max-s");
    FAIL() << "no throw";
  } catch (const ptv::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--t-min-s"), std::string::npos) << e.what();
  }
  w.t_max_s = 2.0;  // empty interval
  EXPECT_THROW(w.validate("a", "b"), ptv::ConfigError);
  w.t_min_s.reset();
  w.t_max_s = std::numeric_limits<double>::quiet_NaN();
  try {
    w.validate("--t-min-s", "--t-max-s");
    FAIL() << "no throw";
  } catch (const ptv::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--t-max-s"), std::string::npos) << e.what();
  }
  w.t_max_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(w.validate("a", "b"), ptv::ConfigError);
  w.t_max_s = 1.0;
  EXPECT_NO_THROW(w.validate("a", "b"));
}

TEST(TimeWindow, ConfigKeysAreReadAndAcceptedByStatsParams) {
  const auto c = ptv::Config::parse("[stats]\nt_min_s = 0.5\nt_max_s = 2\n", "w.toml");
  const auto w = time_window_params(c);
  EXPECT_DOUBLE_EQ(*w.t_min_s, 0.5);
  EXPECT_DOUBLE_EQ(*w.t_max_s, 2.0);
  EXPECT_NO_THROW(stats_params(c, ptv::RunInfo{}));  // not refused as unknown [stats] keys
  EXPECT_FALSE(time_window_params(ptv::Config()).active());
  try {
    time_window_params(ptv::Config::parse("[stats]\nt_min_s = 3\nt_max_s = 1\n", "bad.toml"));
    FAIL() << "no throw";
  } catch (const ptv::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stats.t_min_s"), std::string::npos) << e.what();
  }
}
