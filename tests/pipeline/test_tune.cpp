// ptv tune (issue 10): settings chosen from the footage, no ground truth.
// Scores checked analytically; the choice checked on rendered soft-edged
// footage whose truth the tuner never sees (~10 s).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/pipeline/tune.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "ptv/tracking/link.hpp"

namespace fs = std::filesystem;

namespace ptv {
namespace {

// A folder per process: ctest runs this binary's tests in parallel processes,
// which must not remove each other's footage.
fs::path scratch() { return fs::path(PTV_TEST_TMP) / ("tune-" + std::to_string(::getpid())); }

PixelTrackPoint point(std::int64_t frame, std::int64_t id, double x, double y) {
  PixelTrackPoint p;
  p.frame = frame;
  p.particle = id;
  p.x = x;
  p.y = y;
  p.r = 10;
  p.quality = 1;
  return p;
}

// Frames and tracks from a track table (each point also a detection).
std::vector<FrameDetections> frames_of(const PixelTracks& tracks, int n_frames) {
  std::vector<FrameDetections> frames(static_cast<std::size_t>(n_frames));
  for (int k = 0; k < n_frames; ++k) frames[static_cast<std::size_t>(k)].frame = k;
  for (const auto& p : tracks) {
    Detection d;
    d.x = p.x;
    d.y = p.y;
    d.r = p.r;
    d.quality = p.quality;
    frames[static_cast<std::size_t>(p.frame)].detections.push_back(d);
  }
  return frames;
}

TEST(TuneScores, QuadraticPathsHaveNoJitterAndShortTracksAreNotLong) {
  PixelTracks t;
  for (int k = 0; k < 10; ++k) {
    t.push_back(point(k, 0, 5 + 0.3 * k + 0.02 * k * k, 7 - 0.1 * k * k));
    t.push_back(point(k, 1, 50 - 1.5 * k, 20 + 0.5 * k));
    if (k < 3) t.push_back(point(k, 2, 90, 90));  // 3 of 10 frames: not long
  }
  const auto s = pipeline::score_tracking(frames_of(t, 10), t);
  EXPECT_NEAR(s.jitter_px, 0, 1e-9);
  EXPECT_NEAR(s.detections_per_frame, 2.3, 1e-12);
  EXPECT_NEAR(s.long_track_share, 20.0 / 23.0, 1e-12);
  EXPECT_NEAR(s.long_per_frame, 2.0, 1e-12);
  EXPECT_GT(s.detections_rel_std, 0.1);  // 3, 3, 3, 2, ...
  EXPECT_NEAR(s.coverage, 2.0 * (1 - s.detections_rel_std), 1e-12);
}

TEST(TuneScores, JitterIsTheResidualOfWhiteNoise) {
  // sigma per coordinate; the quadratic's residual per degree of freedom
  // (w - 3 of a w-frame window) estimates sigma^2: 2D RMS sigma * sqrt(2),
  // whether the windows have 7 frames (10-frame tracks) or 5 (5-frame tracks).
  const double sigma = 0.1;
  for (int frames : {10, 5}) {
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, sigma);
    PixelTracks t;
    for (int id = 0; id < 400; ++id)
      for (int k = 0; k < frames; ++k) t.push_back(point(k, id, 20 * id + 0.7 * k + noise(rng), 3 + noise(rng)));
    const auto s = pipeline::score_tracking(frames_of(t, frames), t);
    // The score is a median over tracks: a 5-frame track's residual has 4
    // degrees of freedom (2 per coordinate), whose chi-square median is
    // 3.357, so the median RMS is sqrt(3.357 / 4) of the mean-square one.
    const double expected = sigma * std::sqrt(2.0) * (frames == 5 ? std::sqrt(3.357 / 4) : 1.0);
    EXPECT_NEAR(s.jitter_px, expected, 0.1 * sigma) << frames << " frames";
    EXPECT_DOUBLE_EQ(s.long_track_share, 1.0);
  }
}

// Soft-edged back-lit flow (blur 2.5 px on r = 10 px disks, noise), rendered
// with truth.
struct SoftFootage {
  fs::path folder;
  PixelTracks truth;
  int width = 320, height = 320;
};

const SoftFootage& soft_footage() {
  static const SoftFootage f = [] {
    SoftFootage s;
    s.folder = scratch() / "soft";
    fs::remove_all(s.folder);
    s.truth = synth::flow_tracks(s.width, s.height, 10, 0.7, 10, 2, 5);
    synth::RenderOptions ro;
    ro.width = s.width;
    ro.height = s.height;
    ro.appearance.blur_sigma_px = 2.5;
    ro.appearance.noise_sigma = 0.02;
    synth::render_sequence(s.truth, ro, s.folder);
    return s;
  }();
  return f;
}

std::vector<FrameDetections> detect_all(const fs::path& folder, const imaging::DetectParams& p) {
  auto source = io::open_frames(folder);
  imaging::Detector det(p);
  std::vector<FrameDetections> out;
  io::Frame f;
  while (source->next(f)) out.push_back(det.detect(f.image, f.index));
  return out;
}

TEST(Tune, SoftEdgesFindAtLeastTheDefaultsAndChooseASmootherMethodThanOutline) {
  const auto& footage = soft_footage();
  pipeline::TuneOptions o;
  o.input = footage.folder;
  o.quiet = true;
  const auto r = pipeline::tune(o);
  const auto& chosen = r.candidates[r.chosen];

  // What the choice gives against the truth the tuner never saw, beside the defaults.
  const auto tuned = synth::score_detections(detect_all(footage.folder, r.chosen_params), footage.truth, footage.width,
                                             footage.height);
  const auto defaults = synth::score_detections(
      detect_all(footage.folder, pipeline::detection_params(Config(), calib::Calibration{})), footage.truth,
      footage.width, footage.height);
  std::printf("[tune soft] chosen %s p2 %g, r %g..%g px, link %g px: recall %.4f precision %.4f RMSE %.3f px; "
              "defaults recall %.4f RMSE %.3f px\n",
              chosen.method.c_str(), chosen.hough_param2, r.r_min_px, r.r_max_px, r.search_radius_px, tuned.recall,
              tuned.precision, tuned.rmse_px, defaults.recall, defaults.rmse_px);
  EXPECT_GE(tuned.recall, defaults.recall);
  EXPECT_GE(tuned.recall, 0.97);
  EXPECT_GE(tuned.precision, 0.97);
  EXPECT_LE(r.r_min_px, 10.0);
  EXPECT_GE(r.r_max_px, 10.0);

  // Outline at the chosen settings is clearly rougher here (soft edges), so
  // the choice is not outline, and its centres are the better ones.
  const pipeline::TuneCandidate* outline = nullptr;
  for (const auto& c : r.candidates)
    if (c.stage != "as given" && c.method == "outline" && c.hough_param2 == chosen.hough_param2 && c.polarity == "auto" &&
        c.outline_edge == "auto")
      outline = &c;
  ASSERT_NE(outline, nullptr);
  ASSERT_GT(outline->scores.jitter_px, 1.5 * chosen.scores.jitter_px) << "the footage no longer tests the choice";
  EXPECT_NE(chosen.method, "outline");
  imaging::DetectParams outline_params = r.chosen_params;
  outline_params.refinement = imaging::Refinement::Outline;
  const auto by_outline =
      synth::score_detections(detect_all(footage.folder, outline_params), footage.truth, footage.width, footage.height);
  EXPECT_LT(tuned.rmse_px, by_outline.rmse_px);

  // The reason names the deciding scores; the config reads back as ptv track's.
  EXPECT_NE(r.reason.find("coverage"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("jitter"), std::string::npos) << r.reason;
  const Config back = Config::parse(r.config_toml, "config.toml");
  EXPECT_NO_THROW(back.reject_unknown_keys(pipeline::config_keys()));
  const auto p = pipeline::detection_params(back, calib::load_calibration(back));
  EXPECT_EQ(p.refinement, r.chosen_params.refinement);
  EXPECT_DOUBLE_EQ(p.r_min_px, r.r_min_px);
  EXPECT_DOUBLE_EQ(p.r_max_px, r.r_max_px);
  EXPECT_DOUBLE_EQ(p.hough_param2, chosen.hough_param2);
  EXPECT_DOUBLE_EQ(tracking::link_params(back, calib::load_calibration(back)).search_radius_px, r.search_radius_px);
}

TEST(Tune, RefusesFewerThanFiveFrames) {
  const auto& footage = soft_footage();
  pipeline::TuneOptions o;
  o.input = footage.folder;
  o.quiet = true;
  o.frames = "0:3";
  try {
    pipeline::tune(o);
    FAIL() << "4 frames accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("`frames`"), std::string::npos) << what;
    EXPECT_NE(what.find("0:3"), std::string::npos) << what;
    EXPECT_NE(what.find("at least 5"), std::string::npos) << what;
  }
  // Footage that is too short, without --frames: the footage is named.
  const fs::path short_clip = scratch() / "short";
  fs::remove_all(short_clip);
  fs::create_directories(short_clip);
  for (int k = 0; k < 4; ++k)
    fs::copy_file(footage.folder / synth::frame_file_name(k), short_clip / synth::frame_file_name(k));
  o.frames.clear();
  o.input = short_clip;
  try {
    pipeline::tune(o);
    FAIL() << "4 frames accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(short_clip.string()), std::string::npos) << what;
    EXPECT_NE(what.find("4 frame"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace ptv
