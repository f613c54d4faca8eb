#include "ptv/tracking/filter.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "ptv/core/error.hpp"

namespace ptv::tracking {

namespace {
bool canonical_less(const PixelTrackPoint& a, const PixelTrackPoint& b) {
  return std::tie(a.frame, a.particle) < std::tie(b.frame, b.particle);
}
}  // namespace

PixelTracks filter_min_length(const PixelTracks& tracks, std::int64_t min_points) {
  std::map<std::int64_t, std::int64_t> count;
  for (const PixelTrackPoint& p : tracks) ++count[p.particle];
  PixelTracks out;
  for (const PixelTrackPoint& p : tracks)
    if (count[p.particle] >= min_points) out.push_back(p);
  return out;
}

PixelTracks split_at_jumps(const PixelTracks& tracks, double max_accel_px_per_frame2) {
  require_positive(max_accel_px_per_frame2, "tracking::split_at_jumps: max_accel_px_per_frame2");
  // Row indices of each track, in frame order.
  std::map<std::int64_t, std::vector<std::size_t>> by_track;
  std::int64_t max_id = -1;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    by_track[tracks[i].particle].push_back(i);
    max_id = std::max(max_id, tracks[i].particle);
  }
  PixelTracks out = tracks;
  struct Split {
    std::int64_t frame, particle;
    std::vector<std::size_t> rows;  // rows (indices into out) that move to the new id
  };
  std::vector<Split> splits;
  for (auto& [id, rows] : by_track) {
    std::sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) { return tracks[a].frame < tracks[b].frame; });
    std::size_t piece_start = 0;  // a split restarts the acceleration check
    for (std::size_t k = 2; k < rows.size(); ++k) {
      if (k - piece_start < 2) continue;
      const PixelTrackPoint &a = tracks[rows[k - 2]], &b = tracks[rows[k - 1]], &c = tracks[rows[k]];
      const double fab = static_cast<double>(b.frame - a.frame), fbc = static_cast<double>(c.frame - b.frame);
      const double ax = (c.x - b.x) / fbc - (b.x - a.x) / fab, ay = (c.y - b.y) / fbc - (b.y - a.y) / fab;
      const double accel = std::hypot(ax, ay) / ((fab + fbc) / 2);
      if (accel > max_accel_px_per_frame2) {
        splits.push_back({c.frame, id, {rows.begin() + static_cast<std::ptrdiff_t>(k), rows.end()}});
        piece_start = k;
      }
    }
  }
  // Fresh ids in order of the split's frame; a later split of the same track
  // takes its rows from the earlier one, so apply in frame order.
  std::stable_sort(splits.begin(), splits.end(),
                   [](const Split& a, const Split& b) { return std::tie(a.frame, a.particle) < std::tie(b.frame, b.particle); });
  for (const Split& s : splits) {
    ++max_id;
    for (std::size_t i : s.rows) out[i].particle = max_id;
  }
  std::sort(out.begin(), out.end(), canonical_less);
  return out;
}

}  // namespace ptv::tracking
