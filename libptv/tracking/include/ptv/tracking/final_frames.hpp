#pragma once
// The final rows of a streaming linker (TrackRows::streamed), frame by frame,
// in the order of the in-memory table: what `ptv track` writes as it goes.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "ptv/core/tables.hpp"
#include "ptv/tracking/link.hpp"

namespace ptv::tracking {

/// Holds the rows Linker::add_frame returns until they are final and releases
/// whole frames in frame order, each sorted by particle: together exactly the
/// rows, in the order, that a TrackRows::kept linker's finish() returns.
///
/// With min_track_length 1 every row is final at once. Otherwise a row is final
/// when its track is decided: it reached min_track_length points (kept), or it
/// ended shorter (dropped); a frame leaves when it and every earlier frame hold
/// only final rows. A track still undecided has fewer than min_track_length
/// points, at most memory + 1 input frames apart, and its last is at most
/// `memory` frames old, so at most (min_track_length - 1) * (memory + 1) input
/// frames wait at any time (frames_waiting_bound).
class FinalFrames {
 public:
  explicit FinalFrames(int min_track_length);

  /// One input frame: the rows add_frame returned for it (any order, all of
  /// `frame`, frames increasing across calls), then the tracks take_ended()
  /// gave after that add_frame. Throws std::logic_error on an ended track
  /// never given or a length that disagrees with the rows given.
  void add(std::int64_t frame, std::vector<PixelTrackPoint> rows, const std::vector<EndedTrack>& ended);

  /// The end of the sequence: the tracks take_ended() gave after
  /// Linker::finish(). Every frame is then final (std::logic_error if a
  /// track is left undecided).
  void finish(const std::vector<EndedTrack>& ended);

  /// Frames final since the last call, oldest first, rows sorted by particle;
  /// frames left without a row (every one dropped, or none detected) are
  /// omitted, as the in-memory table has no row of them.
  std::vector<PixelTracks> take_final();

  /// Input frames and rows waiting for a track's decision now, and the most
  /// at any time (checked after each add): the memory this costs.
  std::size_t frames_waiting() const { return waiting_.size(); }
  std::size_t rows_waiting() const { return rows_waiting_; }
  std::size_t max_frames_waiting() const { return max_frames_waiting_; }
  std::size_t max_rows_waiting() const { return max_rows_waiting_; }
  /// Tracks whose decision is pending or that are kept and still active.
  std::size_t tracks_tracked() const { return undecided_.size() + kept_active_.size(); }

  /// (min_track_length - 1) * (memory + 1): the most input frames that can wait.
  static std::int64_t frames_waiting_bound(int min_track_length, int memory);

 private:
  struct Frame {
    std::int64_t frame = 0;
    PixelTracks rows;         // sorted by particle
    std::vector<char> keep;   // parallel to rows; false: the track was dropped
    std::size_t undecided = 0;
  };
  struct Undecided {
    std::int64_t length = 0;
    std::vector<std::pair<std::int64_t, std::size_t>> rows;  // (sequence number of the frame, row)
  };
  Frame& at(std::int64_t sequence) { return waiting_[static_cast<std::size_t>(sequence - first_sequence_)]; }
  void end(const std::vector<EndedTrack>& ended);
  void release();

  int min_track_length_;
  std::deque<Frame> waiting_;
  std::int64_t first_sequence_ = 0;  // sequence number of waiting_.front()
  std::int64_t next_sequence_ = 0;
  std::unordered_map<std::int64_t, Undecided> undecided_;  // id -> its rows so far
  std::unordered_set<std::int64_t> kept_active_;           // ids decided kept, not ended yet
  std::vector<PixelTracks> final_;
  std::size_t rows_waiting_ = 0, max_frames_waiting_ = 0, max_rows_waiting_ = 0;
};

}  // namespace ptv::tracking
