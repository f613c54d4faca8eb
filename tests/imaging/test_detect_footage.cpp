// Accuracy of detection on the kinds of footage the independent renderer
// showed ours lacked (issue 10), rendered by synth with known truth (label
// accuracy): triangular crystals of (nearly) touching disks, back-lit, clean
// and noisy; the same crystals front-lit by a point light at a finite
// distance (shaded spheres, highlight offset varying across the field, rim
// near the background); back-lit and strongly defocused (PSF sigma wider than
// the edge). The point-lit model cases take ~25 s each: learning the shaded
// appearance on the first frame is that slow.
//
// Frames: 300 x 300 px crops, r = 12.2 px (24.4 px beads), three frames per
// sequence through one imaging::Detector (method "model" learns the
// appearance on the first frame), for the model and the default outline method.
//
// Two tiers per figure. The product target (issue 10, never loosened): where
// it is met it is asserted; where it is not, the test prints "target NOT MET"
// with the figure and asserts the regression guard instead, set just beyond
// the value measured when the test was written, so a change that makes
// things worse fails.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "ptv/imaging/detector.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"

namespace ptv::imaging {
namespace {

constexpr int kSize = 300;
constexpr double kRadius = 12.2;

/// Bounds a score must meet; an unset field is not checked.
struct Bounds {
  std::optional<double> min_recall, min_precision, max_rmse_px, max_abs_bias_px;
};

struct Footage {
  synth::Appearance look;
  synth::LatticeOptions lattice;
};

synth::LatticeOptions crystal(std::uint64_t seed) {
  synth::LatticeOptions o;
  o.r_px = kRadius;
  o.gap_px = 0.1;       // neighbours nearly touch: only the triangular holes stay bright
  o.jitter_px = 0.05;
  o.grains = 3;         // a few crystals with loose boundaries between them
  o.vacancy_frac = 0.02;
  o.faults = 1;
  o.seed = seed;
  return o;
}

synth::DetectionScore run(const Footage& f, Refinement method, const std::string& name, int n_frames = 3) {
  DetectParams p;
  p.r_min_px = 0.85 * kRadius;  // what detect_params gives for a +-15 % tolerance
  p.r_max_px = 1.15 * kRadius;
  p.refinement = method;
  Detector det(p);
  PixelTracks truth;
  std::vector<FrameDetections> found;
  for (int k = 0; k < n_frames; ++k) {
    auto lo = f.lattice;
    lo.seed = f.lattice.seed + k;
    const auto disks = synth::lattice_packing(kSize, kSize, lo);
    synth::RenderOptions o;
    o.width = o.height = kSize;
    o.appearance = f.look;
    o.seed = lo.seed;
    const cv::Mat img = synth::render_frame(disks, o, k);
    for (std::size_t i = 0; i < disks.size(); ++i)
      truth.push_back({k, static_cast<std::int64_t>(i), disks[i].x, disks[i].y, disks[i].r, 1.0});
    found.push_back(det.detect(img, k));
    std::printf("  frame %d: %zu disks, %zu detections\n", k, disks.size(), found.back().detections.size());
  }
  if (method == Refinement::Model) std::printf("  learned: %s\n", to_json(det.appearance()).dump().c_str());
  const auto s = synth::score_detections(found, truth, kSize, kSize);
  std::printf("[%s, %s] true %zu found %zu matched %zu recall %.4f precision %.4f rmse %.4f px "
              "bias (%+.4f, %+.4f) px max %.3f px\n",
              name.c_str(), to_string(method).c_str(), s.n_true, s.n_found, s.n_matched, s.recall, s.precision,
              s.rmse_px, s.bias_x_px, s.bias_y_px, s.max_error_px);
  return s;
}

/// One figure against its target, else against its guard. `higher` = larger is better.
void check(const std::string& what, double value, std::optional<double> target, std::optional<double> guard,
           bool higher) {
  if (!target) return;
  const bool met = higher ? value >= *target : value <= *target;
  if (met) {
    if (higher) EXPECT_GE(value, *target) << what;
    else EXPECT_LE(value, *target) << what;
    return;
  }
  std::printf("  target NOT MET: %s = %.4f (target %s %.4f)\n", what.c_str(), value, higher ? ">=" : "<=", *target);
  ASSERT_TRUE(guard.has_value()) << what << ": target not met and no regression guard";
  if (higher) EXPECT_GE(value, *guard) << what << " (regression guard)";
  else EXPECT_LE(value, *guard) << what << " (regression guard)";
}

void check(const synth::DetectionScore& s, const Bounds& target, const Bounds& guard) {
  check("recall", s.recall, target.min_recall, guard.min_recall, true);
  check("precision", s.precision, target.min_precision, guard.min_precision, true);
  check("rmse_px", s.rmse_px, target.max_rmse_px, guard.max_rmse_px, false);
  check("|bias_x_px|", std::abs(s.bias_x_px), target.max_abs_bias_px, guard.max_abs_bias_px, false);
  check("|bias_y_px|", std::abs(s.bias_y_px), target.max_abs_bias_px, guard.max_abs_bias_px, false);
}

// Product targets (issue 10).
const Bounds kBackLitClean{0.995, 0.995, 0.05, std::nullopt};
const Bounds kFrontLitShaded{0.995, 0.995, 0.15, 0.05};
const Bounds kDefocused{0.99, std::nullopt, 0.3, std::nullopt};

Footage back_lit_crystal() { return {synth::Appearance{}, crystal(200)}; }

Footage point_lit_crystal(std::array<double, 3> light_px) {
  Footage f{synth::default_appearance(synth::Lighting::FrontLitPointLight), crystal(300)};
  f.look.light_px = light_px;
  return f;
}

// The crop is the upper-left 300 x 300 px of the 832 x 880 camera with the
// light 1500 px above its centre: highlights lean toward the lower right, more
// so at the crop's far corner.
constexpr std::array<double, 3> kLightOverCameraCentre{416, 440, 1500};
// Light low at the upper left (as in the independent footage that biased
// centres toward the light by ~0.35 px).
constexpr std::array<double, 3> kLightUpperLeft{-300, -300, 600};

const Bounds kBackLitNoisy{0.995, 0.995, 0.15, std::nullopt};

Footage noisy_crystal() {
  Footage f{synth::Appearance{}, crystal(500)};
  f.look.noise_sigma = 0.03;  // 7.7 grey levels at 8 bit
  return f;
}

Footage defocused_crystal() {
  Footage f{synth::Appearance{}, crystal(400)};
  f.look.blur_sigma_px = 2.0;
  return f;
}

TEST(DetectFootage, BackLitCrystalOutline) {
  // Measured: recall 0.579 (Hough's votes are weak where only the triangular
  // holes stay bright), precision 1, rmse 0.049 px.
  check(run(back_lit_crystal(), Refinement::Outline, "back-lit crystal"), kBackLitClean, {0.55, 0.99, 0.06, std::nullopt});
}
TEST(DetectFootage, BackLitCrystalModel) {
  // Measured: recall 1, precision 1, rmse 0.013 px.
  check(run(back_lit_crystal(), Refinement::Model, "back-lit crystal"), kBackLitClean, {0.99, 0.99, 0.03, std::nullopt});
}
TEST(DetectFootage, NoisyBackLitCrystalOutline) {
  // Measured: recall 0.639, precision 1, rmse 0.050 px.
  check(run(noisy_crystal(), Refinement::Outline, "noisy back-lit crystal"), kBackLitNoisy, {0.60, 0.99, 0.07, std::nullopt});
}
TEST(DetectFootage, NoisyBackLitCrystalModel) {
  // Measured: recall 1, precision 1, rmse 0.013 px.
  check(run(noisy_crystal(), Refinement::Model, "noisy back-lit crystal"), kBackLitNoisy, {0.99, 0.99, 0.03, std::nullopt});
}
TEST(DetectFootage, PointLitCrystalOutline) {
  // Measured: recall 1, precision 1, rmse 0.609 px, bias (+0.400, +0.436) px: the
  // outline follows the lit side, toward the light (lower right of the crop).
  check(run(point_lit_crystal(kLightOverCameraCentre), Refinement::Outline, "point-lit crystal"), kFrontLitShaded,
        {0.99, 0.99, 0.70, 0.50});
}
TEST(DetectFootage, PointLitCrystalModel) {
  // Measured: recall 1, precision 1, rmse 0.130 px, bias (+0.086, +0.091) px.
  check(run(point_lit_crystal(kLightOverCameraCentre), Refinement::Model, "point-lit crystal"), kFrontLitShaded,
        {0.99, 0.99, 0.16, 0.11});
}
TEST(DetectFootage, PointLitFromUpperLeftOutline) {
  // Measured: recall 0.997, precision 1, rmse 0.263 px, bias (-0.129, -0.121) px.
  check(run(point_lit_crystal(kLightUpperLeft), Refinement::Outline, "point-lit upper left"), kFrontLitShaded,
        {0.99, 0.99, 0.32, 0.16});
}
TEST(DetectFootage, PointLitFromUpperLeftModel) {
  // Measured: recall 0.997, precision 1, rmse 0.197 px, bias (-0.068,
  // -0.067) px. The shaded appearance is not learned on frames 0 and 1: there
  // the outline's detections stand (before, the model gave none: recall
  // 0.339); frame 2 learns it (light fitted at (-301, -302, 596) px).
  check(run(point_lit_crystal(kLightUpperLeft), Refinement::Model, "point-lit upper left"), kFrontLitShaded,
        {0.99, 0.99, 0.21, 0.08});
}
TEST(DetectFootage, DefocusedCrystalOutline) {
  // Measured: recall 0.369, rmse 0.356 px.
  check(run(defocused_crystal(), Refinement::Outline, "defocused crystal"), kDefocused, {0.33, std::nullopt, 0.42, std::nullopt});
}
TEST(DetectFootage, DefocusedCrystalModel) {
  // Measured: recall 1, rmse 0.248 px.
  check(run(defocused_crystal(), Refinement::Model, "defocused crystal"), kDefocused, {0.99, std::nullopt, 0.28, std::nullopt});
}

}  // namespace
}  // namespace ptv::imaging
