#pragma once
// Contact laws of the embedded DEM, as small structs composed at compile time.
//
// Units: d = m = g = 1 (lengths in grain diameters, masses in grain masses,
// time in sqrt(d/g), forces in m g). The conventions are those of LAMMPS
// `pair_style gran/hooke/history` and `gran/hertz/history` (see docs/dem.md):
//
//   delta = Ri + Rj - r            overlap, d
//   n     = (xi - xj) / r          unit normal pointing from j to i
//   F_i   = f * [(kn delta n - m_eff gn v_n) - (kt s + m_eff gt v_t)]
//   f     = 1 (Hooke)   or   sqrt(delta R_eff), R_eff = Ri Rj / (Ri + Rj) (Hertz)
//
// The Hertz factor multiplies the elastic AND the damping terms (LAMMPS's
// "polyhertz"). m_eff = mi mj / (mi + mj); against a fixed sphere or a wall
// m_eff = mi (and R_eff = Ri for a flat wall). The shear history s grows by
// v_t dt from zero at contact start, is projected into the current contact
// plane every step, and when |F_t| > mu |F_n| it is rescaled so that the
// total tangential force is exactly mu |F_n| (Coulomb cap, as LAMMPS does).
#include <cmath>

namespace ptv::dem {

enum class Law { hooke, hertz };

/// Parameters of one contact law, in d = m = g = 1 units.
struct ContactParams {
  Law law = Law::hertz;
  double kn = 2e8;            ///< normal stiffness, m g / d^2 (Hertz: pressure-like; Hooke: force/length)
  double kt = 2.0 / 7 * 2e8;  ///< tangential stiffness, same unit as kn
  double gn = 1850;           ///< normal damping, 1/(time d) (Hertz) or 1/time (Hooke)
  double gt = 925;            ///< tangential damping, same unit as gn
  bool friction = true;       ///< tangential force + history + rotation
  double mu_grain = 0.36;     ///< grain-grain Coulomb coefficient
  double mu_wall = 0.5;       ///< grain-flat-wall Coulomb coefficient
  double mu_fixed = 0.36;     ///< grain-fixed-sphere (floor, obstacle) coefficient
  bool limit_damping = false; ///< zero an attractive (damping-dominated) normal force, LAMMPS keyword
};

/// Linear spring: factor 1.
struct HookeNormal {
  static constexpr const char* name = "hooke";
  static double factor(double /*delta*/, double /*reff*/) { return 1.0; }
};

/// Hertz: every term scaled by sqrt(delta R_eff).
struct HertzNormal {
  static constexpr const char* name = "hertz";
  static double factor(double delta, double reff) { return std::sqrt(delta * reff); }
};

/// One contact as the pair loop sees it; i is always a mobile grain.
struct ContactGeometry {
  double dx = 0, dy = 0;   ///< x_i - x_j (for a wall: x_i - contact point), d
  double rsq = 0;          ///< dx^2 + dy^2, d^2
  double radsum = 0;       ///< Ri + Rj (wall: Ri), d
  double vrx = 0, vry = 0; ///< v_i - v_j, sqrt(g d)
  double wsum = 0;         ///< Ri omega_i + Rj omega_j (z components), sqrt(g d)
  double meff = 1;         ///< effective mass, m
  double reff = 0.25;      ///< effective radius, d (Hertz only)
  double mu = 0.36;        ///< Coulomb coefficient
};

/// Result on grain i (j gets the opposite force); torque on i is -Ri * tor,
/// on j is -Rj * tor (LAMMPS convention), tor in m g.
struct ContactForce {
  double fx = 0, fy = 0;
  double tor = 0;
  double fn_mag = 0;  ///< |normal force|, m g (for tests and diagnostics)
  double ftx = 0, fty = 0;  ///< tangential force on i, m g
  double ft_mag() const { return std::sqrt(ftx * ftx + fty * fty); }
  double delta = 0;   ///< overlap, d
};

/// No tangential force, no history, no rotation.
struct Frictionless {
  static constexpr bool enabled = false;
  static constexpr const char* name = "frictionless";
};

/// Tangential spring with history + damping, Coulomb cap (LAMMPS */history).
struct CoulombHistory {
  static constexpr bool enabled = true;
  static constexpr const char* name = "coulomb-history";
};

/// Normal + tangential force of one touching contact (r < radsum assumed).
/// `shear` points to the pair's 2-vector history (ignored when frictionless);
/// it is updated by v_t dt, projected and rescaled exactly as in LAMMPS.
/// Always inlined: GCC does not always inline it in the pair loop, and a call
/// per contact (the result returned through memory) costs about as much as
/// the arithmetic.
template <class Normal, class Friction>
[[gnu::always_inline]] inline ContactForce contact_force(const ContactGeometry& c, const ContactParams& p, double dt, double* shear) {
  ContactForce out;
  const double r = std::sqrt(c.rsq);
  const double rinv = 1.0 / r;
  const double rsqinv = rinv * rinv;
  const double delta = c.radsum - r;
  const double vnnr = c.vrx * c.dx + c.vry * c.dy;
  const double factor = Normal::factor(delta, c.reff);
  // ccel = normal force / r, so that F_n = ccel * (dx, dy).
  double ccel = (p.kn * delta * rinv - c.meff * p.gn * vnnr * rsqinv) * factor;
  ccel = (p.limit_damping & (ccel < 0)) ? 0.0 : ccel;
  out.fx = c.dx * ccel;
  out.fy = c.dy * ccel;
  out.fn_mag = std::fabs(ccel * r);
  out.delta = delta;
  if constexpr (Friction::enabled) {
    const double vtx = c.vrx - c.dx * vnnr * rsqinv;
    const double vty = c.vry - c.dy * vnnr * rsqinv;
    // Relative tangential velocity at the contact point (omega along z).
    const double wr = c.wsum * rinv;
    const double vtr1 = vtx + c.dy * wr;
    const double vtr2 = vty - c.dx * wr;
    shear[0] += vtr1 * dt;
    shear[1] += vtr2 * dt;
    // LAMMPS tests |shear| != 0 before the projection; only that test is needed.
    const bool has_shear = (shear[0] != 0.0) | (shear[1] != 0.0);
    // Keep the history in the current contact plane.
    const double rsht = (shear[0] * c.dx + shear[1] * c.dy) * rsqinv;
    shear[0] -= rsht * c.dx;
    shear[1] -= rsht * c.dy;
    const double damp_t = c.meff * p.gt;
    double fs1 = -factor * (p.kt * shear[0] + damp_t * vtr1);
    double fs2 = -factor * (p.kt * shear[1] + damp_t * vtr2);
    const double fs_sq = fs1 * fs1 + fs2 * fs2;
    const double fn = c.mu * out.fn_mag;
    // Coulomb cap when |F_t| > mu |F_n|, as selects rather than branches so
    // that a loop over contacts vectorises (contact_batch.cpp); s and the
    // capped history are used only when slipping (fs_sq > 0 then).
    const bool slip = fs_sq > fn * fn;
    const double s = fn / std::sqrt(fs_sq);
    const double a = damp_t / p.kt;
    const double capped0 = s * (shear[0] + a * vtr1) - a * vtr1;
    const double capped1 = s * (shear[1] + a * vtr2) - a * vtr2;
    shear[0] = (slip & has_shear) ? capped0 : shear[0];
    shear[1] = (slip & has_shear) ? capped1 : shear[1];
    fs1 = slip ? (has_shear ? fs1 * s : 0.0) : fs1;
    fs2 = slip ? (has_shear ? fs2 * s : 0.0) : fs2;
    out.fx += fs1;
    out.fy += fs2;
    out.tor = rinv * (c.dx * fs2 - c.dy * fs1);
    out.ftx = fs1;
    out.fty = fs2;
  }
  return out;
}

}  // namespace ptv::dem
