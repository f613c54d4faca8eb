// The threaded force loop (IntegratorOptions::threads): deterministic for a
// given thread count, and equal to the serial loop up to round-off (the
// per-thread force buffers are summed in another order than the serial loop
// adds the pair forces).
//
// Scene: 360 grains (d = 1, Hertz kn = 2e5 with friction and history, dt =
// 4e-4, as the sample scenes) dropped with random velocities onto a floor of
// fixed spheres between flat side walls, so that the steps compared contain
// impacts, sliding (Coulomb cap), wall and floor contacts and list rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/dem/integrator.hpp"

using namespace ptv::dem;

namespace {

World falling_grains() {
  World w;
  w.walls.x_left = 0;
  w.walls.x_right = 18;
  for (int k = 0; k < 18; ++k) w.fixed.add(0.5 + k, 0.5, 0.5, FixedSpheres::floor);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02), v(-1, 1), w0(-2, 2);
  int id = 0;
  for (int row = 0; id < 360; ++row)
    for (int col = 0; col < 16 && id < 360; ++col) {
      w.grains.add(1.0 + 1.05 * col + jitter(rng), 1.6 + 1.05 * row + jitter(rng), 0.5, unit_density, id++);
      w.grains.vx.back() = v(rng);
      w.grains.vy.back() = v(rng);
    }
  return w;
}

ContactParams hertz_friction() {
  ContactParams p;
  p.law = Law::hertz;
  p.kn = 2e5;
  p.kt = 2.0 / 7 * p.kn;
  p.gn = 29.32;
  p.gt = p.gn / 2;
  p.friction = true;
  return p;
}

/// Steps a copy of `start` on `threads` threads (spins set after the
/// integrator allocates them) and returns the final world.
World run(const World& start, int threads, int steps, std::int64_t* rebuilds = nullptr) {
  World w = start;
  IntegratorOptions o;
  o.dt = 4e-4;
  o.threads = threads;
  auto integ = make_integrator(w, hertz_friction(), o);
  for (std::size_t i = 0; i < w.grains.size(); ++i) w.grains.omega[i] = 0.1 * std::sin(static_cast<double>(i));
  integ->run(steps);
  if (rebuilds) *rebuilds = integ->rebuilds();
  return w;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

}  // namespace

constexpr int kSteps = 2500;  // 1 sqrt(d/g): the bed falls ~0.5 d, grains collide and slide

TEST(DemThreads, SameThreadCountGivesBitIdenticalResults) {
  const World start = falling_grains();
  for (int threads : {2, 3}) {
    const World a = run(start, threads, kSteps);
    const World b = run(start, threads, kSteps);
    EXPECT_EQ(a.grains.x, b.grains.x) << threads << " threads";
    EXPECT_EQ(a.grains.y, b.grains.y) << threads << " threads";
    EXPECT_EQ(a.grains.vx, b.grains.vx) << threads << " threads";
    EXPECT_EQ(a.grains.vy, b.grains.vy) << threads << " threads";
    EXPECT_EQ(a.grains.omega, b.grains.omega) << threads << " threads";
  }
}

TEST(DemThreads, TwoThreadsEqualOneUpToRoundOff) {
  const World start = falling_grains();
  std::int64_t rebuilds = 0;
  const World one = run(start, 1, kSteps, &rebuilds);
  const World two = run(start, 2, kSteps);
  EXPECT_GT(rebuilds, 3);  // the lists were rebuilt (history carried over) during the run
  // The scene did something: grains moved by a sizeable fraction of d.
  EXPECT_GT(max_abs_diff(one.grains.y, start.grains.y), 0.3);
  // Round-off only: measured 0 d in position, 2.2e-16 sqrt(gd) in velocity,
  // 1.1e-15 sqrt(g/d) in spin after 2500 steps. A wrong force (a pair
  // missed or counted twice at a thread boundary) changes them by > 1e-4.
  const double dx = std::max(max_abs_diff(one.grains.x, two.grains.x), max_abs_diff(one.grains.y, two.grains.y));
  const double dv = std::max(max_abs_diff(one.grains.vx, two.grains.vx), max_abs_diff(one.grains.vy, two.grains.vy));
  const double dw = max_abs_diff(one.grains.omega, two.grains.omega);
  std::printf("1 vs 2 threads after %d steps: position %.3g d, velocity %.3g sqrt(gd), spin %.3g sqrt(g/d)\n", kSteps,
              dx, dv, dw);
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(dv, 1e-12);
  EXPECT_LT(dw, 1e-12);
}

TEST(DemThreads, RejectsZeroThreads) {
  World w = falling_grains();
  IntegratorOptions o;
  o.threads = 0;
  EXPECT_THROW(make_integrator(w, hertz_friction(), o), ptv::ConfigError);
}
