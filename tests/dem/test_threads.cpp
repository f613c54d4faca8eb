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
#include <fstream>
#include <random>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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

// Issue 14 (10): a thread that could not be created (under a memory limit)
// aborted the process (std::terminate, SIGABRT). Now it is a ptv::Error,
// raised when the integrator is made (before any run has started). Run in a
// child process, whose address space is limited so that thread stacks
// (8 MiB each) cannot be mapped: exit 3 = ptv::Error caught, anything else
// (SIGABRT) = the old behaviour. The limit is 1 GiB beyond what the child has
// mapped already: under ASan that is ~20 TiB of shadow memory, and a limit
// below it fails every mmap, the sanitizer's own before any thread's.
TEST(DemThreads, ThreadThatCannotStartIsAnError) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    World w = falling_grains();
    IntegratorOptions o;
    o.dt = 4e-4;
    o.threads = 1000;
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;  // first field: the address space, in pages
    rlimit lim{};
    getrlimit(RLIMIT_AS, &lim);
    // 1 GiB more: ~100 stacks at most, not 1000
    lim.rlim_cur = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (rlim_t{1} << 30);
    setrlimit(RLIMIT_AS, &lim);
    try {
      auto integ = make_integrator(w, hertz_friction(), o);
      _exit(2);  // all 1000 threads started: the limit did not bite
    } catch (const ptv::Error& e) {
      const std::string m = e.what();
      _exit(m.find("cannot start thread") != std::string::npos && m.find("of 1000") != std::string::npos ? 3 : 4);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "child killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 3) << "2: no failure under the limit; 4: wrong message";
}

// The integrator refuses a dt the contacts cannot resolve (issue 15): the
// defaults kn = 2e8 (ContactParams) and dt = 4e-4 (IntegratorOptions) together.
TEST(DemThreads, DefaultStiffnessWithDefaultDtIsRefused) {
  World w = falling_grains();
  try {
    make_integrator(w, ContactParams{}, IntegratorOptions{});
    FAIL() << "kn = 2e8 with dt = 4e-4 accepted";
  } catch (const ptv::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t_c/5"), std::string::npos) << m;
    EXPECT_NE(m.find("reduce dt"), std::string::npos) << m;
  }
}
