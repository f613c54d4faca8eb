#pragma once
// Two-body collision: duration and restitution of the contact laws, the
// time-step rule and the stiffness-softening rule (units d = m = g = 1).
#include "ptv/dem/contact.hpp"

namespace ptv::dem {

struct Collision {
  double t_c = 0;  ///< contact duration, sqrt(d/g)
  double e = 0;    ///< normal restitution coefficient (outgoing / incoming speed)
};

/// Hooke (LAMMPS gran/hooke): m_eff x'' = -kn x - m_eff gn x', so
/// t_c = pi / sqrt(kn/m_eff - (gn/2)^2), e = exp(-gn t_c / 2).
/// Throws ConfigError when overdamped. kn in m g/d, gn in 1/time, m_eff in m.
Collision hooke_collision(double kn, double gn, double meff);

/// Numerical head-on collision (RK4 on the overlap with ~1e5 steps per
/// contact) of the normal law alone: m_eff x'' = -f (kn x + m_eff gn x'),
/// f = 1 (Hooke) or sqrt(x R_eff) (Hertz). Contact ends when x returns to 0.
/// v_impact: approach speed, sqrt(g d). Independent of the Integrator.
Collision two_body_collision(Law law, double kn, double gn, double meff, double reff, double v_impact);

/// Softening that keeps the restitution: gn = gn_ref (kn / kn_ref)^p with
/// p = 0.6 (Hertz) or 0.5 (Hooke).
double softened_gn(Law law, double kn, double kn_ref, double gn_ref);

}  // namespace ptv::dem
