// Linking accuracy on ground-truth flow without imaging (noise, drop-outs,
// false detections), scored link by link against the true particle ids.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "flow_truth.hpp"
#include "link_oracle.hpp"
#include "noisy_detections.hpp"
#include "ptv/tracking/link.hpp"

using namespace ptv;
using namespace ptv::tracking;
using ptv::test::kHeight;
using ptv::test::kWidth;
using ptv::test::OracleScore;

namespace {

struct Case {
  double noise_px;
  bool predict;
};

class TrackingAccuracy : public ::testing::TestWithParam<Case> {};

}  // namespace

// phi ~0.8 of 24.4 px disks (neighbour spacing ~26 px), 50 frames, speeds up
// to 4 px/frame; 0.5% of detections dropped, 3 false detections per frame.
TEST_P(TrackingAccuracy, DenseFlowFourPxPerFrame) {
  const Case c = GetParam();
  const PixelTracks truth = test::simple_flow_truth(kWidth, kHeight, 12.2, 0.8, 50, 4.0, 11);
  const test::NoisyDetections det = test::make_noisy_detections(truth, c.noise_px, 0.005, 3, kWidth, kHeight, 5);
  LinkParams p;  // defaults: radius 6 px, memory 2
  p.predict = c.predict;
  const OracleScore s = test::link_and_score(truth, det, p);
  std::cout << "noise " << c.noise_px << " px, predict " << c.predict << ": true links " << s.true_links
            << ", reproduced " << s.reproduced << " (" << s.fraction() << "), gaps " << s.gaps << " closed "
            << s.gaps_closed << ", found links " << s.found_links << " wrong " << s.wrong_links
            << " identity switches " << s.identity_switches << "\n";
  ASSERT_GT(s.true_links, 40000u);  // ~1000 particles in view x 49 frame pairs
  EXPECT_GE(s.fraction(), 0.995);
  EXPECT_EQ(s.identity_switches, 0u);
  // Memory: a particle dropped for one frame moves up to 8 px meanwhile, more
  // than the radius, so only the predicted position can find it again.
  if (c.predict) {
    EXPECT_GE(static_cast<double>(s.gaps_closed), 0.95 * static_cast<double>(s.gaps));
  }
}

INSTANTIATE_TEST_SUITE_P(NoiseLevels, TrackingAccuracy,
                         ::testing::Values(Case{0.05, true}, Case{0.15, true}, Case{0.05, false},
                                           Case{0.15, false}),
                         [](const auto& param_info) {
                           const Case& c = param_info.param;
                           return std::string(c.predict ? "predict" : "nopredict") + "_noise" +
                                  std::to_string(static_cast<int>(std::lround(c.noise_px * 100))) +
                                  "cpx";
                         });
