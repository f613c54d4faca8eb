// Velocity field binning on a hand case.
#include <gtest/gtest.h>

#include <cmath>

#include "ptv/analysis/named_arrays.hpp"
#include "ptv/analysis/field.hpp"
#include "ptv/core/units.hpp"

using namespace ptv::analysis;

TEST(VelocityField, HandCase) {
  // Two 10 mm cells: [0,10] and [10,20] in x, y in [-10, 0].
  ptv::Trajectories t;
  t.frame_interval_s = 0.002;
  for (int f = 0; f < 2; ++f) {
    t.points.push_back({f, f * 0.002, 0, 5.0, -5.0, 2.0});   // wholly in cell 0
    t.points.push_back({f, f * 0.002, 1, 10.0, -5.0, 2.0});  // half in each cell
  }
  std::vector<VelocitySample> samples = {
      {0, 0.0, 0, 2.0, -3.0, 1.0, 10.0}, {1, 0.002, 0, 8.0, -7.0, 3.0, 30.0},  // cell 0
      {0, 0.0, 1, 15.0, -5.0, -4.0, 0.0},                                     // cell 1
      {0, 0.0, 2, 50.0, -5.0, 99.0, 99.0},                                    // outside the grid
  };
  StatsParams p;
  p.field_bin_mm = 10.0;
  p.disk_diameter_mm.reset();  // use r_mm = 2
  p.field_extent_mm = ptv::Rect{0, 20, -10, 0};
  const auto f = velocity_field(t, samples, p);
  ASSERT_EQ(f.nx, 2u);
  ASSERT_EQ(f.ny, 1u);
  EXPECT_EQ(f.count[0], 2);
  EXPECT_EQ(f.count[1], 1);
  EXPECT_DOUBLE_EQ(f.mean_vx_mm_s[0], 2.0);
  EXPECT_DOUBLE_EQ(f.mean_vy_mm_s[0], 20.0);
  EXPECT_DOUBLE_EQ(f.tgx_mm2_s2[0], 1.0);   // <(1-2)^2, (3-2)^2>
  EXPECT_DOUBLE_EQ(f.tgy_mm2_s2[0], 100.0);
  EXPECT_DOUBLE_EQ(f.mean_vx_mm_s[1], -4.0);
  EXPECT_TRUE(std::isnan(f.tgx_mm2_s2[1]));  // one sample: undefined
  const double pi = ptv::units::pi;
  EXPECT_NEAR(f.phi[0], (4 * pi + 2 * pi) / 100.0, 1e-14);
  EXPECT_NEAR(f.phi[1], 2 * pi / 100.0, 1e-14);
  EXPECT_EQ(f.n_frames, 2);
  const auto arrays = field_arrays(f);
  ASSERT_FALSE(arrays.empty());
  EXPECT_EQ(arrays[2].path, "observables/field/count");
  EXPECT_EQ(arrays[2].shape, (std::vector<std::size_t>{1, 2}));
}

TEST(VelocityField, DefaultGridHasEdgesOnMultiplesOfTheBinFromZero) {
  ptv::Trajectories t;
  t.frame_interval_s = 0.002;
  t.points = {{0, 0.0, 0, -3.0, -12.0, 3.0}, {0, 0.0, 1, 13.0, -1.0, 3.0}};
  StatsParams p;
  p.field_bin_mm = 5.0;
  const auto f = velocity_field(t, std::vector<VelocitySample>{}, p);
  EXPECT_DOUBLE_EQ(f.x0_mm, -5.0);
  EXPECT_EQ(f.nx, 4u);  // [-5, 15]
  EXPECT_DOUBLE_EQ(f.y0_mm, -15.0);
  EXPECT_EQ(f.ny, 3u);  // [-15, 0]
  for (double c : f.count) EXPECT_EQ(c, 0);
  EXPECT_TRUE(std::isnan(f.mean_vx_mm_s[0]));
  // Default bin: one nominal diameter.
  p.field_bin_mm.reset();
  EXPECT_DOUBLE_EQ(field_bin_mm(t, p), 6.35);
}
