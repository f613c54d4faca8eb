// The cell-grid contact search against the O(N^2) reference on random scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/dem/integrator.hpp"

using namespace ptv::dem;

namespace {
/// Random grains (radii 0.3-0.6 d) and fixed spheres; with `separated`, grains
/// do not overlap each other, the fixed spheres or the walls.
World random_world(unsigned seed, int n, double box, bool separated = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, box), ur(0.3, 0.6);
  World w;
  w.walls.x_left = 0;
  w.walls.x_right = box;
  if (separated)
    for (int k = 0; k < n / 4; ++k) w.fixed.add(u(rng), u(rng), 0.5, FixedSpheres::obstacle);
  for (int i = 0, tries = 0; i < n && tries < 100000; ++tries) {
    const double x = u(rng), y = u(rng) - (separated ? 0 : 5), r = ur(rng);
    bool ok = true;
    if (separated) {
      ok = x > r && x < box - r;
      for (std::size_t j = 0; ok && j < w.grains.size(); ++j)
        ok = std::hypot(x - w.grains.x[j], y - w.grains.y[j]) > r + w.grains.radius[j];
      for (std::size_t j = 0; ok && j < w.fixed.size(); ++j)
        ok = std::hypot(x - w.fixed.x[j], y - w.fixed.y[j]) > r + w.fixed.radius[j];
    }
    if (ok) w.grains.add(x, y, r, unit_density, i++);
  }
  if (separated) return w;
  for (int k = 0; k < n / 4; ++k) {
    w.fixed.add(u(rng), u(rng), 0.5, FixedSpheres::obstacle);
    if (k % 5 == 0) w.fixed.active.back() = 0;
  }
  return w;
}
}  // namespace

TEST(DemContactSearch, CellGridEqualsBruteForce) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const World w = random_world(seed, 50 + 20 * static_cast<int>(seed), 12.0 + seed);
    for (double extra : {0.0, 0.3}) {
      EXPECT_EQ(cell_grain_pairs(w, extra), brute_force_grain_pairs(w, extra)) << "seed " << seed;
      EXPECT_EQ(cell_fixed_pairs(w, extra), brute_force_fixed_pairs(w, extra)) << "seed " << seed;
    }
  }
}

TEST(DemContactSearch, IntegratorListsCoverEveryTouchingPairAfterMotion) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    World w = random_world(seed, 60, 14.0, true);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uv(-2, 2);
    for (std::size_t i = 0; i < w.grains.size(); ++i) { w.grains.vx[i] = uv(rng); w.grains.vy[i] = uv(rng); }
    // Spread out so that the soft contacts do not blow up; then let them fall and collide.
    ContactParams p;
    p.kn = 2e4; p.kt = 2.0 / 7 * p.kn; p.gn = 5; p.gt = 2.5;
    IntegratorOptions o;
    o.dt = 5e-4;
    o.max_overlap = 1.0;
    o.max_speed = 1e3;
    auto integ = make_integrator(w, p, o);
    for (int block = 0; block < 10; ++block) {
      integ->run(300);
      EXPECT_EQ(integ->touching_grain_pairs(), brute_force_grain_pairs(w, 0.0)) << "seed " << seed;
      EXPECT_EQ(integ->touching_fixed_pairs(), brute_force_fixed_pairs(w, 0.0)) << "seed " << seed;
    }
    EXPECT_GT(integ->rebuilds(), 10);
  }
}

// The paper's stiff kn = 2e8 with a soft run's dt = 4e-4 (t_c/dt = 3.1) is
// refused where the integrator is made (issue 15), before any step.
TEST(DemInstability, TooLargeDtIsRefusedWhenTheIntegratorIsMade) {
  World w;
  w.walls.x_left = 0;
  w.walls.x_right = 6;
  for (int k = 0; k < 6; ++k) w.fixed.add(0.5 + k, 0.5, 0.5, FixedSpheres::floor);
  w.grains.add(1.0, 1.5, 0.5, unit_density, 0);
  ContactParams p;  // paper's stiff kn = 2e8
  IntegratorOptions o;
  o.dt = 4e-4;
  for (double t_c : {0.0, 1.24e-3}) {  // computed by make_integrator, or the scene's value
    o.t_c = t_c;
    try {
      make_integrator(w, p, o);
      FAIL() << "dt = 4e-4 accepted at kn = 2e8 (t_c = " << t_c << ")";
    } catch (const ptv::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("t_c/5"), std::string::npos) << m;
      EXPECT_NE(m.find("reduce dt"), std::string::npos) << m;
    }
  }
  o.dt = 1.24e-3 / 5;  // at the limit: accepted
  EXPECT_NO_THROW(make_integrator(w, p, o));
}

// A run that blows up all the same (here: grains started deep inside each
// other at the paper's stiffness, with a valid dt) stops with a message naming
// step, grain and remedy, never with NaN.
TEST(DemInstability, BlowUpStopsWithMessage) {
  World w;
  w.walls.x_left = 0;
  w.walls.x_right = 6;
  for (int k = 0; k < 6; ++k) w.fixed.add(0.5 + k, 0.5, 0.5, FixedSpheres::floor);
  for (int k = 0; k < 5; ++k) w.grains.add(1.0 + 0.7 * k, 1.4, 0.5, unit_density, k);  // overlaps of 0.3 d
  ContactParams p;
  IntegratorOptions o;
  o.dt = 1.24e-3 / 50;
  o.max_overlap = 0.5;  // the start is allowed; the explosion is not
  auto integ = make_integrator(w, p, o);
  try {
    integ->run(2000);
    FAIL() << "no instability reported";
  } catch (const ptv::NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step"), std::string::npos) << m;
    EXPECT_NE(m.find("grain id"), std::string::npos) << m;
    EXPECT_NE(m.find("reduce dt"), std::string::npos) << m;
  }
  for (double x : w.grains.x) EXPECT_FALSE(std::isnan(x));
}
