// Rendered frames against their known geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"
#include "ptv/synth/render.hpp"

using namespace ptv::synth;

namespace {

RenderOptions clean16(int w, int h) {
  RenderOptions o;
  o.width = w, o.height = h;
  o.appearance.bit_depth = 16;
  return o;
}

double value(const cv::Mat& m, int row, int col) {
  return m.depth() == CV_16U ? m.at<std::uint16_t>(row, col) / 65535.0 : m.at<std::uint8_t>(row, col) / 255.0;
}

struct Moments {
  double mass = 0, x = 0, y = 0;
};

/// Darkness-weighted centroid of a back-lit frame: weight = background - I.
Moments darkness_centroid(const cv::Mat& img, double background) {
  Moments m;
  for (int i = 0; i < img.rows; ++i)
    for (int j = 0; j < img.cols; ++j) {
      const double w = background - value(img, i, j);
      m.mass += w, m.x += w * j, m.y += w * i;
    }
  m.x /= m.mass, m.y /= m.mass;
  return m;
}

}  // namespace

TEST(Render, PixelConventionCentreOnPixelCentre) {
  auto o = clean16(20, 30);
  const auto img = render_frame({{7.0, 13.0, 3.3}}, o, 0);
  ASSERT_EQ(img.rows, 30);
  ASSERT_EQ(img.cols, 20);
  for (int k = 1; k <= 5; ++k) {
    EXPECT_EQ(img.at<std::uint16_t>(13, 7 + k), img.at<std::uint16_t>(13, 7 - k)) << k;
    EXPECT_EQ(img.at<std::uint16_t>(13 + k, 7), img.at<std::uint16_t>(13 - k, 7)) << k;
  }
  // Inside fully dark, outside fully background; the edge pixel at distance 3 is partial.
  EXPECT_EQ(img.at<std::uint16_t>(13, 7), std::lround(0.15 * 65535));
  EXPECT_EQ(img.at<std::uint16_t>(13, 11), std::lround(0.85 * 65535));
  const double edge = value(img, 13, 10);
  EXPECT_GT(edge, 0.16);
  EXPECT_LT(edge, 0.84);
}

TEST(Render, IsolatedDiskCentroidAndAreaAreExact) {
  // Paper scale radius, fractional positions on a 0.1 px pattern and odd offsets.
  const double r = 6.35 / 2 / 0.26;
  auto o = clean16(48, 48);
  double worst = 0, worst_area = 0;
  for (double fx : {0.0, 0.13, 0.25, 0.5, 0.71, 0.9})
    for (double fy : {0.0, 0.37, 0.5, 0.62}) {
      const double x = 23 + fx, y = 24 + fy;
      const auto img = render_frame({{x, y, r}}, o, 0);
      const auto m = darkness_centroid(img, 0.85);
      worst = std::max({worst, std::abs(m.x - x), std::abs(m.y - y)});
      // Coverage sum: darkness / (background - disk) = covered area.
      worst_area = std::max(worst_area, std::abs(m.mass / 0.7 / (ptv::units::pi * r * r) - 1));
    }
  EXPECT_LT(worst, 0.005) << "centroid error, px";
  EXPECT_LT(worst_area, 1e-3) << "relative coverage error";
  std::printf("exact coverage: worst centroid error %.2e px, worst area error %.2e\n", worst, worst_area);
}

TEST(Render, SupersampledCoverageAlsoCentresWell) {
  const double r = 12.21;
  auto o = clean16(48, 48);
  o.supersample = 4;
  double worst = 0, worst_area = 0;
  for (double fx : {0.0, 0.13, 0.3, 0.5, 0.77})
    for (double fy : {0.0, 0.41, 0.5}) {
      const double x = 23 + fx, y = 24 + fy;
      const auto m = darkness_centroid(render_frame({{x, y, r}}, o, 0), 0.85);
      worst = std::max({worst, std::abs(m.x - x), std::abs(m.y - y)});
      worst_area = std::max(worst_area, std::abs(m.mass / 0.7 / (ptv::units::pi * r * r) - 1));
    }
  std::printf("4x4 supersampling: worst centroid error %.2e px, worst area error %.2e\n", worst, worst_area);
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(worst_area, 5e-3);
}

TEST(Render, TouchingDisksAddExactly) {
  // Two disks touching at (24.3, 20.1): the darkness of the pair is the sum of
  // each alone in every pixel, including those both partly cover.
  auto o = clean16(48, 40);
  const Disk a{16.3, 20.1, 8.0}, b{32.3, 20.1, 8.0};
  const auto pair = render_frame({a, b}, o, 0), one = render_frame({a}, o, 0), two = render_frame({b}, o, 0);
  double worst = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 48; ++j) {
      const double sum = value(one, i, j) + value(two, i, j) - 0.85;
      worst = std::max(worst, std::abs(value(pair, i, j) - sum));
    }
  EXPECT_LT(worst, 2.0 / 65535);  // two roundings
  // The same disk twice (overlap, never made by the scenes): its inside stays at
  // the disk intensity instead of going darker than any real disk.
  EXPECT_NEAR(value(render_frame({a, a}, o, 0), 20, 16), 0.15, 1e-5);
}

TEST(Render, EightBitOutputAndRange) {
  RenderOptions o;
  o.width = 10, o.height = 8;
  const auto img = render_frame({}, o, 0);
  EXPECT_EQ(img.type(), CV_8UC1);
  EXPECT_EQ(img.at<std::uint8_t>(3, 3), std::lround(0.85 * 255));
  auto o16 = clean16(10, 8);
  const auto img16 = render_frame({}, o16, 0);
  EXPECT_EQ(img16.type(), CV_16UC1);
  EXPECT_EQ(img16.at<std::uint16_t>(3, 3), std::lround(0.85 * 65535));
}

TEST(Render, NoiseHasRequestedSigmaAndIsSeededPerFrame) {
  auto o = clean16(256, 256);
  o.appearance.background = 0.5;
  o.appearance.noise_sigma = 0.02;
  const auto a = render_frame({}, o, 3), b = render_frame({}, o, 3), c = render_frame({}, o, 4);
  cv::Scalar mean, sd;
  cv::meanStdDev(a, mean, sd);
  EXPECT_NEAR(mean[0] / 65535, 0.5, 0.0005);
  EXPECT_NEAR(sd[0] / 65535, 0.02, 0.02 * 0.02);  // 65536 samples: sd of sd ~ 0.3%
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
}

TEST(Render, GradientScalesIlluminationAcrossTheFrame) {
  auto o = clean16(101, 51);
  o.appearance.background = 0.5;
  o.appearance.gradient = 0.2;
  auto img = render_frame({}, o, 0);
  EXPECT_NEAR(value(img, 25, 0), 0.5 * 0.9, 2e-5);
  EXPECT_NEAR(value(img, 25, 50), 0.5, 2e-5);
  EXPECT_NEAR(value(img, 25, 100), 0.5 * 1.1, 2e-5);
  EXPECT_NEAR(value(img, 0, 100), value(img, 50, 100), 2e-5);
  o.appearance.gradient_angle_rad = ptv::units::pi / 2;  // increasing downward
  img = render_frame({}, o, 0);
  EXPECT_NEAR(value(img, 0, 30), 0.45, 2e-5);
  EXPECT_NEAR(value(img, 50, 30), 0.55, 2e-5);
}

TEST(Render, MotionBlurIsCentredOnTheFrameTimePosition) {
  auto o = clean16(64, 48);
  o.appearance.exposure_frames = 0.5;
  const Disk d{30.0, 24.0, 8.0, 6.0, 0.0};  // smear 3 px along x
  const auto img = render_frame({d}, o, 0);
  for (int k = 1; k < 14; ++k) EXPECT_NEAR(value(img, 24, 30 + k), value(img, 24, 30 - k), 2e-5) << k;
  const auto m = darkness_centroid(img, 0.85);
  EXPECT_NEAR(m.x, 30.0, 0.005);
  EXPECT_NEAR(m.y, 24.0, 0.005);
  EXPECT_NEAR(m.mass / 0.7, ptv::units::pi * 64, ptv::units::pi * 64 * 1e-3);  // smearing keeps the area
  // The smear widens the disk along x only: at 9.5 px from the centre it is still partly dark along x.
  EXPECT_LT(value(img, 24, 39), 0.84);
  EXPECT_NEAR(value(img, 33, 30), 0.85, 2e-5);
  // A fractional position with oblique motion is centred too.
  const Disk e{30.37, 23.81, 8.0, 3.0, -4.0};
  const auto m2 = darkness_centroid(render_frame({e}, o, 0), 0.85);
  EXPECT_NEAR(m2.x, 30.37, 0.005);
  EXPECT_NEAR(m2.y, 23.81, 0.005);
}

TEST(Render, OpticalBlurKeepsCentreAndSoftensEdge) {
  auto o = clean16(64, 64);
  o.appearance.blur_sigma_px = 1.5;
  const auto img = render_frame({{31.3, 32.6, 10.0}}, o, 0);
  const auto m = darkness_centroid(img, 0.85);
  EXPECT_NEAR(m.x, 31.3, 0.005);
  EXPECT_NEAR(m.y, 32.6, 0.005);
  // 1.5 px from the outline (outside) the unblurred frame is background; blurred it is not.
  EXPECT_LT(value(img, 33, 31 + 12), 0.84);
}

TEST(Render, FrontLitHasRimBodyAndOffCentreHighlight) {
  auto o = clean16(64, 64);
  auto& a = o.appearance;
  a.lighting = Lighting::FrontLitSpecular;
  a.background = 0.25, a.disk = 0.55, a.rim = 0.05, a.rim_width_px = 2.0, a.highlight = 0.95;
  a.highlight_radius_frac = 0.25, a.highlight_offset_frac = {0.4, -0.3};
  const double r = 12.0;
  const auto img = render_frame({{32, 32, r}}, o, 0);
  // Highlight centre at (32 + 4.8, 32 - 3.6): rounded pixel (row 28, col 37) is the peak.
  double best = 0;
  int bi = 0, bj = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      if (value(img, i, j) > best) best = value(img, i, j), bi = i, bj = j;
  EXPECT_EQ(bi, 28);
  EXPECT_EQ(bj, 37);
  EXPECT_GT(best, 0.85);  // the soft highlight peaks at 0.95 at its centre, inside this pixel
  EXPECT_LE(best, 0.95 + 1e-4);
  EXPECT_NEAR(value(img, 32, 32 - 11), 0.05, 1e-4);  // rim: 10..12 px from the centre
  EXPECT_NEAR(value(img, 32 + 7, 32 - 5), 0.55, 1e-4);  // body, away from highlight
  EXPECT_NEAR(value(img, 32, 32 + 15), 0.25, 1e-4);  // background
}

TEST(Render, ObstaclesAreDrawnUnderDisks) {
  auto o = clean16(80, 60);
  Obstacle circle;
  circle.circle_px = std::array<double, 3>{20, 30, 8};
  circle.intensity = 0.3;
  Obstacle tri;
  tri.polygon_px = {50, 10, 75, 10, 62.5, 40};
  tri.intensity = 0.4;
  o.obstacles = {circle, tri};
  const auto img = render_frame({}, o, 0);
  EXPECT_NEAR(value(img, 30, 20), 0.3, 2e-5);
  EXPECT_NEAR(value(img, 30, 29), 0.85, 2e-5);
  EXPECT_NEAR(value(img, 20, 62), 0.4, 2e-5);
  EXPECT_NEAR(value(img, 35, 52), 0.85, 2e-5);
  // Obstacle area: the dimmed amount equals the triangle's area (25 x 30 / 2), to the 8x8 sampling.
  double dim = 0;
  for (int i = 0; i < 60; ++i)
    for (int j = 40; j < 80; ++j) dim += (0.85 - value(img, i, j)) / (0.85 - 0.4);
  EXPECT_NEAR(dim, 375.0, 375.0 * 0.01);
  // A disk drawn over the obstacle shows its own intensity.
  const auto img2 = render_frame({{20, 30, 4}}, o, 0);
  EXPECT_NEAR(value(img2, 30, 20), 0.15, 2e-5);
}

TEST(Render, InvalidOptionsAndDisksThrow) {
  RenderOptions o;
  o.appearance.bit_depth = 12;
  EXPECT_THROW(render_frame({}, o, 0), ptv::ConfigError);
  o = RenderOptions{};
  o.appearance.noise_sigma = -1;
  EXPECT_THROW(render_frame({}, o, 0), ptv::ConfigError);
  o = RenderOptions{};
  EXPECT_THROW(render_frame({{1, 1, 0}}, o, 0), ptv::InputError);
  EXPECT_THROW(render_frame({{NAN, 1, 2}}, o, 0), ptv::InputError);
  o.appearance.exposure_frames = 0.5;
  EXPECT_THROW(render_frame({{10, 10, 5, 1e7, 0}}, o, 0), ptv::InputError);
  // Disks far outside the frame are skipped, not an overflow.
  auto far = render_frame({{-1e12, 1e12, 5.0}}, clean16(8, 8), 0);
  EXPECT_EQ(far.at<std::uint16_t>(4, 4), std::lround(0.85 * 65535));
}

TEST(Render, SequenceWritesFramesAndTruth) {
  const std::filesystem::path dir = std::filesystem::path(PTV_TEST_TMP) / "synth_sequence";
  std::filesystem::remove_all(dir);
  ptv::PixelTracks truth = {{0, 1, 10.0, 12.0, 5.0, 1}, {1, 1, 12.0, 12.5, 5.0, 1}, {2, 1, 14.0, 13.0, 5.0, 1},
                            {1, 2, 30.25, 20.0, 6.0, 1}};
  auto o = clean16(48, 32);
  o.appearance.exposure_frames = 0.5;
  render_sequence(truth, o, dir);
  for (int f = 0; f < 3; ++f) EXPECT_TRUE(std::filesystem::exists(dir / frame_file_name(f))) << f;
  // Velocities by central differences: particle 1 at frame 1 moves (2, 0.5) px/frame.
  const auto disks = disks_by_frame(truth);
  ASSERT_EQ(disks.size(), 3u);
  ASSERT_EQ(disks[1].size(), 2u);
  EXPECT_DOUBLE_EQ(disks[1][0].vx, 2.0);
  EXPECT_DOUBLE_EQ(disks[1][0].vy, 0.5);
  EXPECT_DOUBLE_EQ(disks[1][1].vx, 0.0);
  const auto back = cv::imread((dir / frame_file_name(1)).string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(back, render_frame(disks[1], o, 1), cv::NORM_INF), 0.0);
  std::ifstream csv(dir / "truth.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(header, "frame,particle,x,y,r");
  EXPECT_EQ(row, "0,1,10,12,5");
}

namespace {

RenderOptions point_lit(int w, int h, std::array<double, 3> light_px) {
  auto o = clean16(w, h);
  o.appearance = default_appearance(Lighting::FrontLitPointLight);
  o.appearance.bit_depth = 16;
  o.appearance.light_px = light_px;
  return o;
}

/// (row, col) of the brightest pixel within `r` of (cx, cy).
std::array<int, 2> brightest(const cv::Mat& img, double cx, double cy, double r) {
  double best = -1;
  std::array<int, 2> at{0, 0};
  for (int i = 0; i < img.rows; ++i)
    for (int j = 0; j < img.cols; ++j)
      if (std::hypot(j - cx, i - cy) < r && value(img, i, j) > best) best = value(img, i, j), at = {i, j};
  return at;
}

/// (x, y) centroid of the pixels within `r` of (cx, cy) brighter than half
/// the brightest there, weighted by how much brighter.
std::array<double, 2> highlight_centre(const cv::Mat& img, double cx, double cy, double r) {
  const auto at = brightest(img, cx, cy, r);
  const double half = 0.5 * value(img, at[0], at[1]);
  double m = 0, mx = 0, my = 0;
  for (int i = 0; i < img.rows; ++i)
    for (int j = 0; j < img.cols; ++j)
      if (std::hypot(j - cx, i - cy) < r && value(img, i, j) > half) {
        const double w = value(img, i, j) - half;
        m += w, mx += w * j, my += w * i;
      }
  return {mx / m, my / m};
}

}  // namespace

TEST(Render, PointLightHighlightIsWhereTheNormalHalvesLightAndView) {
  // A (nearly) distant light 60 degrees from the camera axis, toward +x: the
  // Blinn-Phong peak is where the normal is tilted by 30 degrees, r sin 30 = 6 px.
  const double r = 12.0, theta = ptv::units::pi / 3, far = 1e7;
  const auto o = point_lit(64, 64, {32 + far * std::sin(theta), 32, far * std::cos(theta)});
  const auto img = render_frame({{32, 32, r}}, o, 0);
  const auto at = brightest(img, 32, 32, r);
  EXPECT_EQ(at[0], 32);
  EXPECT_EQ(at[1], 38);
}

TEST(Render, PointLightAtAFiniteDistanceMovesTheHighlightAcrossTheField) {
  // Light 120 px above the middle of a wide frame: each sphere's highlight is
  // offset toward the light, the far ones the most.
  const double r = 12.0;
  const auto o = point_lit(200, 40, {100, 20, 120});
  const auto img = render_frame({{20, 20, r}, {100, 20, r}, {180, 20, r}}, o, 0);
  const auto left = highlight_centre(img, 20, 20, r), mid = highlight_centre(img, 100, 20, r),
             right = highlight_centre(img, 180, 20, r);
  EXPECT_NEAR(mid[0], 100, 1e-6);
  EXPECT_NEAR(mid[1], 20, 1e-6);
  EXPECT_NEAR(left[1], 20, 1e-6);
  EXPECT_GT(left[0] - 20, 2.0);  // toward +x (the light)
  EXPECT_LT(left[0] - 20, r);
  EXPECT_NEAR(left[0] - 20, 180 - right[0], 1e-6);  // mirror images
}

TEST(Render, PointLightRimFallsNearlyToTheBackground) {
  const double r = 12.0;
  const auto o = point_lit(64, 64, {32, 32, 1500});
  const auto& a = o.appearance;
  const auto img = render_frame({{32, 32, r}}, o, 0);
  // The outermost pixels (11.5..12.5 px out, half covered) are within 0.03 of
  // the background; the centre, facing the light, is far brighter.
  for (auto [i, j] : {std::array<int, 2>{32, 20}, {32, 44}, {20, 32}, {44, 32}})
    EXPECT_NEAR(value(img, i, j), a.background, 0.03) << i << "," << j;
  EXPECT_GT(value(img, 32, 32), a.ambient + a.diffuse + 0.5 * a.specular);
  EXPECT_NEAR(value(img, 32, 50), a.background, 1e-4);
}

TEST(Render, PointLightAboveTheCentreKeepsTheGeometricCentre) {
  // Light straight above a sphere at a sub-pixel position: the image is
  // symmetric about the true centre, so any symmetric weighting of it (here
  // the signed departure from the background) has its centroid there.
  const double cx = 31.3, cy = 32.6, r = 12.2;
  const auto o = point_lit(64, 64, {cx, cy, 800});
  const auto img = render_frame({{cx, cy, r}}, o, 0);
  double m = 0, mx = 0, my = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const double w = value(img, i, j) - o.appearance.background;
      m += w, mx += w * j, my += w * i;
    }
  EXPECT_GT(m, 10.0);
  EXPECT_NEAR(mx / m, cx, 0.003);
  EXPECT_NEAR(my / m, cy, 0.003);
}

TEST(Render, PointLightOptionsAreValidated) {
  auto o = point_lit(32, 32, {16, 16, 0});
  EXPECT_THROW(render_frame({}, o, 0), ptv::ConfigError);  // light not above the spheres
  o = point_lit(32, 32, {16, 16, 100});
  o.appearance.shininess = 0;
  EXPECT_THROW(render_frame({}, o, 0), ptv::ConfigError);
  o = point_lit(32, 32, {16, 16, 100});
  o.appearance.specular = -1;
  EXPECT_THROW(render_frame({}, o, 0), ptv::ConfigError);
}

TEST(Render, StrongDefocusWiderThanTheEdgeKeepsTheCentre) {
  // sigma 2.5 px: the edge spreads over ~10 px, yet the blur is symmetric so
  // the darkness centroid stays at the truth.
  auto o = clean16(80, 80);
  o.appearance.blur_sigma_px = 2.5;
  const auto img = render_frame({{40.3, 39.6, 12.2}}, o, 0);
  const auto m = darkness_centroid(img, 0.85);
  EXPECT_NEAR(m.x, 40.3, 0.005);
  EXPECT_NEAR(m.y, 39.6, 0.005);
  EXPECT_LT(value(img, 40, 40 + 15), 0.84);  // 2.7 px outside the outline: still darkened
  EXPECT_NEAR(value(img, 40, 40), 0.15, 1e-3);  // 12 px = 4.9 sigma from the edge: the disk level
}
