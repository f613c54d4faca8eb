// Unit tests of detect(): single disks with analytically known centres.
#include <cmath>

#include <gtest/gtest.h>

#include "disk_drawing.hpp"
#include "ptv/core/error.hpp"
#include "ptv/imaging/detect.hpp"

namespace ptv::imaging {
namespace {
using test::draw_disks;
using test::TestDisk;

DetectParams params_for(double r, Refinement method = Refinement::Outline) {
  DetectParams p;
  p.r_min_px = 0.85 * r;
  p.r_max_px = 1.15 * r;
  p.refinement = method;
  return p;
}

Detection only(const FrameDetections& fd) {
  EXPECT_EQ(fd.detections.size(), 1u);
  return fd.detections.at(0);
}

TEST(DetectUnit, SingleDiskAtFractionalPosition) {
  for (const auto& [x, y] : {std::pair{40.3, 37.7}, {41.5, 40.0}, {39.85, 42.25}}) {
    const cv::Mat img = draw_disks(80, 80, {{x, y, 12.2}});
    const auto fd = detect(img, 5, params_for(12.2));
    EXPECT_EQ(fd.frame, 5);
    const Detection d = only(fd);
    EXPECT_NEAR(d.x, x, 0.02);
    EXPECT_NEAR(d.y, y, 0.02);
    EXPECT_NEAR(d.r, 12.2, 0.3);
    EXPECT_GT(d.quality, 0.8);
    EXPECT_LE(d.quality, 1.0);
  }
}

// trackpy's convention test: a disk drawn at (x=7, y=13) is found at (7, 13),
// i.e. pixel (row i, col j) has its centre at x = j, y = i. (r = 5.5 px, near
// the smallest radius HoughCircles seeds reliably.)
TEST(DetectUnit, PixelConvention) {
  const cv::Mat img = draw_disks(30, 30, {{7.0, 13.0, 5.5}});
  const Detection d = only(detect(img, 0, params_for(5.5)));
  EXPECT_NEAR(d.x, 7.0, 0.03);
  EXPECT_NEAR(d.y, 13.0, 0.03);
  // And the transpose: x is the column.
  const cv::Mat t = draw_disks(30, 30, {{13.0, 7.0, 5.5}});
  const Detection e = only(detect(t, 0, params_for(5.5)));
  EXPECT_NEAR(e.x, 13.0, 0.03);
  EXPECT_NEAR(e.y, 7.0, 0.03);
}

// Large disks (longer rays than the paper's r ~ 12 px) work the same way.
TEST(DetectUnit, LargeDisk) {
  const cv::Mat img = draw_disks(260, 260, {{131.3, 127.6, 100.0}});
  const Detection d = only(detect(img, 0, params_for(100.0)));
  EXPECT_NEAR(d.x, 131.3, 0.05);
  EXPECT_NEAR(d.y, 127.6, 0.05);
  EXPECT_NEAR(d.r, 100.0, 0.5);
}

TEST(DetectUnit, BrightDiskOnDarkBackground) {
  const cv::Mat img = draw_disks(80, 80, {{38.4, 41.1, 12.2}}, 30, 200);
  const Detection d = only(detect(img, 0, params_for(12.2)));
  EXPECT_NEAR(d.x, 38.4, 0.02);
  EXPECT_NEAR(d.y, 41.1, 0.02);
}

TEST(DetectUnit, SixteenBitInput) {
  cv::Mat img16;
  draw_disks(80, 80, {{40.3, 37.7, 12.2}}).convertTo(img16, CV_16U, 257.0);
  const Detection d = only(detect(img16, 0, params_for(12.2)));
  EXPECT_NEAR(d.x, 40.3, 0.02);
  EXPECT_NEAR(d.y, 37.7, 0.02);
}

// Hough centres sit on a coarse grid and are pulled by neighbours; the
// outline fit must be markedly better on the same disks.
TEST(DetectUnit, OutlineImprovesOnHough) {
  std::vector<TestDisk> disks;
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) disks.push_back({30.0 + 26.0 * l + 0.37 * k, 30.0 + 26.0 * k + 0.21 * l, 12.2});
  const cv::Mat img = draw_disks(110, 110, disks);
  auto rmse = [&](const FrameDetections& fd) {
    double s = 0;
    for (const auto& t : disks) {
      double best = 1e9;
      for (const auto& d : fd.detections) best = std::min(best, std::hypot(d.x - t.x, d.y - t.y));
      EXPECT_LT(best, 3.0);
      s += best * best;
    }
    return std::sqrt(s / disks.size());
  };
  const double hough = rmse(detect(img, 0, params_for(12.2, Refinement::None)));
  const double outline = rmse(detect(img, 0, params_for(12.2, Refinement::Outline)));
  EXPECT_LT(outline, 0.03);
  EXPECT_GT(hough, 5 * outline);
}

TEST(DetectUnit, EmptyFrameGivesNoDetections) {
  const cv::Mat flat(60, 60, CV_8U, cv::Scalar(128));
  EXPECT_TRUE(detect(flat, 0, params_for(12.2)).detections.empty());
}

TEST(DetectUnit, BadImagesThrowInputError) {
  EXPECT_THROW(detect(cv::Mat(), 0, params_for(12.2)), InputError);
  EXPECT_THROW(detect(cv::Mat(40, 40, CV_8UC3, cv::Scalar(0)), 0, params_for(12.2)), InputError);
  EXPECT_THROW(detect(cv::Mat(40, 40, CV_32F, cv::Scalar(0)), 0, params_for(12.2)), InputError);
}

TEST(DetectUnit, PolarityFromTheImage) {
  const cv::Mat dark = draw_disks(110, 110, {{30, 30, 12.2}, {70, 40, 12.2}, {45, 75, 12.2}}, 220, 40);
  const cv::Mat bright = draw_disks(110, 110, {{30, 30, 12.2}, {70, 40, 12.2}, {45, 75, 12.2}}, 40, 220);
  EXPECT_EQ(estimate_polarity(dark, params_for(12.2)), Polarity::DarkOnBright);
  EXPECT_EQ(estimate_polarity(bright, params_for(12.2)), Polarity::BrightOnDark);
}

// Extra seeds (e.g. the previous frame's detections) are refined like Hough
// seeds: a disk Hough does not seed (accumulator threshold set impossibly
// high) is found from a seed a few px off, to the same sub-pixel accuracy; a
// seed on empty background yields nothing.
TEST(DetectUnit, ExtraSeedsAreRefinedAndEmptyOnesYieldNothing) {
  const cv::Mat img = draw_disks(200, 100, {{50.4, 47.7, 12.2}});
  DetectParams p = params_for(12.2);
  p.hough_param2 = 1000;  // no Hough seed at all
  EXPECT_TRUE(detect(img, 0, p).detections.empty());
  const std::vector<Detection> seeds = {{53.0, 45.5, 11.0, 1.0}, {150.0, 50.0, 12.2, 1.0}};
  const Detection d = only(detect(img, 0, p, nullptr, seeds));
  EXPECT_NEAR(d.x, 50.4, 0.03);
  EXPECT_NEAR(d.y, 47.7, 0.03);
  EXPECT_NEAR(d.r, 12.2, 0.3);
}

// A disk seen as a bright ring on a dark ground (tubes, rims: dark inside,
// bright ring, dark gap) has two edges of opposite sign. outline_edge = falling
// follows the outer one (ring -> gap): the particle's outline.
TEST(DetectUnit, RingDiskFollowsTheOuterEdgeWhenFalling) {
  const double x = 60.3, y = 58.6, r_out = 30.0, r_in = 25.0;
  // ring = (disk r_out bright) minus (disk r_in back to dark)
  const cv::Mat outer = draw_disks(120, 120, {{x, y, r_out}}, 30, 200);
  const cv::Mat inner = draw_disks(120, 120, {{x, y, r_in}}, 0, 170);
  cv::Mat img;
  cv::subtract(outer, inner, img);
  DetectParams p;
  p.r_min_px = 22;
  p.r_max_px = 34;
  p.outline_edge = OutlineEdge::Falling;
  const Detection d = only(detect(img, 0, p));
  EXPECT_NEAR(d.x, x, 0.05);
  EXPECT_NEAR(d.y, y, 0.05);
  EXPECT_NEAR(d.r, r_out, 0.4);
  p.outline_edge = OutlineEdge::Rising;  // the inner edge: same centre, inner radius
  const Detection e = only(detect(img, 0, p));
  EXPECT_NEAR(e.x, x, 0.05);
  EXPECT_NEAR(e.r, r_in, 0.4);
}

}  // namespace
}  // namespace ptv::imaging
