#include "track_tally.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "ptv/core/json.hpp"
#include "ptv/core/order_stats.hpp"

namespace ptv::pipeline::detail {

void TrackTally::add(const PixelTracks& rows) {
  for (const auto& p : rows) {
    // Linker ids are dense from 0: a vector indexed by id is the map.
    if (p.particle < 0) throw std::logic_error("TrackTally: negative track id " + std::to_string(p.particle));
    const auto id = static_cast<std::size_t>(p.particle);
    if (id >= length_by_id_.size()) length_by_id_.resize(std::max(id + 1, 2 * length_by_id_.size()), 0);
    if (length_by_id_[id]++ == 0) ++tracks_;
    ++points_;
    const double q = std::isfinite(p.quality) ? std::clamp(p.quality, 0.0, 1.0) : 0.0;
    ++quality_bins_[std::min(kQualityBins - 1, static_cast<std::size_t>(q * kQualityBins))];
    if (p.quality < kWeakMedianQuality) ++weak_points_;
  }
}

nlohmann::json TrackTally::median_track_length() const {
  std::vector<double> lengths;
  lengths.reserve(tracks_);
  for (const auto n : length_by_id_)
    if (n > 0) lengths.push_back(static_cast<double>(n));
  return json_or_null(median(lengths));
}

double TrackTally::median_quality() const {
  // The middle ranks' bins (two for an even count), averaged at their centres.
  const auto value_at = [this](std::size_t rank) {
    std::size_t seen = 0;
    for (std::size_t b = 0; b < kQualityBins; ++b) {
      seen += static_cast<std::size_t>(quality_bins_[b]);
      if (seen > rank) return (static_cast<double>(b) + 0.5) / kQualityBins;
    }
    return 1.0;
  };
  if (points_ == 0) return std::nan("");
  return 0.5 * (value_at((points_ - 1) / 2) + value_at(points_ / 2));
}

nlohmann::json TrackTally::warnings() const {
  nlohmann::json warnings = nlohmann::json::array();
  if (points_ == 0) {
    warnings.push_back("no particle detected in any frame: check the radius range (`radius_px`, mm_per_px, "
                       "diameter_mm) and the polarity");
  } else if (2 * weak_points_ > points_) {
    // More than half the points below the threshold: the median is below it
    // (counted exactly; the histogram only gives the value printed).
    char text[320];
    std::snprintf(text, sizeof text,
                  "the detections look little like disks (median quality %.2f < %.2f): is this footage of "
                  "particles of this size? Check the radius range and the polarity, or let `ptv tune` choose",
                  median_quality(), kWeakMedianQuality);
    warnings.push_back(text);
  }
  return warnings;
}

}  // namespace ptv::pipeline::detail
