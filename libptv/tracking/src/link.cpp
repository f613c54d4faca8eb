#include "ptv/tracking/link.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "assign.hpp"
#include "candidates.hpp"
#include "ptv/core/error.hpp"

namespace ptv::tracking {

namespace {

struct Track {
  std::int64_t id = 0;
  std::vector<PixelTrackPoint> rows;  // in frame order (TrackRows::streamed: the last two)
  int missed = 0;                     // input frames since the last match
  std::int64_t length = 1;            // points so far
};

detail::Point predicted_position(const Track& t, std::int64_t frame, bool predict) {
  const PixelTrackPoint& last = t.rows.back();
  if (!predict || t.rows.size() < 2) return {last.x, last.y};
  // Constant velocity from the last two points, in px per frame number, so a
  // source frame step > 1 or a gap closed by memory is handled.
  const PixelTrackPoint& prev = t.rows[t.rows.size() - 2];
  const double dt_prev = static_cast<double>(last.frame - prev.frame);
  const double dt_next = static_cast<double>(frame - last.frame);
  return {last.x + (last.x - prev.x) / dt_prev * dt_next, last.y + (last.y - prev.y) / dt_prev * dt_next};
}

void append_sorted_rows(std::vector<Track>& tracks, int min_track_length, PixelTracks& out) {
  std::size_t n = out.size();
  for (const Track& t : tracks) n += t.rows.size();
  out.reserve(n);
  for (Track& t : tracks)
    if (static_cast<int>(t.rows.size()) >= min_track_length) out.insert(out.end(), t.rows.begin(), t.rows.end());
  tracks.clear();
  std::sort(out.begin(), out.end(), [](const PixelTrackPoint& a, const PixelTrackPoint& b) {
    return std::tie(a.frame, a.particle) < std::tie(b.frame, b.particle);
  });
}

}  // namespace

struct Linker::State {
  LinkParams params;
  TrackRows keep = TrackRows::kept;
  std::vector<Track> active;    // can still be extended
  std::vector<Track> finished;  // ended, not drained yet (TrackRows::kept)
  std::vector<EndedTrack> ended;  // ended, not taken yet (TrackRows::streamed)
  std::int64_t next_id = 0;
  std::optional<std::int64_t> last_frame;

  void end(Track&& t) {
    if (keep == TrackRows::kept) finished.push_back(std::move(t));
    else ended.push_back({t.id, t.length});
  }
};

Linker::Linker(LinkParams params, TrackRows rows) : state_(std::make_unique<State>()) {
  params.validate("tracking::Linker");
  state_->params = params;
  state_->keep = rows;
}
Linker::~Linker() = default;
Linker::Linker(Linker&&) noexcept = default;
Linker& Linker::operator=(Linker&&) noexcept = default;

std::vector<PixelTrackPoint> Linker::add_frame(const FrameDetections& frame) {
  State& s = *state_;
  const LinkParams& p = s.params;
  const std::string where = "tracking::Linker: frame " + std::to_string(frame.frame);
  if (s.last_frame && frame.frame <= *s.last_frame)
    throw InputError(describe(where, "frames must arrive in increasing order (previous frame " +
                                         std::to_string(*s.last_frame) + ")"));
  std::vector<detail::Point> detections;
  detections.reserve(frame.detections.size());
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {
    const Detection& d = frame.detections[i];
    if (!std::isfinite(d.x) || !std::isfinite(d.y))
      throw InputError(describe(where, "detection " + std::to_string(i) + " has a non-finite position (" +
                                           std::to_string(d.x) + ", " + std::to_string(d.y) + ")"));
    detections.push_back({d.x, d.y});
  }
  s.last_frame = frame.frame;

  std::vector<detail::Point> predicted;
  predicted.reserve(s.active.size());
  for (const Track& t : s.active) predicted.push_back(predicted_position(t, frame.frame, p.predict));
  const double radius = p.search_radius_px;
  auto candidates = p.candidate_search == LinkParams::CandidateSearch::grid
                        ? detail::grid_candidates(predicted, detections, radius)
                        : detail::brute_force_candidates(predicted, detections, radius);
  const std::vector<int> track_to =
      detail::assign(std::move(candidates), static_cast<int>(s.active.size()), static_cast<int>(detections.size()),
                     radius * radius, p.max_subnet_tracks);

  std::vector<PixelTrackPoint> rows(frame.detections.size());
  std::vector<bool> claimed(frame.detections.size(), false);
  auto row_of = [&](std::size_t i, std::int64_t id) {
    const Detection& d = frame.detections[i];
    return PixelTrackPoint{frame.frame, id, d.x, d.y, d.r, d.quality};
  };
  std::vector<Track> still_active;
  still_active.reserve(s.active.size() + detections.size());
  for (std::size_t k = 0; k < s.active.size(); ++k) {
    Track& t = s.active[k];
    const int d = track_to[k];
    if (d >= 0) {
      const auto i = static_cast<std::size_t>(d);
      rows[i] = row_of(i, t.id);
      claimed[i] = true;
      // Streamed: prediction needs only the last two rows.
      if (s.keep == TrackRows::streamed && t.rows.size() == 2) t.rows.erase(t.rows.begin());
      t.rows.push_back(rows[i]);
      ++t.length;
      t.missed = 0;
      still_active.push_back(std::move(t));
    } else if (++t.missed > p.memory) {
      s.end(std::move(t));
    } else {
      still_active.push_back(std::move(t));
    }
  }
  // Unclaimed detections start new tracks, ids in detection order.
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {
    if (claimed[i]) continue;
    rows[i] = row_of(i, s.next_id++);
    still_active.push_back(Track{rows[i].particle, {rows[i]}, 0, 1});
  }
  s.active = std::move(still_active);
  return rows;
}

PixelTracks Linker::drain_finished() {
  PixelTracks out;
  append_sorted_rows(state_->finished, state_->params.min_track_length, out);
  return out;
}

PixelTracks Linker::finish() {
  State& s = *state_;
  for (Track& t : s.active) s.end(std::move(t));
  s.active.clear();
  s.last_frame.reset();
  return drain_finished();
}

void Linker::set_search_radius_px(double px) {
  if (state_->next_id > 0) throw std::logic_error("tracking::Linker: the search radius is set before the first track");
  LinkParams p = state_->params;
  p.search_radius_px = px;
  p.validate("tracking::Linker");
  state_->params = p;
}

double bead_search_radius_px(double bead_radius_px) {
  const double floor = LinkParams{}.search_radius_px;
  return std::isfinite(bead_radius_px) && bead_radius_px > 0 ? std::max(floor, 0.3 * 2 * bead_radius_px) : floor;
}

std::vector<Detection> Linker::expected_positions(std::int64_t frame) const {
  const State& s = *state_;
  std::vector<Detection> out;
  out.reserve(s.active.size());
  for (const Track& t : s.active) {
    const detail::Point q = predicted_position(t, frame, s.params.predict);
    out.push_back({q.x, q.y, t.rows.back().r, t.rows.back().quality});
  }
  return out;
}

std::vector<EndedTrack> Linker::take_ended() { return std::exchange(state_->ended, {}); }

std::size_t Linker::rows_held() const {
  std::size_t n = 0;
  for (const Track& t : state_->active) n += t.rows.size();
  for (const Track& t : state_->finished) n += t.rows.size();
  return n;
}

std::int64_t Linker::tracks_started() const { return state_->next_id; }
double Linker::search_radius_px() const { return state_->params.search_radius_px; }
std::size_t Linker::active_tracks() const { return state_->active.size(); }

PixelTracks link(const std::vector<FrameDetections>& frames, const LinkParams& params) {
  Linker linker(params);
  for (const FrameDetections& f : frames) linker.add_frame(f);
  return linker.finish();
}

}  // namespace ptv::tracking
