#pragma once
// The velocity-Verlet half kicks and drift over a range of grains as plain
// loops (private to the dem module), compiled like the contact kernel for
// AVX-512, AVX2 and baseline x86-64 and chosen at load time: lane by lane
// the same IEEE operations as one grain at a time, so the same bits.
#include <cstddef>

namespace ptv::dem::detail {

/// The grains' arrays a step reads and writes (omega, torque, inv_inertia
/// null without friction); units as in world.hpp.
struct VerletArrays {
  double *x, *y, *vx, *vy, *omega;
  const double *fx, *fy, *torque, *inv_mass, *inv_inertia;
  const double *x0, *y0;  ///< positions at the last list rebuild
};

/// First half kick and drift of grains [a, z) with step dt; true when one of
/// them is farther than sqrt(half_skin_sq) from its position at the last
/// rebuild (or NaN).
bool kick_and_drift(const VerletArrays& v, std::size_t a, std::size_t z, double dt, double half_skin_sq);

/// Second half kick of grains [a, z).
void kick(const VerletArrays& v, std::size_t a, std::size_t z, double dt);

}  // namespace ptv::dem::detail
