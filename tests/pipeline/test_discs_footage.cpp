// Regression on real footage (label regression): detection and linking of
// tests/io/data/discs.mp4 (particletracker, MIT; 1280 x 960, 60 frames, 30 fps,
// lossy H.264) with the committed config tests/data/real/discs.toml.
//
// No ground truth comes with the clip. The disc count was established by eye
// on overlays of frames 0 and 59 (circles checked one by one, at 2x zoom where
// in doubt): 73 discs in the cell. In frame 0 the detector circles 72: 71 on
// their discs, one too large on the disc cut by the left wall at (180, 100),
// and it misses the small disc at (345, 90); in frame 59 it circles 70 and
// misses e.g. the disc at (300, 690).
// The discs move slowly (net speed of the long tracks 0.22 px/frame median,
// 0.49 at most: ~30 px over the clip), so along a true track the second
// difference of position x[k+1] - 2 x[k] + x[k-1] is ~0.01 px and what is
// measured is localisation jitter: for white noise of sigma per coordinate its
// RMS (2D) is sqrt(12) sigma; the bound 1.5 px is sigma ~ 0.43 px, 1 % of a
// disc radius. Measured (docs/imaging.md): 70-72 detections per frame, 80
// tracks of which 68 span >= 50 frames, median track length 60 frames, 98.3 %
// of detections in tracks >= 30 frames, median RMS second difference 0.78 px.
// Runs in ~6 s.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/tracking/link.hpp"
#include "../common/figures.hpp"
#include "real_footage.hpp"

namespace ptv {
namespace {

constexpr int kDiscsByEye = 73;
constexpr int kFrames = 60;

TEST(DiscsFootage, NearlyEveryDiscInEveryFrameAndLongSmoothTracks) {
  const Config config = Config::load(std::string(PTV_SOURCE_DIR) + "/tests/data/real/discs.toml");
  ASSERT_TRUE(imaging::detect_params(config, calib::load_calibration(config)).seed_from_previous);
  const auto run = test::track_discs();
  const auto& frames = run.frames;
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));

  // Every frame: at least 90 % of the discs, and at most 10 % more circles
  // than discs (false ones: gaps, misfits).
  std::size_t total = 0, fewest = frames.front().detections.size(), most = 0;
  for (const auto& f : frames) {
    fewest = std::min(fewest, f.detections.size());
    most = std::max(most, f.detections.size());
    EXPECT_GE(f.detections.size(), static_cast<std::size_t>(0.9 * kDiscsByEye)) << "frame " << f.frame;
    EXPECT_LE(f.detections.size(), static_cast<std::size_t>(1.1 * kDiscsByEye)) << "frame " << f.frame;
    total += f.detections.size();
  }

  const PixelTracks& tracks = run.tracks;
  ASSERT_EQ(tracks.size(), total);  // min_track_length 1: every detection is in a track
  std::map<std::int64_t, std::vector<PixelTrackPoint>> by_id;
  for (const auto& p : tracks) by_id[p.particle].push_back(p);
  std::vector<double> lengths, rms_second_diff;
  int long_tracks = 0;
  std::size_t in_tracks_30 = 0;
  for (auto& [id, pts] : by_id) {
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.frame < b.frame; });
    lengths.push_back(static_cast<double>(pts.size()));
    long_tracks += pts.size() >= 50;
    if (pts.size() >= 30) in_tracks_30 += pts.size();
    if (pts.size() < 10) continue;
    double sum = 0;
    int n = 0;
    for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
      if (pts[k + 1].frame - pts[k].frame != 1 || pts[k].frame - pts[k - 1].frame != 1) continue;  // gaps
      const double ax = pts[k + 1].x - 2 * pts[k].x + pts[k - 1].x, ay = pts[k + 1].y - 2 * pts[k].y + pts[k - 1].y;
      sum += ax * ax + ay * ay;
      ++n;
    }
    if (n > 0) rms_second_diff.push_back(std::sqrt(sum / n));
  }
  const double fraction_30 = static_cast<double>(in_tracks_30) / static_cast<double>(total);
  std::printf("[discs.mp4] %zu detections (%.1f / frame, %zu..%zu), %zu tracks, %d >= 50 frames, median length %.0f, "
              "%.3f of detections in tracks >= 30 frames, median RMS 2nd difference %.3f px\n",
              total, static_cast<double>(total) / kFrames, fewest, most, by_id.size(), long_tracks, median_high(lengths), fraction_30,
              median_high(rms_second_diff));
  // The figures README.md and docs/imaging.md quote (tests/common/figures.hpp).
  test::expect_figure("discs_per_frame", std::to_string(fewest) + "-" + std::to_string(most));
  test::expect_figure("discs_tracks", std::to_string(by_id.size()));
  test::expect_figure("discs_tracks_50", std::to_string(long_tracks));
  test::expect_figure("discs_median_length", test::fixed_text(median_high(lengths), 0));
  test::expect_figure("discs_in_tracks_30", test::fixed_text(100 * fraction_30, 1) + "%");
  test::expect_figure("discs_rms_2nd_diff_px", test::fixed_text(median_high(rms_second_diff), 2));
  // Most discs are followed through (nearly) the whole clip.
  EXPECT_GE(long_tracks, static_cast<int>(0.8 * kDiscsByEye));
  EXPECT_GE(median_high(lengths), 0.75 * kFrames);
  EXPECT_GE(fraction_30, 0.9);
  EXPECT_LE(median_high(rms_second_diff), 1.5);
}

}  // namespace
}  // namespace ptv
