// Detection modes through the pipeline (flags over config), fast mode's
// accuracy on a rendered back-lit frame, run.json's timing, and `ptv tradeoff --quick`.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/photron_writer.hpp"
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

// The same targets over a sequence, where fast mode refines each particle near
// where its track expects it (track-guided frames) and finds the grains that
// enter from the top in the unexplained pixels: a flowing dense packing
// (416 x 440 px, ~330 disks, up to 4 px/frame, noise 0.01), written as 8-bit
// Photron footage, through track_footage. Targets: recall >= 0.995, RMSE <=
// 0.1 px; guards near the measured values (recall 1.0000, RMSE 0.066 px,
// link recall 1.000 on this sequence): RMSE <= 0.08 px, links >= 0.995.
TEST(ModeAccuracy, FastModeTracksAFlowingPackingWithGuidedFrames) {
  const int w = 416, h = 440, n = 40;
  const auto truth = synth::flow_tracks(w, h, 12.2, 0.8, n, 4.0, 11);
  std::vector<std::int64_t> frames;
  const auto disks = synth::disks_by_frame(truth, &frames);
  const fs::path dir = fresh_dir("guided");
  fs::create_directories(dir);
  {
    synth::RenderOptions ro;
    ro.width = w;
    ro.height = h;
    ro.appearance.noise_sigma = 0.01;
    io::PhotronWriter writer(dir / "flow.cih", w, h, 8, 500.0);
    for (std::size_t k = 0; k < disks.size(); ++k) writer.add(synth::render_frame(disks[k], ro, frames[k]));
    writer.finish();
  }
  std::map<int, PixelTracks> tracks;
  for (int threads : {1, 2}) {
    pipeline::TrackOptions o;
    o.input = dir / "flow.cih";
    o.quiet = true;
    o.detect.mode = "fast";
    o.threads = threads;
    std::vector<FrameDetections> found;
    const auto r = pipeline::track_footage(o, [&](const io::Frame&, const FrameDetections& d) { found.push_back(d); });
    tracks[threads] = r.pixels;
    if (threads == 2) continue;
    const auto s = synth::score_detections(found, truth, w, h);
    const auto links = synth::score_links(r.pixels, truth, w, h);
    const auto& g = r.summary.at("guided");
    std::printf("fast mode, flowing packing %dx%d, %d frames: recall %.5f precision %.5f rmse %.4f px, links %.4f, "
                "switches %zu; guided %s\n",
                w, h, n, s.recall, s.precision, s.rmse_px, links.fraction_reproduced, links.identity_switches,
                g.dump().c_str());
    EXPECT_EQ(g.at("full_frames"), 1);
    EXPECT_EQ(g.at("guided_frames"), n - 1);
    EXPECT_GT(g.at("found_new").get<int>(), 0);  // grains came in from the top
    EXPECT_GE(s.recall, 0.995);
    EXPECT_GE(s.precision, 0.995);
    EXPECT_LE(s.rmse_px, 0.1);
    EXPECT_LE(s.rmse_px, 0.08);  // guard
    EXPECT_GE(links.fraction_reproduced, 0.995);
  }
  // The threads share the disks; the tracks do not depend on their number.
  ASSERT_EQ(tracks[1].size(), tracks[2].size());
  for (std::size_t k = 0; k < tracks[1].size(); ++k) {
    EXPECT_EQ(tracks[1][k].particle, tracks[2][k].particle);
    EXPECT_EQ(tracks[1][k].x, tracks[2][k].x);
  }
  fs::remove_all(dir);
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
// --threads: at least 1, at most the cores; the message names the flag and value.
TEST(TrackCli, ThreadsOutOfRangeAreRefused) {
  const fs::path dir = fresh_dir("threads");
  const std::string clip = std::string(PTV_SOURCE_DIR) + "/sample_data/clip/frames";
  for (const char* bad : {"0", "4096"}) {
    const std::string log = dir.string() + ".log";
    const std::string cmd = std::string("'") + PTV_BIN + "' track '" + clip + "' --mode fast --threads " + bad +
                            " -q -o '" + dir.string() + "' >'" + log + "' 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1) << bad;
    const std::string m = read_text(log);
    EXPECT_NE(m.find("--threads"), std::string::npos) << m;
    EXPECT_NE(m.find(bad), std::string::npos) << m;
    EXPECT_FALSE(fs::exists(dir)) << bad;
  }
}

// --footage DIR --truth CSV: the same measurements on footage the user gives
// (here rendered as PNG frames with their truth.csv, as `ptv render` writes).
TEST(TradeoffCli, GivenFootageAndTruth) {
  const fs::path dir = fresh_dir("given");
  const auto truth = synth::flow_tracks(240, 240, 12.2, 0.75, 3, 2.0, 13);
  synth::RenderOptions ro;
  ro.width = ro.height = 240;
  ro.appearance.noise_sigma = 0.01;
  synth::render_sequence(truth, ro, dir / "clip");
  const fs::path out = dir / "out";
  const std::string cmd = std::string("'") + PTV_BIN + "' tradeoff -q -o '" + out.string() + "' --footage '" +
                          (dir / "clip").string() + "' --truth '" + (dir / "clip" / "truth.csv").string() + "' >'" +
                          dir.string() + "/log' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir / "log");
  const auto j = nlohmann::json::parse(read_text(out / "tradeoff.json"));
  EXPECT_EQ(j.at("footage").at("frames"), 3);
  ASSERT_EQ(j.at("rows").size(), 4u + 12u);  // 4 detection settings, 12 linking
  for (const auto& r : j.at("rows")) {
    EXPECT_EQ(r.at("appearance"), "clip");
    if (r.at("stage") == "detection" && r.at("setting") != "hough-only") {
      EXPECT_GE(r.at("recall").get<double>(), 0.99) << r.dump();
    }
  }
  // One without the other is refused, naming the missing flag.
  const std::string half = std::string("'") + PTV_BIN + "' tradeoff -q -o '" + (dir / "x").string() + "' --footage '" +
                           (dir / "clip").string() + "' >'" + dir.string() + "/log2' 2>&1";
  const int status = std::system(half.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1);
  EXPECT_NE(read_text(dir / "log2").find("--truth"), std::string::npos) << read_text(dir / "log2");
  fs::remove_all(dir);
}

TEST(TradeoffCli, QuickWritesRowsInTheMeasuredOrder) {
  const fs::path out = fresh_dir("tradeoff");
  const std::string cmd = std::string("'") + PTV_BIN + "' tradeoff --quick -q -o '" + out.string() + "' >'" +
                          out.string() + ".log' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(out.string() + ".log");
  ASSERT_TRUE(fs::exists(out / "tradeoff.csv"));
  const auto j = nlohmann::json::parse(read_text(out / "tradeoff.json"));
  std::map<std::string, std::map<std::string, nlohmann::json>> by, linking;  // appearance -> setting -> row
  for (const auto& r : j.at("rows")) (r.at("stage") == "linking" ? linking : by)[r.at("appearance")][r.at("setting")] = r;
  ASSERT_EQ(by.size(), 2u);
  // The linking stage: prediction x memory x every 1st / 2nd / 3rd frame, on balanced's detections.
  for (const auto& [appearance, s] : linking) {
    SCOPED_TRACE(appearance);
    ASSERT_EQ(s.size(), 12u);
    const auto& r = s.at("predict, memory 2, every 1");
    EXPECT_GE(r.at("link_recall").get<double>(), 0.99);
    EXPECT_EQ(r.at("identity_switches"), 0);
    EXPECT_TRUE(r.at("rmse_px").is_null());  // a detection measure: not applicable
    EXPECT_EQ(s.at("no-predict, memory 0, every 3").at("frame_step"), 3);
  }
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
    // The Pareto front: a row is on it exactly when no other row is as cheap,
    // as accurate and finds as much, and better in one of these.
    const auto num = [](const nlohmann::json& r, const char* k) { return r.at(k).get<double>(); };
    for (const auto& [name, a] : s) {
      bool dominated = false;
      for (const auto& [other, b] : s)
        if (other != name && num(b, "cpu_ms_per_frame") <= num(a, "cpu_ms_per_frame") &&
            num(b, "rmse_px") <= num(a, "rmse_px") && num(b, "recall") >= num(a, "recall") &&
            (num(b, "cpu_ms_per_frame") < num(a, "cpu_ms_per_frame") || num(b, "rmse_px") < num(a, "rmse_px") ||
             num(b, "recall") > num(a, "recall")))
          dominated = true;
      EXPECT_EQ(a.at("pareto").get<bool>(), !dominated) << name;
    }
    EXPECT_TRUE(s.at("accurate").at("pareto").get<bool>());  // the most accurate is never dominated
  }
  // csv: a header and one line per row
  const std::string csv = read_text(out / "tradeoff.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + static_cast<long>(j.at("rows").size()));
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}
#endif
