// The integrator's pair loop (neighbour list, contacts gathered into columns
// and computed as one vector loop, src/contact_batch.cpp) against a naive
// velocity Verlet written here: every pair (i < j) tested each step in
// lexicographic order, contact_force called one contact at a time, the
// forces added in that order, the shear history kept per pair (i, j).
// One thread must give the same bits: the batched loop computes each contact
// with the same IEEE operations and adds the forces in the same order,
// whatever vector width the CPU offers.
//
// Scene: 300 polydisperse grains (r 0.4-0.6 d) on a jittered lattice with
// random velocities and spins, no gravity, walls or fixed spheres; kn 2e5,
// dt 4e-4, Hertz and Hooke, with and without friction, so that the steps hold
// impacts, sticking and sliding contacts (Coulomb cap), separations and list
// rebuilds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>
#include <array>

#include "ptv/dem/integrator.hpp"

using namespace ptv::dem;

namespace {

World scattered_grains() {
  World w;
  w.gravity = 0;
  w.walls.enabled = false;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05), v(-1, 1), r(0.4, 0.6);
  for (int id = 0; id < 300; ++id) {
    const int row = id / 20, col = id % 20;
    w.grains.add(1.1 * col + jitter(rng), 1.1 * row + jitter(rng), r(rng), unit_density, id);
    w.grains.vx.back() = v(rng);
    w.grains.vy.back() = v(rng);
  }
  return w;
}

ContactParams params(Law law, bool friction) {
  ContactParams p;
  p.law = law;
  p.kn = 2e5;
  p.kt = 2.0 / 7 * p.kn;
  p.gn = law == Law::hertz ? 29.32 : 58.5;  // softened 1850 (1e-3)^0.6 (Hertz), ^0.5 (Hooke)
  p.gt = p.gn / 2;
  p.friction = friction;
  return p;
}

void set_spins(World& w) {
  for (std::size_t i = 0; i < w.grains.omega.size(); ++i)
    w.grains.omega[i] = 2 * std::sin(3.0 * static_cast<double>(i));
}

/// The naive reference: forces at the current state, all pairs in order.
template <class Normal, class Friction>
struct NaiveVerlet {
  static constexpr bool kFriction = Friction::enabled;
  World& w;
  ContactParams p;
  double dt;
  std::vector<std::array<double, 2>> history;  ///< pair (i, j): history[i * n + j]
  long slipping = 0;  ///< contact-steps on the Coulomb cap
  long touching = 0;  ///< contact-steps

  void forces(bool update_history) {
    auto& g = w.grains;
    const std::size_t n = g.size();
    history.resize(n * n, {0.0, 0.0});
    for (std::size_t i = 0; i < n; ++i) g.fx[i] = 0, g.fy[i] = -g.mass[i] * w.gravity;
    if (kFriction) g.torque.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        ContactGeometry c;
        c.dx = g.x[i] - g.x[j];
        c.dy = g.y[i] - g.y[j];
        c.rsq = c.dx * c.dx + c.dy * c.dy;
        c.radsum = g.radius[i] + g.radius[j];
        auto& h = history[i * n + j];
        if (c.rsq >= c.radsum * c.radsum) {
          h = {0, 0};
          continue;
        }
        c.vrx = g.vx[i] - g.vx[j];
        c.vry = g.vy[i] - g.vy[j];
        c.meff = g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]);
        c.reff = g.radius[i] * g.radius[j] / (g.radius[i] + g.radius[j]);
        c.mu = p.mu_grain;
        if (kFriction) c.wsum = g.radius[i] * g.omega[i] + g.radius[j] * g.omega[j];
        std::array<double, 2> s = h;
        const ContactForce f = contact_force<Normal, Friction>(c, p, update_history ? dt : 0.0, s.data());
        if (update_history) h = s;
        ++touching;
        if (kFriction && f.ft_mag() >= c.mu * f.fn_mag * (1 - 1e-12) && f.ft_mag() > 0) ++slipping;
        g.fx[i] += f.fx;
        g.fy[i] += f.fy;
        g.fx[j] -= f.fx;
        g.fy[j] -= f.fy;
        if (kFriction) {
          g.torque[i] -= g.radius[i] * f.tor;
          g.torque[j] -= g.radius[j] * f.tor;
        }
      }
  }

  void step() {
    auto& g = w.grains;
    const std::size_t n = g.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double h = 0.5 * dt * (1.0 / g.mass[i]);
      g.vx[i] += h * g.fx[i];
      g.vy[i] += h * g.fy[i];
      g.x[i] += dt * g.vx[i];
      g.y[i] += dt * g.vy[i];
    }
    if (kFriction)
      for (std::size_t i = 0; i < n; ++i) g.omega[i] += 0.5 * dt * g.torque[i] * inertia_inv(i);
    forces(true);
    for (std::size_t i = 0; i < n; ++i) {
      const double h = 0.5 * dt * (1.0 / g.mass[i]);
      g.vx[i] += h * g.fx[i];
      g.vy[i] += h * g.fy[i];
    }
    if (kFriction)
      for (std::size_t i = 0; i < n; ++i) g.omega[i] += 0.5 * dt * g.torque[i] * inertia_inv(i);
  }
  double inertia_inv(std::size_t i) const {
    const auto& g = w.grains;
    return 1.0 / (0.4 * g.mass[i] * g.radius[i] * g.radius[i]);
  }
};

/// Our integrator and the naive one from the same start; true when the run
/// exercised what it should (rebuilds, and with friction the Coulomb cap).
template <class Normal, class Friction>
void expect_same_bits(Law law) {
  constexpr int kSteps = 1500;  // 0.6 sqrt(d/g): grains travel ~0.6 d, the lists are rebuilt
  constexpr bool kFriction = Friction::enabled;
  const World start = scattered_grains();
  const ContactParams p = params(law, kFriction);

  World ours = start;
  IntegratorOptions o;
  o.dt = 4e-4;
  auto integ = make_integrator(ours, p, o);
  set_spins(ours);
  integ->run(kSteps);

  World ref = start;
  ref.grains.fx.assign(ref.grains.size(), 0.0);
  ref.grains.fy.assign(ref.grains.size(), 0.0);
  if (kFriction) ref.grains.omega.assign(ref.grains.size(), 0.0);
  set_spins(ref);
  NaiveVerlet<Normal, Friction> naive{ref, p, o.dt, {}};
  naive.forces(false);
  for (int s = 0; s < kSteps; ++s) naive.step();

  std::printf("%s %s: %lld rebuilds, %ld contact-steps, %ld slipping\n", Normal::name, Friction::name,
              static_cast<long long>(integ->rebuilds()), naive.touching, naive.slipping);
  EXPECT_GT(integ->rebuilds(), 2);  // lists rebuilt, history carried over
  EXPECT_GT(naive.touching, 10000);  // measured 16k (Hooke) to 66k (Hertz): ~50-200 contact-steps per grain
  if (kFriction) {
    EXPECT_GT(naive.slipping, 1000);  // the Coulomb cap was exercised
  }
  EXPECT_EQ(ours.grains.x, ref.grains.x);
  EXPECT_EQ(ours.grains.y, ref.grains.y);
  EXPECT_EQ(ours.grains.vx, ref.grains.vx);
  EXPECT_EQ(ours.grains.vy, ref.grains.vy);
  EXPECT_EQ(ours.grains.omega, ref.grains.omega);
}

}  // namespace

TEST(DemPairLoop, OneThreadEqualsOneContactAtATimeBitForBit) {
  expect_same_bits<HertzNormal, CoulombHistory>(Law::hertz);
}
TEST(DemPairLoop, SameBitsForEveryLaw) {
  expect_same_bits<HookeNormal, CoulombHistory>(Law::hooke);
  expect_same_bits<HertzNormal, Frictionless>(Law::hertz);
  expect_same_bits<HookeNormal, Frictionless>(Law::hooke);
}
