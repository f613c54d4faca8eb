// Opt-in (label validation): how far beyond the 4 px/frame target linking holds
// on synth::flow_tracks, with the radius scaled to the speed (R = v + 2 px).
#include <gtest/gtest.h>

#include <iostream>

#include "link_oracle.hpp"
#include "noisy_detections.hpp"
#include "ptv/core/error.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/tracking/link.hpp"

using namespace ptv;

namespace {
constexpr int kSide = 500;  // px
class TrackingSpeedSweep : public ::testing::TestWithParam<double> {};
}  // namespace

TEST_P(TrackingSpeedSweep, PredictionKeepsIdentities) {
  const double v = GetParam();
  const PixelTracks truth = synth::flow_tracks(kSide, kSide, 12.2, 0.8, 50, v, 21);
  const test::NoisyDetections det = test::make_noisy_detections(truth, 0.15, 0.005, 3, kSide, kSide, 5);
  for (bool predict : {true, false}) {
    tracking::LinkParams p;
    p.search_radius_px = v + 2;
    p.predict = predict;
    const test::OracleScore s = test::link_and_score(truth, det, p, kSide, kSide);
    std::cout << "max speed " << v << " px/frame, R " << p.search_radius_px << " px, predict " << predict << ": "
              << s.reproduced << "/" << s.true_links << " = " << s.fraction() << ", identity switches "
              << s.identity_switches << ", wrong links " << s.wrong_links << ", gaps closed " << s.gaps_closed << "/"
              << s.gaps << "\n";
    if (predict) {
      EXPECT_GE(s.fraction(), 0.995);
      EXPECT_EQ(s.identity_switches, 0u);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Speeds, TrackingSpeedSweep, ::testing::Values(6.0, 8.0, 10.0),
                         [](const auto& param_info) {
                           return "v" + std::to_string(static_cast<int>(param_info.param)) + "px";
                         });
