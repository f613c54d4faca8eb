// Detection modes through the pipeline (flags over config), fast mode's
// accuracy on a rendered back-lit frame, run.json's timing, and `ptv tradeoff --quick`.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"

namespace fs = std::filesystem;
using namespace ptv;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("ptv_test_modes_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

}  // namespace

TEST(ModePipeline, FlagModeReplacesConfigModeAndMethodFlagWins) {
  const Config cfg = Config::parse("[detect]\nmode = \"accurate\"\n", "t.toml");
  const calib::Calibration c;
  EXPECT_EQ(pipeline::detection_params(cfg, c).refinement, imaging::Refinement::Model);
  pipeline::DetectOverrides o;
  o.mode = "fast";
  const auto fast = pipeline::detection_params(cfg, c, o);
  EXPECT_EQ(fast.refinement, imaging::Refinement::Outline);
  EXPECT_FALSE(fast.second_pass);
  o.method = "centroid";
  EXPECT_EQ(pipeline::detection_params(cfg, c, o).refinement, imaging::Refinement::Centroid);
  o.mode = "quick";
  try {
    pipeline::detection_params(cfg, c, o);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--mode"), std::string::npos) << m;
    EXPECT_NE(m.find("quick"), std::string::npos) << m;
  }
}

// The target for fast mode on clean back-lit footage: recall >= 0.995,
// centre RMSE <= 0.1 px. A full 832 x 880 frame, ~1200 disks, noise 0.01.
TEST(ModeAccuracy, FastModeOnBackLitFrame) {
  const auto disks = synth::dense_packing(832, 880, 12.2, 0.80, 3);
  synth::RenderOptions ro;
  ro.appearance.noise_sigma = 0.01;
  const cv::Mat img = synth::render_frame(disks, ro, 0);
  PixelTracks truth;
  for (std::size_t i = 0; i < disks.size(); ++i)
    truth.push_back({0, static_cast<std::int64_t>(i), disks[i].x, disks[i].y, disks[i].r, 1.0});
  pipeline::DetectOverrides o;
  o.mode = "fast";
  const auto p = pipeline::detection_params(Config(), calib::Calibration(), o);
  const auto found = imaging::detect(img, 0, p);
  const auto s = synth::score_detections({found}, truth, img.cols, img.rows);
  std::printf("fast mode, back-lit 832x880, %zu disks: recall %.5f precision %.5f rmse %.4f px\n", disks.size(),
              s.recall, s.precision, s.rmse_px);
  EXPECT_GE(s.recall, 0.995);
  EXPECT_GE(s.precision, 0.995);
  EXPECT_LE(s.rmse_px, 0.1);
}

TEST(ModePipeline, RunSummaryTimesReadingApartFromDetection) {
  const fs::path dir = fresh_dir("footage");
  const auto truth = synth::flow_tracks(240, 240, 12.2, 0.7, 3, 2.0, 5);
  synth::RenderOptions ro;
  ro.width = ro.height = 240;
  synth::render_sequence(truth, ro, dir);
  pipeline::TrackOptions o;
  o.input = dir;
  o.quiet = true;
  o.detect.mode = "fast";
  const auto r = pipeline::track_footage(o);
  const auto& t = r.summary.at("timing");
  EXPECT_EQ(r.summary.at("detect_mode"), "fast");
  for (const char* stage : {"read_decode", "detect_link"}) {
    const double s = t.at(stage).at("seconds").get<double>();
    EXPECT_GT(s, 0) << stage;
    EXPECT_NEAR(t.at(stage).at("frames_per_s").get<double>(), 3 / s, 1e-9 * (3 / s)) << stage;
  }
  fs::remove_all(dir);
}

#ifdef PTV_BIN
TEST(TradeoffCli, QuickWritesRowsInTheMeasuredOrder) {
  const fs::path out = fresh_dir("tradeoff");
  const std::string cmd = std::string("'") + PTV_BIN + "' tradeoff --quick -q -o '" + out.string() + "' >'" +
                          out.string() + ".log' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(out.string() + ".log");
  ASSERT_TRUE(fs::exists(out / "tradeoff.csv"));
  const auto j = nlohmann::json::parse(read_text(out / "tradeoff.json"));
  std::map<std::string, std::map<std::string, nlohmann::json>> by;  // appearance -> setting -> row
  for (const auto& r : j.at("rows")) by[r.at("appearance")][r.at("setting")] = r;
  ASSERT_EQ(by.size(), 2u);
  for (const auto& [appearance, s] : by) {
    SCOPED_TRACE(appearance);
    ASSERT_EQ(s.size(), 4u);
    const auto cpu = [&](const char* k) { return s.at(k).at("cpu_ms_per_frame").get<double>(); };
    const auto rmse = [&](const char* k) { return s.at(k).at("rmse_px").get<double>(); };
    EXPECT_LT(cpu("fast"), cpu("balanced"));
    EXPECT_LT(cpu("balanced"), cpu("accurate"));
    EXPECT_LT(rmse("accurate"), rmse("balanced"));
    EXPECT_LE(rmse("balanced"), rmse("fast"));
    EXPECT_LT(rmse("fast"), 0.1);
    EXPECT_GT(rmse("hough-only"), rmse("fast"));
    EXPECT_DOUBLE_EQ(s.at("balanced").at("cpu_time_vs_balanced").get<double>(), 1.0);
    for (const auto& [name, row] : s) {
      EXPECT_GE(row.at("recall").get<double>(), 0.99) << name;
      EXPECT_GT(row.at("frames_per_s").get<double>(), 0) << name;
    }
  }
  // csv: a header and one line per row
  const std::string csv = read_text(out / "tradeoff.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + static_cast<long>(j.at("rows").size()));
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}
#endif
