#include "ptv/dem/collision.hpp"

#include <cmath>
#include <string>

#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"

namespace ptv::dem {

Collision hooke_collision(double kn, double gn, double meff) {
  require_positive(kn, "dem collision: kn");
  require_non_negative(gn, "dem collision: gn");
  require_positive(meff, "dem collision: m_eff");
  const double w2 = kn / meff - 0.25 * gn * gn;
  if (!(w2 > 0))
    throw ConfigError(describe("dem collision", "Hooke contact is overdamped (gn^2/4 >= kn/m_eff), gn = " +
                                                    std::to_string(gn)));
  Collision c;
  c.t_c = units::pi / std::sqrt(w2);
  c.e = std::exp(-0.5 * gn * c.t_c);
  return c;
}

Collision two_body_collision(Law law, double kn, double gn, double meff, double reff, double v) {
  require_positive(kn, "dem collision: kn");
  require_non_negative(gn, "dem collision: gn");
  require_positive(meff, "dem collision: m_eff");
  require_positive(v, "dem collision: impact speed");
  auto accel = [&](double x, double u) {
    const double f = law == Law::hertz ? std::sqrt(std::max(x, 0.0) * reff) : 1.0;
    return -f * (kn * x + meff * gn * u) / meff;
  };
  // Undamped duration estimate, only to choose the step (the exact constant is 3.2181, see test_collision.cpp).
  const double t_est = law == Law::hertz
                           ? 3.2145 * std::pow(meff / (kn * std::sqrt(reff)), 0.4) * std::pow(v, -0.2)
                           : units::pi * std::sqrt(meff / kn);
  const double h = t_est / 1e5;
  double x = 0, u = v, t = 0;
  for (long k = 0; k < 100000000L; ++k) {
    const double k1x = u, k1u = accel(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = accel(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = accel(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = accel(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (xn <= 0 && k > 0) {
      // Linear interpolation of the crossing inside the last step.
      const double s = x / (x - xn);
      Collision c;
      c.t_c = t + s * h;
      c.e = -(u + s * (un - u)) / v;
      return c;
    }
    x = xn; u = un; t += h;
  }
  throw NumericalError("dem collision: contact did not end (overdamped?)");
}

double softened_gn(Law law, double kn, double kn_ref, double gn_ref) {
  require_positive(kn, "dem softening: kn");
  require_positive(kn_ref, "dem softening: kn_reference");
  require_non_negative(gn_ref, "dem softening: gn_reference");
  return gn_ref * std::pow(kn / kn_ref, law == Law::hertz ? 0.6 : 0.5);
}

}  // namespace ptv::dem
