// The PTV chain against ground truth it cannot see: synth renders frames from
// known tracks; detection, linking, calibration and the statistics run on the
// pixels alone; the same statistics of the true trajectories are the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "ptv/tracking/link.hpp"

using namespace ptv;

namespace {

constexpr int kWidth = 320, kHeight = 300;
constexpr double kRadiusPx = 6.35 / 2 / 0.26;  // the paper's 24.4 px beads

struct ChainResult {
  synth::DetectionScore detection;
  synth::LinkScore links;
  analysis::RegionStats measured, truth;
};


// `track_guided`: as `ptv track` with [detect] seed_from_previous = true — the
// linker's expected positions are extra seeds for each frame's detection.
ChainResult run_chain(const PixelTracks& truth, const synth::RenderOptions& render, bool track_guided = false) {
  // 0.26 mm/px, 500 fps, 6.35 mm. The exit sits 40 px above the image's bottom
  // edge, as when the camera also sees below the silo: region A then holds whole
  // disks only (the synthetic flow leaves through the image's bottom edge, where
  // disks cut by the border cannot be detected by anyone).
  calib::Calibration cal;
  cal.exit_px = std::array<double, 2>{(kWidth - 1) / 2.0, kHeight - 40.0};
  auto params = imaging::detect_params(Config(), cal);
  params.seed_from_previous = track_guided;
  const auto link = tracking::link_params(Config(), cal);
  tracking::Linker linker(link);

  std::vector<FrameDetections> found;
  std::vector<synth::Disk> disks;
  std::int64_t frame = truth.empty() ? 0 : truth.front().frame;
  std::size_t i = 0;
  while (i < truth.size()) {
    disks.clear();
    frame = truth[i].frame;
    for (; i < truth.size() && truth[i].frame == frame; ++i) disks.push_back({truth[i].x, truth[i].y, truth[i].r});
    const cv::Mat image = synth::render_frame(disks, render, frame);
    found.push_back(imaging::detect(image, frame, params, nullptr,
                                    track_guided ? linker.expected_positions(frame) : std::vector<Detection>{}));
    linker.add_frame(found.back());
  }
  ChainResult r;
  r.detection = synth::score_detections(found, truth, kWidth, kHeight);
  const PixelTracks tracks = linker.finish();
  r.links = synth::score_links(tracks, truth, kWidth, kHeight);

  RunInfo info;
  info.source_kind = "synthetic";
  const auto measured = calib::to_physical(tracks, cal, kWidth, kHeight, info);
  const auto reference = calib::to_physical(truth, cal, kWidth, kHeight, info);
  const auto stats = analysis::stats_params(Config(), info);
  r.measured = analysis::region_stats(measured, stats);
  r.truth = analysis::region_stats(reference, stats);
  return r;
}

void report(const char* name, const ChainResult& r) {
  std::printf("[%s] detection recall %.4f precision %.4f rmse %.4f px | links %.4f, %zu switches | "
              "phi %.4f vs %.4f | Tgx %.2f vs %.2f mm^2/s^2 (%.2f%%)\n",
              name, r.detection.recall, r.detection.precision, r.detection.rmse_px, r.links.fraction_reproduced,
              r.links.identity_switches, *r.measured.phi, *r.truth.phi, *r.measured.tgx_mm2_s2, *r.truth.tgx_mm2_s2,
              100.0 * (*r.measured.tgx_mm2_s2 / *r.truth.tgx_mm2_s2 - 1.0));
}

// The targets for clean back-lit footage at phi ~0.8, and the statistics
// through the whole chain against those of the true tracks.
void expect_clean_targets(const ChainResult& r) {
  EXPECT_GE(r.detection.recall, 0.995);
  EXPECT_GE(r.detection.precision, 0.995);
  EXPECT_LE(r.detection.rmse_px, 0.05);
  EXPECT_GE(r.links.fraction_reproduced, 0.995);
  EXPECT_EQ(r.links.identity_switches, 0u);
  ASSERT_TRUE(r.measured.phi && r.truth.phi && r.measured.tgx_mm2_s2 && r.truth.tgx_mm2_s2);
  EXPECT_NEAR(*r.measured.phi, *r.truth.phi, 0.01);
  EXPECT_NEAR(*r.measured.tgx_mm2_s2 / *r.truth.tgx_mm2_s2, 1.0, 0.05);
}

}  // namespace

// Issue targets: links >= 99.5% and no identity switches over 50 frames at up
// to 4 px/frame; phi within 0.01 and Tgx within 5% of the truth's statistics.
TEST(Chain, CleanBackLitFlowReproducesTruthStatistics) {
  const auto truth = synth::flow_tracks(kWidth, kHeight, kRadiusPx, 0.80, 50, 4.0, 7);
  synth::RenderOptions render;
  render.width = kWidth;
  render.height = kHeight;
  const auto r = run_chain(truth, render);
  report("clean", r);
  expect_clean_targets(r);
}

// Noisy footage: the bias is reported (the velocity-noise term of docs/analysis.md),
// with the noisy-footage centre target RMSE <= 0.15 px.
TEST(Chain, NoisyBackLitFlowBiasIsReported) {
  const auto truth = synth::flow_tracks(kWidth, kHeight, kRadiusPx, 0.80, 50, 4.0, 11);
  synth::RenderOptions render;
  render.width = kWidth;
  render.height = kHeight;
  render.appearance.noise_sigma = 0.05;
  render.appearance.blur_sigma_px = 0.8;
  render.appearance.gradient = 0.2;
  const auto r = run_chain(truth, render);
  report("noisy", r);
  // target
  EXPECT_GE(r.detection.recall, 0.995);
  EXPECT_GE(r.detection.precision, 0.995);
  EXPECT_LE(r.detection.rmse_px, 0.15);
  EXPECT_GE(r.links.fraction_reproduced, 0.995);  // measured 0.9950: on the target, no margin
  EXPECT_EQ(r.links.identity_switches, 0u);
  ASSERT_TRUE(r.measured.phi && r.truth.phi && r.measured.tgx_mm2_s2 && r.truth.tgx_mm2_s2);
  EXPECT_NEAR(*r.measured.phi, *r.truth.phi, 0.01);
  const double tgx_rel = *r.measured.tgx_mm2_s2 / *r.truth.tgx_mm2_s2 - 1;
  EXPECT_LE(std::abs(tgx_rel), 0.05);
  // guard (measured: recall 0.9967, precision 1.000, RMSE 0.0884 px, phi +1e-4, Tgx +0.41 %)
  EXPECT_GE(r.detection.precision, 0.999);
  EXPECT_LE(r.detection.rmse_px, 0.10);
  EXPECT_NEAR(*r.measured.phi, *r.truth.phi, 0.002);
  EXPECT_LE(std::abs(tgx_rel), 0.015);
}

// Re-detection guided by the tracks (what discs.mp4 needs) must not cost
// accuracy on footage that does not need it: same targets as the clean case.
TEST(Chain, TrackGuidedRedetectionKeepsTheCleanTargets) {
  const auto truth = synth::flow_tracks(kWidth, kHeight, kRadiusPx, 0.80, 50, 4.0, 7);
  synth::RenderOptions render;
  render.width = kWidth;
  render.height = kHeight;
  const auto r = run_chain(truth, render, true);
  report("clean, track-guided", r);
  expect_clean_targets(r);
}
