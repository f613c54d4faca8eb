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
// Two tiers per figure, both asserted on every run (tests/common/tiers.hpp):
// the product target (issue 10, never loosened; the ones not met yet declared
// as known misses) and a regression guard near the value measured on
// 2026-12-22: recall and precision of 1 guarded at 0.997 (one disk of ~370),
// a met RMSE at 1.3x its value (at most the target), a missed figure at the
// guard it had when the test was written (never loosened).
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "ptv/imaging/detector.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "../common/tiers.hpp"

namespace ptv::imaging {
namespace {

constexpr int kSize = 300;
constexpr double kRadius = 12.2;

using test::Better;
using test::Target;

/// A figure's target and guard.
struct Tier {
  Target target;
  double guard;
};

/// What a score must meet; an unset figure is not checked (|bias| on each axis).
struct Expected {
  std::optional<Tier> recall, precision, rmse_px, abs_bias_px;
};

struct Footage {
  synth::RenderedAppearance look;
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

void check(const synth::DetectionScore& s, const Expected& e) {
  const auto one = [](const char* what, double value, const std::optional<Tier>& t, Better better) {
    if (t) test::expect_tiers(what, value, better, t->target, t->guard);
  };
  one("recall", s.recall, e.recall, Better::Higher);
  one("precision", s.precision, e.precision, Better::Higher);
  one("rmse_px", s.rmse_px, e.rmse_px, Better::Lower);
  one("|bias_x_px|", std::abs(s.bias_x_px), e.abs_bias_px, Better::Lower);
  one("|bias_y_px|", std::abs(s.bias_y_px), e.abs_bias_px, Better::Lower);
}


// Product targets (issue 10): recall and precision >= 0.995 (defocused:
// recall >= 0.99); centre RMSE <= 0.05 px clean back-lit, 0.15 px noisy or
// front-lit, 0.3 px defocused; |bias| <= 0.05 px on each axis front-lit.
constexpr double kRate = 0.995, kRateDefocused = 0.99;
constexpr double kRmseClean = 0.05, kRmseNoisy = 0.15, kRmseFrontLit = 0.15, kRmseDefocused = 0.3, kBias = 0.05;
// Guard of a recall or precision measured at 1.
constexpr double kAllFound = 0.997;

Footage back_lit_crystal() { return {synth::RenderedAppearance{}, crystal(200)}; }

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

Footage noisy_crystal() {
  Footage f{synth::RenderedAppearance{}, crystal(500)};
  f.look.noise_sigma = 0.03;  // 7.7 grey levels at 8 bit
  return f;
}

Footage defocused_crystal() {
  Footage f{synth::RenderedAppearance{}, crystal(400)};
  f.look.blur_sigma_px = 2.0;
  return f;
}

TEST(DetectFootage, BackLitCrystalOutline) {
  // Measured: recall 0.5785 (Hough's votes are weak where only the triangular
  // holes stay bright), precision 1, rmse 0.0489 px (the guard is the target).
  check(run(back_lit_crystal(), Refinement::Outline, "back-lit crystal"),
        {{{Target::missed(kRate), 0.55}}, {{{kRate}, kAllFound}}, {{{kRmseClean}, 0.05}}, {}});
}
TEST(DetectFootage, BackLitCrystalModel) {
  // Measured: recall 1, precision 1, rmse 0.0125 px.
  check(run(back_lit_crystal(), Refinement::Model, "back-lit crystal"),
        {{{{kRate}, kAllFound}}, {{{kRate}, kAllFound}}, {{{kRmseClean}, 0.017}}, {}});
}
TEST(DetectFootage, NoisyBackLitCrystalOutline) {
  // Measured: recall 0.639, precision 1, rmse 0.0497 px.
  check(run(noisy_crystal(), Refinement::Outline, "noisy back-lit crystal"),
        {{{Target::missed(kRate), 0.60}}, {{{kRate}, kAllFound}}, {{{kRmseNoisy}, 0.065}}, {}});
}
TEST(DetectFootage, NoisyBackLitCrystalModel) {
  // Measured: recall 1, precision 1, rmse 0.0126 px (issue 25: the guard of
  // 0.03 px ran only when the 0.15 px target was missed, so 11x passed).
  check(run(noisy_crystal(), Refinement::Model, "noisy back-lit crystal"),
        {{{{kRate}, kAllFound}}, {{{kRate}, kAllFound}}, {{{kRmseNoisy}, 0.017}}, {}});
}
TEST(DetectFootage, PointLitCrystalOutline) {
  // Measured: recall 1, precision 1, rmse 0.609 px, bias (+0.400, +0.436) px: the
  // outline follows the lit side, toward the light (lower right of the crop).
  check(run(point_lit_crystal(kLightOverCameraCentre), Refinement::Outline, "point-lit crystal"),
        {{{{kRate}, kAllFound}}, {{{kRate}, kAllFound}}, {{Target::missed(kRmseFrontLit), 0.70}},
         {{Target::missed(kBias), 0.50}}});
}
TEST(DetectFootage, PointLitCrystalModel) {
  // Measured: recall 1, precision 1, rmse 0.0282 px, bias (-0.015, -0.017) px
  // (0.0756 px, bias (+0.050, +0.055) while the shading fit pushed against its
  // bounds and stalled; guards 1.3x).
  check(run(point_lit_crystal(kLightOverCameraCentre), Refinement::Model, "point-lit crystal"),
        {{{{kRate}, kAllFound}}, {{{kRate}, kAllFound}}, {{{kRmseFrontLit}, 0.037}},
         {{{kBias}, 0.022}}});
}
TEST(DetectFootage, PointLitFromUpperLeftOutline) {
  // Measured: recall 0.9973 (one disk of 369 missed; guard 0.996: 1.5x the
  // misses), precision 1, rmse 0.263 px, bias (-0.129, -0.121) px.
  check(run(point_lit_crystal(kLightUpperLeft), Refinement::Outline, "point-lit upper left"),
        {{{{kRate}, 0.996}}, {{{kRate}, kAllFound}}, {{Target::missed(kRmseFrontLit), 0.32}},
         {{Target::missed(kBias), 0.16}}});
}
TEST(DetectFootage, PointLitFromUpperLeftModel) {
  // Measured: recall 0.9973, precision 1, rmse 0.197 px, bias (-0.064,
  // -0.063) px. The shaded appearance is not learned on frames 0 and 1: there
  // the outline's detections stand (before, the model gave none: recall
  // 0.339); frame 2 learns it (light fitted at (-301, -302, 596) px).
  check(run(point_lit_crystal(kLightUpperLeft), Refinement::Model, "point-lit upper left"),
        {{{{kRate}, 0.996}}, {{{kRate}, kAllFound}}, {{Target::missed(kRmseFrontLit), 0.21}},
         {{Target::missed(kBias), 0.08}}});
}
TEST(DetectFootage, DefocusedCrystalOutline) {
  // Measured: recall 0.369, rmse 0.356 px.
  check(run(defocused_crystal(), Refinement::Outline, "defocused crystal"),
        {{{Target::missed(kRateDefocused), 0.33}}, {}, {{Target::missed(kRmseDefocused), 0.42}}, {}});
}
TEST(DetectFootage, DefocusedCrystalModel) {
  // Measured: recall 1, rmse 0.248 px.
  check(run(defocused_crystal(), Refinement::Model, "defocused crystal"),
        {{{{kRateDefocused}, kAllFound}}, {}, {{{kRmseDefocused}, 0.28}}, {}});
}

}  // namespace
}  // namespace ptv::imaging
