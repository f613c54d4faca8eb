// Track-guided frames (DetectParams::full_detect_every, mode fast): the narrow
// refinement near an expected position (white-box, libptv/imaging/src/guided.hpp),
// and the Detector's schedule of full and guided frames, on rendered frames
// whose disk positions are known.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../../libptv/imaging/src/guided.hpp"
#include "../common/tiers.hpp"
#include "ptv/core/error.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"

using namespace ptv;
using imaging::detail::Candidate;
using imaging::detail::refine_near;

namespace {

imaging::DetectParams fast_params() {
  imaging::DetectParams p;
  p.r_min_px = 0.85 * 12.2;
  p.r_max_px = 1.15 * 12.2;
  imaging::apply_mode(p, imaging::DetectMode::Fast);
  // The outline's guided frames, as given: nothing decided from the footage.
  p.choose_radius = p.choose_refinement = false;
  return p;
}

imaging::DetectParams model_params() {
  imaging::DetectParams p;
  p.r_min_px = 0.85 * 12.2;
  p.r_max_px = 1.15 * 12.2;
  imaging::apply_mode(p, imaging::DetectMode::Accurate);
  p.model_guided_frames = imaging::ModelGuidedFrames::Always;  // as mode fast has them
  return p;
}

cv::Mat render(const std::vector<synth::Disk>& disks, int w, int h, double noise = 0.01, double blur_sigma_px = 0.0) {
  synth::RenderOptions ro;
  ro.width = w;
  ro.height = h;
  ro.appearance.noise_sigma = noise;
  ro.appearance.blur_sigma_px = blur_sigma_px;
  return synth::render_frame(disks, ro, 0);
}

Candidate at(double x, double y, double r) {
  Candidate c;
  c.x = x;
  c.y = y;
  c.r = r;
  return c;
}

struct Scene {
  std::vector<synth::Disk> disks;
  cv::Mat image;
  PixelTracks truth;
};

Scene dense_scene(int w, int h, std::uint64_t seed) {
  Scene s;
  s.disks = synth::dense_packing(w, h, 12.2, 0.8, seed);
  s.image = render(s.disks, w, h);
  for (std::size_t i = 0; i < s.disks.size(); ++i)
    s.truth.push_back({0, static_cast<std::int64_t>(i), s.disks[i].x, s.disks[i].y, s.disks[i].r, 1.0});
  return s;
}

std::vector<Detection> expected_from(const std::vector<synth::Disk>& disks, double dx, double dy) {
  std::vector<Detection> e;
  for (const auto& d : disks) e.push_back({d.x + dx, d.y + dy, d.r, 1.0});
  return e;
}

synth::DetectionScore score(FrameDetections d, const Scene& s) {
  d.frame = 0;  // the truth's frame
  return synth::score_detections({d}, s.truth, s.image.cols, s.image.rows);
}

}  // namespace

TEST(RefineNear, FindsARenderedDiskFromAnOffsetStart) {
  const synth::Disk disk{40.3, 37.7, 12.2, 0, 0};
  const cv::Mat img = render({disk}, 80, 80, 0.0);
  const auto p = fast_params();
  // Found from the first +-1 px window (with a recast), and 3.6 or 4 px off
  // only from the +-2 px one (the +-1 px window alone misses these).
  for (const auto& [dx, dy] : {std::pair{0.6, -0.4}, std::pair{-0.9, 0.2}, std::pair{0.0, 0.0}, std::pair{3.5, 1.0},
                               std::pair{4.0, 0.0}}) {
    const Candidate c = refine_near(img, at(disk.x + dx, disk.y + dy, 12.0), +1, p, 1.0 / 255);
    ASSERT_TRUE(c.ok) << dx << "," << dy;
    // Noise-free: what is left is the edge's pixel locking (bilinear samples
    // of an 8-bit frame), ~0.02 px.
    EXPECT_NEAR(c.x, disk.x, 0.05) << dx << "," << dy;
    EXPECT_NEAR(c.y, disk.y, 0.05) << dx << "," << dy;
    EXPECT_NEAR(c.r, disk.r, 0.15);
    EXPECT_GT(c.quality, 0.9);
  }
}

TEST(RefineNear, SixteenBitAndFloatFramesGiveTheEightBitAnswer) {
  // The same frame as 8-bit (fixed point, int32), 16-bit (fixed point,
  // int64) and float samples: one disk, the same centre to the 8-bit
  // quantisation's 0.01 px, the same contrast in full-scale units.
  const synth::Disk disk{40.3, 37.7, 12.2, 0, 0};
  const cv::Mat img = render({disk}, 80, 80, 0.0);
  cv::Mat img16, img32;
  img.convertTo(img16, CV_16U, 257.0);
  img.convertTo(img32, CV_32F, 1.0 / 255);
  const auto p = fast_params();
  const Candidate c8 = refine_near(img, at(40.9, 37.3, 12.0), +1, p, 1.0 / 255);
  const Candidate c16 = refine_near(img16, at(40.9, 37.3, 12.0), +1, p, 1.0 / 65535);
  const Candidate c32 = refine_near(img32, at(40.9, 37.3, 12.0), +1, p, 1.0);
  ASSERT_TRUE(c8.ok && c16.ok && c32.ok);
  for (const Candidate* c : {&c16, &c32}) {
    EXPECT_NEAR(c->x, c8.x, 0.01);
    EXPECT_NEAR(c->y, c8.y, 0.01);
    EXPECT_NEAR(c->r, c8.r, 0.01);
    EXPECT_NEAR(c->contrast, c8.contrast, 0.01 * c8.contrast);
  }
  EXPECT_NEAR(c16.x, disk.x, 0.05);
  EXPECT_NEAR(c32.y, disk.y, 0.05);
}

TEST(RefineNear, FailsWhereNoDiskIsOrWithTheWrongEdgeSign) {
  const synth::Disk disk{40.0, 40.0, 12.2, 0, 0};
  const cv::Mat img = render({disk}, 80, 80, 0.0);
  const auto p = fast_params();
  const cv::Mat blank(80, 80, CV_8U, cv::Scalar(200));
  EXPECT_FALSE(refine_near(blank, at(40, 40, 12.2), +1, p).ok);
  // A dark disk on a bright background rises going outward (+1); -1 finds no outline.
  EXPECT_FALSE(refine_near(img, at(40, 40, 12.2), -1, p).ok);
  // Expected half a disk away: the fit may not walk over to it.
  EXPECT_FALSE(refine_near(img, at(53, 40, 12.2), +1, p).ok);
  // Other pixel types are refused, not misread.
  cv::Mat f64;
  img.convertTo(f64, CV_64F);
  EXPECT_FALSE(refine_near(f64, at(40, 40, 12.2), +1, p).ok);
}

TEST(DetectGuided, RefinesEveryExpectedDiskOfADensePacking) {
  const Scene s = dense_scene(416, 440, 4);
  auto p = fast_params();
  p.full_detect_every = 1000;
  imaging::Detector det(p);
  const auto first = det.detect_guided(s.image, 0, {});  // nothing expected: a full detection
  const auto full = score(first, s);
  // Expected where a constant-velocity prediction would be: 0.3 px off.
  const auto guided = det.detect_guided(s.image, 1, expected_from(s.disks, 0.3, -0.2));
  const auto g = score(guided, s);
  std::printf("guided frame, %zu disks: recall %.4f precision %.4f rmse %.4f px (full pass: %.4f, %.4f px)\n",
              s.disks.size(), g.recall, g.precision, g.rmse_px, full.recall, full.rmse_px);
  EXPECT_EQ(det.guided().full_frames, 1);
  EXPECT_EQ(det.guided().guided_frames, 1);
  // Targets (mode fast's): recall, precision >= 0.995, RMSE <= 0.1 px. Guards
  // (measured 2026-12-22, 349 disks: recall 1, precision 1, RMSE 0.0530 px):
  // 0.997 (one disk), RMSE 1.3x.
  using test::Better;
  test::expect_tiers("recall", g.recall, Better::Higher, {0.995}, 0.997);
  test::expect_tiers("precision", g.precision, Better::Higher, {0.995}, 0.997);
  test::expect_tiers("rmse_px", g.rmse_px, Better::Lower, {0.1}, 0.069);
}

TEST(DetectGuided, NarrowFirstWindowOnlyWhereItGivesTheWideWindowsCentres) {
  // Sharp back-lit outlines: the +-1 px first window reproduces +-2 px, so the
  // full pass chooses it. Defocused (blur sigma 2.5 px): the edge's derivative
  // peak is wider than the narrow window, which would move the centres; the
  // full pass chooses +-2 px, and the guided frame then finds the same disks as
  // a refinement that never tries the narrow window.
  const Scene sharp = dense_scene(320, 320, 8);
  auto p = fast_params();
  p.full_detect_every = 1000;
  imaging::Detector a(p);
  a.detect_guided(sharp.image, 0, {});
  EXPECT_EQ(a.guided().first_window_px, 1);

  Scene soft = sharp;
  soft.image = render(soft.disks, 320, 320, 0.01, 2.5);
  imaging::Detector b(p);
  const auto first = b.detect_guided(soft.image, 0, {});
  EXPECT_EQ(b.guided().first_window_px, 2);
  const auto expected = expected_from(soft.disks, 0.3, -0.2);
  const auto guided = b.detect_guided(soft.image, 1, expected);
  ASSERT_EQ(b.guided().guided_frames, 1);
  // The same refinement with the wide window only, disk by disk, on the
  // guided frames' smoothed image.
  imaging::detail::GuidedState st;
  imaging::detail::guided_image(soft.image, st);
  double full_scale = 0;
  cv::minMaxLoc(soft.image, nullptr, &full_scale);
  std::size_t same = 0;
  for (const auto& d : guided.detections)
    for (const auto& e : expected) {
      if (std::hypot(e.x - d.x, e.y - d.y) > 3) continue;
      const Candidate w = refine_near(st.smooth, at(e.x, e.y, e.r), +1, p, 1.0 / full_scale, false);
      same += w.ok && std::hypot(w.x - d.x, w.y - d.y) < 1e-9;
    }
  EXPECT_GT(same, guided.detections.size() * 9 / 10) << first.detections.size() << " disks in the full pass";
}

TEST(DetectGuided, FindsADiskNoTrackExpectsInItsUnexplainedPixels) {
  const Scene s = dense_scene(320, 320, 6);
  auto p = fast_params();
  p.full_detect_every = 1000;
  imaging::Detector det(p);
  det.detect_guided(s.image, 0, {});
  // Leave out a disk well inside the frame: a particle whose track was lost.
  std::vector<Detection> expected = expected_from(s.disks, 0, 0);
  std::size_t gone = 0;
  for (std::size_t i = 0; i < s.disks.size(); ++i)
    if (std::abs(s.disks[i].x - 160) < 40 && std::abs(s.disks[i].y - 160) < 40) gone = i;
  expected.erase(expected.begin() + static_cast<std::ptrdiff_t>(gone));
  const auto d = det.detect_guided(s.image, 1, expected);
  bool found = false;
  for (const auto& x : d.detections)
    if (std::hypot(x.x - s.disks[gone].x, x.y - s.disks[gone].y) < 0.2) found = true;
  EXPECT_TRUE(found) << "disk at " << s.disks[gone].x << "," << s.disks[gone].y;
  EXPECT_GE(det.guided().found_new, 1);
  EXPECT_GE(det.guided().searched, 1);
  EXPECT_GE(score(d, s).recall, 0.995);
}

TEST(DetectGuided, FullPassEveryNFramesAndAfterManyLosses) {
  const Scene s = dense_scene(240, 240, 8);
  auto p = fast_params();
  p.full_detect_every = 3;
  imaging::Detector det(p);
  // Expected: what was found, as a tracker expects it (disks cut by the border
  // that no fit finds are not expected).
  const auto expected = det.detect_guided(s.image, 0, {}).detections;
  for (int k = 1; k < 7; ++k) det.detect_guided(s.image, k, expected);
  EXPECT_EQ(det.guided().full_frames, 3);  // frames 0, 3, 6
  EXPECT_EQ(det.guided().guided_frames, 4);
  // Every expected position 7 px off (a jump of the camera): most are lost,
  // and the next frame is detected afresh.
  p.full_detect_every = 1000;
  imaging::Detector jumpy(p);
  jumpy.detect_guided(s.image, 0, {});
  jumpy.detect_guided(s.image, 1, expected_from(s.disks, 7, 0));
  EXPECT_GT(jumpy.guided().lost, static_cast<std::int64_t>(s.disks.size() / 2));
  jumpy.detect_guided(s.image, 2, expected);
  EXPECT_EQ(jumpy.guided().full_frames, 2);
  jumpy.detect_guided(s.image, 3, expected);  // and guided again after it
  EXPECT_EQ(jumpy.guided().full_frames, 2);
}

TEST(DetectGuided, ThreadsDoNotChangeTheDetections) {
  const Scene s = dense_scene(320, 320, 9);
  auto p = fast_params();
  p.full_detect_every = 1000;
  const auto expected = expected_from(s.disks, 0.2, 0.1);
  imaging::Detector one(p, nullptr, 1), two(p, nullptr, 2);
  one.detect_guided(s.image, 0, {});
  two.detect_guided(s.image, 0, {});
  const auto a = one.detect_guided(s.image, 1, expected), b = two.detect_guided(s.image, 1, expected);
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    EXPECT_EQ(a.detections[i].x, b.detections[i].x);
    EXPECT_EQ(a.detections[i].y, b.detections[i].y);
  }
  EXPECT_THROW(imaging::Detector(p, nullptr, 0), ConfigError);
}

TEST(DetectGuided, OtherMethodsDetectEveryFrameInFull) {
  const Scene s = dense_scene(240, 240, 10);
  auto p = fast_params();
  p.full_detect_every = 1000;
  p.refinement = imaging::Refinement::Centroid;
  imaging::Detector det(p);
  for (int k = 0; k < 3; ++k) det.detect_guided(s.image, k, expected_from(s.disks, 0, 0));
  EXPECT_EQ(det.guided().guided_frames, 0);
}

TEST(DetectGuidedParams, ModeKeyAndBadValues) {
  const calib::Calibration c;
  EXPECT_EQ(imaging::detect_params(Config(), c).full_detect_every, 100);  // mode auto
  EXPECT_EQ(imaging::detect_params(Config(), c, imaging::DetectMode::Balanced).full_detect_every, 0);
  EXPECT_EQ(imaging::detect_params(Config(), c, imaging::DetectMode::Fast).full_detect_every, 250);
  const Config mine = Config::parse("[detect]\nmode = \"fast\"\nfull_detect_every = 40\n", "t.toml");
  EXPECT_EQ(imaging::detect_params(mine, c).full_detect_every, 40);
  for (const char* bad : {"-1", "10000000000"}) {
    const Config cfg = Config::parse(std::string("[detect]\nfull_detect_every = ") + bad + "\n", "bad.toml");
    try {
      imaging::detect_params(cfg, c);
      FAIL() << bad;
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("full_detect_every"), std::string::npos) << m;
      EXPECT_NE(m.find(bad), std::string::npos) << m;
    }
  }
}

// Guided frames of the model method: the learned appearance fitted where the
// tracks expect their particles, new ones from the template's correlation.
TEST(DetectModelGuided, FitsEveryExpectedDiskAsTheFullModelDetectionDoes) {
  const Scene s = dense_scene(416, 440, 4);
  auto p = model_params();
  p.full_detect_every = 1000;
  imaging::Detector det(p);
  const auto full = score(det.detect_guided(s.image, 0, {}), s);  // nothing expected: a full detection
  const auto guided = score(det.detect_guided(s.image, 1, expected_from(s.disks, 0.3, -0.2)), s);
  std::printf("model, guided frame, %zu disks: recall %.4f precision %.4f rmse %.4f px (full: %.4f, %.4f px)\n",
              s.disks.size(), guided.recall, guided.precision, guided.rmse_px, full.recall, full.rmse_px);
  EXPECT_EQ(det.guided().full_frames, 1);
  EXPECT_EQ(det.guided().guided_frames, 1);
  // Guards (measured 2026-12-22, 349 disks: recall 1, precision 1, RMSE 0.0056 px, the full
  // detection's): 0.997 (one disk).
  using test::Better;
  test::expect_tiers("recall", guided.recall, Better::Higher, {0.995}, 0.997);
  test::expect_tiers("precision", guided.precision, Better::Higher, {0.995}, 0.997);
  // As accurate as the full detection: the same fit, started 0.36 px off.
  EXPECT_LE(guided.rmse_px, std::max(0.02, 1.2 * full.rmse_px));
}

TEST(DetectModelGuided, FindsADiskNoTrackExpectsAndDetectsAfreshAfterAJump) {
  const Scene s = dense_scene(320, 320, 6);
  auto p = model_params();
  p.full_detect_every = 1000;
  imaging::Detector det(p);
  const auto first = det.detect_guided(s.image, 0, {}).detections;
  std::vector<Detection> expected = first;
  std::size_t gone = 0;
  for (std::size_t i = 0; i < expected.size(); ++i)
    if (std::abs(expected[i].x - 160) < 40 && std::abs(expected[i].y - 160) < 40) gone = i;
  const Detection missing = expected[gone];
  expected.erase(expected.begin() + static_cast<std::ptrdiff_t>(gone));
  const auto d = det.detect_guided(s.image, 1, expected);
  bool found = false;
  for (const auto& x : d.detections)
    if (std::hypot(x.x - missing.x, x.y - missing.y) < 0.1) found = true;
  EXPECT_TRUE(found) << "disk at " << missing.x << "," << missing.y;
  EXPECT_GE(det.guided().found_new, 1);
  EXPECT_EQ(det.guided().guided_frames, 1);
  // Every expected position 7 px off (more than half a radius): many fits end
  // too far from where they were expected, and the next frame is a full detection.
  det.detect_guided(s.image, 2, expected_from(s.disks, 7, 0));
  EXPECT_GT(det.guided().lost, static_cast<std::int64_t>(s.disks.size() / 10));
  det.detect_guided(s.image, 3, first);
  EXPECT_EQ(det.guided().full_frames, 2);
  det.detect_guided(s.image, 4, first);
  EXPECT_EQ(det.guided().full_frames, 2);
  EXPECT_EQ(det.guided().guided_frames, 3);
}

// A cluster of touching disks that no track expects (as when the guided fit
// loses a group whose motion changed) leaves one unexplained blob of many
// disks; it is searched because the last full detection explained it. A
// wall, unexplained at the full detection too, is not.
TEST(DetectModelGuided, FindsAClusterNoTrackExpectsButNotTheWall) {
  Scene s;  // a crystal of touching soft-edged disks: their shadows merge
  synth::LatticeOptions lo;
  lo.r_px = 12.2;
  lo.gap_px = 1.0;
  s.disks = synth::lattice_packing(416, 440, lo);
  s.image = render(s.disks, 416, 440, 0.01, 1.5);
  cv::rectangle(s.image, cv::Rect(0, 0, 14, s.image.rows), cv::Scalar(0), cv::FILLED);  // a dark wall strip
  auto p = model_params();
  p.full_detect_every = 1000;
  imaging::Detector det(p);
  const auto first = det.detect_guided(s.image, 0, {}).detections;
  std::vector<Detection> expected, missing;
  for (const auto& d : first) (std::hypot(d.x - 208, d.y - 220) < 45 ? missing : expected).push_back(d);
  ASSERT_GE(missing.size(), 8u);  // more than kMaxBlobDisks (4) touching disks: one blob
  const auto d = det.detect_guided(s.image, 1, expected);
  const auto found_in = [&](const std::vector<Detection>& want, double within_px) {
    std::size_t n = 0;
    for (const auto& m : want)
      for (const auto& x : d.detections)
        if (std::hypot(x.x - m.x, x.y - m.y) < within_px) {
          ++n;
          break;
        }
    return n;
  };
  EXPECT_EQ(found_in(missing, 0.1), missing.size());
  EXPECT_GE(det.guided().found_new, static_cast<std::int64_t>(missing.size()));
  // The rest stay where they were, but for a few half hidden by the wall
  // (the cluster's neighbours within 0.12 px: they were fitted before it was found).
  std::vector<Detection> clear_of_wall;
  for (const auto& e : expected)
    if (e.x > 14 + 2 * 12.2) clear_of_wall.push_back(e);
  EXPECT_EQ(found_in(clear_of_wall, 0.25), clear_of_wall.size());
  for (const auto& x : d.detections) EXPECT_GT(x.x, 14 - 12.2 * 0.5) << "a detection inside the wall at y " << x.y;
}

// Mode auto on the first frame: the model where the outline misses touching
// disks of a crystal (a frame from another renderer, tests/data/independent),
// the outline where both agree (the project's own well separated sharp disks).
TEST(DetectorDecides, ModelForACrystalOutlineWhereBothAgree) {
  const auto file = std::filesystem::path(PTV_SOURCE_DIR) / "tests/data/independent/backlit_dense/frame_00000.png";
  const cv::Mat touching = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(touching.empty()) << file;
  imaging::DetectParams p;
  p.r_min_px = 0.85 * 12.21;
  p.r_max_px = 1.15 * 12.21;
  imaging::apply_mode(p, imaging::DetectMode::Auto);
  imaging::Detector a(p);
  a.detect_guided(touching, 0, {});
  const auto& da = a.decisions();
  std::printf("crystal: %s\n", da["refinement"]["reason"].get<std::string>().c_str());
  EXPECT_EQ(da["refinement"]["chosen"], "model");
  EXPECT_EQ(a.params().refinement, imaging::Refinement::Model);
  EXPECT_TRUE(da["radius"]["kept_given"].get<bool>());

  const Scene sparse = [] {
    Scene s;
    s.disks = synth::dense_packing(320, 320, 12.2, 0.4, 5);
    s.image = render(s.disks, 320, 320);
    return s;
  }();
  imaging::Detector b(p);
  b.detect_guided(sparse.image, 0, {});
  std::printf("sparse: %s\n", b.decisions()["refinement"]["reason"].get<std::string>().c_str());
  EXPECT_EQ(b.params().refinement, imaging::Refinement::Outline);
  // Nothing decided when the method and radius are given.
  p.choose_radius = p.choose_refinement = false;
  imaging::Detector c(p);
  c.detect_guided(sparse.image, 0, {});
  EXPECT_TRUE(c.decisions().is_null());
}
