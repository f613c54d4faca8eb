// Accuracy of detect() against synth's rendered ground truth (label accuracy).
//
// Frames: 300 x 300 crops of dense packings (phi = 0.80, r = 12.2 px, i.e. the
// paper's 24.4 px beads, touching), three seeds per case. Targets are the
// product's (docs/imaging.md): clean back-lit recall and precision >= 99.5 %,
// centre RMSE <= 0.05 px; noisy / blurred / front-lit specular RMSE <= 0.15 px.
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "ptv/imaging/detect.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "../common/tiers.hpp"

namespace ptv::imaging {
namespace {

constexpr int kSize = 300;
constexpr double kRadius = 12.2;

DetectParams default_params() {
  DetectParams p;
  p.r_min_px = 0.85 * kRadius;  // what detect_params gives for a +-15 % tolerance
  p.r_max_px = 1.15 * kRadius;
  return p;
}

struct Case {
  synth::RenderedAppearance look;
  DetectParams params = default_params();
  const calib::Masks* masks = nullptr;
  double r_spread_px = 0.0;
  double phi = 0.80;
};

synth::DetectionScore run(const Case& c, const char* name, int n_frames = 3) {
  PixelTracks truth;
  std::vector<FrameDetections> found;
  for (int k = 0; k < n_frames; ++k) {
    const std::uint64_t seed = 100 + k;
    const auto disks = synth::dense_packing(kSize, kSize, kRadius, c.phi, seed, c.r_spread_px);
    synth::RenderOptions o;
    o.width = o.height = kSize;
    o.appearance = c.look;
    o.seed = seed;
    const cv::Mat img = synth::render_frame(disks, o, k);
    for (std::size_t i = 0; i < disks.size(); ++i)
      if (!c.masks || c.masks->allows(disks[i].x, disks[i].y))
        truth.push_back({k, static_cast<std::int64_t>(i), disks[i].x, disks[i].y, disks[i].r, 1.0});
    found.push_back(detect(img, k, c.params, c.masks));
  }
  const auto s = synth::score_detections(found, truth, kSize, kSize);
  std::printf("[%s] true %zu found %zu matched %zu recall %.4f precision %.4f rmse %.4f px max %.3f px\n", name,
              s.n_true, s.n_found, s.n_matched, s.recall, s.precision, s.rmse_px, s.max_error_px);
  return s;
}

synth::RenderedAppearance front_lit() {
  synth::RenderedAppearance a;
  a.lighting = synth::Lighting::FrontLitSpecular;
  a.background = 0.3;
  a.disk = 0.55;
  a.rim = 0.08;
  a.rim_width_px = 2.0;
  a.highlight = 1.0;
  a.highlight_radius_frac = 0.25;
  a.highlight_offset_frac = {0.25, -0.2};  // off-centre highlight
  return a;
}

// One accuracy case: footage, the product's targets (docs/imaging.md) and the
// regression guards. Guards (measured 2026-12-22, every case found all its
// disks: recall = precision = 1): recall and precision >= 0.997 (at most one
// of the ~370 disks lost or invented), centre RMSE <= 1.3 x the measured value.
struct AccuracyCase {
  const char* name;
  Case footage;
  double target_rmse_px, guard_rmse_px;
  bool motion_flow = false;  ///< synth's flow with the shutter open (the footage's look is ignored)
  int n_frames = 3;
};

std::ostream& operator<<(std::ostream& os, const AccuracyCase& c) { return os << c.name; }

const calib::Masks& obstacle_and_label_masks() {
  static const calib::Masks m = [] {
    calib::Masks k;
    k.exclude_circles_px.push_back({150, 150, 60});                  // an obstacle
    k.exclude_polygons_px.push_back({0, 0, 300, 0, 300, 40, 0, 40});  // a label strip at the top
    return k;
  }();
  return m;
}

Case noisy() {
  Case c;
  c.look.noise_sigma = 0.05;  // 5 % of full scale, SNR ~14 on the disk contrast
  return c;
}
Case blurred() {
  Case c;
  c.look.blur_sigma_px = 1.5;
  c.look.noise_sigma = 0.01;
  return c;
}
Case gradient() {
  Case c;
  c.look.gradient = 0.5;  // 50 % brighter on one side
  c.look.gradient_angle_rad = 0.6;
  return c;
}
Case sixteen_bit_dim() {
  Case c;
  c.look.bit_depth = 16;
  c.look.background = 0.30;  // a dim exposure: the detector must not assume full range
  c.look.disk = 0.10;
  c.look.noise_sigma = 0.005;
  return c;
}
Case front_lit_noisy() {
  Case c;
  c.look = front_lit();
  c.look.noise_sigma = 0.03;
  return c;
}
// Blur + noise on front-lit frames: the holes of the packing, ringed by their
// neighbours' dark rims, must not be taken for disks.
Case front_lit_blurred_noisy() {
  Case c = front_lit_noisy();
  c.look.blur_sigma_px = 1.0;
  return c;
}
Case front_lit_dark_background() {
  Case c;
  c.look = front_lit();
  c.look.background = 0.08;  // rim barely darker than the background
  c.look.rim = 0.04;
  c.look.noise_sigma = 0.02;
  return c;
}
Case polydisperse() {
  Case c;
  c.r_spread_px = 1.2;  // r uniform in [11.0, 13.4] px, inside [0.85, 1.15] * 12.2
  c.phi = 0.72;         // close to the densest such a spread allows
  return c;
}
Case masked() {
  Case c;
  c.masks = &obstacle_and_label_masks();
  return c;
}

// Moving disks (synth's silo-like flow, up to 4 px/frame) with the shutter open
// for a whole frame interval: smeared along their velocity, truth at mid-exposure.
synth::DetectionScore run_motion_blur() {
  const auto truth = synth::flow_tracks(kSize, kSize, kRadius, 0.80, 4, 4.0, 5);
  std::vector<std::int64_t> frames;
  const auto per_frame = synth::disks_by_frame(truth, &frames);
  synth::RenderOptions o;
  o.width = o.height = kSize;
  o.appearance.exposure_frames = 1.0;
  o.appearance.noise_sigma = 0.01;
  std::vector<FrameDetections> found;
  for (std::size_t k = 0; k < per_frame.size(); ++k)
    found.push_back(detect(synth::render_frame(per_frame[k], o, frames[k]), frames[k], default_params()));
  const auto s = synth::score_detections(found, truth, kSize, kSize);
  std::printf("[motion blur] true %zu matched %zu recall %.4f precision %.4f rmse %.4f px max %.3f px\n", s.n_true,
              s.n_matched, s.recall, s.precision, s.rmse_px, s.max_error_px);
  return s;
}

// Measured RMSE (2026-12-22) in each case's comment; guard = 1.3 x that, rounded up.
const AccuracyCase kCases[] = {
    {"CleanBackLitDensePacking", {}, 0.05, 0.043},                // 0.0329 px
    {"NoisyBackLit", noisy(), 0.15, 0.053},                       // 0.0401 px
    {"BlurredBackLit", blurred(), 0.15, 0.143},                   // 0.1098 px
    {"IlluminationGradient", gradient(), 0.05, 0.043},            // 0.0326 px
    {"SixteenBitLowContrast", sixteen_bit_dim(), 0.05, 0.045},    // 0.0343 px
    {"FrontLitSpecularOffCentreHighlight", front_lit_noisy(), 0.15, 0.037},  // 0.0284 px
    {"FrontLitBlurredNoisy", front_lit_blurred_noisy(), 0.15, 0.097},       // 0.0746 px
    {"FrontLitOnDarkBackground", front_lit_dark_background(), 0.15, 0.026},  // 0.0199 px
    {"PolydisperseWithinTheRadiusRange", polydisperse(), 0.05, 0.034},       // 0.0261 px
    {"MotionBlurInFlow", {}, 0.15, 0.047, true},                             // 0.0356 px
    {"MasksAreRespected", masked(), 0.05, 0.043, false, 1},                  // 0.0328 px, 93 disks
};

class DetectAccuracyCase : public ::testing::TestWithParam<AccuracyCase> {};

TEST_P(DetectAccuracyCase, TargetsAndGuards) {
  using test::Better;
  const AccuracyCase& c = GetParam();
  const auto s = c.motion_flow ? run_motion_blur() : run(c.footage, c.name, c.n_frames);
  test::expect_tiers("recall", s.recall, Better::Higher, {0.995}, 0.997);
  test::expect_tiers("precision", s.precision, Better::Higher, {0.995}, 0.997);
  test::expect_tiers("rmse_px", s.rmse_px, Better::Lower, {c.target_rmse_px}, c.guard_rmse_px);
}

INSTANTIATE_TEST_SUITE_P(DetectAccuracy, DetectAccuracyCase, ::testing::ValuesIn(kCases),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(DetectAccuracy, PolarityAutoDecidesFromTheImage) {
  const auto disks = synth::dense_packing(kSize, kSize, kRadius, 0.80, 7);
  synth::RenderOptions o;
  o.width = o.height = kSize;
  EXPECT_EQ(estimate_polarity(synth::render_frame(disks, o, 0), default_params()), Polarity::DarkOnBright);
  o.appearance = front_lit();
  EXPECT_EQ(estimate_polarity(synth::render_frame(disks, o, 0), default_params()), Polarity::BrightOnDark);
  // Auto and the explicit polarity give the same detections.
  DetectParams explicit_p = default_params();
  explicit_p.polarity = Polarity::BrightOnDark;
  const cv::Mat img = synth::render_frame(disks, o, 0);
  const auto a = detect(img, 0, default_params()), b = detect(img, 0, explicit_p);
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.detections[i].x, b.detections[i].x);
    EXPECT_DOUBLE_EQ(a.detections[i].y, b.detections[i].y);
  }
}

// Nothing is found inside the masks (what is allowed is still found: the
// MasksAreRespected case above).
TEST(DetectAccuracy, NothingInsideTheMasks) {
  const calib::Masks& m = obstacle_and_label_masks();
  const auto disks = synth::dense_packing(kSize, kSize, kRadius, 0.80, 100);
  synth::RenderOptions o;
  o.width = o.height = kSize;
  o.seed = 100;
  for (const auto& d : detect(synth::render_frame(disks, o, 0), 0, default_params(), &m).detections)
    EXPECT_TRUE(m.allows(d.x, d.y)) << d.x << ", " << d.y;
}

// Front-lit steel: the specular highlight sits off-centre (+x, -y here), so
// intensity centroids are pulled toward it while the outline is not. This is
// why the outline is the default. (Centroid weights are clipped at the 99th
// percentile, which limits the pull; the bias is still several times the
// outline's error.)
TEST(DetectAccuracy, CentroidIsBiasedTowardFrontLitHighlight) {
  const auto disks = synth::dense_packing(kSize, kSize, kRadius, 0.80, 11);
  synth::RenderOptions o;
  o.width = o.height = kSize;
  o.appearance = front_lit();
  const cv::Mat img = synth::render_frame(disks, o, 0);
  auto mean_error = [&](Refinement method) {
    DetectParams p = default_params();
    p.refinement = method;
    double ex = 0, ey = 0, e2 = 0;
    int n = 0;
    for (const auto& d : detect(img, 0, p).detections) {
      for (const auto& t : disks)
        if (std::hypot(d.x - t.x, d.y - t.y) < t.r) {
          ex += d.x - t.x;
          ey += d.y - t.y;
          e2 += (d.x - t.x) * (d.x - t.x) + (d.y - t.y) * (d.y - t.y);
          ++n;
        }
    }
    EXPECT_GT(n, 100);
    return std::array<double, 3>{ex / n, ey / n, std::sqrt(e2 / n)};
  };
  const auto c = mean_error(Refinement::Centroid), o_err = mean_error(Refinement::Outline);
  std::printf("[front-lit bias] centroid mean (%.3f, %.3f) rms %.3f px; outline mean (%.3f, %.3f) rms %.3f px\n", c[0],
              c[1], c[2], o_err[0], o_err[1], o_err[2]);
  EXPECT_GT(c[0], 0.05);  // toward the highlight
  EXPECT_LT(c[1], -0.05);
  EXPECT_LT(std::hypot(o_err[0], o_err[1]), 0.02);
  EXPECT_GT(c[2], 3 * o_err[2]);
}

// The accuracy a user pays for: Hough alone is ~10x worse than the outline.
TEST(DetectAccuracy, RefinementMethodsRankedOnCleanFrames) {
  Case none, centroid;
  none.params.refinement = Refinement::None;
  centroid.params.refinement = Refinement::Centroid;
  const double e_none = run(none, "hough only", 1).rmse_px;
  const double e_centroid = run(centroid, "centroid", 1).rmse_px;
  const double e_outline = run({}, "outline", 1).rmse_px;
  EXPECT_GT(e_none, 0.3);
  EXPECT_LT(e_outline, e_centroid);
  EXPECT_LT(e_centroid, e_none);
}

}  // namespace
}  // namespace ptv::imaging
