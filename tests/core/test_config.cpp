#include <gtest/gtest.h>

#include "ptv/core/config.hpp"
#include "ptv/core/error.hpp"

using namespace ptv;

TEST(Config, TypedGettersAndDefaults) {
  auto c = Config::parse("[camera]\nfps = 500\nmm_per_px = 0.26\nname = \"SA5\"\nexit_px = [416, 870.5]\n", "cam.toml");
  EXPECT_DOUBLE_EQ(*c.get_double("camera.fps"), 500.0);  // integer accepted as double
  EXPECT_DOUBLE_EQ(c.get_positive("camera.mm_per_px", 1.0), 0.26);
  EXPECT_DOUBLE_EQ(c.get_double("camera.missing", 7.0), 7.0);
  EXPECT_EQ(*c.get_string("camera.name"), "SA5");
  auto v = *c.get_doubles("camera.exit_px");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_DOUBLE_EQ(v[1], 870.5);
  EXPECT_EQ(c.to_json()["camera"]["fps"].get<int>(), 500);
}

TEST(Config, ErrorsNameFileKeyAndValue) {
  auto c = Config::parse("[camera]\nfps = -500\nmm_per_px = \"wide\"\n", "cam.toml");
  try {
    c.get_positive("camera.fps", 500);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cam.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("camera.fps"), std::string::npos) << m;
    EXPECT_NE(m.find("-500"), std::string::npos) << m;
  }
  EXPECT_THROW(c.get_double("camera.mm_per_px"), ConfigError);
  EXPECT_THROW(Config::parse("[camera\nfps=1", "broken.toml"), ConfigError);
  EXPECT_THROW(Config::load("/nonexistent/file.toml"), ConfigError);
}

TEST(Config, UnknownKeysAreReported) {
  auto c = Config::parse("[camera]\nfsp = 500\n[detect]\nmethod = \"outline\"\n", "cam.toml");
  auto unknown = c.unknown_keys({"camera.fps", "detect."});
  ASSERT_EQ(unknown.size(), 1u);
  EXPECT_EQ(unknown[0], "camera.fsp");
  EXPECT_THROW(c.reject_unknown_keys({"camera.fps", "detect."}), ConfigError);
}

// ---- Issue 14.5: one unknown-key check, per section, with the nearest known key ----

namespace {
std::string refusal(const Config& c, const KnownKeys& known, KeyScope scope = KeyScope::whole_file) {
  try {
    c.reject_unknown_keys(known, scope);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}
const KnownKeys kCameraAndDetect = {"camera.mm_per_px", "camera.fps", "particles.diameter_mm", "detect.method"};
}  // namespace

TEST(Config, MisspeltKeyInAKnownSectionSuggestsTheNearOne) {
  const auto c = Config::parse("[camera]\nmm_per_pixel = 0.30\n", "cam.toml");
  const std::string m = refusal(c, kCameraAndDetect);
  EXPECT_NE(m.find("cam.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("'camera.mm_per_pixel'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'camera.mm_per_px'"), std::string::npos) << m;
  // A swap of two letters, and a key put in the wrong section.
  EXPECT_NE(refusal(Config::parse("[camera]\nfsp = 500\n", "c.toml"), kCameraAndDetect).find("'camera.fps'"),
            std::string::npos);
  EXPECT_NE(refusal(Config::parse("[camera]\ndiameter_mm = 6\n", "c.toml"), kCameraAndDetect)
                .find("did you mean 'particles.diameter_mm'"),
            std::string::npos);
  // Nothing near: no guess.
  EXPECT_EQ(refusal(Config::parse("[camera]\nshutter = 1\n", "c.toml"), kCameraAndDetect).find("did you mean"),
            std::string::npos);
}

TEST(Config, UnknownSectionIsRefusedInTheWholeFileScopeOnly) {
  const auto c = Config::parse("seed = 3\n[box]\nwidth = 10\nheight = 5\n[camera]\nfps = 500\n", "scene.toml");
  const std::string m = refusal(c, kCameraAndDetect);
  EXPECT_NE(m.find("unknown section [box]"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown top-level key 'seed'"), std::string::npos) << m;
  EXPECT_EQ(m.find("[box]"), m.rfind("[box]")) << "one report per section: " << m;
  EXPECT_NE(m.find("this file may hold [camera], [particles], [detect]"), std::string::npos) << m;
  // A module checking its own sections of a shared file leaves the others alone...
  EXPECT_EQ(refusal(c, {"camera.fps"}, KeyScope::own_sections), "(accepted)");
  // ...but not its own typos.
  EXPECT_NE(refusal(Config::parse("[camera]\nfsp = 1\n[box]\nx = 1\n", "c.toml"), {"camera.fps"}, KeyScope::own_sections)
                .find("camera.fsp"),
            std::string::npos);
  // Free-form tables ("extra.") accept anything under them.
  EXPECT_EQ(refusal(Config::parse("[extra]\nwhatever = 1\n", "c.toml"), {"extra."}), "(accepted)");
}
