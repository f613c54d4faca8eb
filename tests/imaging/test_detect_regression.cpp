// Regression on real footage (label regression): the PeGS photoelastic-disk
// photo (tests/data/real/pegs-disks, PeGS licence). No ground truth comes with
// it; the expected counts were verified by eye on `ptv detect --overlay`
// (29 disks: 15 small, r ~ 52 px, and 14 large, r ~ 74 px; every disk circled,
// nothing else). This test catches unintended change, it does not prove accuracy.
//
//   ptv detect tests/data/real/pegs-disks/Step09-0001.jpg -o out --channel red --radius-px 45,85 --overlay
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "ptv/imaging/detect.hpp"
#include "../common/figures.hpp"

namespace ptv::imaging {
namespace {

TEST(DetectRegression, PegsPhotoelasticDisksCountedByEye) {
  const std::string path = std::string(PTV_SOURCE_DIR) + "/tests/data/real/pegs-disks/Step09-0001.jpg";
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty()) << path;
  cv::Mat red;
  cv::extractChannel(bgr, red, 2);  // the particles show in the red channel
  DetectParams p;
  p.r_min_px = 45;
  p.r_max_px = 85;
  const auto fd = detect(red, 0, p);
  int small = 0, large = 0, good = 0;
  for (const auto& d : fd.detections) {
    (d.r < 63 ? small : large)++;
    good += d.quality >= 0.6;
    EXPECT_TRUE(std::abs(d.r - 51.6) < 3 || std::abs(d.r - 73.5) < 3) << "r = " << d.r << " at " << d.x << ", " << d.y;
  }
  test::expect_figure("pegs_found", std::to_string(fd.detections.size()));  // quoted by README.md
  test::expect_figure("pegs_small", std::to_string(small));
  test::expect_figure("pegs_large", std::to_string(large));
  EXPECT_NEAR(static_cast<double>(fd.detections.size()), 29, 1);
  EXPECT_NEAR(small, 15, 1);
  EXPECT_NEAR(large, 14, 1);
  EXPECT_GE(good, 27);
}

}  // namespace
}  // namespace ptv::imaging
