#pragma once
// Ground-truth generators for tests and for `ptv render --scene`.
#include <cstdint>
#include <vector>

#include "ptv/core/tables.hpp"
#include "ptv/synth/render.hpp"

namespace ptv::synth {

/// Dense packing of non-overlapping disks in a width x height frame (px), at
/// area fraction close to phi (disk area inside the frame / frame area; e.g.
/// 0.80). Method: a hexagonal lattice whose spacing is chosen for the target
/// phi (plus vacancies when phi is below what the spacing allows), randomly
/// perturbed within the free gap, so no two disks overlap by construction.
/// Polydisperse with r uniform in [r_px - r_spread_px, r_px + r_spread_px].
/// phi above the hexagonal maximum (0.9069 at the spacing of the largest
/// radius) throws ConfigError. Seeded and deterministic.
std::vector<Disk> dense_packing(int width, int height, double r_px, double phi,
                                std::uint64_t seed, double r_spread_px = 0.0);

/// Crystalline packing: triangular lattices whose neighbours (nearly) touch.
struct LatticeOptions {
  double r_px = 12.2;       ///< disk radius, px (monodisperse, as a crystal needs)
  double gap_px = 0.1;      ///< surface gap between lattice neighbours, px: centre spacing 2 r + gap (0 = tangent)
  /// Random displacement of each centre, px, uniform in a disk of this radius
  /// but at most gap_px / 2, so neighbours never overlap (0 = perfect lattice).
  double jitter_px = 0.0;
  int grains = 1;             ///< crystalline domains (Voronoi cells of random seeds, random orientations)
  double vacancy_frac = 0.0;  ///< share of lattice sites left empty, [0, 0.5]
  /// Stacking faults: in a random grain, the rows beyond a random row slip by
  /// half a spacing along the row and move apart to one spacing, so one line
  /// of square (4-neighbour) contacts runs through the crystal.
  int faults = 0;
  std::uint64_t seed = 1;
};

/// Disks of a width x height frame (px) filled by `o.grains` triangular
/// crystals with centre spacing 2 r + gap, plus vacancies, stacking faults
/// and jitter as `o` says. Where two grains meet, a disk that would overlap
/// one already kept is dropped (loose grain boundaries, as in real
/// monolayers). Keeps every disk that shows in the frame, even partly; sorted
/// by (y, x). Seeded and deterministic. ConfigError on out-of-range options.
std::vector<Disk> lattice_packing(int width, int height, const LatticeOptions& o);

/// A packing that flows for n_frames frames toward an exit below the frame.
/// Velocity field: a 2D point sink at E = ((width-1)/2, height-0.5+d0),
/// d0 = max(0.3 height, 3 r_px): v = -Q (p - E) / |p - E|^2 (divergence-free,
/// so the density is kept while the flow converges), Q chosen so the speed is
/// 0.8 max_speed on the last visible row, plus Gaussian fluctuations of
/// 0.05 max_speed per component and frame. The initial packing (as
/// dense_packing, monodisperse r_px, area fraction phi) fills a reservoir
/// around the frame large enough that every grain that reaches the view
/// within n_frames is already there: new grains thus enter from the top (and
/// the upper sides) at the same density, never by insertion. Kinematic rule
/// for non-overlap, every frame: Gauss-Seidel pair pushes (each disk moves 3/4
/// of the overlap, target gap 0.01 px), then each displacement is clamped to
/// max_speed, repeated until no pair overlaps and nothing is clamped
/// (NumericalError if that takes more than 5000 sweeps). Grains that are fully
/// below the frame are removed. A grain is listed from the first frame it
/// shows (even partly) until it leaves, with a stable id (ids numbered in
/// order of first appearance). Returns frames 0..n_frames-1 sorted by
/// (frame, particle); r = r_px; quality = 1.
PixelTracks flow_tracks(int width, int height, double r_px, double phi, int n_frames,
                        double max_speed_px_per_frame, std::uint64_t seed);

}  // namespace ptv::synth
