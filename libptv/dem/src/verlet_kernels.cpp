// Half kicks and drift (verlet_kernels.hpp).
#include "verlet_kernels.hpp"
#include "vector_clones.hpp"

namespace ptv::dem::detail {
namespace {

[[gnu::always_inline]] inline void spin_kick(const VerletArrays& v, std::size_t a, std::size_t z, double dt) {
  if (!v.omega) return;
  double* __restrict om = v.omega;
  const double* __restrict tq = v.torque;
  const double* __restrict inv_inertia = v.inv_inertia;
#pragma GCC ivdep
  for (std::size_t i = a; i < z; ++i) om[i] += 0.5 * dt * tq[i] * inv_inertia[i];
}

}  // namespace

PTV_DEM_VECTOR_CLONES bool kick_and_drift(const VerletArrays& v, std::size_t a, std::size_t z, double dt,
                                          double half_skin_sq) {
  double* __restrict x = v.x;
  double* __restrict y = v.y;
  double* __restrict vx = v.vx;
  double* __restrict vy = v.vy;
  const double* __restrict fx = v.fx;
  const double* __restrict fy = v.fy;
  const double* __restrict inv_mass = v.inv_mass;
  const double* __restrict x0 = v.x0;
  const double* __restrict y0 = v.y0;
  unsigned moved_far = 0;  // an integer reduction vectorises, a bool one may not
#pragma GCC ivdep  // the arrays never overlap (GCC does not take the local restricts as proof)
  for (std::size_t i = a; i < z; ++i) {
    const double h = 0.5 * dt * inv_mass[i];
    vx[i] += h * fx[i];
    vy[i] += h * fy[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    const double ddx = x[i] - x0[i], ddy = y[i] - y0[i];
    // NaN compares false, so a NaN position also triggers the rebuild that reports it.
    moved_far |= static_cast<unsigned>(!(ddx * ddx + ddy * ddy <= half_skin_sq));
  }
  spin_kick(v, a, z, dt);
  return moved_far != 0;
}

PTV_DEM_VECTOR_CLONES void kick(const VerletArrays& v, std::size_t a, std::size_t z, double dt) {
  double* __restrict vx = v.vx;
  double* __restrict vy = v.vy;
  const double* __restrict fx = v.fx;
  const double* __restrict fy = v.fy;
  const double* __restrict inv_mass = v.inv_mass;
#pragma GCC ivdep
  for (std::size_t i = a; i < z; ++i) {
    const double h = 0.5 * dt * inv_mass[i];
    vx[i] += h * fx[i];
    vy[i] += h * fy[i];
  }
  spin_kick(v, a, z, dt);
}

}  // namespace ptv::dem::detail
