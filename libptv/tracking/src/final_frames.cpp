#include "ptv/tracking/final_frames.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ptv::tracking {

FinalFrames::FinalFrames(int min_track_length) : min_track_length_(min_track_length) {
  if (min_track_length < 1)
    throw std::logic_error("tracking::FinalFrames: min_track_length must be >= 1, got " + std::to_string(min_track_length));
}

std::int64_t FinalFrames::frames_waiting_bound(int min_track_length, int memory) {
  return static_cast<std::int64_t>(min_track_length - 1) * (memory + 1);
}

void FinalFrames::add(std::int64_t frame, std::vector<PixelTrackPoint> rows, const std::vector<EndedTrack>& ended) {
  if (!waiting_.empty() && frame <= waiting_.back().frame)
    throw std::logic_error("tracking::FinalFrames: frame " + std::to_string(frame) + " after frame " +
                           std::to_string(waiting_.back().frame));
  std::sort(rows.begin(), rows.end(),
            [](const PixelTrackPoint& a, const PixelTrackPoint& b) { return a.particle < b.particle; });
  const std::int64_t sequence = next_sequence_++;
  if (waiting_.empty()) first_sequence_ = sequence;
  Frame& f = waiting_.emplace_back();
  f.frame = frame;
  f.keep.assign(rows.size(), 1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::int64_t id = rows[i].particle;
    if (rows[i].frame != frame)
      throw std::logic_error("tracking::FinalFrames: a row of frame " + std::to_string(rows[i].frame) +
                             " given as frame " + std::to_string(frame));
    if (kept_active_.count(id)) continue;  // final already
    auto it = undecided_.find(id);
    if (it == undecided_.end()) {  // a new track
      if (min_track_length_ <= 1) {
        kept_active_.insert(id);
        continue;
      }
      it = undecided_.emplace(id, Undecided{}).first;
    }
    Undecided& u = it->second;
    if (++u.length >= min_track_length_) {
      // Long enough: the track's earlier rows, and this one, are final.
      for (const auto& [s, row] : u.rows) --at(s).undecided;
      undecided_.erase(it);
      kept_active_.insert(id);
      continue;
    }
    u.rows.emplace_back(sequence, i);
    ++f.undecided;
  }
  rows_waiting_ += rows.size();
  f.rows = std::move(rows);
  end(ended);
  release();
  max_frames_waiting_ = std::max(max_frames_waiting_, waiting_.size());
  max_rows_waiting_ = std::max(max_rows_waiting_, rows_waiting_);
}

void FinalFrames::end(const std::vector<EndedTrack>& ended) {
  for (const EndedTrack& e : ended) {
    if (kept_active_.erase(e.id)) continue;
    const auto it = undecided_.find(e.id);
    if (it == undecided_.end())
      throw std::logic_error("tracking::FinalFrames: ended track " + std::to_string(e.id) + " was never given");
    if (it->second.length != e.length)
      throw std::logic_error("tracking::FinalFrames: track " + std::to_string(e.id) + " ended with " +
                             std::to_string(e.length) + " points but " + std::to_string(it->second.length) +
                             " were given");
    // Ended shorter than min_track_length: dropped.
    for (const auto& [s, row] : it->second.rows) {
      Frame& f = at(s);
      f.keep[row] = 0;
      --f.undecided;
    }
    undecided_.erase(it);
  }
}

void FinalFrames::release() {
  while (!waiting_.empty() && waiting_.front().undecided == 0) {
    Frame& f = waiting_.front();
    rows_waiting_ -= f.rows.size();
    PixelTracks kept;
    kept.reserve(f.rows.size());
    for (std::size_t i = 0; i < f.rows.size(); ++i)
      if (f.keep[i]) kept.push_back(f.rows[i]);
    if (!kept.empty()) final_.push_back(std::move(kept));
    waiting_.pop_front();
    ++first_sequence_;
  }
}

void FinalFrames::finish(const std::vector<EndedTrack>& ended) {
  end(ended);
  if (!undecided_.empty())
    throw std::logic_error("tracking::FinalFrames: track " + std::to_string(undecided_.begin()->first) +
                           " neither reached min_track_length nor ended");
  release();
}

std::vector<PixelTracks> FinalFrames::take_final() { return std::exchange(final_, {}); }

}  // namespace ptv::tracking
