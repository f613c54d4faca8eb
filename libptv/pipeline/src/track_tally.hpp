#pragma once
// What a tracking run's summary says about its tracks, counted row by row so
// that a streamed run needs no table: one length counter per track id (memory
// grows with the tracks, 8 bytes each, not with their points) and a fixed
// histogram of detection quality.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/tables.hpp"

namespace ptv::pipeline::detail {

class TrackTally {
 public:
  /// Rows of the final table, in any order (ids from a Linker: 0, 1, 2, ...).
  void add(const PixelTracks& rows);

  std::size_t tracks() const { return tracks_; }
  std::size_t points() const { return points_; }
  /// Median points per track (null: no track).
  nlohmann::json median_track_length() const;
  /// Median quality to within half a histogram bin (kQualityBins over [0, 1]).
  double median_quality() const;
  /// What the run should be told about its detections (none: an empty list).
  nlohmann::json warnings() const;

  static constexpr std::size_t kQualityBins = 1000;
  /// Typical detection quality this low looks little like disks: on frames of
  /// pure noise the median quality is ~0.5, on footage of disks 0.8-0.98
  /// (0.58 on strongly defocused back-lit footage with the default method).
  static constexpr double kWeakMedianQuality = 0.55;

 private:
  std::vector<std::int64_t> length_by_id_;
  std::array<std::int64_t, kQualityBins> quality_bins_{};
  std::size_t tracks_ = 0, points_ = 0, weak_points_ = 0;  // weak: quality < kWeakMedianQuality
};

}  // namespace ptv::pipeline::detail
