// `ptv simulate` as a user runs it: --set, bad input (exit 1, message naming
// file, key and value, no output or .partial left), --threads bounds, the
// resume message, the summary's pixel exit position.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

/// A folder per test: ctest runs the tests of this file in parallel processes.
fs::path tmp() {
  static const fs::path t = [] {
    fs::path p = fs::path(PTV_TEST_TMP) / "dem_cli" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return t;
}

std::string last_log;

int ptv(const std::string& args) {
  const fs::path log = tmp() / "last.log";
  const std::string cmd = std::string("'") + PTV_BIN + "' " + args + " >'" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  last_log = s.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool has(const std::string& part) { return last_log.find(part) != std::string::npos; }

const std::string scene() { return std::string(PTV_SOURCE_DIR) + "/sample_data/scenes/campaign_tiny.toml"; }

}  // namespace

TEST(DemCli, SetVariesTheSceneAndIsEchoed) {
  const fs::path out = tmp() / "set_run";
  ASSERT_EQ(ptv("simulate '" + scene() + "' -o '" + out.string() +
                "' -q --set obstacle.shape=bar --set obstacle.height_mm=20 --set discharge.max_time_s=0.5"),
            0)
      << last_log;
  EXPECT_TRUE(has("--set obstacle.shape=bar")) << last_log;
  EXPECT_TRUE(has("obstacle: bar")) << last_log;
  EXPECT_TRUE(has("exit centre at pixel (415.5, 879.5)")) << last_log;
  std::ifstream in(out / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["set"], nlohmann::json({"obstacle.shape=bar", "obstacle.height_mm=20", "discharge.max_time_s=0.5"}));
  EXPECT_EQ(s["scene"]["obstacle"]["shape"], "bar");
  EXPECT_EQ(s["scene"]["grains"]["count"], 150);  // the file's keys are there too
  EXPECT_EQ(s["run"]["obstacle_shape"], "bar");
  EXPECT_DOUBLE_EQ(s["run"]["obstacle_height_mm"].get<double>(), 20.0);
  EXPECT_EQ(s["exit_px"], nlohmann::json({415.5, 879.5}));
  EXPECT_EQ(s["camera"]["width_px"], 832);
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

TEST(DemCli, BadSetIsRefusedLikeABadFile) {
  const fs::path out = tmp() / "bad_set";
  EXPECT_EQ(ptv("simulate '" + scene() + "' -o '" + out.string() + "' -q --set obstacle.height_mm=-3"), 1);
  EXPECT_TRUE(has("ptv: error:") && has("campaign_tiny.toml with --set") && has("obstacle.height_mm") && has("-3"))
      << last_log;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  EXPECT_EQ(ptv("simulate '" + scene() + "' -o '" + out.string() + "' -q --set nonsense"), 1);
  EXPECT_TRUE(has("KEY=VALUE")) << last_log;
}

// Issue 14 (7).
TEST(DemCli, EmptySceneIsRefused) {
  const fs::path empty = tmp() / "empty.toml";
  std::ofstream(empty) << "# nothing\n";
  const fs::path out = tmp() / "empty_run";
  EXPECT_EQ(ptv("simulate '" + empty.string() + "' -o '" + out.string() + "' -q"), 1);
  EXPECT_TRUE(has("empty.toml") && has("empty scene")) << last_log;
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

// Issue 14 (10): --threads 1000 aborted (SIGABRT) and left a .partial folder.
TEST(DemCli, ThreadsAreBoundedByTheCores) {
  const fs::path out = tmp() / "threads_run";
  EXPECT_EQ(ptv("simulate '" + scene() + "' -o '" + out.string() + "' -q --threads 1000"), 1);
  EXPECT_TRUE(has("--threads") && has("1000") && has("cores")) << last_log;
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  EXPECT_FALSE(fs::exists(out));
}

// Issue 14 (12): after a run killed before its first checkpoint the message
// offered --resume, and --resume then failed with "no checkpoint".
TEST(DemCli, ResumeIsOfferedOnlyWithACheckpoint) {
  const fs::path out = tmp() / "killed_run";
  fs::create_directories(out.string() + ".partial");
  std::ofstream(out.string() + ".partial/frames.bin") << "x";  // what a run killed early leaves
  EXPECT_EQ(ptv("simulate '" + scene() + "' -o '" + out.string() + "' -q"), 1);
  EXPECT_TRUE(has("interrupted run") && has("--overwrite")) << last_log;
  EXPECT_FALSE(has("--resume to continue")) << last_log;
  EXPECT_EQ(ptv("simulate '" + scene() + "' -o '" + out.string() + "' -q --resume"), 1);
  EXPECT_TRUE(has("before its first checkpoint") && has("--overwrite")) << last_log;
  // With a checkpoint, --resume is offered (and works: the workflow test resumes a killed run).
  std::ofstream(out.string() + ".partial/checkpoint.bin") << "x";
  EXPECT_EQ(ptv("simulate '" + scene() + "' -o '" + out.string() + "' -q"), 1);
  EXPECT_TRUE(has("--resume to continue it")) << last_log;
}
