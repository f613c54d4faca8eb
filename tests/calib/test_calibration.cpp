#include <gtest/gtest.h>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/error.hpp"

using namespace ptv;
using namespace ptv::calib;

TEST(Calibration, PixelToPhysicalKeepsYDownAndExitOrigin) {
  Calibration c;
  c.mm_per_px = 0.25;
  c.fps = 500;
  c.exit_px = std::array<double, 2>{400.0, 860.0};
  PixelTracks px = {{10, 1, 400.0, 860.0, 12.0, 1}, {10, 2, 440.0, 760.0, 12.0, 1}};
  auto t = to_physical(px, c, 832, 880, {});
  ASSERT_EQ(t.points.size(), 2u);
  EXPECT_DOUBLE_EQ(t.points[0].x_mm, 0.0);  // the exit centre is the origin
  EXPECT_DOUBLE_EQ(t.points[0].y_mm, 0.0);
  EXPECT_DOUBLE_EQ(t.points[1].x_mm, 10.0);   // 40 px right
  EXPECT_DOUBLE_EQ(t.points[1].y_mm, -25.0);  // 100 px up = inside the silo, y < 0
  EXPECT_DOUBLE_EQ(t.points[1].r_mm, 3.0);
  EXPECT_DOUBLE_EQ(t.points[1].time_s, 10.0 / 500.0);
  EXPECT_DOUBLE_EQ(t.frame_interval_s, 1.0 / 500.0);
  auto back = to_pixels(t, c, 832, 880);
  EXPECT_DOUBLE_EQ(back[1].x, 440.0);
  EXPECT_DOUBLE_EQ(back[1].y, 760.0);
}

TEST(Calibration, DefaultExitIsBottomCentreAndSaidSo) {
  Calibration c;
  auto e = resolve_exit_px(c, 832, 880);
  EXPECT_DOUBLE_EQ(e[0], 415.5);
  EXPECT_DOUBLE_EQ(e[1], 879.5);
  EXPECT_NE(summary(c, 832, 880).find("bottom-centre default"), std::string::npos);
  EXPECT_EQ(to_json(c, 832, 880)["exit_px_source"], "bottom-centre default");
}

TEST(Calibration, ConfigAndOverrides) {
  auto cfg = Config::parse(
      "[camera]\nmm_per_px = 0.3\nfps = 1000\n[cell]\nexit_px = [100, 200]\n"
      "[mask]\nexclude_circles_px = [[50, 50, 10]]\n",
      "cam.toml");
  auto c = load_calibration(cfg);
  EXPECT_DOUBLE_EQ(c.mm_per_px, 0.3);
  EXPECT_FALSE(c.masks.allows(52, 48));
  EXPECT_TRUE(c.masks.allows(70, 50));
  CalibrationOverrides o;
  o.fps = 500;
  o.exit_px = parse_point("415.5,879.5", "--exit-px");
  c = apply(c, o);
  EXPECT_DOUBLE_EQ(c.fps, 500);
  EXPECT_DOUBLE_EQ((*c.exit_px)[1], 879.5);
  EXPECT_THROW(parse_point("415.5;879", "--exit-px"), ConfigError);
  EXPECT_THROW(load_calibration(Config::parse("[camera]\nfps = 0\n", "bad.toml")), ConfigError);
  EXPECT_THROW(load_calibration(Config::parse("[cell]\nexit_px = [1]\n", "bad.toml")), ConfigError);
  auto back = calibration_from_json(to_json(c, 832, 880), "tracks.h5");
  EXPECT_DOUBLE_EQ(back.fps, 500);
}

TEST(Calibration, AutoScaleFromMedianDiameter) {
  // 24.4 px beads of 6.35 mm -> 0.26 mm/px, robust to an outlier.
  std::vector<double> r = {12.2, 12.2, 12.2, 30.0, 12.2};
  EXPECT_NEAR(auto_scale_mm_per_px(r, 6.35), 6.35 / 24.4, 1e-12);
  EXPECT_THROW(auto_scale_mm_per_px({}, 6.35), InputError);
}

// The columns written by to_physical give back the calibration that made them,
// also when one axis has no spread (the scale is shared: square pixels).
TEST(Calibration, ColumnsImplyTheirCalibration) {
  Calibration c;
  c.mm_per_px = 0.25;
  c.fps = 1000;
  c.exit_px = std::array<double, 2>{400.5, 860.0};
  PixelTracks px;
  for (int f = 0; f < 5; ++f)
    for (int i = 0; i < 3; ++i) px.push_back({f, i, 100.0 + 50 * i + 0.5 * f, 700.0, 12.0, 1});  // y constant
  const auto t = to_physical(px, c, 0, 0, {});
  const auto got = calibration_of_columns(px, t);
  ASSERT_TRUE(got.mm_per_px && got.fps && got.exit_px) << (got.problems.empty() ? "" : got.problems[0]);
  EXPECT_NEAR(*got.mm_per_px, 0.25, 1e-12);
  EXPECT_NEAR(*got.fps, 1000.0, 1e-9);
  EXPECT_NEAR((*got.exit_px)[0], 400.5, 1e-9);
  EXPECT_NEAR((*got.exit_px)[1], 860.0, 1e-9);
  EXPECT_NEAR(got.t0_s, 0.0, 1e-15);
  EXPECT_TRUE(got.problems.empty());

  // A row off the law: no scale, and the row is named.
  auto bent = t;
  bent.points[7].x_mm += 1.0;
  const auto off = calibration_of_columns(px, bent);
  EXPECT_FALSE(off.mm_per_px);
  ASSERT_FALSE(off.problems.empty());
  EXPECT_NE(off.problems[0].find("row 7"), std::string::npos) << off.problems[0];
  EXPECT_TRUE(off.fps);  // time_s still follows frame / fps

  // One frame: no frame rate.
  PixelTracks one(px.begin(), px.begin() + 3);
  Trajectories t1 = t;
  t1.points.resize(3);
  const auto single = calibration_of_columns(one, t1);
  EXPECT_FALSE(single.fps);
  EXPECT_TRUE(single.mm_per_px);
}
