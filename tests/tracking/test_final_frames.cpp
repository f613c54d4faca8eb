// tracking::FinalFrames with a streamed Linker gives, frame by frame, exactly
// the table a Linker that keeps its rows returns from finish(); and what it
// holds stays within the bound said in final_frames.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "noisy_detections.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/tracking/final_frames.hpp"
#include "ptv/tracking/link.hpp"

using namespace ptv;
using namespace ptv::tracking;

namespace {

FrameDetections frame_of(std::int64_t f, std::vector<double> xs) {
  FrameDetections fd;
  fd.frame = f;
  for (double x : xs) fd.detections.push_back({x, 0.0, 5.0, 0.9});
  return fd;
}

struct Streamed {
  std::vector<PixelTracks> frames;  // as released
  std::size_t max_frames_waiting = 0, max_rows_waiting = 0;
  std::size_t max_linker_rows = 0, max_active = 0;
};

Streamed stream(const std::vector<FrameDetections>& input, const LinkParams& p) {
  Linker linker(p, TrackRows::streamed);
  FinalFrames final_frames(p.min_track_length);
  Streamed s;
  for (const auto& f : input) {
    auto rows = linker.add_frame(f);
    s.max_linker_rows = std::max(s.max_linker_rows, linker.rows_held());
    s.max_active = std::max(s.max_active, linker.active_tracks());
    final_frames.add(f.frame, std::move(rows), linker.take_ended());
    for (auto& fr : final_frames.take_final()) s.frames.push_back(std::move(fr));
  }
  EXPECT_TRUE(linker.finish().empty());
  EXPECT_TRUE(linker.drain_finished().empty());
  final_frames.finish(linker.take_ended());
  for (auto& fr : final_frames.take_final()) s.frames.push_back(std::move(fr));
  EXPECT_EQ(final_frames.frames_waiting(), 0u);
  EXPECT_EQ(final_frames.rows_waiting(), 0u);
  s.max_frames_waiting = final_frames.max_frames_waiting();
  s.max_rows_waiting = final_frames.max_rows_waiting();
  return s;
}

}  // namespace

// A flowing packing with 10 % of the detections dropped (gaps the memory
// closes, or that end tracks) and false detections (short tracks that
// min_track_length drops): the streamed frames, joined, are the kept linker's
// table, row for row, for each memory and minimum length.
TEST(FinalFrames, StreamedFramesJoinedAreTheKeptLinkersTable) {
  const auto truth = synth::flow_tracks(320, 320, 8.0, 0.7, 60, 3.0, 11);
  const auto noisy = test::make_noisy_detections(truth, 0.2, 0.10, 5, 320, 320, 3);
  std::size_t max_detections = 0;
  for (const auto& f : noisy.frames) max_detections = std::max(max_detections, f.detections.size());
  for (int memory : {0, 2}) {
    for (int min_length : {1, 2, 5, 20}) {
      SCOPED_TRACE("memory " + std::to_string(memory) + ", min_track_length " + std::to_string(min_length));
      LinkParams p;
      p.search_radius_px = 6;
      p.memory = memory;
      p.min_track_length = min_length;
      const PixelTracks kept = link(noisy.frames, p);
      ASSERT_FALSE(kept.empty());
      const auto s = stream(noisy.frames, p);
      PixelTracks joined;
      for (std::size_t k = 0; k < s.frames.size(); ++k) {
        ASSERT_FALSE(s.frames[k].empty()) << "released frames hold rows";
        if (k > 0) EXPECT_LT(s.frames[k - 1].front().frame, s.frames[k].front().frame);
        for (const auto& r : s.frames[k]) EXPECT_EQ(r.frame, s.frames[k].front().frame);
        joined.insert(joined.end(), s.frames[k].begin(), s.frames[k].end());
      }
      EXPECT_TRUE(joined == kept) << joined.size() << " streamed rows, " << kept.size() << " kept";
      // The bounds of final_frames.hpp and link.hpp.
      const auto bound = FinalFrames::frames_waiting_bound(min_length, memory);
      EXPECT_LE(static_cast<std::int64_t>(s.max_frames_waiting), bound);
      EXPECT_LE(s.max_rows_waiting, static_cast<std::size_t>(bound) * max_detections);
      if (min_length == 1) EXPECT_EQ(s.max_frames_waiting, 0u);
      EXPECT_LE(s.max_linker_rows, 2 * s.max_active);
    }
  }
}

// One particle seen every other frame (memory 1 closes each gap) and a false
// detection that lives one frame: with min_track_length 3 frame 0 waits until
// the particle's third point, in frame 4 ((3 - 1) * (1 + 1) = 4 frames
// waiting, the bound, reached), and the false detection's row is dropped.
TEST(FinalFrames, FramesWaitForTheirTracksDecisionAndNoLonger) {
  LinkParams p;
  p.search_radius_px = 3;
  p.predict = false;
  p.memory = 1;
  p.min_track_length = 3;
  Linker linker(p, TrackRows::streamed);
  FinalFrames ff(p.min_track_length);
  const std::vector<FrameDetections> input = {frame_of(0, {10, 50}), frame_of(1, {}), frame_of(2, {11}),
                                              frame_of(3, {}), frame_of(4, {12}), frame_of(5, {13})};
  std::vector<std::size_t> released;  // frames released after each add
  std::vector<PixelTracks> out;
  for (const auto& f : input) {
    ff.add(f.frame, linker.add_frame(f), linker.take_ended());
    auto fr = ff.take_final();
    released.push_back(fr.size());
    for (auto& x : fr) out.push_back(std::move(x));
  }
  // Frames 0..3 wait for track 0 (length 1 after frame 0, 2 after frame 2);
  // its third point (frame 4) releases 0, 2 and 4 (1 and 3 have no row, so
  // are not given); frame 5 is final at once.
  EXPECT_EQ(released, (std::vector<std::size_t>{0, 0, 0, 0, 3, 1}));
  EXPECT_EQ(ff.max_frames_waiting(), 4u);
  EXPECT_EQ(FinalFrames::frames_waiting_bound(3, 1), 4);
  ASSERT_EQ(out.size(), 4u);
  ASSERT_EQ(out[0].size(), 1u);  // the false detection at x = 50 (track 1, ended in frame 2) dropped
  EXPECT_EQ(out[0][0].particle, 0);
  EXPECT_EQ(out[0][0].x, 10);
  EXPECT_EQ(out[1][0].frame, 2);
  EXPECT_EQ(out[2][0].frame, 4);
  EXPECT_EQ(out[3][0].frame, 5);
  linker.finish();
  ff.finish(linker.take_ended());
  EXPECT_TRUE(ff.take_final().empty());
}

TEST(FinalFrames, StreamedLinkerReportsEveryEndedTrackWithItsLength) {
  LinkParams p;
  p.search_radius_px = 3;
  p.memory = 0;
  Linker linker(p, TrackRows::streamed);
  linker.add_frame(frame_of(0, {10, 50}));
  linker.add_frame(frame_of(1, {11}));  // track 1 (x = 50) missed: ends
  auto ended = linker.take_ended();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].id, 1);
  EXPECT_EQ(ended[0].length, 1);
  for (int f = 2; f < 10; ++f) linker.add_frame(frame_of(f, {10.0 + f}));
  EXPECT_EQ(linker.rows_held(), 2u);  // the last two rows of track 0, not its ten
  EXPECT_TRUE(linker.finish().empty());
  ended = linker.take_ended();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].id, 0);
  EXPECT_EQ(ended[0].length, 10);
  EXPECT_TRUE(linker.take_ended().empty());
}

TEST(FinalFrames, MisuseIsALogicError) {
  FinalFrames ff(2);
  PixelTracks rows = {{0, 0, 1, 1, 1, 1}};
  ff.add(0, rows, {});
  EXPECT_THROW(ff.add(0, {}, {}), std::logic_error);               // frame not increasing
  EXPECT_THROW(ff.add(1, {}, {{7, 1}}), std::logic_error);         // ended track never given
  EXPECT_THROW(ff.add(2, {}, {{0, 3}}), std::logic_error);         // length disagrees (1 given)
  FinalFrames open(3);
  open.add(0, rows, {});
  EXPECT_THROW(open.finish({}), std::logic_error);  // track 0 left undecided
  EXPECT_THROW({ FinalFrames bad(0); }, std::logic_error);
}
