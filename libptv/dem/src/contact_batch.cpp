// The vectorisable loop over a block's contacts (contact_batch.hpp).
#include "contact_batch.hpp"
#include "vector_clones.hpp"

namespace ptv::dem::detail {
namespace {

// One loop, the scalar contact_force inside: GCC vectorises it (if-converting
// the Coulomb cap), and every lane computes what the scalar call would.
template <class Normal, class Friction>
[[gnu::always_inline]] inline void batch_loop(ContactBatch& b, const ContactParams& params, double mu, double dt) {
  const ContactParams p = params;  // a local copy: no store below can alias it
  const std::size_t n = b.size;
#pragma GCC ivdep
  for (std::size_t k = 0; k < n; ++k) {
    ContactGeometry c;
    c.dx = b.dx[k];
    c.dy = b.dy[k];
    c.rsq = b.rsq[k];
    c.radsum = b.radsum[k];
    c.vrx = b.vrx[k];
    c.vry = b.vry[k];
    c.meff = b.meff[k];
    c.reff = b.reff[k];
    c.mu = mu;
    double shear[2] = {0.0, 0.0};
    if constexpr (Friction::enabled) {
      c.wsum = b.wsum[k];
      shear[0] = b.shear0[k];
      shear[1] = b.shear1[k];
    }
    const ContactForce f = contact_force<Normal, Friction>(c, p, dt, shear);
    b.fx[k] = f.fx;
    b.fy[k] = f.fy;
    b.tor[k] = f.tor;
    b.delta[k] = f.delta;
    if constexpr (Friction::enabled) {
      b.shear0[k] = shear[0];
      b.shear1[k] = shear[1];
    }
  }
}

}  // namespace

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
