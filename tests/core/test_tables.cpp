#include <gtest/gtest.h>

#include <cmath>

#include "ptv/core/error.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/core/units.hpp"

using namespace ptv;

namespace {
Trajectories two_frames() {
  Trajectories t;
  t.frame_interval_s = 0.002;
  t.points = {{1, 0.002, 3, 1, -2, 3.175}, {0, 0.0, 7, 0, -1, 3.175}, {0, 0.0, 3, 0, -2, 3.175}};
  t.vx_instantaneous_mm_s = {30, 70, 0};
  t.vy_instantaneous_mm_s = {31, 71, 1};
  return t;
}
}  // namespace

TEST(Tables, SortCanonicalKeepsVelocityColumnsAligned) {
  auto t = two_frames();
  sort_canonical(t);
  ASSERT_EQ(t.points[0].frame, 0);
  EXPECT_EQ(t.points[0].id, 3);
  EXPECT_EQ(t.points[1].id, 7);
  EXPECT_EQ(t.points[2].frame, 1);
  EXPECT_DOUBLE_EQ(t.vx_instantaneous_mm_s[0], 0);
  EXPECT_DOUBLE_EQ(t.vx_instantaneous_mm_s[1], 70);
  EXPECT_DOUBLE_EQ(t.vy_instantaneous_mm_s[2], 31);
  EXPECT_NO_THROW(validate(t, "test"));
}

TEST(Tables, ValidateRejectsNaNUnsortedAndDuplicates) {
  auto t = two_frames();
  EXPECT_THROW(validate(t, "test"), InputError);  // unsorted
  sort_canonical(t);
  auto nan = t;
  nan.points[1].x_mm = std::nan("");
  try {
    validate(nan, "tracks.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tracks.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos);
  }
  auto dup = t;
  dup.points[1].id = 3;
  EXPECT_THROW(validate(dup, "x"), InputError);
  auto bad_dt = t;
  bad_dt.frame_interval_s = 0;
  EXPECT_THROW(validate(bad_dt, "x"), InputError);
}

TEST(Tables, RunInfoRoundTripsThroughJson) {
  RunInfo info;
  info.source_kind = "dem";
  info.obstacle_shape = "bar";
  info.exit_width_mm = 25;
  info.obstacle_height_mm = 45;
  info.seed = 42;
  info.extra["kn"] = 2e5;
  auto back = run_info_from_json(to_json(info), "run.json");
  EXPECT_EQ(back.obstacle_shape, "bar");
  EXPECT_DOUBLE_EQ(*back.exit_width_mm, 25);
  EXPECT_DOUBLE_EQ(*back.obstacle_height_mm, 45);
  EXPECT_EQ(*back.seed, 42u);
  EXPECT_DOUBLE_EQ(back.extra["kn"].get<double>(), 2e5);
  RunInfo none;
  auto back_none = run_info_from_json(to_json(none), "run.json");
  EXPECT_FALSE(back_none.obstacle_height_mm.has_value());
  EXPECT_THROW(run_info_from_json(nlohmann::json{{"exit_width_mm", "wide"}}, "run.json"), InputError);
}

TEST(Units, SteelBallMass) {
  // 6.35 mm steel ball at 8000 kg/m^3: (4/3) pi (3.175e-3 m)^3 * 8000 kg/m^3 = 1.0725 g.
  EXPECT_NEAR(units::sphere_mass_g(6.35), 1.07253, 1e-4);
}
