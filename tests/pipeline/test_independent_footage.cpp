// Detection and linking on footage from a renderer that is NOT ours
// (tests/data/independent/README.md): touching disks in a triangular lattice,
// soft defocused edges, shaded front-lit steel with a point light. Ground
// truth comes with the frames; scored as that footage's README says (one-to-one
// matches within half a diameter, 15 px border left out; greedy by distance
// here, which equals the Hungarian assignment when, as here, every match is
// far closer than the next disk).
//
// Two tiers, both asserted on every run (tests/common/tiers.hpp):
//   target  the numbers for the product (never loosened); the ones not
//           met yet are declared known misses, asserted as targets in the
//           `targets` ctest entry (label validation: `ctest -L targets`);
//   guard   a regression guard near the measured value.
// Plus: the pipeline never finds fewer disks than plain cv::HoughCircles at its
// best settings on the same frame (its parameters swept with the truth).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/csv.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/synth/score.hpp"
#include "../common/figures.hpp"
#include "../common/tiers.hpp"

namespace fs = std::filesystem;
using namespace ptv;

namespace {

constexpr int kW = 832, kH = 880;

fs::path data(const std::string& kind) { return fs::path(PTV_SOURCE_DIR) / "tests/data/independent" / kind; }

using test::Better;
using test::expect_tiers;
using test::Target;

PixelTracks read_truth(const fs::path& file) {
  csv::Reader in(file);  // frame,id,x_px,y_px,r_px
  const std::size_t frame = in.require("frame"), id = in.require("id"), x = in.require("x_px"),
                    y = in.require("y_px"), r = in.require("r_px");
  PixelTracks t;
  while (in.next())
    t.push_back({static_cast<std::int64_t>(in.number(frame)), static_cast<std::int64_t>(in.number(id)), in.number(x),
                 in.number(y), in.number(r), 1.0});
  return t;
}

struct Tracked {
  std::vector<FrameDetections> detections;
  pipeline::TrackResult result;
};

/// `method` empty: no flags at all, as a new user runs it (mode auto decides).
Tracked track_folder(const fs::path& folder, const std::string& method, const std::string& mode = "") {
  pipeline::TrackOptions o;
  o.input = folder;
  o.detect.mode = mode;
  o.quiet = true;
  o.detect.method = method;  // the default calibration: 0.26 mm/px, 6.35 mm beads = 24.4 px
  Tracked r;
  r.result = pipeline::track_footage(o, [&](const io::Frame&, const FrameDetections& d) { r.detections.push_back(d); });
  return r;
}

Tracked track(const std::string& kind, const std::string& method) { return track_folder(data(kind), method); }

/// The frames of `kind` played forward and backward (0 1 2 1 0 1 ...) to n
/// frames in a temporary folder of links, and the truth renumbered alike: the
/// motion reverses every other frame, so the tracks' predictions are off by
/// twice a frame's displacement (up to 13 px above the exit).
fs::path back_and_forth(const std::string& kind, int n, const PixelTracks& truth, PixelTracks& truth_out) {
  const fs::path dir = fs::temp_directory_path() / ("ptv_back_and_forth_" + kind + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int order[] = {0, 1, 2, 1};
  truth_out.clear();
  for (int k = 0; k < n; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    char source[32];
    std::snprintf(source, sizeof source, "frame_%05d.png", order[k % 4]);
    fs::create_symlink(data(kind) / source, dir / name);
    for (auto p : truth)
      if (p.frame == order[k % 4]) {
        p.frame = k;
        truth_out.push_back(p);
      }
  }
  return dir;
}

/// The frames of `kind` with Gaussian read noise of `sigma_dn` added (seeded,
/// so every run sees the same noise), rounded and clipped to 8 bits; clipped
/// pixels of the original (255) and their 1 px surroundings stay 255, as a
/// camera's saturated highlight would. In a temporary folder.
fs::path with_noise(const std::string& kind, double sigma_dn) {
  const fs::path dir = fs::temp_directory_path() / ("ptv_noisy_" + kind + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  cv::RNG rng(20261222);
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    const cv::Mat frame = cv::imread((data(kind) / name).string(), cv::IMREAD_GRAYSCALE);
    cv::Mat clipped;
    cv::dilate(frame >= 255, clipped, cv::Mat::ones(3, 3, CV_8U));
    cv::Mat f, noise(frame.size(), CV_32F);
    frame.convertTo(f, CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0, sigma_dn);
    cv::Mat out;
    cv::Mat(f + noise).convertTo(out, CV_8U);
    out.setTo(255, clipped);
    cv::imwrite((dir / name).string(), out);
  }
  return dir;
}

/// What mode auto decided on the first frame (run.json's tracking_summary.decided).
std::string decided_method(const Tracked& r) {
  const auto& d = r.result.summary.at("decided");
  std::printf("  decided: %s; %s\n", d.at("radius").at("reason").get<std::string>().c_str(),
              d.at("refinement").at("reason").get<std::string>().c_str());
  return d.at("refinement").at("chosen").get<std::string>();
}

synth::DetectionScore score(const Tracked& r, const PixelTracks& truth, const char* label) {
  const auto s = synth::score_detections(r.detections, truth, kW, kH);
  std::printf("[%s] true %zu found %zu matched %zu recall %.4f precision %.4f rmse %.4f px bias (%+.3f, %+.3f) px\n",
              label, s.n_true, s.n_found, s.n_matched, s.recall, s.precision, s.rmse_px, s.bias_x_px, s.bias_y_px);
  return s;
}

/// The most true disks plain cv::HoughCircles matches on frame 0 over a sweep
/// of its parameters (both gradient methods), the radius range the pipeline
/// searches (calibration +-15 %).
std::size_t hough_best_matched(const std::string& kind, const PixelTracks& truth) {
  const cv::Mat image = cv::imread((data(kind) / "frame_00000.png").string(), cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(image.empty());
  PixelTracks truth0;
  for (const auto& p : truth)
    if (p.frame == 0) truth0.push_back(p);
  std::size_t best = 0;
  std::string best_setting;
  for (double sigma : {1.0, 2.0}) {
    cv::Mat smooth;
    cv::GaussianBlur(image, smooth, cv::Size(), sigma);
    auto attempt = [&](int method, double p1, double p2) {
      std::vector<cv::Vec3f> circles;
      cv::HoughCircles(smooth, circles, method, 1, 0.7 * 24.42, p1, p2, 10, 14);
      FrameDetections fd{0, {}};
      for (const auto& c : circles) fd.detections.push_back({c[0], c[1], c[2], 1});
      const auto s = synth::score_detections({fd}, truth0, kW, kH);
      if (s.n_matched > best) {
        best = s.n_matched;
        char text[160];
        std::snprintf(text, sizeof text, "blur sigma %.3g px, %s, param1 %.3g, param2 %.3g", sigma,
                      method == cv::HOUGH_GRADIENT ? "HOUGH_GRADIENT" : "HOUGH_GRADIENT_ALT", p1, p2);
        best_setting = text;
      }
    };
    for (double p1 : {10.0, 20.0, 40.0, 80.0})
      for (double p2 : {3.0, 5.0, 8.0, 12.0, 20.0}) attempt(cv::HOUGH_GRADIENT, p1, p2);
    for (double p2 : {0.5, 0.7, 0.85}) attempt(cv::HOUGH_GRADIENT_ALT, 150, p2);
  }
  std::printf("[%s] plain HoughCircles at its best (%s): %zu matched on frame 0\n", kind.c_str(), best_setting.c_str(),
              best);
  return best;
}

std::size_t matched_on_frame0(const Tracked& r, const PixelTracks& truth) {
  PixelTracks truth0;
  for (const auto& p : truth)
    if (p.frame == 0) truth0.push_back(p);
  const auto s = synth::score_detections({r.detections.at(0)}, truth0, kW, kH);
  std::printf("  the pipeline matches %zu of %zu on frame 0\n", s.n_matched, s.n_true);
  return s.n_matched;
}

}  // namespace

// Back-lit, touching disks in large crystalline regions, light read noise.
TEST(IndependentFootage, BackLitDenseCrystal) {
  const auto truth = read_truth(data("backlit_dense") / "gt.csv");
  const Tracked model = track("backlit_dense", "");
  EXPECT_EQ(decided_method(model), "model");
  const auto s = score(model, truth, "backlit_dense, no flags (model decided)");
  const auto links = synth::score_links(model.result.pixels, truth, kW, kH);
  std::printf("[backlit_dense, no flags] links %zu/%zu (%.4f), %zu identity switches\n", links.reproduced,
              links.true_links, links.fraction_reproduced, links.identity_switches);
  // Guards (measured with no flags, the model decided and fitted in full in every frame: recall 1.000,
  // precision 1.000, RMSE 0.023 px, links 1.000, 0 switches).
  expect_tiers("recall", s.recall, Better::Higher, {0.995}, 0.999);
  expect_tiers("precision", s.precision, Better::Higher, {0.995}, 0.999);
  expect_tiers("rmse_px (clean)", s.rmse_px, Better::Lower, {0.05}, 0.03);
  expect_tiers("links reproduced", links.fraction_reproduced, Better::Higher, {0.995}, 0.999);
  expect_tiers("identity switches", static_cast<double>(links.identity_switches), Better::Lower, {0}, 0);
  test::expect_figure("indep_dense_rmse_px", test::fixed_text(s.rmse_px, 4));  // quoted by README.md
  EXPECT_GE(matched_on_frame0(model, truth), hough_best_matched("backlit_dense", truth));

  // The whole chain: region A statistics of the tracks against those of the
  // true tracks, through the same analysis code (exit at (416, 858) px, meta.json).
  calib::Calibration cal = model.result.calibration;
  cal.exit_px = std::array<double, 2>{416.0, 858.0};
  RunInfo info;
  info.source_kind = "synthetic";
  const auto params = analysis::stats_params(Config(), info);
  const auto measured = analysis::region_stats(calib::to_physical(model.result.pixels, cal, kW, kH, info), params);
  const auto reference = analysis::region_stats(calib::to_physical(truth, cal, kW, kH, info), params);
  ASSERT_TRUE(measured.phi && reference.phi && measured.tgx_mm2_s2 && reference.tgx_mm2_s2);
  const double tgx_rel = *measured.tgx_mm2_s2 / *reference.tgx_mm2_s2 - 1;
  std::printf("[backlit_dense, no flags] chain: phi %.5f vs %.5f true, Tgx %.2f vs %.2f mm^2/s^2 (%+.2f%%)\n",
              *measured.phi, *reference.phi, *measured.tgx_mm2_s2, *reference.tgx_mm2_s2, 100 * tgx_rel);
  // Guards, 1.5x the values measured over these 3 frames on 2026-12-22 (phi -9.6e-5, Tgx -0.49 %).
  expect_tiers("|phi - phi_true| in region A", std::abs(*measured.phi - *reference.phi), Better::Lower, {0.01},
               0.00015);
  expect_tiers("|Tgx / Tgx_true - 1|", std::abs(tgx_rel), Better::Lower, {0.05}, 0.0075);
  test::expect_figure("indep_dense_phi", test::fixed_text(*measured.phi, 5));
  test::expect_figure("indep_dense_phi_true", test::fixed_text(*reference.phi, 5));
  test::expect_figure("indep_dense_tgx", (tgx_rel >= 0 ? "+" : "") + test::fixed_text(100 * tgx_rel, 2) + "%");

  // The outline method (mode balanced's), for the README's table; it misses touching disks.
  const auto outline = score(track("backlit_dense", "outline"), truth, "backlit_dense, outline");
  test::expect_figure("indep_dense_outline_recall", test::fixed_text(100 * outline.recall, 1) + "%");
  test::expect_figure("indep_dense_outline_rmse_px", test::fixed_text(outline.rmse_px, 3));
}

// The same crystal with the motion reversing every other frame, no flags and
// mode fast: the guided frames meet tracks that mispredict by up to 13 px
// above the exit. A group of touching particles lost together is searched
// (the last full detection explained its place) and a fit left between two
// particles is a loss whose place is searched, so nothing stays lost.
TEST(IndependentFootage, BackLitDenseCrystalPlayedBackAndForth) {
  PixelTracks truth;
  const fs::path dir = back_and_forth("backlit_dense", 32, read_truth(data("backlit_dense") / "gt.csv"), truth);
  for (const std::string mode : {"auto", "fast"}) {
    const Tracked r = track_folder(dir, "", mode);
    const auto s = score(r, truth, ("backlit_dense back and forth, 32 frames, mode " + mode).c_str());
    // Guards (measured 2026-12-22: auto recall 1.000, RMSE 0.027 px; fast 1.000, 0.026 px; before
    // the searches: recall 0.990 and 0.989, RMSE 0.056 and 0.076 px over 64 frames).
    expect_tiers("recall", s.recall, Better::Higher, {0.995}, 0.999);
    expect_tiers("precision", s.precision, Better::Higher, {0.995}, 0.999);
    expect_tiers("rmse_px (clean)", s.rmse_px, Better::Lower, {0.05}, 0.035);
  }
  fs::remove_all(dir);
}

// Back-lit, strongly defocused (edge sigma 2 px + 1.2 px PSF), shot and read noise.
TEST(IndependentFootage, BackLitStronglyDefocused) {
  const auto truth = read_truth(data("backlit_soft") / "gt.csv");
  const Tracked model = track("backlit_soft", "");
  EXPECT_EQ(decided_method(model), "model");
  const auto s = score(model, truth, "backlit_soft, no flags (model decided)");
  // Guards (measured: recall 1.000, precision 1.000, RMSE 0.257 px); precision has no target here.
  expect_tiers("recall", s.recall, Better::Higher, {0.99}, 0.995);
  EXPECT_GE(s.precision, 0.995) << "precision (regression guard)";
  expect_tiers("rmse_px", s.rmse_px, Better::Lower, {0.3}, 0.28);
  test::expect_figure("indep_soft_rmse_px", test::fixed_text(s.rmse_px, 3));
  EXPECT_GE(matched_on_frame0(model, truth), hough_best_matched("backlit_soft", truth));
  const auto outline = score(track("backlit_soft", "outline"), truth, "backlit_soft, outline");
  test::expect_figure("indep_soft_outline_recall", test::fixed_text(100 * outline.recall, 1) + "%");
  test::expect_figure("indep_soft_outline_rmse_px", test::fixed_text(outline.rmse_px, 2));
}

// The front-lit tiers: RMSE target 0.15 px and bias 0.05 px per axis (the issue's),
// guards rmse_guard_px and 0.025 px; recall and precision only guarded (no target here).
static void expect_front_lit_tiers(const synth::DetectionScore& s, double rmse_guard_px) {
  EXPECT_GE(s.recall, 0.995) << "recall (regression guard)";
  EXPECT_GE(s.precision, 0.995) << "precision (regression guard)";
  expect_tiers("rmse_px", s.rmse_px, Better::Lower, {0.15}, rmse_guard_px);
  expect_tiers("|bias_x_px|", std::abs(s.bias_x_px), Better::Lower, {0.05}, 0.025);
  expect_tiers("|bias_y_px|", std::abs(s.bias_y_px), Better::Lower, {0.05}, 0.025);
}

// Front-lit steel: shaded body, dark rim, highlight displaced towards a point
// light (so the offset varies over the field), shot noise, vignetting.
TEST(IndependentFootage, FrontLitShadedSteel) {
  const auto truth = read_truth(data("frontlit_specular") / "gt.csv");
  const Tracked model = track("frontlit_specular", "");
  EXPECT_EQ(decided_method(model), "model");
  const auto s = score(model, truth, "frontlit_specular, no flags (model decided)");
  // Guards (measured 2026-12-22, the shading fit holding its bounds, the ambient body fading to
  // the background at the limb: recall 1.000, RMSE 0.0590 px, bias (-0.013, -0.020) px; while
  // the fit stalled on its bounds 0.0608 px, (-0.010, -0.011) px, and with one shared rim
  // profile 0.162 px, (-0.048, -0.132) px). RMSE guarded at 1.3x; the biases at 0.025 px.
  // Recall and precision have no target here.
  expect_front_lit_tiers(s, 0.08);
  test::expect_figure("indep_frontlit_rmse_px", test::fixed_text(s.rmse_px, 3));
  test::expect_figure("indep_frontlit_bias_x_px", test::fixed_text(s.bias_x_px, 2));
  test::expect_figure("indep_frontlit_bias_y_px", test::fixed_text(s.bias_y_px, 2));
  EXPECT_GE(matched_on_frame0(model, truth), hough_best_matched("frontlit_specular", truth));
  score(track("frontlit_specular", "outline"), truth, "frontlit_specular, outline");
}

// The same steel with 6 DN of Gaussian noise added: the "noisy" front-lit
// case, no flags.
TEST(IndependentFootage, FrontLitShadedSteelNoisy) {
  const auto truth = read_truth(data("frontlit_specular") / "gt.csv");
  const fs::path dir = with_noise("frontlit_specular", 6.0);
  const Tracked model = track_folder(dir, "");
  fs::remove_all(dir);
  EXPECT_EQ(decided_method(model), "model");
  const auto s = score(model, truth, "frontlit_specular + 6 DN noise, no flags (model decided)");
  // Guards (measured 2026-12-22: RMSE 0.0629 px, bias (-0.015, -0.022) px; before the
  // shading fit held its bounds 0.104 px, +0.08 px on y; the fit holding them but the
  // decision's bound at 0.05 r chose the outline, 0.63 px, (-0.16, -0.55) px). RMSE guarded
  // at 1.3x, the biases at 0.025 px as the clean case.
  expect_front_lit_tiers(s, 0.082);
  test::expect_figure("indep_frontlit_noisy_rmse_px", test::fixed_text(s.rmse_px, 3));
}
