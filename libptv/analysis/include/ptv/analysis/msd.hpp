#pragma once
// Mean squared displacement and drift of tracks: what trackpy's imsd, emsd and
// compute_drift give, computed by the library (the Python module's ptv.imsd,
// ptv.emsd, ptv.compute_drift and ptv.subtract_drift call these).
//
// Units are the positions' own: mm for Trajectories (physical frame, y down),
// px for PixelTracks, times `length_scale` (trackpy's mpp). A lag is counted in
// frame numbers (lag frames f -> f + lag, both present in the same track), its
// time is lag * frame_interval_s, as trackpy's lag / fps. Means are running
// (Welford) means; no row is made for a lag without any displacement pair, so
// nothing divides by an empty count.
#include <cstdint>
#include <optional>
#include <vector>

#include "ptv/core/tables.hpp"

namespace ptv::analysis {

/// One position of one track, in the caller's length unit.
struct TrackPosition {
  std::int64_t frame = 0;
  std::int64_t id = 0;
  double x = 0;
  double y = 0;
};

/// The positions of a physical table (mm) or a pixel table (px).
std::vector<TrackPosition> track_positions(const Trajectories& t);
std::vector<TrackPosition> track_positions(const PixelTracks& t);

struct MsdOptions {
  std::int64_t max_lag_frames = 100;  ///< largest lag, frames (trackpy's max_lagtime); >= 1
  double frame_interval_s = 0;        ///< s per frame number (1/fps); > 0
  double length_scale = 1;            ///< positions are multiplied by it first (trackpy's mpp); > 0
  /// ConfigError naming the field unless the values above hold.
  void validate(const std::string& where) const;
};

/// Displacement moments at one lag over n_pairs >= 1 pairs (f, f + lag).
/// dx = x(f + lag) - x(f); means in the length unit, squares in its square.
struct LagMoments {
  std::int64_t lag_frames = 0;
  double lag_s = 0;  ///< lag_frames * frame_interval_s
  std::int64_t n_pairs = 0;
  double mean_dx = 0, mean_dy = 0, mean_dx2 = 0, mean_dy2 = 0;
  double msd() const { return mean_dx2 + mean_dy2; }  ///< <dx^2 + dy^2>, 2-D
};

/// One track's MSD: the lags 1..max_lag_frames at which it has a pair, ascending.
struct TrackMsd {
  std::int64_t id = 0;
  std::vector<LagMoments> lags;
};

/// Per-track MSD (trackpy's imsd), tracks in ascending id. Positions in any order;
/// InputError naming `where`, the track and the frame for a duplicate (frame, id),
/// or a non-finite position.
std::vector<TrackMsd> individual_msd(std::vector<TrackPosition> positions, const MsdOptions& o,
                                     const std::string& where);

/// The ensemble MSD at one lag: the moments over every pair of every track
/// (each pair weighs the same), the tracks that have a pair at this lag, and the
/// standard error of msd with the tracks as independent units (the ratio
/// estimator's, block_standard_error; pairs within a track overlap and are
/// correlated). Absent with fewer than 2 tracks.
struct EnsembleLag {
  LagMoments moments;
  std::int64_t n_tracks = 0;
  std::optional<double> msd_stderr;
};

/// Ensemble MSD (trackpy's emsd, weighted by pairs rather than by trackpy's
/// effective number of independent measurements), lags ascending.
std::vector<EnsembleLag> ensemble_msd(const std::vector<TrackMsd>& tracks);

/// Cumulative drift at one frame: the sum over the frames up to it of the mean
/// displacement from the previous frame number (over the tracks present in both).
struct DriftRow {
  std::int64_t frame = 0;
  double x = 0, y = 0;       ///< cumulative drift, length unit
  std::int64_t n_pairs = 0;  ///< tracks in this frame's mean displacement
};

/// trackpy's compute_drift: one row per frame with at least one track also in
/// the previous frame number, ascending. smoothing > 0 averages each frame's
/// mean displacement with those of the smoothing - 1 rows before it (trackpy's
/// rolling mean) before the cumulative sum (compensated summation).
/// ConfigError for smoothing < 0; the InputErrors of individual_msd.
std::vector<DriftRow> compute_drift(std::vector<TrackPosition> positions, int smoothing, const std::string& where);

/// The positions with the drift at their frame subtracted (trackpy's
/// subtract_drift), in the input order. Frames before the first drift row keep
/// their positions; a frame between rows takes the last row's drift before it.
std::vector<TrackPosition> subtract_drift(std::vector<TrackPosition> positions, const std::vector<DriftRow>& drift);

}  // namespace ptv::analysis
