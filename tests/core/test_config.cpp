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
