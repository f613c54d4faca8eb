#pragma once
// Track filtering helpers over pixel track tables (rows sorted by (frame, particle)).
#include <cstdint>

#include "ptv/core/tables.hpp"

namespace ptv::tracking {

/// Drops tracks with fewer than min_points rows. Order of rows is kept.
PixelTracks filter_min_length(const PixelTracks& tracks, std::int64_t min_points);

/// Splits a track wherever its acceleration exceeds max_accel_px_per_frame2:
/// for consecutive points a, b, c the velocity change
/// |(c - b)/(fc - fb) - (b - a)/(fb - fa)| / ((fc - fa) / 2), px/frame^2.
/// The part from c on gets a fresh id (larger than every id in the input, in
/// order of the split's frame). Such jumps are the signature of a wrong link.
/// Output sorted by (frame, particle). Throws ConfigError on a non-positive threshold.
PixelTracks split_at_jumps(const PixelTracks& tracks, double max_accel_px_per_frame2);

}  // namespace ptv::tracking
