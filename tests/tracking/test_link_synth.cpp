// Linking accuracy on the synth module's flow truth (non-overlapping dense
// packing converging to an exit), scored by synth::score_links and, as a
// second independent oracle, link by link against the true ids.
#include <gtest/gtest.h>

#include <iostream>

#include "link_oracle.hpp"
#include "noisy_detections.hpp"
#include "ptv/core/error.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "ptv/tracking/link.hpp"
#include "../common/tiers.hpp"

using namespace ptv;

namespace {

constexpr int kSide = 600;  // px: the 600 px square the thresholds below were measured on

// synth::flow_tracks at phi 0.8 and 4 px/frame, seed 21 (the first seed this
// test used to try in turn: seeds 1, 5 and 21 once failed to keep the disks
// apart, which synth's relaxation fixed, test FlowTracks.PaperScaleSeeds; a
// failure now fails the test). Made once for all cases.
const PixelTracks& truth() {
  static const PixelTracks cached = synth::flow_tracks(kSide, kSide, 12.2, 0.8, 50, 4.0, 21);
  return cached;
}

class TrackingSynthFlow : public ::testing::TestWithParam<double> {};

// Regression guard of the reproduced fraction: 1 - 1.5x the fraction missed on
// 2026-12-22 (26733 links: 0 missed at 0.05 px, 2 at 0.15 px), at most 0.9999.
double links_guard(double noise_px) { return noise_px < 0.1 ? 0.9999 : 0.99988; }

}  // namespace

// phi 0.8, 24.4 px disks, 50 frames, speeds up to 4 px/frame, Gaussian noise,
// 0.5% of detections dropped, 3 false detections per frame.
TEST_P(TrackingSynthFlow, ReproducesLinksWithoutIdentitySwitches) {
  const double noise = GetParam();
  const PixelTracks& truth = ::truth();
  const test::NoisyDetections det = test::make_noisy_detections(truth, noise, 0.005, 3, kSide, kSide, 8);
  const tracking::LinkParams params;  // defaults: radius 6 px, prediction, memory 2

  // A dropped detection makes its two true links impossible for any linker, so
  // the linker is scored against the truth that was detected; the score against
  // the full truth (which also counts the drop-outs) is printed beside it.
  const PixelTracks found = tracking::link(det.frames, params);
  const synth::LinkScore s = synth::score_links(found, det.detected_truth, kSide, kSide);
  const synth::LinkScore all = synth::score_links(found, truth, kSide, kSide);
  const test::OracleScore o = test::link_and_score(truth, det, params, kSide, kSide);
  std::cout << "synth flow, noise " << noise << " px: score_links vs detected truth: " << s.reproduced << "/"
            << s.true_links << " = " << s.fraction_reproduced << ", wrong " << s.wrong_links << ", switches "
            << s.identity_switches << "; vs full truth " << all.fraction_reproduced << "; oracle " << o.reproduced
            << "/" << o.true_links << " = " << o.fraction() << ", switches " << o.identity_switches << ", gaps closed "
            << o.gaps_closed << "/" << o.gaps << "\n";
  ASSERT_GT(s.true_links, 20000u);  // ~650 particles in view x 49 frame pairs
  using test::Better;
  test::expect_tiers("links reproduced", s.fraction_reproduced, Better::Higher, {0.995}, links_guard(noise));
  test::expect_tiers("identity switches", static_cast<double>(s.identity_switches), Better::Lower, {0}, 0);
  test::expect_tiers("links reproduced (oracle)", o.fraction(), Better::Higher, {0.995}, links_guard(noise));
  test::expect_tiers("identity switches (oracle)", static_cast<double>(o.identity_switches), Better::Lower, {0}, 0);
}

INSTANTIATE_TEST_SUITE_P(NoiseLevels, TrackingSynthFlow, ::testing::Values(0.05, 0.15),
                         [](const auto& param_info) {
                           return "noise" + std::to_string(static_cast<int>(param_info.param * 100 + 0.5)) + "cpx";
                         });
