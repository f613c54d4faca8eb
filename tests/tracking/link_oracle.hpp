#pragma once
// Independent link-by-link scoring: links detections made by
// make_noisy_detections (which remember the true particle of each detection)
// and compares every link with the true ids. Used by the accuracy tests as a
// second oracle beside synth::score_links.
#include <map>
#include <vector>

#include "noisy_detections.hpp"
#include "ptv/tracking/link.hpp"

namespace ptv::test {

inline constexpr int kWidth = 832, kHeight = 880;  // the paper's camera frame, px
inline constexpr double kBorder = 15.0;            // px, the scoring margin (docs/synth.md, "Scoring rules")

struct OracleScore {
  std::size_t true_links = 0;         // truth p in consecutive frames, both detected, both inside the border
  std::size_t reproduced = 0;         // ... joined by one found track
  std::size_t gaps = 0;               // truth p detected in f and f+2, dropped in f+1 (inside the border)
  std::size_t gaps_closed = 0;        // ... f and f+2 joined by one found track
  std::size_t found_links = 0;        // consecutive points of found tracks
  std::size_t wrong_links = 0;        // ... not joining two detections of the same true particle
  std::size_t identity_switches = 0;  // ... joining detections of two different true particles
  double fraction() const { return true_links ? static_cast<double>(reproduced) / static_cast<double>(true_links) : 0; }
};

inline bool inside(double x, double y, int width, int height) {
  return x >= kBorder && x <= width - 1 - kBorder && y >= kBorder && y <= height - 1 - kBorder;
}

inline OracleScore link_and_score(const PixelTracks& truth, const NoisyDetections& det, const tracking::LinkParams& params,
                                  int width = kWidth, int height = kHeight) {
  auto inside = [&](double x, double y) { return test::inside(x, y, width, height); };
  tracking::Linker linker(params);
  // found[k][i]: track id given to detection i of frame k.
  std::vector<std::vector<std::int64_t>> found;
  for (const FrameDetections& f : det.frames) {
    std::vector<std::int64_t> ids;
    for (const PixelTrackPoint& r : linker.add_frame(f)) ids.push_back(r.particle);
    found.push_back(ids);
  }
  // truth id -> found id, per frame index; and each found track's (frame index, truth id) in order.
  std::vector<std::map<std::int64_t, std::int64_t>> found_of(det.frames.size());
  std::map<std::int64_t, std::vector<std::pair<std::size_t, std::int64_t>>> track_points;
  for (std::size_t k = 0; k < det.frames.size(); ++k)
    for (std::size_t i = 0; i < found[k].size(); ++i) {
      if (det.truth_id[k][i] >= 0) found_of[k][det.truth_id[k][i]] = found[k][i];
      track_points[found[k][i]].push_back({k, det.truth_id[k][i]});
    }
  std::map<std::int64_t, std::size_t> frame_index;
  for (std::size_t k = 0; k < det.frames.size(); ++k) frame_index[det.frames[k].frame] = k;
  // Truth positions per (frame index, id), to apply the border.
  std::vector<std::map<std::int64_t, std::pair<double, double>>> true_pos(det.frames.size());
  for (const PixelTrackPoint& p : truth) true_pos[frame_index.at(p.frame)][p.particle] = {p.x, p.y};

  OracleScore s;
  for (std::size_t k = 0; k + 1 < det.frames.size(); ++k)
    for (const auto& [id, xy] : true_pos[k]) {
      if (!inside(xy.first, xy.second)) continue;
      auto next = true_pos[k + 1].find(id);
      if (next == true_pos[k + 1].end() || !inside(next->second.first, next->second.second)) continue;
      auto a = found_of[k].find(id), b = found_of[k + 1].find(id);
      if (a != found_of[k].end() && b != found_of[k + 1].end()) {
        ++s.true_links;
        if (a->second == b->second) ++s.reproduced;
      } else if (a != found_of[k].end() && k + 2 < det.frames.size()) {
        auto c = found_of[k + 2].find(id);
        auto c_pos = true_pos[k + 2].find(id);
        if (c != found_of[k + 2].end() && inside(c_pos->second.first, c_pos->second.second)) {
          ++s.gaps;
          if (c->second == a->second) ++s.gaps_closed;
        }
      }
    }
  for (const auto& [id, pts] : track_points)
    for (std::size_t j = 1; j < pts.size(); ++j) {
      ++s.found_links;
      const std::int64_t t0 = pts[j - 1].second, t1 = pts[j].second;
      if (t0 < 0 || t1 < 0 || t0 != t1) ++s.wrong_links;
      if (t0 >= 0 && t1 >= 0 && t0 != t1) ++s.identity_switches;
    }
  return s;
}

}  // namespace ptv::test
