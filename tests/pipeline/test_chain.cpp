// The PTV chain against ground truth it cannot see: synth renders frames from
// known tracks; detection, linking, calibration and the statistics run on the
// pixels alone; the same statistics of the true trajectories are the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "ptv/tracking/link.hpp"
#include "../common/figures.hpp"
#include "../common/tiers.hpp"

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

/// Prints the figures; false (and a failure) when a statistic is missing.
bool report(const char* name, const ChainResult& r) {
  const bool complete = r.measured.phi && r.truth.phi && r.measured.tgx_mm2_s2 && r.truth.tgx_mm2_s2;
  EXPECT_TRUE(complete) << name << ": phi or Tgx missing from the measured or the true statistics";
  if (!complete) return false;
  std::printf("[%s] detection recall %.4f precision %.4f rmse %.4f px | links %.4f, %zu switches | "
              "phi %.5f vs %.5f | Tgx %.2f vs %.2f mm^2/s^2 (%.2f%%)\n",
              name, r.detection.recall, r.detection.precision, r.detection.rmse_px, r.links.fraction_reproduced,
              r.links.identity_switches, *r.measured.phi, *r.truth.phi, *r.measured.tgx_mm2_s2, *r.truth.tgx_mm2_s2,
              100.0 * (*r.measured.tgx_mm2_s2 / *r.truth.tgx_mm2_s2 - 1.0));
  return true;
}

/// Regression guards of one case (targets: the issue's, the same for every case).
struct Guards {
  double recall, precision, rmse_px, links, phi_diff, tgx_rel;
};

// The targets for back-lit footage at phi ~0.8 (centre RMSE: 0.05 px
// clean, 0.15 px noisy), the statistics through the whole chain against those
// of the true tracks; each with its case's guard.
void expect_targets_and_guards(const ChainResult& r, double target_rmse_px, const Guards& g) {
  using test::Better;
  test::expect_tiers("detection recall", r.detection.recall, Better::Higher, {0.995}, g.recall);
  test::expect_tiers("detection precision", r.detection.precision, Better::Higher, {0.995}, g.precision);
  test::expect_tiers("centre rmse_px", r.detection.rmse_px, Better::Lower, {target_rmse_px}, g.rmse_px);
  test::expect_tiers("links reproduced", r.links.fraction_reproduced, Better::Higher, {0.995}, g.links);
  test::expect_tiers("identity switches", static_cast<double>(r.links.identity_switches), Better::Lower, {0}, 0);
  test::expect_tiers("|phi - phi_true|", std::abs(*r.measured.phi - *r.truth.phi), Better::Lower, {0.01}, g.phi_diff);
  test::expect_tiers("|Tgx / Tgx_true - 1|", std::abs(*r.measured.tgx_mm2_s2 / *r.truth.tgx_mm2_s2 - 1), Better::Lower,
                     {0.05}, g.tgx_rel);
}

/// The figures README.md quotes of case `name` (tests/common/figures.hpp);
/// `rates`: its recall and link fraction too (the clean case's are 1).
void quote_figures(const std::string& name, const ChainResult& r, bool rates) {
  const double tgx_pct = 100 * (*r.measured.tgx_mm2_s2 / *r.truth.tgx_mm2_s2 - 1);
  test::expect_figure("chain_" + name + "_rmse_px", test::fixed_text(r.detection.rmse_px, 3));
  test::expect_figure("chain_" + name + "_tgx", (tgx_pct >= 0 ? "+" : "") + test::fixed_text(tgx_pct, 2) + "%");
  if (!rates) return;
  test::expect_figure("chain_" + name + "_recall", test::fixed_text(100 * r.detection.recall, 2) + "%");
  test::expect_figure("chain_" + name + "_links", test::fixed_text(100 * r.links.fraction_reproduced, 2) + "%");
}

}  // namespace

// Issue targets: links >= 99.5% and no identity switches over 50 frames at up
// to 4 px/frame; phi within 0.01 and Tgx within 5% of the truth's statistics.
// Guards (measured 2026-12-22: recall 1, precision 1, RMSE 0.0360 px, links 1,
// 0 switches, |phi diff| 5.5e-6, Tgx +0.13 %): recall, precision and links >= 0.998,
// RMSE 1.3x, phi and Tgx 1.5x the measured difference (at least 0.0005 and 0.1 %).
TEST(Chain, CleanBackLitFlowReproducesTruthStatistics) {
  const auto truth = synth::flow_tracks(kWidth, kHeight, kRadiusPx, 0.80, 50, 4.0, 7);
  synth::RenderOptions render;
  render.width = kWidth;
  render.height = kHeight;
  const auto r = run_chain(truth, render);
  if (!report("clean", r)) return;
  expect_targets_and_guards(r, 0.05, {0.998, 0.998, 0.047, 0.998, 0.0005, 0.002});
  quote_figures("clean", r, false);
}

// Noisy footage: the bias is reported (the velocity-noise term of docs/analysis.md),
// with the noisy-footage centre target RMSE <= 0.15 px. Guards (measured:
// recall 0.9967, precision 1.000, RMSE 0.0884 px, links 0.9950 (on the target:
// the guard is the target), 0 switches, phi +1e-4, Tgx +0.41 %).
TEST(Chain, NoisyBackLitFlowBiasIsReported) {
  const auto truth = synth::flow_tracks(kWidth, kHeight, kRadiusPx, 0.80, 50, 4.0, 11);
  synth::RenderOptions render;
  render.width = kWidth;
  render.height = kHeight;
  render.appearance.noise_sigma = 0.05;
  render.appearance.blur_sigma_px = 0.8;
  render.appearance.gradient = 0.2;
  const auto r = run_chain(truth, render);
  if (!report("noisy", r)) return;
  expect_targets_and_guards(r, 0.15, {0.995, 0.999, 0.10, 0.995, 0.002, 0.015});
  quote_figures("noisy", r, true);
}

// Re-detection guided by the tracks (what discs.mp4 needs) must not cost
// accuracy on footage that does not need it: same targets as the clean case.
// Guards as the clean case's (measured 2026-12-22: RMSE 0.0366 px, |phi diff| 1.2e-5,
// Tgx +0.09 %).
TEST(Chain, TrackGuidedRedetectionKeepsTheCleanTargets) {
  const auto truth = synth::flow_tracks(kWidth, kHeight, kRadiusPx, 0.80, 50, 4.0, 7);
  synth::RenderOptions render;
  render.width = kWidth;
  render.height = kHeight;
  const auto r = run_chain(truth, render, true);
  if (report("clean, track-guided", r)) expect_targets_and_guards(r, 0.05, {0.998, 0.998, 0.048, 0.998, 0.0005, 0.0015});
}
