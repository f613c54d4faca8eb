// `ptv tune` end to end: its config.toml drives `ptv track --config`, tune.json
// holds every candidate and the reason, and too few frames are refused.
#include <gtest/gtest.h>


#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "../common/ptv_cli.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = PTV_SOURCE_DIR;
const fs::path kClip = kSource / "sample_data" / "clip" / "frames";
const fs::path kClipConfig = kSource / "sample_data" / "clip" / "config.toml";

using ptv::test::has;
using ptv::test::Outcome;
using ptv::test::q;
using ptv::test::run_ptv;

fs::path fresh(const std::string& name) { return ptv::test::fresh_folder("tune_cli", name); }

TEST(TuneCli, ConfigDrivesPtvTrackAndTuneJsonExplainsTheChoice) {
  const fs::path dir = fresh("roundtrip");
  const Outcome t = run_ptv(dir, "tune " + q(kClip) + " --config " + q(kClipConfig) +
                                     " --frames 0:9 --methods outline,centroid -q -o tuned");
  ASSERT_EQ(t.status, 0) << t.output;
  EXPECT_TRUE(has(t.output, "<- chosen")) << t.output;
  EXPECT_TRUE(has(t.output, "jitter_px")) << t.output;
  EXPECT_FALSE(has(t.output, "tune: ")) << "-q prints no notes: " << t.output;
  ASSERT_TRUE(fs::exists(dir / "tuned" / "config.toml"));
  EXPECT_TRUE(fs::exists(dir / "tuned" / "overlay_000000.png"));

  const auto j = nlohmann::json::parse(ptv::read_text(dir / "tuned" / "tune.json"));
  ASSERT_TRUE(j["candidates"].is_array());
  // as given + 2 methods x 4 thresholds + 2 polarities + 2 edges + seeds + radius range
  EXPECT_EQ(j["candidates"].size(), 15u);
  const auto chosen = j["chosen"].get<std::size_t>();
  ASSERT_LT(chosen, j["candidates"].size());
  EXPECT_NE(chosen, 0u);  // "as given" is for reference only
  for (const char* key : {"detections_per_frame", "detections_rel_std", "long_track_share", "jitter_px", "radius_rel_std"})
    EXPECT_TRUE(j["candidates"][chosen]["scores"].contains(key)) << key;
  EXPECT_TRUE(has(j["reason"].get<std::string>(), "coverage")) << j["reason"];

  // The config as ptv track reads it (its unknown-key check included).
  const Outcome tr = run_ptv(dir, "track " + q(kClip) + " --config tuned/config.toml --frames 0:9 -q -o run");
  ASSERT_EQ(tr.status, 0) << tr.output;
  const auto run = nlohmann::json::parse(ptv::read_text(dir / "run" / "run.json"));
  EXPECT_EQ(run["config"]["detect"]["method"], j["chosen_settings"]["method"]);
  EXPECT_GT(run["tracking_summary"]["detections_per_frame"].get<double>(), 0);
}

TEST(TuneCli, FewerThanSevenFramesIsRefusedNamingTheFlag) {
  const fs::path dir = fresh("short");
  const Outcome t = run_ptv(dir, "tune " + q(kClip) + " --frames 0:3 -q -o tuned");
  EXPECT_EQ(t.status, 1) << t.output;
  EXPECT_TRUE(has(t.output, "ptv: error: ")) << t.output;
  EXPECT_TRUE(has(t.output, "--frames")) << t.output;
  EXPECT_TRUE(has(t.output, "0:3")) << t.output;
  EXPECT_FALSE(fs::exists(dir / "tuned"));
}

}  // namespace
