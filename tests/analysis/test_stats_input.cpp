// What `ptv stats` reads and assumes: the calibration stored with the tracks
// (tracks.h5, run.json beside a tracks.csv, the csv's own time_s/x_mm/y_mm
// columns), trackpy's CSV, contradicting flags, results on stdout.
//
// The scene: 20 particles at rest in y, x moving by +-0.1 px per frame
// (alternating), in region A for all 50 frames, at 0.26 mm/px. At F fps every
// velocity is +-0.1 * 0.26 * F mm/s, so Tgx = (0.026 F)^2 exactly: 676 mm^2/s^2
// at 1000 fps, 169 at the default 500 fps. These numbers are worked out here,
// not by the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/units.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/io/tracks_csv.hpp"

namespace fs = std::filesystem;

namespace {

fs::path tmp;

constexpr double kTgx1000 = 676.0, kTgx500 = 169.0;  // mm^2/s^2, (0.026 F)^2

// Runs ptv; stdout and stderr kept apart.
int ptv_cmd(const std::string& args) {
  const std::string cmd = std::string("'") + PTV_BIN + "' " + args + " >'" + (tmp / "out.log").string() + "' 2>'" +
                          (tmp / "err.log").string() + "'";
  return std::system(cmd.c_str());
}
std::string out_log() { return ptv::read_text(tmp / "out.log"); }
std::string err_log() { return ptv::read_text(tmp / "err.log"); }
std::string logs() { return "stdout:\n" + out_log() + "\nstderr:\n" + err_log(); }

nlohmann::json stats_json(const std::string& dir) { return nlohmann::json::parse(ptv::read_text(tmp / dir / "stats.json")); }

ptv::PixelTracks alternating() {
  ptv::PixelTracks px;
  for (int f = 0; f < 50; ++f)
    for (int i = 0; i < 20; ++i)
      px.push_back({f, i, 416 + (-20 + 2.0 * i) / 0.26 + (i % 2 ? 0.1 : -0.1) * f, 860 - 15 / 0.26, 3.175 / 0.26, 1});
  return px;
}

ptv::calib::Calibration camera(double fps) {
  ptv::calib::Calibration c;
  c.fps = fps;
  c.exit_px = std::array<double, 2>{416, 860};
  return c;
}

// What `ptv track --fps 1000` writes: tracks.csv with the physical columns,
// tracks.h5, run.json with the calibration.
void track_output(const fs::path& dir, bool with_run_json, bool with_columns) {
  fs::create_directories(dir);
  const auto c = camera(1000);
  const auto t = ptv::calib::to_physical(alternating(), c, 832, 880, ptv::RunInfo{});
  ptv::io::write_tracks_csv(dir / "tracks.csv", alternating(), with_columns ? &t : nullptr);
  const nlohmann::json params{{"calibration", ptv::calib::to_json(c, 832, 880)}, {"run", ptv::to_json(t.info)}};
  ptv::io::H5mdOptions ho;
  ho.frame_interval_s = t.frame_interval_s;
  ho.with_pixels = true;
  const auto px = alternating();
  ptv::io::write_trajectories_h5(dir / "tracks.h5", t, &px, params, ho);
  if (with_run_json) ptv::write_text_atomic(dir / "run.json", params.dump(2));
}

std::string path(const std::string& rel) { return "'" + (tmp / rel).string() + "'"; }

}  // namespace

class StatsInput : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp = fs::path(PTV_TEST_TMP) / "stats_input" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(tmp);
    fs::create_directories(tmp);
  }
};

// Issue 14: tracks.csv ignored its time_s, x_mm, y_mm columns and used the
// default 500 fps (Tgx 169 instead of 676) without a word.
TEST_F(StatsInput, CsvColumnsGiveTheSameTgxAsTracksH5) {
  track_output(tmp / "run", /*run_json=*/false, /*columns=*/true);
  ASSERT_EQ(ptv_cmd("stats " + path("run/tracks.h5") + " -q -o " + path("h5")), 0) << logs();
  EXPECT_NEAR(stats_json("h5")["tgx_mm2_s2"].get<double>(), kTgx1000, 1e-6);
  // --exit-px agrees with the columns (they imply 416, 860): accepted, and changes nothing.
  ASSERT_EQ(ptv_cmd("stats " + path("run/tracks.csv") + " --exit-px 416,860 -o " + path("csv")), 0) << logs();
  const auto j = stats_json("csv");
  EXPECT_NEAR(j["tgx_mm2_s2"].get<double>(), kTgx1000, 1e-6);
  EXPECT_NEAR(j["calibration"]["fps"].get<double>(), 1000.0, 1e-6);
  EXPECT_NE(j["calibration_source"].get<std::string>().find("columns"), std::string::npos) << j["calibration_source"];
  EXPECT_NE(err_log().find("assumed: positions and times from the time_s, x_mm, y_mm columns"), std::string::npos)
      << logs();
  // Without any flag: the columns alone say where the exit is.
  ASSERT_EQ(ptv_cmd("stats " + path("run/tracks.csv") + " -q -o " + path("bare")), 0) << logs();
  EXPECT_NEAR(stats_json("bare")["tgx_mm2_s2"].get<double>(), kTgx1000, 1e-6);
}

TEST_F(StatsInput, FlagContradictingTheColumnsIsRefusedUnlessRecalibrating) {
  track_output(tmp / "run", false, true);
  EXPECT_NE(ptv_cmd("stats " + path("run/tracks.csv") + " --fps 500 -q -o " + path("refused")), 0);
  EXPECT_NE(err_log().find("--fps 500"), std::string::npos) << logs();
  EXPECT_NE(err_log().find("--recalibrate"), std::string::npos) << logs();
  EXPECT_FALSE(fs::exists(tmp / "refused"));
  // Told to: positions recomputed from the pixels at 500 fps, velocities halved.
  ASSERT_EQ(ptv_cmd("stats " + path("run/tracks.csv") + " --fps 500 --exit-px 416,860 --recalibrate -q -o " +
                    path("recal")),
            0)
      << logs();
  EXPECT_NEAR(stats_json("recal")["tgx_mm2_s2"].get<double>(), kTgx500, 1e-6);
}

// Issue 13: run.json beside tracks.csv holds the calibration; no --exit-px needed.
TEST_F(StatsInput, RunJsonBesideTracksCsvGivesTheCalibration) {
  track_output(tmp / "run", /*run_json=*/true, /*columns=*/false);
  ASSERT_EQ(ptv_cmd("stats " + path("run/tracks.csv") + " -q -o " + path("a")), 0) << logs();
  auto j = stats_json("a");
  EXPECT_NEAR(j["tgx_mm2_s2"].get<double>(), kTgx1000, 1e-6);
  EXPECT_NE(j["calibration_source"].get<std::string>().find("run.json"), std::string::npos);
  // The same value as stored is no contradiction; another one is.
  EXPECT_EQ(ptv_cmd("stats " + path("run/tracks.csv") + " --fps 1000 -q -o " + path("same")), 0) << logs();
  EXPECT_NE(ptv_cmd("stats " + path("run/tracks.csv") + " --mm-per-px 0.3 -q -o " + path("other")), 0);
  EXPECT_NE(err_log().find("--mm-per-px 0.3 (run.json says 0.26)"), std::string::npos) << logs();
}

TEST_F(StatsInput, TracksH5RefusesAContradictingFlagUnlessRecalibrating) {
  track_output(tmp / "run", false, false);
  EXPECT_NE(ptv_cmd("stats " + path("run/tracks.h5") + " --fps 500 -q -o " + path("refused")), 0);
  EXPECT_NE(err_log().find("tracks.h5 says 1000"), std::string::npos) << logs();
  ASSERT_EQ(ptv_cmd("stats " + path("run/tracks.h5") + " --fps 500 --recalibrate -q -o " + path("recal")), 0)
      << logs();
  EXPECT_NEAR(stats_json("recal")["tgx_mm2_s2"].get<double>(), kTgx500, 1e-6);
}

// trackpy: DataFrame.to_csv() with its index, columns y before x, no r,
// rows not sorted by particle within a frame, numbers as pandas writes them
// (the shortest text that reads back).
TEST_F(StatsInput, TrackpyCsvWithIndexAndNoRadius) {
  std::string text = ",y,x,mass,size,ecc,signal,raw_mass,ep,frame,particle\n";
  const auto px = alternating();
  std::size_t row = 0;
  for (int f = 0; f < 50; ++f)
    for (int i = 19; i >= 0; --i) {
      const auto& p = px[static_cast<std::size_t>(f * 20 + i)];
      text += std::to_string(row++) + "," + ptv::format_exact(p.y) + "," + ptv::format_exact(p.x) +
              ",1000.5,3.1,0.02,40.0,9000.0,0.01," + std::to_string(f) + "," + std::to_string(i) + "\n";
    }
  ptv::write_text_atomic(tmp / "trackpy.csv", text);
  ptv::write_text_atomic(tmp / "measured.toml", "[stats]\ndisk_radius = \"measured\"\n");
  ASSERT_EQ(ptv_cmd("stats " + path("trackpy.csv") + " --exit-px 416,860 --fps 1000 --config " + path("measured.toml") +
                    " -o " + path("tp")),
            0)
      << logs();
  const auto j = stats_json("tp");
  EXPECT_NEAR(j["tgx_mm2_s2"].get<double>(), kTgx1000, 1e-6);
  EXPECT_EQ(j["n_samples"].get<int>(), 20 * 48);
  // Measured radii: each disk has the calibration's bead radius, so phi is the
  // nominal one: 20 whole disks of 6.35 mm in the 50 x 30 mm region.
  EXPECT_NEAR(j["phi"].get<double>(), 20 * ptv::units::pi * 3.175 * 3.175 / (50.0 * 30.0), 1e-9);
  const std::string said = j["assumptions"].dump();
  EXPECT_NE(said.find("no r column"), std::string::npos) << said;
  EXPECT_NE(said.find("mass"), std::string::npos) << said;
  EXPECT_NE(said.find("unnamed index"), std::string::npos) << said;
  EXPECT_NE(err_log().find("assumed: no r column"), std::string::npos) << logs();
}

TEST_F(StatsInput, DefaultsAreSaid) {
  ptv::io::write_tracks_csv(tmp / "tracks.csv", alternating());
  ASSERT_EQ(ptv_cmd("stats " + path("tracks.csv") + " --exit-px 416,860 -o " + path("d")), 0) << logs();
  EXPECT_NEAR(stats_json("d")["tgx_mm2_s2"].get<double>(), kTgx500, 1e-6);
  EXPECT_NE(err_log().find("assumed: defaults"), std::string::npos) << logs();
  EXPECT_NE(err_log().find("500 fps"), std::string::npos) << logs();
}

TEST_F(StatsInput, ResultsGoToStdoutEvenWithQuiet) {
  ptv::io::write_tracks_csv(tmp / "tracks.csv", alternating());
  ASSERT_EQ(ptv_cmd("stats " + path("tracks.csv") + " --exit-px 416,860 --fps 1000 -q -o " + path("q")), 0) << logs();
  EXPECT_NE(out_log().find("Tgx = 676 +- "), std::string::npos) << logs();
  EXPECT_EQ(err_log(), "") << logs();
}

// Issue 13: `ptv stats` on a DEM trajectories.h5 without a window used every
// point (the fill included: phi 0.535 against the summary's 0.744 on the demo
// scene); by default it now uses the run's flow windows, as the summary does.
TEST_F(StatsInput, DemRunDefaultsToTheSummaryWindow) {
  const std::string scene = std::string(PTV_SOURCE_DIR) + "/sample_data/scenes/demo_small.toml";
  ASSERT_EQ(ptv_cmd("simulate '" + scene + "' -q -o " + path("sim")), 0) << logs();
  const auto summary = nlohmann::json::parse(ptv::read_text(tmp / "sim/summary.json"));
  ASSERT_TRUE(summary["phi"].is_number()) << summary.dump(2);
  ASSERT_EQ(ptv_cmd("stats " + path("sim/trajectories.h5") + " -q -o " + path("st")), 0) << logs();
  const auto j = stats_json("st");
  // The summary's statistics are of the points cropped to region A + 3 d: the
  // same velocity samples in A and the same disk area in A, so the same numbers.
  EXPECT_NEAR(j["phi"].get<double>(), summary["phi"].get<double>(), 1e-12);
  EXPECT_NEAR(j["tgx_mm2_s2"].get<double>(), summary["tgx_mm2_s2"].get<double>(),
              1e-9 * summary["tgx_mm2_s2"].get<double>());
  EXPECT_EQ(j["n_samples"], summary["stats_samples"]);
  const auto& w = j["time_window_s"];
  ASSERT_EQ(w["intervals_s"].size(), summary["flow_windows"].size());
  EXPECT_DOUBLE_EQ(w["intervals_s"][0][0].get<double>(), summary["flow_windows"][0]["t0_s"].get<double>());
  EXPECT_NE(w["source"].get<std::string>().find("flow windows"), std::string::npos);
  // Every point (the fill at t < 0 too): another phi.
  ASSERT_EQ(ptv_cmd("stats " + path("sim/trajectories.h5") + " --all-times -q -o " + path("all")), 0) << logs();
  const auto all = stats_json("all");
  EXPECT_GT(std::fabs(all["phi"].get<double>() - j["phi"].get<double>()), 0.01);
  EXPECT_TRUE(all["time_window_s"]["intervals_s"].empty());
  // The field figures of a DEM run draw its walls and floor.
  EXPECT_NE(ptv::read_text(tmp / "st/field_speed.gp").find("nohead front lw 2.5"), std::string::npos);
}
