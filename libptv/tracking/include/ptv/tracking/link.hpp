#pragma once
// Nearest-neighbour linking of per-frame detections into pixel tracks.
//
// Units: pixels and frames (ARCHITECTURE.md, "Units by layer"). See docs/tracking.md for the algorithm:
// uniform grid candidate search around each track's (predicted) position,
// global greedy assignment by increasing distance, small conflict subnetworks
// solved exactly, memory for short gaps.
#include <cstdint>
#include <memory>
#include <vector>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/tables.hpp"

namespace ptv::tracking {

struct LinkParams {
  double search_radius_px = 6.0;  ///< max displacement between consecutive frames (after prediction), px
  bool predict = true;            ///< constant-velocity prediction from the track's last two points
  int memory = 2;                 ///< input frames a particle may be missing and still be relinked (0 = none)
  int min_track_length = 1;       ///< tracks shorter than this (points) are dropped by finish()
  /// Conflict subnetworks (connected sets of tracks and detections sharing
  /// candidates) with at most this many tracks are solved exactly (minimum
  /// total squared displacement, an unlinked track costing radius^2); larger
  /// ones keep the greedy result. 0 = greedy only.
  int max_subnet_tracks = 8;
  /// How candidates are found. `grid` (uniform grid, cell >= search radius) is
  /// the production path; `brute_force` checks every (track, detection) pair,
  /// O(N*M): the reference for tests and the baseline for benchmarks. Both
  /// give identical links.
  enum class CandidateSearch { grid, brute_force };
  CandidateSearch candidate_search = CandidateSearch::grid;

  /// Throws ConfigError naming `where` and the field on impossible values.
  void validate(const std::string& where) const;
};

/// Reads [link] keys (all optional):
///   link.max_speed_mm_s    physical maximum speed, mm/s; gives
///                          search_radius_px = max_speed / fps / mm_per_px + 1 px noise margin
///   link.search_radius_px  px, overrides max_speed_mm_s (default 6)
///   link.predict           bool (default true)
///   link.memory            input frames, >= 0 (default 2)
///   link.min_track_length  points, >= 1 (default 1)
///   link.max_subnet_tracks tracks, >= 0 (default 8)
/// Unknown link.* keys and bad values throw ConfigError naming key and value.
LinkParams link_params(const Config& config, const calib::Calibration& calibration);
/// The [link] keys above, for Config::reject_unknown_keys.
const KnownKeys& known_keys();

/// The noise margin added to max_speed / fps / mm_per_px by link_params, px.
inline constexpr double kSpeedRadiusMarginPx = 1.0;

/// What a Linker keeps of each track. Not a linking parameter: the links are
/// the same either way; only who holds the rows differs.
enum class TrackRows {
  /// Every row of every track until drain_finished()/finish() returns it
  /// (memory grows with the points of tracks not yet drained).
  kept,
  /// Only what linking needs (each active track's last two rows and its
  /// length): the caller keeps add_frame's rows (tracking::FinalFrames
  /// orders them), drain_finished()/finish() return none, and take_ended()
  /// says which tracks ended. Memory follows the particles in view.
  streamed,
};

/// A track that can no longer be extended (TrackRows::streamed).
struct EndedTrack {
  std::int64_t id = 0;
  std::int64_t length = 0;  ///< points
};

/// Streaming linker. Frames must arrive in strictly increasing frame order (a
/// frame step > 1 in the source is fine: prediction uses frame numbers; memory
/// counts input frames). With TrackRows::kept ended tracks can be drained with
/// drain_finished(); with TrackRows::streamed the linker holds no track's
/// history at all.
class Linker {
 public:
  explicit Linker(LinkParams params, TrackRows rows = TrackRows::kept);
  ~Linker();
  Linker(Linker&&) noexcept;
  Linker& operator=(Linker&&) noexcept;

  /// Links one frame's detections; returns the rows assigned in this frame
  /// (frame, particle, x, y, r, quality), in detection order. Rows are
  /// provisional with respect to min_track_length. Throws InputError on a
  /// frame number not greater than the previous one or non-finite coordinates.
  std::vector<PixelTrackPoint> add_frame(const FrameDetections& frame);

  /// Rows of tracks that have ended (can no longer be extended) and were not
  /// drained before, sorted by (frame, particle); applies min_track_length.
  /// Empty with TrackRows::streamed.
  PixelTracks drain_finished();

  /// Ends every track; returns all rows not drained before, sorted by
  /// (frame, particle); applies min_track_length. The linker is then empty
  /// (further frames start new tracks, ids keep increasing). Empty with
  /// TrackRows::streamed (the tracks are then in take_ended()).
  PixelTracks finish();

  /// TrackRows::streamed: the tracks that ended since the last call (in
  /// add_frame, when missed more than `memory` input frames, or in finish()),
  /// every one, whatever its length, in the order they ended. Empty with
  /// TrackRows::kept.
  std::vector<EndedTrack> take_ended();

  /// Rows the linker holds now (active and finished tracks): with
  /// TrackRows::streamed at most 2 per active track. For memory tests.
  std::size_t rows_held() const;

  /// Sets the search radius (px, positive and finite) before the first track
  /// starts: for a radius decided from the footage's first frame with
  /// particles. ConfigError on a bad value; std::logic_error once a track has
  /// started (every link of a run uses one radius).
  void set_search_radius_px(double px);
  double search_radius_px() const;

  /// Where each active track (in view or within memory) is expected in `frame`
  /// (> the last frame added): the position the linker itself will search
  /// around (constant velocity when `predict`, else the last position), with
  /// the track's last radius and quality; px. Used to re-detect particles that
  /// a detector missed (imaging::detect with extra seeds). In track order.
  std::vector<Detection> expected_positions(std::int64_t frame) const;

  /// Number of track ids handed out so far (ids are 0, 1, 2, ... in order of appearance).
  std::int64_t tracks_started() const;
  /// Tracks currently able to be extended (in view or within memory).
  std::size_t active_tracks() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The search radius for beads of radius `bead_radius_px` (px) when nothing
/// says how far they move in a frame: 0.3 diameters (ptv tune's floor), at
/// least the default LinkParams::search_radius_px. A fixed 6 px breaks the
/// tracks of large beads: on a real clip of r ~ 45 px discs, no flags gave a
/// median track of 4 frames; 0.3 diameters, 57 of its 60.
double bead_search_radius_px(double bead_radius_px);

/// Links a whole sequence (frames in increasing frame order).
PixelTracks link(const std::vector<FrameDetections>& frames, const LinkParams& params);

}  // namespace ptv::tracking
