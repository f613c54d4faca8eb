#include "ptv/analysis/msd.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>

#include "ptv/analysis/accumulate.hpp"
#include "ptv/core/error.hpp"

namespace ptv::analysis {

std::vector<TrackPosition> track_positions(const Trajectories& t) {
  std::vector<TrackPosition> out;
  out.reserve(t.points.size());
  for (const auto& p : t.points) out.push_back({p.frame, p.id, p.x_mm, p.y_mm});
  return out;
}

std::vector<TrackPosition> track_positions(const PixelTracks& t) {
  std::vector<TrackPosition> out;
  out.reserve(t.size());
  for (const auto& p : t) out.push_back({p.frame, p.particle, p.x, p.y});
  return out;
}

void MsdOptions::validate(const std::string& where) const {
  if (max_lag_frames < 1)
    throw ConfigError(describe(where + ": max_lag_frames", "must be >= 1 (" + std::to_string(max_lag_frames) + ")"));
  require_positive(frame_interval_s, where + ": frame_interval_s");
  require_positive(length_scale, where + ": length_scale");
}

namespace {

// Sorted by (id, frame); InputError for a duplicate (frame, id) or a non-finite position.
void sort_by_track(std::vector<TrackPosition>& p, const std::string& where) {
  for (const auto& q : p)
    if (!std::isfinite(q.x) || !std::isfinite(q.y))
      throw InputError(describe(where, "non-finite position of track " + std::to_string(q.id) + " at frame " +
                                           std::to_string(q.frame)));
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return std::tie(a.id, a.frame) < std::tie(b.id, b.frame); });
  for (std::size_t k = 1; k < p.size(); ++k)
    if (p[k].id == p[k - 1].id && p[k].frame == p[k - 1].frame)
      throw InputError(describe(where, "track " + std::to_string(p[k].id) + " has two positions at frame " +
                                           std::to_string(p[k].frame)));
}

// Running means of dx, dy, dx^2, dy^2 at one lag.
struct LagAccumulator {
  Welford dx, dy, dx2, dy2;
  void add(double ddx, double ddy) { dx.add(ddx), dy.add(ddy), dx2.add(ddx * ddx), dy2.add(ddy * ddy); }
  LagMoments moments(std::int64_t lag, double frame_interval_s) const {
    return {lag, static_cast<double>(lag) * frame_interval_s, dx.count(), *dx.mean(), *dy.mean(), *dx2.mean(),
            *dy2.mean()};
  }
};

// One track's positions [begin, end), sorted by frame: every lag that has a pair.
TrackMsd one_track(const TrackPosition* begin, const TrackPosition* end, const MsdOptions& o) {
  TrackMsd out{begin->id, {}};
  const std::int64_t span = (end - 1)->frame - begin->frame;
  const std::int64_t max_lag = std::min(o.max_lag_frames, span);
  const double k = o.length_scale;
  for (std::int64_t lag = 1; lag <= max_lag; ++lag) {
    LagAccumulator acc;
    const TrackPosition* j = begin;
    for (const TrackPosition* i = begin; i != end; ++i) {
      const std::int64_t target = i->frame + lag;
      while (j != end && j->frame < target) ++j;
      if (j == end) break;
      if (j->frame == target) acc.add(k * (j->x - i->x), k * (j->y - i->y));
    }
    if (acc.dx.count() > 0) out.lags.push_back(acc.moments(lag, o.frame_interval_s));
  }
  return out;
}

// Neumaier's compensated sum, for the cumulative drift over long sequences.
struct CompensatedSum {
  double sum = 0, carry = 0;
  void add(double v) {
    const double t = sum + v;
    carry += std::abs(sum) >= std::abs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
  }
  double value() const { return sum + carry; }
};

}  // namespace

std::vector<TrackMsd> individual_msd(std::vector<TrackPosition> positions, const MsdOptions& o,
                                     const std::string& where) {
  o.validate(where);
  sort_by_track(positions, where);
  std::vector<TrackMsd> out;
  for (std::size_t b = 0; b < positions.size();) {
    std::size_t e = b;
    while (e < positions.size() && positions[e].id == positions[b].id) ++e;
    out.push_back(one_track(positions.data() + b, positions.data() + e, o));
    b = e;
  }
  return out;
}

std::vector<EnsembleLag> ensemble_msd(const std::vector<TrackMsd>& tracks) {
  // Per lag: the tracks' moments, pooled with weights n_pairs.
  std::map<std::int64_t, std::vector<const LagMoments*>> by_lag;
  for (const auto& t : tracks)
    for (const auto& m : t.lags) by_lag[m.lag_frames].push_back(&m);
  std::vector<EnsembleLag> out;
  for (const auto& [lag, members] : by_lag) {
    EnsembleLag e;
    e.moments.lag_frames = lag;
    e.moments.lag_s = members.front()->lag_s;
    e.n_tracks = static_cast<std::int64_t>(members.size());
    std::vector<double> sums, counts;
    auto& p = e.moments;
    for (const LagMoments* m : members) {
      p.n_pairs += m->n_pairs;
      // Weighted running means: stable, and never a sum of squares minus a square.
      const double w = static_cast<double>(m->n_pairs) / static_cast<double>(p.n_pairs);
      p.mean_dx += w * (m->mean_dx - p.mean_dx);
      p.mean_dy += w * (m->mean_dy - p.mean_dy);
      p.mean_dx2 += w * (m->mean_dx2 - p.mean_dx2);
      p.mean_dy2 += w * (m->mean_dy2 - p.mean_dy2);
      sums.push_back(static_cast<double>(m->n_pairs) * m->msd());
      counts.push_back(static_cast<double>(m->n_pairs));
    }
    e.msd_stderr = block_standard_error(sums, counts);
    out.push_back(e);
  }
  return out;
}

std::vector<DriftRow> compute_drift(std::vector<TrackPosition> positions, int smoothing, const std::string& where) {
  if (smoothing < 0) throw ConfigError(describe(where + ": smoothing", "must be >= 0 (" + std::to_string(smoothing) + ")"));
  sort_by_track(positions, where);
  // Mean displacement from frame f - 1 to f over the tracks present in both.
  std::map<std::int64_t, std::pair<Welford, Welford>> steps;
  for (std::size_t k = 1; k < positions.size(); ++k) {
    const auto &a = positions[k - 1], &b = positions[k];
    if (a.id != b.id || b.frame != a.frame + 1) continue;
    auto& s = steps[b.frame];
    s.first.add(b.x - a.x), s.second.add(b.y - a.y);
  }
  std::vector<DriftRow> out;
  std::vector<std::pair<double, double>> increments;
  CompensatedSum cx, cy;
  for (const auto& [frame, s] : steps) {
    increments.emplace_back(*s.first.mean(), *s.second.mean());
    double ix = increments.back().first, iy = increments.back().second;
    if (smoothing > 1) {  // trackpy's rolling mean over the last `smoothing` rows (fewer at the start)
      Welford mx, my;
      const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(smoothing), increments.size());
      for (std::size_t q = increments.size() - n; q < increments.size(); ++q) mx.add(increments[q].first), my.add(increments[q].second);
      ix = *mx.mean(), iy = *my.mean();
    }
    cx.add(ix), cy.add(iy);
    out.push_back({frame, cx.value(), cy.value(), s.first.count()});
  }
  return out;
}

std::vector<TrackPosition> subtract_drift(std::vector<TrackPosition> positions, const std::vector<DriftRow>& drift) {
  for (auto& p : positions) {
    // The last row at or before this frame (drift is sorted by frame).
    auto it = std::upper_bound(drift.begin(), drift.end(), p.frame,
                               [](std::int64_t f, const DriftRow& r) { return f < r.frame; });
    if (it == drift.begin()) continue;
    --it;
    p.x -= it->x, p.y -= it->y;
  }
  return positions;
}

}  // namespace ptv::analysis
