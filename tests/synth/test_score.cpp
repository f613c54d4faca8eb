// Scorers on hand-made cases with counts worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ptv/core/error.hpp"

#include "ptv/synth/score.hpp"

using namespace ptv;
using namespace ptv::synth;

namespace {
constexpr int W = 200, H = 100;
}

TEST(ScoreDetections, MissedFalseAndBorderParticles) {
  // Frame 0: A (50,50) found 0.3 px off; B (100,50) missed; C (5,50) near the border, found.
  // A false detection at (150,50); a false detection in the border band at (195,50).
  PixelTracks truth = {{0, 1, 50, 50, 10, 1}, {0, 2, 100, 50, 10, 1}, {0, 3, 5, 50, 10, 1}};
  std::vector<FrameDetections> found = {
      {0, {{50.3, 50, 10, 1}, {150, 50, 10, 1}, {5.5, 50, 10, 1}, {195, 50, 10, 1}}}};
  const auto s = score_detections(found, truth, W, H);
  EXPECT_EQ(s.n_true, 2u);    // A, B (C is in the border band)
  EXPECT_EQ(s.n_found, 2u);   // A's match and the false one at 150 (C's match and the one at 195 ignored)
  EXPECT_EQ(s.n_matched, 1u);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_NEAR(s.rmse_px, 0.3, 1e-12);
  EXPECT_NEAR(s.max_error_px, 0.3, 1e-12);
  EXPECT_NEAR(s.bias_x_px, 0.3, 1e-12);  // found - true, over the one match
  EXPECT_NEAR(s.bias_y_px, 0.0, 1e-12);
}

TEST(ScoreDetections, BiasIsTheMeanSignedErrorPerAxis) {
  PixelTracks truth = {{0, 1, 50, 50, 10, 1}, {0, 2, 100, 50, 10, 1}};
  std::vector<FrameDetections> found = {{0, {{50.4, 49.0, 10, 1}, {99.8, 50.5, 10, 1}}}};
  const auto s = score_detections(found, truth, W, H);
  EXPECT_NEAR(s.bias_x_px, (0.4 - 0.2) / 2, 1e-12);
  EXPECT_NEAR(s.bias_y_px, (-1.0 + 0.5) / 2, 1e-12);
}

TEST(ScoreDetections, MatchRadiusIsHalfADiameterOneToOne) {
  PixelTracks truth = {{0, 1, 50, 50, 10, 1}, {0, 2, 70, 50, 10, 1}};
  // Two detections near particle 1 only (3 and 4 px away), one 10.5 px from particle 2.
  std::vector<FrameDetections> found = {{0, {{53, 50, 10, 1}, {46, 50, 10, 1}, {70, 60.5, 10, 1}}}};
  const auto s = score_detections(found, truth, W, H);
  EXPECT_EQ(s.n_true, 2u);
  EXPECT_EQ(s.n_matched, 1u);  // the closer (3 px) takes particle 1; the 4 px one is a duplicate
  EXPECT_EQ(s.n_found, 3u);
  EXPECT_NEAR(s.rmse_px, 3.0, 1e-12);
}

TEST(ScoreDetections, RmseOverSeveralFramesAndMissingFrame) {
  PixelTracks truth = {{0, 1, 50, 50, 10, 1}, {1, 1, 52, 50, 10, 1}, {2, 1, 54, 50, 10, 1}};
  // Frame 2 absent from the detections: its particle is a miss.
  std::vector<FrameDetections> found = {{0, {{51, 50, 10, 1}}}, {1, {{52, 53, 10, 1}}}};
  const auto s = score_detections(found, truth, W, H);
  EXPECT_EQ(s.n_true, 3u);
  EXPECT_EQ(s.n_matched, 2u);
  EXPECT_NEAR(s.rmse_px, std::sqrt((1.0 + 9.0) / 2), 1e-12);
  EXPECT_DOUBLE_EQ(s.max_error_px, 3.0);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  // Signed mean over the two matches: (+1, 0) and (0, +3).
  EXPECT_NEAR(s.bias_x_px, 0.5, 1e-12);
  EXPECT_NEAR(s.bias_y_px, 1.5, 1e-12);
}

TEST(ScoreDetections, OppositeErrorsHaveNoBiasButAnRmse) {
  PixelTracks truth = {{0, 1, 50, 50, 10, 1}, {0, 2, 100, 50, 10, 1}};
  std::vector<FrameDetections> found = {{0, {{50.4, 49.8, 10, 1}, {99.6, 50.2, 10, 1}}}};
  const auto s = score_detections(found, truth, W, H);
  EXPECT_NEAR(s.bias_x_px, 0.0, 1e-12);
  EXPECT_NEAR(s.bias_y_px, 0.0, 1e-12);
  EXPECT_NEAR(s.rmse_px, std::hypot(0.4, 0.2), 1e-12);
}

TEST(ScoreLinks, PerfectTracksReproduceEveryLink) {
  PixelTracks truth, found;
  for (int f = 0; f < 4; ++f) {
    truth.push_back({f, 1, 50.0 + f, 50, 10, 1});
    truth.push_back({f, 2, 100.0, 50.0 + f, 10, 1});
    found.push_back({f, 7, 50.2 + f, 50, 10, 1});
    found.push_back({f, 9, 100.1, 50.0 + f, 10, 1});
  }
  const auto s = score_links(found, truth, W, H);
  EXPECT_EQ(s.true_links, 6u);
  EXPECT_EQ(s.reproduced, 6u);
  EXPECT_EQ(s.wrong_links, 0u);
  EXPECT_EQ(s.identity_switches, 0u);
  EXPECT_DOUBLE_EQ(s.fraction_reproduced, 1.0);
}

TEST(ScoreLinks, SwappedIdentities) {
  // Two particles over frames 0..2; the found tracks swap between frames 1 and 2.
  PixelTracks truth, found;
  for (int f = 0; f < 3; ++f) {
    truth.push_back({f, 1, 60, 50.0 + f, 10, 1});
    truth.push_back({f, 2, 90, 50.0 + f, 10, 1});
  }
  found = {{0, 10, 60, 50, 10, 1}, {1, 10, 60, 51, 10, 1}, {2, 10, 90, 52, 10, 1},
           {0, 11, 90, 50, 10, 1}, {1, 11, 90, 51, 10, 1}, {2, 11, 60, 52, 10, 1}};
  const auto s = score_links(found, truth, W, H);
  EXPECT_EQ(s.true_links, 4u);
  EXPECT_EQ(s.reproduced, 2u);  // frames 0 -> 1 of both
  EXPECT_EQ(s.wrong_links, 2u);
  EXPECT_EQ(s.identity_switches, 2u);
  EXPECT_DOUBLE_EQ(s.fraction_reproduced, 0.5);
}

TEST(ScoreLinks, MissedPointFalseDetectionAndBorder) {
  // Particle 1 over frames 0..3, its detection missed in frame 2; the found track
  // bridges 1 -> 3 (gap link: not wrong, not reproducing). Particle 2 lives in the
  // border band (x = 8) and is not scored. Track 5 links particle 3 to a false
  // detection in frame 1 (wrong link, not a switch).
  PixelTracks truth, found;
  for (int f = 0; f < 4; ++f) {
    truth.push_back({f, 1, 50.0 + f, 50, 10, 1});
    truth.push_back({f, 2, 8, 50.0 + f, 10, 1});
    if (f != 2) found.push_back({f, 4, 50.0 + f, 50, 10, 1});
    found.push_back({f, 6, 8, 50.0 + f, 10, 1});
  }
  truth.push_back({0, 3, 120, 50, 10, 1});
  found.push_back({0, 5, 120, 50, 10, 1});
  found.push_back({1, 5, 150, 50, 10, 1});
  std::sort(found.begin(), found.end(), [](auto& a, auto& b) { return a.frame != b.frame ? a.frame < b.frame : a.particle < b.particle; });
  const auto s = score_links(found, truth, W, H);
  EXPECT_EQ(s.true_links, 3u);  // particle 1: 0->1, 1->2, 2->3
  EXPECT_EQ(s.reproduced, 1u);  // 0->1 only
  EXPECT_EQ(s.wrong_links, 1u);
  EXPECT_EQ(s.identity_switches, 0u);
  EXPECT_NEAR(s.fraction_reproduced, 1.0 / 3.0, 1e-12);
}

TEST(ScoreLinks, DuplicatePointInATrackThrows) {
  PixelTracks truth = {{0, 1, 50, 50, 10, 1}};
  PixelTracks found = {{0, 1, 50, 50, 10, 1}, {0, 1, 60, 50, 10, 1}};
  EXPECT_THROW(score_links(found, truth, W, H), ptv::InputError);
}
