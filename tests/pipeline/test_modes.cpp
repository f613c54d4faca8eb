// Detection modes through the pipeline (flags over config), fast mode's
// accuracy on a rendered back-lit frame, run.json's timing, and `ptv tradeoff --quick`.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/photron_writer.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/tradeoff/tradeoff.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "../common/figures.hpp"
#include "../common/tiers.hpp"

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
    EXPECT_NE(m.find("`mode`"), std::string::npos) << m;
    EXPECT_NE(m.find("quick"), std::string::npos) << m;
  }
}

// The issue's target for fast mode on clean back-lit footage: recall >= 0.995,
// centre RMSE <= 0.1 px. A full 832 x 880 frame, ~1300 disks, noise 0.01.
// Guards (measured 2026-12-22: 1324 disks, recall 1, precision 1, RMSE
// 0.0404 px): recall and precision >= 0.998 (two disks), RMSE 1.3x.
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
  using test::Better;
  test::expect_tiers("recall", s.recall, Better::Higher, {0.995}, 0.998);
  test::expect_tiers("precision", s.precision, Better::Higher, {0.995}, 0.998);
  test::expect_tiers("rmse_px", s.rmse_px, Better::Lower, {0.1}, 0.053);
}

// The same targets over a sequence, where fast mode refines each particle near
// where its track expects it (track-guided frames) and finds the grains that
// enter from the top in the unexplained pixels: a flowing dense packing
// (416 x 440 px, ~330 disks, up to 4 px/frame, noise 0.01), written as 8-bit
// Photron footage, through track_footage. Targets: recall >= 0.995, RMSE <=
// 0.1 px, links >= 0.995 with no identity switch; guards near the values
// measured on 2026-12-22 (recall 1, precision 1, RMSE 0.0685 px, links 1,
// 0 switches over ~13000 detections): recall and precision >= 0.998, RMSE
// <= 0.08 px (1.17x), links >= 0.998, 0 switches. The RMSE is a figure the
// README and docs/imaging.md quote (tests/common/figures.hpp).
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
    using test::Better;
    test::expect_tiers("recall", s.recall, Better::Higher, {0.995}, 0.998);
    test::expect_tiers("precision", s.precision, Better::Higher, {0.995}, 0.998);
    test::expect_tiers("rmse_px", s.rmse_px, Better::Lower, {0.1}, 0.08);
    test::expect_tiers("links reproduced", links.fraction_reproduced, Better::Higher, {0.995}, 0.998);
    test::expect_tiers("identity switches", static_cast<double>(links.identity_switches), Better::Lower, {0}, 0);
    test::expect_figure("fast_guided_rmse_px", test::fixed_text(s.rmse_px, 3));
    test::expect_figure("fast_guided_links", test::fixed_text(100 * links.fraction_reproduced, 0) + "%");
    test::expect_figure("fast_guided_switches", std::to_string(links.identity_switches));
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
  const std::string cmd = std::string("'") + PTV_BIN + "' tradeoff --quick --stages detection,linking -q -o '" +
                          out.string() + "' >'" + out.string() + ".log' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(out.string() + ".log");
  ASSERT_TRUE(fs::exists(out / "tradeoff.csv"));
  const auto j = nlohmann::json::parse(read_text(out / "tradeoff.json"));
  std::map<std::string, std::map<std::string, nlohmann::json>> by, linking;  // appearance -> setting -> row
  for (const auto& r : j.at("rows")) {
    ASSERT_TRUE(r.at("stage") == "detection" || r.at("stage") == "linking") << r.dump();  // the stages asked for
    (r.at("stage") == "linking" ? linking : by)[r.at("appearance")][r.at("setting")] = r;
  }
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
  EXPECT_FALSE(fs::exists(out / "tradeoff_velocity.dat"));  // stage not asked for: no figure
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

namespace {

// `ptv tradeoff --quick --stages STAGES -q -o OUT`: its tradeoff.json, after
// checking that every row has every field of the CSV's header.
nlohmann::json run_quick_stage(const std::string& stages, const fs::path& out) {
  const std::string cmd = std::string("'") + PTV_BIN + "' tradeoff --quick --stages " + stages + " -q -o '" +
                          out.string() + "' >'" + out.string() + ".log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    ADD_FAILURE() << cmd << "\n" << read_text(out.string() + ".log");
    return {};
  }
  const auto j = nlohmann::json::parse(read_text(out / "tradeoff.json"));
  const std::string csv = read_text(out / "tradeoff.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + static_cast<long>(j.at("rows").size()));
  for (const auto& r : j.at("rows")) {
    EXPECT_EQ(r.at("stage"), stages) << r.dump();
    EXPECT_EQ(static_cast<long>(r.size()), 1 + std::count(header.begin(), header.end(), ',')) << r.dump();
  }
  fs::remove(out.string() + ".log");
  return j;
}

double num(const nlohmann::json& r, const char* k) {
  if (!r.at(k).is_number()) ADD_FAILURE() << k << " is not a number in " << r.dump();
  return r.at(k).is_number() ? r.at(k).get<double>() : std::nan("");
}

}  // namespace

// Stage velocity: the estimators against the DEM's instantaneous velocities.
// The physics asserted: a finite difference averages the velocity over the
// collisions inside its span, so the Tgx it gives is below the instantaneous
// one, and falls as the span grows, with a lower frame rate or a wider
// Savitzky-Golay window; the error against the instantaneous velocity grows
// alike. Position noise adds G sigma^2 / dt^2 to Tgx (G = 1/2 for central
// differences), the formula of analysis/velocity.hpp derived by hand;
// Savitzky-Golay windows add less (G = 0.1 for sg5), so at 0.5 px they give
// a smaller velocity RMSE than central differences at 500 fps.
TEST(TradeoffCli, QuickVelocityStage) {
  const fs::path out = fresh_dir("tradeoff_velocity");
  const auto j = run_quick_stage("velocity", out);
  ASSERT_TRUE(j.contains("rows"));
  std::map<std::string, std::map<std::string, nlohmann::json>> by;  // appearance -> setting -> row
  for (const auto& r : j.at("rows")) by[r.at("appearance")][r.at("setting")] = r;
  ASSERT_EQ(by.size(), 3u);  // without position noise, with 0.05 px and 0.5 px
  const auto& clean = by.at("dem discharge, noise 0 px");
  for (const auto& [appearance, group] : by) {
    SCOPED_TRACE(appearance);
    const auto* rows = &group;
    ASSERT_EQ(rows->size(), 12u);  // central, sg5, sg9 at 500, 250, 125, 50 fps
    for (const auto& [name, r] : *rows) {
      SCOPED_TRACE(name);
      EXPECT_GT(num(r, "velocity_samples"), 500);
      EXPECT_GT(num(r, "cpu_ms_per_frame"), 0);
      EXPECT_GT(num(r, "velocity_rmse_mm_s"), 0);
      EXPECT_GT(num(r, "tgx_instantaneous_mm2_s2"), 0);
      EXPECT_LT(num(r, "tgx_mm2_s2"), num(r, "tgx_instantaneous_mm2_s2"));  // the camera sees less
      EXPECT_NEAR(num(r, "tgx_bias"), num(r, "tgx_mm2_s2") / num(r, "tgx_instantaneous_mm2_s2") - 1, 1e-12);
      EXPECT_TRUE(r.at("rmse_px").is_null());   // a detection measure: not applicable
      EXPECT_TRUE(r.at("q_grains_s").is_null());  // a dem measure
    }
    const auto tgx = [&](const std::string& s) { return num(rows->at(s), "tgx_mm2_s2"); };
    const auto bias = [&](const std::string& s) { return num(rows->at(s), "tgx_bias"); };
    const auto rmse = [&](const std::string& s) { return num(rows->at(s), "velocity_rmse_mm_s"); };
    const std::vector<std::string> rates{"500fps", "250fps", "125fps", "50fps"};
    for (std::size_t k = 0; k + 1 < rates.size(); ++k) {  // a slower camera: a longer span
      SCOPED_TRACE(rates[k]);
      EXPECT_LT(bias("central@" + rates[k + 1]), bias("central@" + rates[k]));
      EXPECT_LT(tgx("central@" + rates[k + 1]), tgx("central@" + rates[k]));
      EXPECT_GT(rmse("central@" + rates[k + 1]), rmse("central@" + rates[k]));
    }
    for (const auto& rate : rates) {  // a wider window: a longer span
      SCOPED_TRACE(rate);
      EXPECT_LT(tgx("sg5@" + rate), tgx("central@" + rate));
      EXPECT_LT(tgx("sg9@" + rate), tgx("sg5@" + rate));
      EXPECT_EQ(rows->at("sg9@" + rate).at("frame_step"), rows->at("central@" + rate).at("frame_step"));
    }
    EXPECT_EQ(rows->at("central@50fps").at("frame_step"), 10);
    EXPECT_NEAR(num(rows->at("central@500fps"), "fps"), 500, 2);  // the DEM's exact rate: 499.6-501.1 fps
    // The Pareto front, against its definition: same frame step, cheaper and
    // a lower velocity RMSE at no larger |Tgx bias|.
    for (const auto& [name, a] : *rows) {
      bool dominated = false;
      for (const auto& [other, b] : *rows) {
        if (other == name || b.at("frame_step") != a.at("frame_step")) continue;
        const double ca = num(a, "cpu_ms_per_frame"), cb = num(b, "cpu_ms_per_frame");
        const double ra = num(a, "velocity_rmse_mm_s"), rb = num(b, "velocity_rmse_mm_s");
        const double ba = std::abs(num(a, "tgx_bias")), bb = std::abs(num(b, "tgx_bias"));
        if (cb <= ca && rb <= ra && bb <= ba && (cb < ca || rb < ra || bb < ba)) dominated = true;
      }
      EXPECT_EQ(a.at("pareto").get<bool>(), !dominated) << name;
    }
  }
  // The noise on every recorded position, at 0.26 mm/px. Central differences
  // at ~500 fps add G sigma^2 / dt^2 = 0.5 sigma^2 / (2 ms)^2 to Tgx over the
  // same trajectories: 21 mm^2/s^2 at 0.05 px (0.013 mm), 2110 at 0.5 px. The
  // cross term of noise and velocity is ~7 and ~70 mm^2/s^2 (one sd) over
  // ~16000 samples: tolerances 15 and 300.
  const double dt_s = 1 / num(clean.at("central@500fps"), "fps");
  for (const auto& [px, tolerance] : {std::pair{0.05, 15.0}, std::pair{0.5, 300.0}}) {
    const auto& noisy = by.at("dem discharge, noise " + std::string(px == 0.05 ? "0.05" : "0.5") + " px");
    const double sigma_mm = px * 0.26;
    EXPECT_DOUBLE_EQ(num(noisy.at("central@500fps"), "position_noise_mm"), sigma_mm);
    const double added = num(noisy.at("central@500fps"), "tgx_mm2_s2") - num(clean.at("central@500fps"), "tgx_mm2_s2");
    EXPECT_NEAR(added, 0.5 * sigma_mm * sigma_mm / (dt_s * dt_s), tolerance) << px << " px";
  }
  // Where the trade-off turns: without noise central differences are closer
  // to the instantaneous velocity than sg5; at 0.5 px the noise they pass on
  // (G = 1/2 against 0.1: ~4200 against ~850 mm^2/s^2 of squared error) makes
  // sg5 the closer one (RMSEs ~88 / ~99 mm/s clean, ~109 / ~103 noisy).
  const auto rmse_of = [&](const std::string& appearance, const std::string& setting) {
    return num(by.at(appearance).at(setting), "velocity_rmse_mm_s");
  };
  EXPECT_LT(rmse_of("dem discharge, noise 0 px", "central@500fps"), rmse_of("dem discharge, noise 0 px", "sg5@500fps"));
  EXPECT_GT(rmse_of("dem discharge, noise 0.5 px", "central@500fps"), rmse_of("dem discharge, noise 0.5 px", "sg5@500fps"));
  EXPECT_TRUE(fs::exists(out / "tradeoff_velocity.dat"));
  EXPECT_FALSE(fs::exists(out / "tradeoff.dat"));  // no detection rows: no detection figure
  fs::remove_all(out);
}

// Stage dem: every kn and t_c/dt against the reference (the stiffest kn at
// t_c/dt 50). Asserted: the reference's differences to itself are 0, each
// row's differences follow from its own Q, phi, Tgx and the reference's, the
// time step follows Hertz's t_c ~ kn^-0.4 (gn softened with kn^0.6: the
// collision is self-similar, so dt(2e5) / dt(2e7) = 100^0.4 exactly), and the
// stiffer DEM costs more CPU per simulated second.
TEST(TradeoffCli, QuickDemStage) {
  const fs::path out = fresh_dir("tradeoff_dem");
  const auto j = run_quick_stage("dem", out);
  ASSERT_TRUE(j.contains("rows"));
  std::map<std::string, nlohmann::json> s;
  for (const auto& r : j.at("rows")) {
    EXPECT_EQ(r.at("appearance"), "kn and dt");  // --quick runs no short window
    s[r.at("setting")] = r;
  }
  ASSERT_EQ(s.size(), 6u);
  const auto& ref = s.at("kn 2e7, tc/dt 50 (reference)");
  for (const char* k : {"q_rel_diff", "phi_diff", "tgx_rel_diff", "deviation"}) EXPECT_EQ(num(ref, k), 0.0) << k;
  EXPECT_TRUE(ref.at("pareto").get<bool>());  // nothing is closer to itself
  for (const auto& [name, r] : s) {
    SCOPED_TRACE(name);
    EXPECT_GT(num(r, "q_grains_s"), 0);
    EXPECT_GT(num(r, "q_stderr_grains_s"), 0);
    EXPECT_GT(num(r, "phi"), 0.5);
    EXPECT_LT(num(r, "phi"), 0.91);  // below the hexagonal packing
    EXPECT_GT(num(r, "tgx_mm2_s2"), 0);
    EXPECT_GT(num(r, "cpu_s_per_sim_s"), 0);
    EXPECT_GT(num(r, "simulated_s"), 1.6);  // fill + 1.6 s of discharge
    EXPECT_GE(num(r, "clogs"), 0);
    EXPECT_TRUE(r.at("velocity_rmse_mm_s").is_null());
    const double q_rel = (num(r, "q_grains_s") - num(ref, "q_grains_s")) / num(ref, "q_grains_s");
    const double phi_rel = (num(r, "phi") - num(ref, "phi")) / num(ref, "phi");
    const double tgx_rel = (num(r, "tgx_mm2_s2") - num(ref, "tgx_mm2_s2")) / num(ref, "tgx_mm2_s2");
    EXPECT_NEAR(num(r, "q_rel_diff"), q_rel, 1e-12);
    EXPECT_NEAR(num(r, "tgx_rel_diff"), tgx_rel, 1e-12);
    EXPECT_NEAR(num(r, "deviation"), std::max({std::abs(q_rel), std::abs(phi_rel), std::abs(tgx_rel)}), 1e-12);
  }
  for (const auto& [name, n] : std::map<std::string, double>{{"kn 2e5, tc/dt 20", 20}, {"kn 2e5, tc/dt 50", 50},
                                                           {"kn 2e5, tc/dt 100", 100}, {"kn 2e7, tc/dt 50 (reference)", 50}})
    EXPECT_NEAR(num(s.at(name), "dt_over_tc"), 1 / n, 1e-12) << name;
  EXPECT_NEAR(num(s.at("kn 2e5, tc/dt 50"), "dt_s") / num(ref, "dt_s"), std::pow(100.0, 0.4), 1e-4 * std::pow(100.0, 0.4));
  EXPECT_NEAR(num(s.at("kn 2e6, tc/dt 50"), "dt_s") / num(ref, "dt_s"), std::pow(10.0, 0.4), 1e-4 * std::pow(10.0, 0.4));
  // ~6.3x the steps per simulated second: at least 2x the CPU on a busy machine.
  EXPECT_GT(num(ref, "cpu_s_per_sim_s"), 2 * num(s.at("kn 2e5, tc/dt 50"), "cpu_s_per_sim_s"));
  EXPECT_GT(num(ref, "grain_steps_per_sim_s"), 4 * num(s.at("kn 2e5, tc/dt 50"), "grain_steps_per_sim_s"));
  // Another seed of the reference: a different discharge (the scatter the
  // differences are read against), at the same numerics.
  const auto& other = s.at("kn 2e7, tc/dt 50, seed 4 (run-to-run scatter)");
  EXPECT_GT(num(other, "deviation"), 0);
  EXPECT_DOUBLE_EQ(num(other, "dt_s"), num(ref, "dt_s"));
  // The Pareto front, against its definition: cheaper (CPU s per simulated s)
  // and no larger deviation, better in one.
  for (const auto& [name, a] : s) {
    bool dominated = false;
    for (const auto& [o, b] : s)
      if (o != name && num(b, "cpu_s_per_sim_s") <= num(a, "cpu_s_per_sim_s") && num(b, "deviation") <= num(a, "deviation") &&
          (num(b, "cpu_s_per_sim_s") < num(a, "cpu_s_per_sim_s") || num(b, "deviation") < num(a, "deviation")))
        dominated = true;
    EXPECT_EQ(a.at("pareto").get<bool>(), !dominated) << name;
  }
  EXPECT_TRUE(fs::exists(out / "tradeoff_dem.dat"));
  fs::remove_all(out);
}

// --stages: unknown or empty names are refused before any work, naming the
// flag and the value; --footage needs a stage that measures footage.
TEST(TradeoffCli, StagesAreChecked) {
  const fs::path out = fresh_dir("tradeoff_stages");
  for (const std::string bad : {"detection,vellocity", "velocity,,dem"}) {
    const std::string log = out.string() + ".log";
    const std::string cmd = std::string("'") + PTV_BIN + "' tradeoff --quick --stages '" + bad + "' -q -o '" +
                            out.string() + "' >'" + log + "' 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1) << bad;
    const std::string m = read_text(log);
    EXPECT_NE(m.find("ptv: error:"), std::string::npos) << m;
    EXPECT_NE(m.find("--stages"), std::string::npos) << m;
    EXPECT_NE(m.find(bad), std::string::npos) << m;
    EXPECT_FALSE(fs::exists(out)) << bad;
    fs::remove(log);
  }
  EXPECT_EQ(tradeoff::parse_stages("dem,detection"), (std::vector<std::string>{"detection", "dem"}));
  tradeoff::TradeoffOptions o = tradeoff::TradeoffOptions::quick();
  o.stages = {"dem"};
  o.footage = "clip";
  o.truth = "truth.csv";
  EXPECT_THROW(tradeoff::run_tradeoff(o), ConfigError);
}
#endif
