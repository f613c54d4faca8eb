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

/// A packing (as dense_packing) that moves for n_frames frames with a smooth
/// silo-like convergent velocity field toward a bottom exit, speeds up to
/// max_speed_px_per_frame, plus small random fluctuations. Particles leaving
/// the frame disappear; new ones enter at the top without overlapping. Non-
/// overlap is kept in every frame (see scenes.cpp). Returns truth tracks with
/// stable particle ids, sorted by (frame, particle), frames 0..n_frames-1.
PixelTracks flow_tracks(int width, int height, double r_px, double phi, int n_frames,
                        double max_speed_px_per_frame, std::uint64_t seed);

}  // namespace ptv::synth
