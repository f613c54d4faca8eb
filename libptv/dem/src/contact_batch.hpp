#pragma once
// The grain-grain contacts of a block of grains as columns (private to the dem
// module), so that contact_force runs over them as one vectorisable loop.
//
// The pair loop gathers the touching contacts of a block of grains into the
// columns (integrator.cpp), contact_forces_batch computes every row with the
// very same contact_force the scalar code calls (only IEEE +, -, *, /, sqrt,
// no fused multiply-add: -ffp-contract=off for this module), and the pair loop
// adds the rows to the grains in list order. The forces and their sums are
// therefore bit-identical to one contact at a time, whatever vector width the
// CPU offers (the kernel is compiled for AVX-512, AVX2 and baseline x86-64 and
// chosen at run time).
#include <cstddef>
#include <cstdint>

#include "ptv/dem/contact.hpp"

namespace ptv::dem::detail {

struct ContactBatch {
  /// Rows of one block: its columns stay in the L1 cache. Fixed arrays, so
  /// that every column is at a constant offset from the batch (one register
  /// for all of them in the loops that fill and read them).
  static constexpr std::size_t kRows = 128;
  std::size_t size = 0;                   ///< rows in use
  alignas(64) std::int32_t entry[kRows];  ///< neighbour-list entry of each row
  // Inputs (ContactGeometry's fields, d, sqrt(g d), m) and the shear history
  // (updated in place by contact_forces_batch).
  alignas(64) double dx[kRows], dy[kRows], rsq[kRows], radsum[kRows], vrx[kRows], vry[kRows], wsum[kRows];
  alignas(64) double meff[kRows], reff[kRows], shear0[kRows], shear1[kRows];
  // Outputs: force on grain i (m g), torque factor tor (ContactForce::tor), overlap (d).
  alignas(64) double fx[kRows], fy[kRows], tor[kRows], delta[kRows];
};

/// contact_force<Normal, Friction> of every row (all touching, r < radsum) with
/// Coulomb coefficient mu and time step dt (0: the history is not advanced),
/// chosen by the tag arguments: contact_forces_batch(Normal{}, Friction{}, ...).
void contact_forces_batch(HookeNormal, Frictionless, ContactBatch& b, const ContactParams& p, double mu, double dt);
void contact_forces_batch(HookeNormal, CoulombHistory, ContactBatch& b, const ContactParams& p, double mu, double dt);
void contact_forces_batch(HertzNormal, Frictionless, ContactBatch& b, const ContactParams& p, double mu, double dt);
void contact_forces_batch(HertzNormal, CoulombHistory, ContactBatch& b, const ContactParams& p, double mu, double dt);

}  // namespace ptv::dem::detail
