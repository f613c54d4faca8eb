#include "ptv/synth/score.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "ptv/core/error.hpp"

namespace ptv::synth {
namespace {

struct Margin {
  double border, width, height;
  bool inside(double x, double y) const {
    return x >= border && x <= width - 1 - border && y >= border && y <= height - 1 - border;
  }
};

struct Point {
  double x, y;
};

/// Result of matching one frame: for each found point, the index of the
/// matched true point or -1, and whether the found point is scored.
struct FrameMatch {
  std::vector<long> true_of_found;
  std::vector<bool> found_scored;
  std::vector<bool> true_scored;
};

/// Greedy one-to-one assignment in increasing distance over all pairs closer
/// than the true radius (half a diameter).
FrameMatch match_frame(const std::vector<Point>& found, const std::vector<const PixelTrackPoint*>& truth,
                       const Margin& m) {
  struct Pair {
    double d2;
    std::size_t f, t;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < truth.size(); ++t)
    for (std::size_t f = 0; f < found.size(); ++f) {
      const double dx = found[f].x - truth[t]->x, dy = found[f].y - truth[t]->y;
      const double d2 = dx * dx + dy * dy;
      if (d2 <= truth[t]->r * truth[t]->r) pairs.push_back({d2, f, t});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d2 != b.d2 ? a.d2 < b.d2 : (a.t != b.t ? a.t < b.t : a.f < b.f);
  });
  FrameMatch r;
  r.true_of_found.assign(found.size(), -1);
  std::vector<bool> true_taken(truth.size(), false);
  for (const auto& p : pairs) {
    if (r.true_of_found[p.f] >= 0 || true_taken[p.t]) continue;
    r.true_of_found[p.f] = static_cast<long>(p.t);
    true_taken[p.t] = true;
  }
  r.true_scored.resize(truth.size());
  for (std::size_t t = 0; t < truth.size(); ++t) r.true_scored[t] = m.inside(truth[t]->x, truth[t]->y);
  r.found_scored.resize(found.size());
  for (std::size_t f = 0; f < found.size(); ++f) {
    const long t = r.true_of_found[f];
    r.found_scored[f] = t >= 0 ? bool(r.true_scored[t]) : m.inside(found[f].x, found[f].y);
  }
  return r;
}

std::map<std::int64_t, std::vector<const PixelTrackPoint*>> truth_by_frame(const PixelTracks& truth) {
  std::map<std::int64_t, std::vector<const PixelTrackPoint*>> out;
  for (const auto& p : truth) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(p.r > 0))
      throw InputError(describe("truth tracks", "frame " + std::to_string(p.frame) + " particle " +
                                                    std::to_string(p.particle) + " needs finite x, y and r > 0"));
    out[p.frame].push_back(&p);
  }
  return out;
}

Margin make_margin(int width, int height, double border_px) {
  if (width <= 0 || height <= 0)
    throw ConfigError(describe("score: frame size", std::to_string(width) + " x " + std::to_string(height)));
  require_non_negative(border_px, "score: border_px");
  return {border_px, static_cast<double>(width), static_cast<double>(height)};
}

}  // namespace

DetectionScore score_detections(const std::vector<FrameDetections>& found, const PixelTracks& truth, int width,
                                int height, double border_px) {
  const Margin m = make_margin(width, height, border_px);
  const auto truth_frames = truth_by_frame(truth);
  std::map<std::int64_t, const FrameDetections*> found_frames;
  for (const auto& fd : found)
    if (!found_frames.emplace(fd.frame, &fd).second)
      throw InputError(describe("detections", "frame " + std::to_string(fd.frame) + " listed twice"));
  std::set<std::int64_t> frames;
  for (const auto& [f, v] : truth_frames) frames.insert(f);
  for (const auto& [f, v] : found_frames) frames.insert(f);

  DetectionScore s;
  double sum_sq = 0, sum_dx = 0, sum_dy = 0;
  for (std::int64_t f : frames) {
    static const std::vector<const PixelTrackPoint*> no_truth;
    auto it = truth_frames.find(f);
    const auto& tr = it == truth_frames.end() ? no_truth : it->second;
    std::vector<Point> pts;
    if (auto jt = found_frames.find(f); jt != found_frames.end())
      for (const auto& d : jt->second->detections) pts.push_back({d.x, d.y});
    const auto r = match_frame(pts, tr, m);
    for (bool b : r.true_scored) s.n_true += b;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (!r.found_scored[k]) continue;
      ++s.n_found;
      const long t = r.true_of_found[k];
      if (t < 0) continue;
      ++s.n_matched;
      const double e = std::hypot(pts[k].x - tr[t]->x, pts[k].y - tr[t]->y);
      sum_sq += e * e;
      sum_dx += pts[k].x - tr[t]->x;
      sum_dy += pts[k].y - tr[t]->y;
      s.max_error_px = std::max(s.max_error_px, e);
    }
  }
  if (s.n_true > 0) s.recall = static_cast<double>(s.n_matched) / s.n_true;
  if (s.n_found > 0) s.precision = static_cast<double>(s.n_matched) / s.n_found;
  if (s.n_matched > 0) {
    s.rmse_px = std::sqrt(sum_sq / s.n_matched);
    s.bias_x_px = sum_dx / s.n_matched;
    s.bias_y_px = sum_dy / s.n_matched;
  }
  return s;
}

LinkScore score_links(const PixelTracks& found, const PixelTracks& truth, int width, int height, double border_px) {
  const Margin m = make_margin(width, height, border_px);
  const auto truth_frames = truth_by_frame(truth);
  std::map<std::int64_t, std::vector<const PixelTrackPoint*>> found_frames;
  for (const auto& p : found) found_frames[p.frame].push_back(&p);

  // Per found point: the true particle it matches (or -1) and whether it is scored.
  struct Status {
    std::int64_t true_particle = -1;
    bool scored = false;
  };
  std::map<const PixelTrackPoint*, Status> status;
  // (true particle, frame) -> found track id of the point matched to it, for scored true points.
  std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> track_of_true;
  std::set<std::pair<std::int64_t, std::int64_t>> scored_true;
  std::set<std::int64_t> frames;
  for (const auto& [f, v] : truth_frames) frames.insert(f);
  for (const auto& [f, v] : found_frames) frames.insert(f);
  for (std::int64_t f : frames) {
    static const std::vector<const PixelTrackPoint*> none;
    auto it = truth_frames.find(f);
    const auto& tr = it == truth_frames.end() ? none : it->second;
    auto jt = found_frames.find(f);
    const auto& fo = jt == found_frames.end() ? none : jt->second;
    std::vector<Point> pts;
    std::set<std::int64_t> ids;
    for (const auto* p : fo) {
      if (!ids.insert(p->particle).second)
        throw InputError(describe("found tracks", "track " + std::to_string(p->particle) + " has two points in frame " +
                                                      std::to_string(f)));
      pts.push_back({p->x, p->y});
    }
    const auto r = match_frame(pts, tr, m);
    for (std::size_t t = 0; t < tr.size(); ++t)
      if (r.true_scored[t]) scored_true.insert({tr[t]->particle, f});
    for (std::size_t k = 0; k < fo.size(); ++k) {
      Status st;
      st.scored = r.found_scored[k];
      if (r.true_of_found[k] >= 0) {
        st.true_particle = tr[r.true_of_found[k]]->particle;
        track_of_true[{st.true_particle, f}] = fo[k]->particle;
      }
      status[fo[k]] = st;
    }
  }

  LinkScore s;
  // True links: p in f and p in f + 1, both scored.
  for (const auto& key : scored_true) {
    const auto next = std::make_pair(key.first, key.second + 1);
    if (!scored_true.count(next)) continue;
    ++s.true_links;
    auto a = track_of_true.find(key), b = track_of_true.find(next);
    // Same found track in consecutive frames: consecutive points, since a track has one point per frame.
    if (a != track_of_true.end() && b != track_of_true.end() && a->second == b->second) ++s.reproduced;
  }
  // Found links: consecutive points of each found track.
  std::map<std::int64_t, std::vector<const PixelTrackPoint*>> tracks;
  for (const auto& p : found) tracks[p.particle].push_back(&p);
  for (auto& [id, pts] : tracks) {
    std::sort(pts.begin(), pts.end(), [](auto* a, auto* b) { return a->frame < b->frame; });
    for (std::size_t k = 1; k < pts.size(); ++k) {
      const Status &a = status[pts[k - 1]], &b = status[pts[k]];
      if (!a.scored || !b.scored) continue;
      const bool same = a.true_particle >= 0 && a.true_particle == b.true_particle;
      if (!same) ++s.wrong_links;
      if (a.true_particle >= 0 && b.true_particle >= 0 && a.true_particle != b.true_particle) ++s.identity_switches;
    }
  }
  if (s.true_links > 0) s.fraction_reproduced = static_cast<double>(s.reproduced) / s.true_links;
  return s;
}

}  // namespace ptv::synth
