// Two-body physics of the contact laws against independent values: Hooke t_c
// and e analytic (t_c = pi / sqrt(kn/m_eff - (gn/2)^2) = 1.5725e-4, e =
// exp(-gn t_c/2) = 0.8646 at the paper's kn = 2e8, gn = 1850); Hertz, which has
// no closed form with LAMMPS's damping, against a fine-step integration of the
// two-body ODE written here (independent of collision.cpp), and the undamped
// Hertz duration against its closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "ptv/dem/collision.hpp"
#include "ptv/dem/integrator.hpp"

using namespace ptv::dem;

namespace {

ContactParams normal_only(Law law, double kn, double gn) {
  ContactParams p;
  p.law = law;
  p.kn = kn;
  p.kt = 2.0 / 7 * kn;
  p.gn = gn;
  p.gt = gn / 2;
  p.friction = false;
  return p;
}

struct Bounce {
  double t_c = 0, e = 0, energy_ratio = 0;
};

/// Head-on collision of two free unit grains through the full Integrator.
Bounce engine_bounce(const ContactParams& p, double v, double dt) {
  World w;
  w.gravity = 0;
  w.walls.enabled = false;
  w.grains.add(0.0, 0.0, 0.5, unit_density, 0);
  w.grains.add(1.0 + 1e-9, 0.0, 0.5, unit_density, 1);
  w.grains.vx[0] = v / 2;
  w.grains.vx[1] = -v / 2;
  IntegratorOptions o;
  o.dt = dt;
  o.max_overlap = 0.5;
  o.reference_speed = v;  // the dt check uses the collision time of this impact
  auto integ = make_integrator(w, p, o);
  const double e0 = integ->kinetic_energy();
  int touching = 0;
  bool started = false;
  for (int s = 0; s < 10000000; ++s) {
    integ->run(1);
    const bool t = w.grains.x[1] - w.grains.x[0] < 1.0;
    if (t) { started = true; ++touching; }
    if (started && !t) break;
  }
  Bounce b;
  b.t_c = touching * dt;
  b.e = (w.grains.vx[1] - w.grains.vx[0]) / v;
  b.energy_ratio = integ->kinetic_energy() / e0;
  return b;
}

}  // namespace

TEST(DemCollision, HookeAnalyticMatchesPaperNumbers) {
  const Collision c = hooke_collision(2e8, 1850, 0.5);
  EXPECT_NEAR(c.t_c, 1.5725e-4, 0.0005e-4);
  EXPECT_NEAR(c.e, 0.8646, 0.0001);
}

TEST(DemCollision, HookeOdeMatchesAnalytic) {
  const Collision a = hooke_collision(2e8, 1850, 0.5);
  const Collision n = two_body_collision(Law::hooke, 2e8, 1850, 0.5, 0.25, 1.0);
  EXPECT_NEAR(n.t_c / a.t_c, 1.0, 1e-4);
  EXPECT_NEAR(n.e / a.e, 1.0, 1e-4);
}

TEST(DemCollision, HookeThroughIntegratorMatchesAnalytic) {
  const Collision a = hooke_collision(2e8, 1850, 0.5);
  // dt = t_c / 500: contact time resolved to 0.2 %, restitution to ~1e-3.
  const Bounce b = engine_bounce(normal_only(Law::hooke, 2e8, 1850), 1.0, a.t_c / 500);
  EXPECT_NEAR(b.t_c / a.t_c, 1.0, 0.005);
  EXPECT_NEAR(b.e, 0.8646, 0.002);
}

namespace {
/// The two-body normal ODE m_eff x'' = -f (kn x + m_eff gn x'), f = sqrt(x R_eff)
/// (LAMMPS gran/hertz), x = overlap, x'(0) = v, integrated here with velocity
/// Verlet in the overlap at a fixed step of t_c/2e6 (not collision.cpp's RK4),
/// the end of contact found by linear interpolation of x = 0.
Collision fine_step_hertz(double kn, double gn, double meff, double reff, double v) {
  const double t_est = 3.2145 * std::pow(meff / (kn * std::sqrt(reff)), 0.4) * std::pow(v, -0.2);
  const double h = t_est / 2e6;
  auto acc = [&](double x, double u) { return -std::sqrt(std::max(x, 0.0) * reff) * (kn * x + meff * gn * u) / meff; };
  double x = 0, u = v, t = 0, a = acc(0, v);
  for (;;) {
    const double uh = u + 0.5 * h * a;
    const double xn = x + h * uh;
    // Implicit in u through the damping: a(xn, u_n) with u_n = uh + h/2 a_n, solved by 3 fixed-point passes.
    double an = acc(xn, uh);
    for (int k = 0; k < 3; ++k) an = acc(xn, uh + 0.5 * h * an);
    const double un = uh + 0.5 * h * an;
    if (xn <= 0 && t > 0) {
      const double s = x / (x - xn);
      return {t + s * h, -(u + s * (un - u)) / v};
    }
    x = xn; u = un; a = an; t += h;
  }
}
}  // namespace

// Issue 15: the Hertz e = 0.989 was checked against the code's own output. Now:
// target = the fine-step ODE above (relative 1e-6 on e and t_c: the RK4 of
// collision.cpp with 1e5 steps per contact and this integration agree to
// ~1e-9, measured), and the rounded 0.989 of the documentation.
TEST(DemCollision, HertzRestitutionAndDurationAtUnitSpeed) {
  const Collision n = two_body_collision(Law::hertz, 2e8, 1850, 0.5, 0.25, 1.0);
  const Collision ref = fine_step_hertz(2e8, 1850, 0.5, 0.25, 1.0);
  std::printf("Hertz kn 2e8 gn 1850 v 1: e = %.9f (code) vs %.9f (fine-step ODE), t_c = %.7g vs %.7g\n", n.e, ref.e,
              n.t_c, ref.t_c);
  EXPECT_NEAR(n.e / ref.e, 1.0, 1e-6);
  EXPECT_NEAR(n.t_c / ref.t_c, 1.0, 1e-6);
  EXPECT_NEAR(ref.e, 0.989, 0.0005);  // the documented value, to its 3 digits
  for (double v : {0.1, 3.0}) {       // and at other impact speeds (e depends on v for this damping)
    const Collision a = two_body_collision(Law::hertz, 2e8, 1850, 0.5, 0.25, v);
    const Collision b = fine_step_hertz(2e8, 1850, 0.5, 0.25, v);
    EXPECT_NEAR(a.e / b.e, 1.0, 1e-6) << "v = " << v;
    EXPECT_NEAR(a.t_c / b.t_c, 1.0, 1e-6) << "v = " << v;
  }
  // Undamped Hertz, closed form (F = k x^1.5, k = kn sqrt(R_eff)):
  // t_c = 2 (5 m_eff / (4 k v))^0.4 I, I = int_0^1 (1 - x^2.5)^-0.5 dx = 0.4 B(0.4, 0.5)
  //     = 3.2181 (m_eff / k)^0.4 v^-0.2.
  const double I = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const double tc_closed = 2 * std::pow(5 * 0.5 / (4 * 2e8 * std::sqrt(0.25)), 0.4) * I;
  const Collision u = fine_step_hertz(2e8, 0.0, 0.5, 0.25, 1.0);
  std::printf("undamped Hertz: t_c = %.7g (fine-step ODE) vs %.7g (closed form, constant %.5f)\n", u.t_c, tc_closed,
              tc_closed / std::pow(0.5 / (2e8 * 0.5), 0.4));
  EXPECT_NEAR(u.t_c / tc_closed, 1.0, 1e-5);
  EXPECT_NEAR(u.e, 1.0, 1e-6);
  // Undamped Hertz (closed form below): t_c = 3.2181 (m_eff / (kn sqrt(R_eff)))^0.4 v^-0.2 = 1.539e-3.
  EXPECT_NEAR(n.t_c, 1.54e-3, 0.02e-3);
  const Collision n3 = two_body_collision(Law::hertz, 2e8, 1850, 0.5, 0.25, 3.0);
  EXPECT_NEAR(n3.t_c, 1.24e-3, 0.02e-3);
  const Bounce b = engine_bounce(normal_only(Law::hertz, 2e8, 1850), 1.0, n.t_c / 500);
  EXPECT_NEAR(b.t_c / n.t_c, 1.0, 0.005);
  EXPECT_NEAR(b.e / n.e, 1.0, 0.002);
}

// Issue 15: the scene check accepts t_c/dt >= 5; energy near that limit.
// Undamped two-body collisions through the integrator at t_c/dt = 5, 6, 10.
// Target: the energy after the collision within 5 % of the energy before (a
// contact resolved well enough for a granular flow, where e is ~0.9);
// regression guard: 1.5x the measured gain (2026-12-17: Hooke +3.31 %, +1.88 %,
// +0.40 %; Hertz +2.11 %, +1.11 %, +0.19 % at t_c/dt = 5, 6, 10).
TEST(DemCollision, UndampedEnergyNearTheStepLimit) {
  struct Case { double steps, guard; };
  for (Law law : {Law::hooke, Law::hertz}) {
    const ContactParams p = normal_only(law, 2e5, 0.0);
    const Collision c = two_body_collision(law, 2e5, 0.0, 0.5, 0.25, 1.0);
    const bool hooke = law == Law::hooke;
    for (const Case k : {Case{5, hooke ? 0.050 : 0.032}, Case{6, hooke ? 0.028 : 0.017},
                         Case{10, hooke ? 0.006 : 0.0028}}) {
      const Bounce b = engine_bounce(p, 1.0, c.t_c / k.steps);
      const double drift = std::fabs(b.energy_ratio - 1.0);
      std::printf("%s undamped, t_c/dt = %g: energy after / before = %.6f\n", law == Law::hooke ? "hooke" : "hertz",
                  k.steps, b.energy_ratio);
      EXPECT_LT(drift, 0.05) << "target";
      EXPECT_LT(drift, k.guard) << "regression guard";
    }
  }
}

TEST(DemCollision, UndampedEnergyConserved) {
  for (Law law : {Law::hooke, Law::hertz}) {
    const ContactParams p = normal_only(law, 2e5, 0.0);
    const Collision c = two_body_collision(law, 2e5, 0.0, 0.5, 0.25, 1.0);
    const Bounce b = engine_bounce(p, 1.0, c.t_c / 100);
    // Velocity Verlet, t_c/dt = 100: energy after the collision within 1e-4.
    EXPECT_NEAR(b.energy_ratio, 1.0, 1e-4) << (law == Law::hooke ? "hooke" : "hertz");
    EXPECT_NEAR(b.e, 1.0, 1e-4);
  }
}

TEST(DemCollision, SofteningKeepsRestitution) {
  // The paper's scene values: 1850 (2e5 / 2e8)^0.6 = 29.32.
  EXPECT_NEAR(softened_gn(Law::hertz, 2e5, 2e8, 1850), 29.32, 0.01);
  const double e_stiff = two_body_collision(Law::hertz, 2e8, 1850, 0.5, 0.25, 1.0).e;
  const double e_soft = two_body_collision(Law::hertz, 2e5, 29.32, 0.5, 0.25, 1.0).e;
  EXPECT_NEAR(e_soft, e_stiff, 0.002);
  const double gh = softened_gn(Law::hooke, 2e5, 2e8, 1850);
  EXPECT_NEAR(hooke_collision(2e5, gh, 0.5).e, hooke_collision(2e8, 1850, 0.5).e, 1e-3);
}

TEST(DemContact, TangentialForceCappedExactlyAtCoulomb) {
  ContactParams p;  // paper's values, friction on
  ContactGeometry c;
  c.dx = 0.0; c.dy = 0.999; c.rsq = c.dy * c.dy; c.radsum = 1.0;
  c.vrx = 2.0; c.vry = -0.1; c.wsum = 0; c.meff = 0.5; c.reff = 0.25; c.mu = 0.36;
  double shear[2] = {0.1, 0};  // large spring: sliding
  for (auto cf : {contact_force<HertzNormal, CoulombHistory>(c, p, 2e-6, shear),
                  contact_force<HookeNormal, CoulombHistory>(c, p, 2e-6, shear)}) {
    EXPECT_GT(cf.fn_mag, 0);
    EXPECT_NEAR(cf.ft_mag(), 0.36 * cf.fn_mag, 1e-12 * cf.fn_mag);
  }
  // Sticking (tiny spring, no slip velocity): below the cap.
  double small[2] = {1e-9, 0};
  c.vrx = 0;
  const auto st = contact_force<HertzNormal, CoulombHistory>(c, p, 2e-6, small);
  EXPECT_LT(st.ft_mag(), 0.36 * st.fn_mag);
}

// A sphere (I = 2/5 m r^2) thrown sliding without spin on a flat support
// decelerates at mu g while sliding, then rolls at v = 5/7 v0 (classic result).
TEST(DemContact, SlidingSphereRollsAtFiveSevenths) {
  World w;
  w.walls.enabled = false;
  const double R = 1e4;  // a huge fixed sphere is a flat floor to 5e-5 d over the run
  w.fixed.add(0.0, -R, R, FixedSpheres::floor);
  ContactParams p;
  p.law = Law::hooke;
  p.kn = 2e5; p.kt = 2.0 / 7 * p.kn; p.gn = 100; p.gt = 50; p.mu_fixed = 0.36;
  w.grains.add(0.0, 0.5 - 1.0 / p.kn, 0.5, unit_density, 0);  // resting overlap m g / kn
  IntegratorOptions o;
  o.dt = 1e-4;
  auto integ = make_integrator(w, p, o);
  integ->run(2000);  // settle vertically
  const double v0 = 2.0;
  w.grains.vx[0] = v0;
  w.grains.omega[0] = 0;
  integ->refresh();
  // While sliding: a = -mu g; the slip time is t* = 2 v0 / (7 mu g).
  const double t_star = 2 * v0 / (7 * 0.36);
  integ->run(static_cast<int>(0.5 * t_star / o.dt));
  EXPECT_NEAR(w.grains.vx[0], v0 - 0.36 * 0.5 * t_star, 2e-3);
  integ->run(static_cast<int>(t_star / o.dt));
  EXPECT_NEAR(w.grains.vx[0], 5.0 / 7.0 * v0, 5e-3);
  EXPECT_NEAR(w.grains.omega[0] * 0.5, -w.grains.vx[0], 5e-3);  // rolling: v = -omega r (omega about z)
}

TEST(DemContact, HistoryStartsFromZeroAtContact) {
  World w;
  w.gravity = 0;
  w.walls.enabled = false;
  w.grains.add(0.0, 0.0, 0.5, unit_density, 0);
  w.grains.add(1.0 + 0.005, 0.3, 0.5, unit_density, 1);  // oblique: tangential motion at contact
  w.grains.vx[0] = 0.5;
  w.grains.vx[1] = -0.5;
  ContactParams p;
  p.kn = 2e5; p.kt = 2.0 / 7 * p.kn; p.gn = 29.32; p.gt = 14.66;
  IntegratorOptions o;
  o.dt = 1e-4;
  auto integ = make_integrator(w, p, o);
  auto dist = [&] { return std::hypot(w.grains.x[1] - w.grains.x[0], w.grains.y[1] - w.grains.y[0]); };
  // Step until the first touching step, then the history is exactly one step of v_t dt (in the plane).
  int guard = 0;
  while (dist() >= 1.0 && guard++ < 100000) {
    integ->run(1);
    if (dist() >= 1.0) {
      auto s = integ->shear_of(0, 1);
      ASSERT_EQ(s[0], 0.0);
      ASSERT_EQ(s[1], 0.0);
    }
  }
  ASSERT_LT(dist(), 1.0);
  auto s1 = integ->shear_of(0, 1);
  const double mag = std::hypot(s1[0], s1[1]);
  EXPECT_GT(mag, 0);
  EXPECT_LT(mag, 1.0 * o.dt * 1.01);  // |v_t| <= 1 here
  while (dist() < 1.0 && guard++ < 200000) integ->run(1);
  integ->run(1);
  auto s2 = integ->shear_of(0, 1);
  EXPECT_EQ(s2[0], 0.0);
  EXPECT_EQ(s2[1], 0.0);
}

TEST(DemContact, FrictionlessHasNoRotationOrHistory) {
  World w;
  w.grains.add(1.0, 1.0, 0.5, unit_density, 0);
  w.grains.add(1.99, 1.0, 0.5, unit_density, 1);
  ContactParams p;
  p.kn = 2e5; p.kt = 2.0 / 7 * p.kn; p.gn = 29.32; p.gt = 14.66;
  p.friction = false;
  auto integ = make_integrator(w, p, IntegratorOptions{});
  integ->run(10);
  EXPECT_FALSE(integ->has_friction());
  EXPECT_TRUE(w.grains.omega.empty());
  EXPECT_TRUE(w.grains.torque.empty());
  EXPECT_EQ(integ->history_size(), 0u);
  ContactParams pf = p;
  pf.friction = true;
  World w2 = w;
  auto integ2 = make_integrator(w2, pf, IntegratorOptions{});
  integ2->run(10);
  EXPECT_EQ(w2.grains.omega.size(), 2u);
  EXPECT_GT(integ2->history_size(), 0u);
}
