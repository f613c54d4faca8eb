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
#include "../common/tiers.hpp"

using namespace ptv;
using namespace ptv::tracking;
using ptv::test::kHeight;
using ptv::test::kWidth;
using ptv::test::OracleScore;

namespace {

struct Case {
  double noise_px;
  bool predict;
  double guard_links;  ///< regression guard of the reproduced fraction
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
  using test::Better;
  test::expect_tiers("links reproduced", s.fraction(), Better::Higher, {0.995}, c.guard_links);
  test::expect_tiers("identity switches", static_cast<double>(s.identity_switches), Better::Lower, {0}, 0);
  // Memory: a particle dropped for one frame moves up to 8 px meanwhile, more
  // than the radius, so only the predicted position can find it again
  // (measured 2026-12-22: 295 of 296 gaps closed with prediction; guard 0.99).
  if (c.predict) {
    test::expect_tiers("gaps closed", static_cast<double>(s.gaps_closed) / static_cast<double>(s.gaps), Better::Higher,
                       {0.95}, 0.99);
  }
}

INSTANTIATE_TEST_SUITE_P(NoiseLevels, TrackingAccuracy,
                         // Guards: 1 - 1.5x the fraction missed on 2026-12-22 (58224 true links:
                         // 0, 6, 15, 16 missed), at most 0.9999.
                         ::testing::Values(Case{0.05, true, 0.9999}, Case{0.15, true, 0.99984},
                                           Case{0.05, false, 0.9996}, Case{0.15, false, 0.9996}),
                         [](const auto& param_info) {
                           const Case& c = param_info.param;
                           return std::string(c.predict ? "predict" : "nopredict") + "_noise" +
                                  std::to_string(static_cast<int>(std::lround(c.noise_px * 100))) +
                                  "cpx";
                         });
