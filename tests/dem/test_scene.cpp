// Scene files and `--set` overrides: every bad value is refused with the file,
// key and value, derived sizes are bounded, an empty scene is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ptv/core/error.hpp"
#include "ptv/dem/scene.hpp"

using namespace ptv::dem;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  fs::create_directories(PTV_TEST_TMP);
  const fs::path p = fs::path(PTV_TEST_TMP) / name;
  std::ofstream(p) << text;
  return p;
}

/// The ConfigError message of loading `text` with `sets`, or "" when accepted.
std::string refusal(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_scene(write("scene_under_test.toml", text), sets);
  } catch (const ptv::ConfigError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& m, const std::string& part) { return m.find(part) != std::string::npos; }

const char* kBase = "[grains]\ncount = 150\n[box]\nwidth = 12.0\nheight = 30.0\n[exit]\nspheres_removed = 3\n"
                    "[contact]\nkn = 2e5\n";

}  // namespace

// Issue 14 (7): an empty file ran the whole default 1900-grain scene.
TEST(DemScene, EmptySceneIsRefused) {
  for (const char* text : {"", "# only a comment\n\n"}) {
    const std::string m = refusal(text);
    EXPECT_TRUE(has(m, "scene_under_test.toml") && has(m, "empty scene")) << "'" << text << "': " << m;
  }
}

// Issue 14 (7): diameter_mm = 1e-300 ran past any sensible time.
TEST(DemScene, DerivedSizesAreBounded) {
  std::string m = refusal("[grains]\ncount = 150\ndiameter_mm = 1e-300\n[box]\nwidth = 12.0\nheight = 30.0\n[exit]\n"
              "spheres_removed = 3\n[contact]\nkn = 2e5\n");
  EXPECT_TRUE(has(m, "grains.diameter_mm") && has(m, "[0.001, 10000] mm")) << m;
  // A dt so small that the discharge would take more than 1e10 steps.
  m = refusal(std::string(kBase) + "[time]\ndt = 1e-8\n");
  EXPECT_TRUE(has(m, "discharge.max_time_s") && has(m, "steps")) << m;
  EXPECT_EQ(refusal(std::string(kBase) + "[time]\ndt = 1e-8\n[discharge]\nmax_time_s = 1.0\n"), "");
  m = refusal(std::string(kBase).replace(std::string(kBase).find("width = 12.0"), 12, "width = 1e9"));
  EXPECT_TRUE(has(m, "box.width")) << m;
}

// Issue 13 (13): output.fps = 1e-9 was reported as an instability ("reduce dt").
TEST(DemScene, FrameRateOutOfRangeIsAFrameRateError) {
  std::string m = refusal(std::string(kBase) + "[output]\nfps = 1e-9\n");
  EXPECT_TRUE(has(m, "output.fps") && has(m, "clog.no_outflow_s")) << m;
  EXPECT_FALSE(has(m, "reduce dt")) << m;
  m = refusal(std::string(kBase) + "[output]\nfps = 1e9\n");
  EXPECT_TRUE(has(m, "output.fps") && has(m, "one frame per step")) << m;
  EXPECT_EQ(refusal(std::string(kBase) + "[output]\nfps = 2.0\n"), "");
}

TEST(DemScene, SetOverridesKeysOfTheFile) {
  const fs::path p = write("set_base.toml", kBase);
  const Scene s = load_scene(p, {"obstacle.shape=circle", "obstacle.height_mm=30", "exit.width_mm=30",
                                 "obstacle.size = 4", "contact.friction=false", "seed=7"});
  EXPECT_EQ(s.obstacle, ObstacleShape::circle);
  EXPECT_DOUBLE_EQ(s.obstacle_height_mm, 30.0);
  EXPECT_DOUBLE_EQ(s.exit_width_mm, 30.0);
  EXPECT_DOUBLE_EQ(s.obstacle_size_d, 4.0);
  EXPECT_FALSE(s.contact.friction);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.exit_spheres, 3);  // exit.spheres_removed of the file still wins over the width
  // The effective scene is echoed: file keys and overrides together.
  EXPECT_EQ(s.as_json["obstacle"]["shape"], "circle");
  EXPECT_EQ(s.as_json["grains"]["count"], 150);
  EXPECT_EQ(s.overrides.size(), 6u);
  // A quoted TOML string works as well as a bare word; a value replaces the file's.
  EXPECT_EQ(load_scene(p, {"obstacle.shape=\"bar\"", "obstacle.size=4"}).obstacle, ObstacleShape::bar);
  EXPECT_DOUBLE_EQ(load_scene(p, {"contact.kn=3e5"}).contact.kn, 3e5);
}

TEST(DemScene, SetIsCheckedAsTheFile) {
  const fs::path p = write("set_bad.toml", kBase);
  auto msg = [&](const std::vector<std::string>& sets) {
    try {
      load_scene(p, sets);
    } catch (const ptv::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string m = msg({"obstacle.height_mm=-3"});
  EXPECT_TRUE(has(m, "set_bad.toml with `set`") && has(m, "obstacle.height_mm") && has(m, "-3")) << m;
  m = msg({"obstacle.heigth_mm=30"});
  EXPECT_TRUE(has(m, "obstacle.heigth_mm") && has(m, "unknown")) << m;
  m = msg({"obstacle.shape=star"});
  EXPECT_TRUE(has(m, "obstacle.shape") && has(m, "star")) << m;
  m = msg({"exit.width_mm=3O"});  // a typo: the bare word is a string, not a number
  EXPECT_TRUE(has(m, "exit.width_mm") && has(m, "3O")) << m;
  m = msg({"obstacle.height_mm"});
  EXPECT_TRUE(has(m, "`set` 'obstacle.height_mm'") && has(m, "KEY=VALUE")) << m;
  m = msg({"=3"});
  EXPECT_TRUE(has(m, "KEY=VALUE")) << m;
  m = msg({"contact.kn.x=3"});
  EXPECT_TRUE(has(m, "'contact.kn' is a value")) << m;
  m = msg({"grains.count=100000"});  // the box check runs on the effective scene
  EXPECT_TRUE(has(m, "grains.count") && has(m, "box.height")) << m;
}
