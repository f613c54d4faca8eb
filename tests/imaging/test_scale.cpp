// Choosing the scale from the footage (imaging::scan_radius, scale.hpp): on
// rendered dense packings of known radius, with the first guess right, wrong
// by 30 % either way, or absent, and on the independent strongly defocused
// footage (tests/data/independent/backlit_soft, true r = 12.21 px), where a
// rule that weighed the detections' area chose r = 50-164 px.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "ptv/imaging/scale.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"

using namespace ptv;

namespace {

cv::Mat dense_frame(double r_px, double blur_px = 0.0) {
  const auto disks = synth::dense_packing(420, 400, r_px, 0.8, 7);
  synth::RenderOptions ro;
  ro.width = 420;
  ro.height = 400;
  ro.appearance.noise_sigma = 0.01;
  ro.appearance.blur_sigma_px = blur_px;
  return synth::render_frame(disks, ro, 0);
}

imaging::DetectParams guess(double r_px) {
  imaging::DetectParams p;
  p.r_min_px = 0.85 * r_px;
  p.r_max_px = 1.15 * r_px;
  return p;
}

}  // namespace

TEST(ScanRadius, KeepsARightGuessAsGiven) {
  const auto s = imaging::scan_radius(dense_frame(12.2), 0, guess(12.2), nullptr, true);
  EXPECT_TRUE(s.kept_guess) << s.reason;
  EXPECT_DOUBLE_EQ(s.r_min_px, 0.85 * 12.2);
  EXPECT_DOUBLE_EQ(s.r_max_px, 1.15 * 12.2);
}

TEST(ScanRadius, OverrulesAGuessWrongByThirtyPercent) {
  for (double factor : {0.7, 1.3}) {
    const auto s = imaging::scan_radius(dense_frame(12.2), 0, guess(factor * 12.2), nullptr, true);
    EXPECT_FALSE(s.kept_guess) << "guess x" << factor << ": " << s.reason;
    EXPECT_NEAR(s.best().median_radius_px, 12.2, 0.3) << s.reason;
    EXPECT_LT(s.r_min_px, 12.2 * 0.95);
    EXPECT_GT(s.r_max_px, 12.2 * 1.05);
    EXPECT_GT(s.r_min_px, 12.2 * 0.7);
    EXPECT_LT(s.r_max_px, 12.2 * 1.4);
  }
}

TEST(ScanRadius, FindsSmallAndLargeDisksWithoutAGuess) {
  for (double r : {7.0, 20.0}) {
    const auto s = imaging::scan_radius(dense_frame(r), 0, guess(12.2), nullptr, false);
    EXPECT_NEAR(s.best().median_radius_px, r, 0.03 * r) << s.reason;
    EXPECT_LE(s.r_min_px, r);
    EXPECT_GE(s.r_max_px, r);
  }
}

TEST(ScanRadius, IsNotFooledByFewHugeCirclesOnDefocusedFootage) {
  const auto file = std::filesystem::path(PTV_SOURCE_DIR) / "tests/data/independent/backlit_soft/frame_00000.png";
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty()) << file;
  for (bool with_guess : {false, true}) {
    const auto s = imaging::scan_radius(image, 0, guess(12.21 * 1.3), nullptr, with_guess);
    std::printf("[backlit_soft, guess %s] %s\n", with_guess ? "x1.3" : "none", s.reason.c_str());
    EXPECT_NEAR(s.best().median_radius_px, 12.21, 1.0) << s.reason;
    EXPECT_LE(s.r_min_px, 12.21);
    EXPECT_GE(s.r_max_px, 12.21);
    EXPECT_GT(s.best().confident, 300u);
  }
}
