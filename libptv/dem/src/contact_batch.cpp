// The vectorisable loop over a block's contacts (contact_batch.hpp).
#include "contact_batch.hpp"

namespace ptv::dem::detail {
namespace {

// One loop, the scalar contact_force inside: GCC vectorises it (if-converting
// the Coulomb cap), and every lane computes what the scalar call would.
template <class Normal, class Friction>
[[gnu::always_inline]] inline void batch_loop(ContactBatch& b, const ContactParams& params, double mu, double dt) {
  const ContactParams p = params;  // a local copy: no store below can alias it
  const std::size_t n = b.size;
  const double* __restrict dx = b.dx.data();
  const double* __restrict dy = b.dy.data();
  const double* __restrict rsq = b.rsq.data();
  const double* __restrict radsum = b.radsum.data();
  const double* __restrict vrx = b.vrx.data();
  const double* __restrict vry = b.vry.data();
  const double* __restrict wsum = b.wsum.data();
  const double* __restrict meff = b.meff.data();
  const double* __restrict reff = b.reff.data();
  double* __restrict s0 = b.shear0.data();
  double* __restrict s1 = b.shear1.data();
  double* __restrict fx = b.fx.data();
  double* __restrict fy = b.fy.data();
  double* __restrict tor = b.tor.data();
  double* __restrict delta = b.delta.data();
#pragma GCC ivdep
  for (std::size_t k = 0; k < n; ++k) {
    ContactGeometry c;
    c.dx = dx[k];
    c.dy = dy[k];
    c.rsq = rsq[k];
    c.radsum = radsum[k];
    c.vrx = vrx[k];
    c.vry = vry[k];
    c.meff = meff[k];
    c.reff = reff[k];
    c.mu = mu;
    double shear[2] = {0.0, 0.0};
    if constexpr (Friction::enabled) {
      c.wsum = wsum[k];
      shear[0] = s0[k];
      shear[1] = s1[k];
    }
    const ContactForce f = contact_force<Normal, Friction>(c, p, dt, shear);
    fx[k] = f.fx;
    fy[k] = f.fy;
    tor[k] = f.tor;
    delta[k] = f.delta;
    if constexpr (Friction::enabled) {
      s0[k] = shear[0];
      s1[k] = shear[1];
    }
  }
}

}  // namespace

// One copy per instruction set, chosen at load time (GCC function
// multi-versioning); all give the same bits (no FMA: -ffp-contract=off).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PTV_DEM_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PTV_DEM_VECTOR_CLONES
#endif

PTV_DEM_VECTOR_CLONES void contact_forces_batch(HookeNormal, Frictionless, ContactBatch& b, const ContactParams& p,
                                                double mu, double dt) {
  batch_loop<HookeNormal, Frictionless>(b, p, mu, dt);
}
PTV_DEM_VECTOR_CLONES void contact_forces_batch(HookeNormal, CoulombHistory, ContactBatch& b, const ContactParams& p,
                                                double mu, double dt) {
  batch_loop<HookeNormal, CoulombHistory>(b, p, mu, dt);
}
PTV_DEM_VECTOR_CLONES void contact_forces_batch(HertzNormal, Frictionless, ContactBatch& b, const ContactParams& p,
                                                double mu, double dt) {
  batch_loop<HertzNormal, Frictionless>(b, p, mu, dt);
}
PTV_DEM_VECTOR_CLONES void contact_forces_batch(HertzNormal, CoulombHistory, ContactBatch& b, const ContactParams& p,
                                                double mu, double dt) {
  batch_loop<HertzNormal, CoulombHistory>(b, p, mu, dt);
}

}  // namespace ptv::dem::detail
