// detect_params(): config keys, radius range from the calibration, errors.
#include <gtest/gtest.h>

#include "ptv/core/error.hpp"
#include "ptv/imaging/detect.hpp"

namespace ptv::imaging {
namespace {

TEST(DetectParamsTest, RadiusRangeFromCalibration) {
  calib::Calibration c;  // 6.35 mm at 0.26 mm/px: r = 12.21 px
  const DetectParams p = detect_params(Config(), c);
  EXPECT_NEAR(p.r_min_px, 6.35 / 0.26 / 2 * 0.85, 1e-9);
  EXPECT_NEAR(p.r_max_px, 6.35 / 0.26 / 2 * 1.15, 1e-9);
  EXPECT_EQ(p.refinement, Refinement::Outline);
  EXPECT_EQ(p.polarity, Polarity::Auto);
}

TEST(DetectParamsTest, PolydisperseRangeAndTolerance) {
  calib::Calibration c;
  c.mm_per_px = 0.5;
  c.diameter_range_mm = std::array<double, 2>{10.0, 20.0};
  const DetectParams p = detect_params(Config::parse("[detect]\nradius_tolerance = 0.1\n", "t.toml"), c);
  EXPECT_NEAR(p.r_min_px, 10.0 * 0.9, 1e-9);
  EXPECT_NEAR(p.r_max_px, 20.0 * 1.1, 1e-9);
}

TEST(DetectParamsTest, KeysAreRead) {
  const Config cfg = Config::parse(
      "[detect]\nmethod = \"centroid\"\npolarity = \"bright-on-dark\"\nmin_quality = 0.5\n"
      "radius_px = [20, 30]\nn_rays = 32\nsecond_pass = false\n",
      "t.toml");
  const DetectParams p = detect_params(cfg, calib::Calibration());
  EXPECT_EQ(p.refinement, Refinement::Centroid);
  EXPECT_EQ(p.polarity, Polarity::BrightOnDark);
  EXPECT_DOUBLE_EQ(p.min_quality, 0.5);
  EXPECT_DOUBLE_EQ(p.r_min_px, 20);
  EXPECT_DOUBLE_EQ(p.r_max_px, 30);
  EXPECT_EQ(p.n_rays, 32);
  EXPECT_FALSE(p.second_pass);
  EXPECT_EQ(p.outline_edge, OutlineEdge::Auto);  // defaults
  EXPECT_FALSE(p.seed_from_previous);
  const DetectParams q = detect_params(
      Config::parse("[detect]\noutline_edge = \"falling\"\nseed_from_previous = true\nhole_test_min_agreement = 0.8\n",
                    "t.toml"),
      calib::Calibration());
  EXPECT_EQ(q.outline_edge, OutlineEdge::Falling);
  EXPECT_TRUE(q.seed_from_previous);
  EXPECT_DOUBLE_EQ(q.hole_test_min_agreement, 0.8);
}

TEST(DetectParamsTest, BadValuesNameTheKey) {
  auto message = [](const std::string& toml) {
    try {
      detect_params(Config::parse(toml, "bad.toml"), calib::Calibration());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("[detect]\nmethod = \"hough2\"\n").find("detect.method"), std::string::npos);
  EXPECT_NE(message("[detect]\nmethod = \"hough2\"\n").find("hough2"), std::string::npos);
  EXPECT_NE(message("[detect]\npolarity = \"up\"\n").find("detect.polarity"), std::string::npos);
  EXPECT_NE(message("[detect]\nmin_quality = 2\n").find("min_quality"), std::string::npos);
  EXPECT_NE(message("[detect]\nradius_px = [30, 20]\n").find("radius_px"), std::string::npos);
  EXPECT_NE(message("[detect]\nradius_tolerance = -1\n").find("radius_tolerance"), std::string::npos);
  EXPECT_NE(message("[detect]\nn_rays = 3\n").find("n_rays"), std::string::npos);
  EXPECT_NE(message("[detect]\nn_rays = 361\n").find("[8, 360]"), std::string::npos);
  EXPECT_NE(message("[detect]\noutline_edge = \"up\"\n").find("detect.outline_edge"), std::string::npos);
  EXPECT_NE(message("[detect]\nhole_test_min_agreement = 0.2\n").find("hole_test_min_agreement"), std::string::npos);
  EXPECT_NE(message("[detect]\nmethd = \"outline\"\n").find("detect.methd"), std::string::npos);  // typo
  EXPECT_EQ(message("[camera]\nfps = 500\n[detect]\nmethod = \"none\"\n"), "no error");  // other sections are not ours
}

TEST(DetectParamsTest, EnumNamesRoundTrip) {
  for (auto r : {Refinement::None, Refinement::Centroid, Refinement::Outline, Refinement::Model})
    EXPECT_EQ(parse_refinement(to_string(r), "t"), r);
  for (auto p : {Polarity::Auto, Polarity::DarkOnBright, Polarity::BrightOnDark})
    EXPECT_EQ(parse_polarity(to_string(p), "t"), p);
  for (auto e : {OutlineEdge::Auto, OutlineEdge::Rising, OutlineEdge::Falling})
    EXPECT_EQ(parse_outline_edge(to_string(e), "t"), e);
}

TEST(DetectParamsTest, ValidateRejectsImpossibleParams) {
  DetectParams p;
  p.r_min_px = 15;
  p.r_max_px = 10;
  EXPECT_THROW(validate(p), ConfigError);
  p = DetectParams();
  p.refinement = Refinement::Model;
  EXPECT_NO_THROW(validate(p));
  p.model_seed_threshold = 1.5;  // a correlation above 1 can never be reached
  EXPECT_THROW(validate(p), ConfigError);
  p = DetectParams();
  p.model_tiles = 0;
  EXPECT_THROW(validate(p), ConfigError);
}

// Modes: a preset applied before the explicit keys; the flag's mode replaces the config's.
TEST(DetectModeTest, ModesSetTheirFields) {
  const calib::Calibration c;
  // The default, auto: the first frame decides the radius and the method; guided frames.
  const DetectParams defaults = detect_params(Config(), c);
  EXPECT_TRUE(defaults.choose_radius);
  EXPECT_TRUE(defaults.choose_refinement);
  EXPECT_GT(defaults.full_detect_every, 1);
  EXPECT_TRUE(defaults.second_pass);
  const DetectParams balanced = detect_params(Config::parse("[detect]\nmode = \"balanced\"\n", "t.toml"), c);
  EXPECT_FALSE(balanced.choose_radius);
  EXPECT_FALSE(balanced.choose_refinement);
  EXPECT_EQ(balanced.full_detect_every, 0);
  EXPECT_EQ(balanced.refinement, Refinement::Outline);
  EXPECT_TRUE(balanced.second_pass);
  EXPECT_EQ(balanced.n_rays, DetectParams{}.n_rays);
  const DetectParams fast = detect_params(Config::parse("[detect]\nmode = \"fast\"\n", "t.toml"), c);
  EXPECT_EQ(fast.refinement, Refinement::Outline);
  EXPECT_FALSE(fast.second_pass);
  EXPECT_LT(fast.n_rays, balanced.n_rays);
  const DetectParams accurate = detect_params(Config::parse("[detect]\nmode = \"accurate\"\n", "t.toml"), c);
  EXPECT_EQ(accurate.refinement, Refinement::Model);
  EXPECT_FALSE(accurate.choose_refinement);
  EXPECT_EQ(accurate.full_detect_every, 0);  // the model in full in every frame
  EXPECT_EQ(accurate.model_guided_frames, ModelGuidedFrames::Never);
  EXPECT_EQ(defaults.model_guided_frames, ModelGuidedFrames::Radial);  // mode auto
  EXPECT_EQ(fast.model_guided_frames, ModelGuidedFrames::Always);
  EXPECT_TRUE(fast.choose_refinement);
  EXPECT_EQ(fast.r_min_px, balanced.r_min_px);  // the radius range is not the mode's
  // What the user gives is kept: a method, a radius range.
  const DetectParams given = detect_params(
      Config::parse("[detect]\nmethod = \"outline\"\nradius_px = [5, 7]\n", "t.toml"), c);
  EXPECT_FALSE(given.choose_refinement);
  EXPECT_FALSE(given.choose_radius);
  EXPECT_EQ(given.r_min_px, 5);
}

TEST(DetectModeTest, ExplicitKeysWinOverTheMode) {
  const Config cfg = Config::parse("[detect]\nmode = \"fast\"\nmethod = \"model\"\nn_rays = 40\n", "t.toml");
  const DetectParams p = detect_params(cfg, calib::Calibration());
  EXPECT_EQ(p.refinement, Refinement::Model);  // method wins
  EXPECT_EQ(p.n_rays, 40);                     // n_rays wins
  EXPECT_FALSE(p.second_pass);                 // the rest of fast holds
  // The override (a --mode flag) replaces the config's mode, not its keys.
  const DetectParams q = detect_params(cfg, calib::Calibration(), DetectMode::Balanced);
  EXPECT_TRUE(q.second_pass);
  EXPECT_EQ(q.refinement, Refinement::Model);
}

TEST(DetectModeTest, UnknownModeNamesKeyAndValue) {
  try {
    detect_params(Config::parse("[detect]\nmode = \"turbo\"\n", "t.toml"), calib::Calibration());
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("detect.mode"), std::string::npos) << m;
    EXPECT_NE(m.find("turbo"), std::string::npos) << m;
  }
  EXPECT_THROW(parse_detect_mode("Fast", "--mode"), ConfigError);
  for (auto m : {DetectMode::Auto, DetectMode::Fast, DetectMode::Balanced, DetectMode::Accurate})
    EXPECT_EQ(parse_detect_mode(to_string(m), "x"), m);
}

}  // namespace
}  // namespace ptv::imaging
