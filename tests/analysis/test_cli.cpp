// `ptv stats` and `ptv series` end to end on a small tracks.csv written here:
// the command's numbers must equal the library's on the same calibrated table,
// empty results must be JSON null, and outputs must be complete.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/tracks_csv.hpp"

namespace fs = std::filesystem;
using namespace ptv::analysis;

namespace {

// One folder per test: ctest may run the tests of this file in parallel.
fs::path tmp;

int ptv_cmd(const std::string& args) {
  const std::string cmd = std::string("'") + PTV_BIN + "' " + args + " >'" + (tmp / "last.log").string() + "' 2>&1";
  return std::system(cmd.c_str());
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(ptv::read_text(p)); }

// 40 particles falling through region A with distinct vx, 60 frames; pixels
// with the exit at (416, 860) px, 0.26 mm/px, 500 fps.
ptv::PixelTracks falling(double y_offset_mm) {
  ptv::PixelTracks px;
  for (int f = 0; f < 60; ++f)
    for (int i = 0; i < 40; ++i) {
      const double s = f / 500.0;
      const double x_mm = -22 + 1.1 * i + (i % 7 - 3) * 20.0 * s, y_mm = y_offset_mm - 28 + (i % 5) * 5 + 150 * s;
      px.push_back({f, i, 416 + x_mm / 0.26, 860 + y_mm / 0.26, 3.175 / 0.26, 1.0});
    }
  return px;
}

// 20 particles at rest in region A until t = 1 s, then moving with vx = +-3
// mm/s (alternating, so Tgx = 9 mm^2/s^2 exactly) and vy = 2 mm/s downward;
// frames 0..20 at 10 fps (t = 0 ... 2 s), exit at (416, 860) px, 0.26 mm/px.
ptv::PixelTracks kinked() {
  ptv::PixelTracks px;
  for (int f = 0; f <= 20; ++f)
    for (int i = 0; i < 20; ++i) {
      const double after = std::max(0.0, f / 10.0 - 1.0);  // s since the change
      const double x_mm = -20 + 2.0 * i + (i % 2 ? 3.0 : -3.0) * after, y_mm = -20 + 3.0 * (i % 3) + 2.0 * after;
      px.push_back({f, i, 416 + x_mm / 0.26, 860 + y_mm / 0.26, 3.175 / 0.26, 1.0});
    }
  return px;
}

}  // namespace

class StatsCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp = fs::path(PTV_TEST_TMP) / "analysis_cli" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(tmp);
    fs::create_directories(tmp / "run");
    ptv::io::write_tracks_csv(tmp / "run" / "tracks.csv", falling(0));
    ptv::write_text_atomic(tmp / "run" / "run.json",
                           R"({"run": {"source_kind": "synthetic", "obstacle_shape": "circle", "exit_width_mm": 25,
                                       "obstacle_height_mm": 20}})");
  }
};

TEST_F(StatsCommand, CsvMatchesTheLibraryOnTheSameTable) {
  ASSERT_EQ(ptv_cmd("stats '" + (tmp / "run/tracks.csv").string() + "' --exit-px 416,860 -q -o '" +
                    (tmp / "out").string() + "'"),
            0)
      << ptv::read_text(tmp / "last.log");
  const auto j = read_json(tmp / "out/stats.json");
  ptv::calib::Calibration c;
  c.exit_px = std::array<double, 2>{416, 860};
  ptv::RunInfo run;
  run.obstacle_shape = "circle";
  run.obstacle_height_mm = 20;
  const auto t = ptv::calib::to_physical(falling(0), c, 0, 0, run);
  const auto s = region_stats(t, stats_params(ptv::Config(), run));
  EXPECT_DOUBLE_EQ(j["region_mm"]["y0"].get<double>(), -20.0);  // L = 20 mm from run.json
  EXPECT_NEAR(j["phi"].get<double>(), *s.phi, 1e-12);
  EXPECT_NEAR(j["tgx_mm2_s2"].get<double>(), *s.tgx_mm2_s2, 1e-9);
  EXPECT_NEAR(j["tgy_mm2_s2"].get<double>(), *s.tgy_mm2_s2, 1e-9);
  EXPECT_EQ(j["n_samples"].get<std::int64_t>(), s.n_samples);
  EXPECT_GT(s.n_samples, 100);
  EXPECT_EQ(j["run"]["obstacle_shape"], "circle");
  // psi6 and the alternate flow: the command gives the library's values.
  ASSERT_TRUE(s.psi6_abs && s.alternation);
  EXPECT_NEAR(j["psi6_abs"].get<double>(), *s.psi6_abs, 1e-12);
  EXPECT_EQ(j["n_psi6_grains"].get<std::int64_t>(), s.n_psi6_grains);
  EXPECT_GT(s.alternation->n_left + s.alternation->n_right, 0);
  EXPECT_EQ(j["alternation"]["n_left"].get<std::int64_t>(), s.alternation->n_left);
  EXPECT_EQ(j["alternation"]["n_right"].get<std::int64_t>(), s.alternation->n_right);
  EXPECT_DOUBLE_EQ(j["alternation"]["line_y_mm"].get<double>(), -20.0);
  EXPECT_TRUE(fs::exists(tmp / "out/stats.h5"));
  // Figures need gnuplot (a side output); their scripts and data are always written.
  const bool gnuplot = std::system("gnuplot --version >/dev/null 2>&1") == 0;
  for (const char* f :
       {"pdf_vx", "pdf_vy", "psi6_hist", "alternation", "field_quiver", "field_speed", "field_tgx", "field_phi"}) {
    EXPECT_TRUE(fs::exists(tmp / "out" / (std::string(f) + ".gp"))) << f;
    if (gnuplot) {
      EXPECT_TRUE(fs::exists(tmp / "out" / (std::string(f) + ".png"))) << f;
    }
  }
  // An existing output folder is refused.
  EXPECT_NE(ptv_cmd("stats '" + (tmp / "run/tracks.csv").string() + "' --exit-px 416,860 -q -o '" +
                    (tmp / "out").string() + "'"),
            0);
}

TEST_F(StatsCommand, EmptyRegionGivesNull) {
  ptv::io::write_tracks_csv(tmp / "run" / "tracks.csv", falling(-200));  // far above region A
  ASSERT_EQ(ptv_cmd("stats '" + (tmp / "run/tracks.csv").string() + "' --exit-px 416,860 -q -o '" +
                    (tmp / "empty").string() + "'"),
            0)
      << ptv::read_text(tmp / "last.log");
  const std::string text = ptv::read_text(tmp / "empty/stats.json");
  const auto j = nlohmann::json::parse(text);
  EXPECT_TRUE(j["tgx_mm2_s2"].is_null());
  EXPECT_TRUE(j["tgx_stderr_mm2_s2"].is_null());
  EXPECT_EQ(j["phi"].get<double>(), 0.0);
  EXPECT_FALSE(j["warnings"].empty());
  EXPECT_EQ(text.find("NaN"), std::string::npos);
}

TEST_F(StatsCommand, CsvWithoutExitOrFrameSizeIsRefused) {
  EXPECT_NE(ptv_cmd("stats '" + (tmp / "run/tracks.csv").string() + "' -q -o '" + (tmp / "noexit").string() + "'"), 0);
  EXPECT_NE(ptv::read_text(tmp / "last.log").find("--exit-px"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp / "noexit"));
}

TEST_F(StatsCommand, SeriesOverRuns) {
  for (const auto& [name, shape, L] : {std::tuple{"a", "circle", 20}, std::tuple{"b", "circle", 40},
                                       std::tuple{"c", "none", 0}}) {
    std::string flags = std::string(" --shape ") + shape + " --exit-width-mm 25";
    if (L > 0) flags += " --obstacle-height-mm " + std::to_string(L);
    ASSERT_EQ(ptv_cmd("stats '" + (tmp / "run/tracks.csv").string() + "' --exit-px 416,860 -q" + flags + " -o '" +
                      (tmp / "runs" / name).string() + "'"),
              0)
        << ptv::read_text(tmp / "last.log");
  }
  ASSERT_EQ(ptv_cmd("series '" + (tmp / "runs/a").string() + "' '" + (tmp / "runs/b").string() + "' '" +
                    (tmp / "runs/c").string() + "' -q -o '" + (tmp / "series").string() + "'"),
            0)
      << ptv::read_text(tmp / "last.log");
  const std::string csv = ptv::read_text(tmp / "series/series.csv");
  EXPECT_NE(csv.find("\na,circle,25,20,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nb,circle,25,40,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nc,none,25,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",psi6_abs,psi6_abs_stderr,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(tmp / "series/psi6_vs_L.gp"));
}

// The window keeps points before velocities: the kept part's analytic values.
// Window bounds fall between frames (0.95, 1.05 s) so that the test does not
// hinge on the rounding of time_s = frame / fps at a bound. Were velocities
// formed first and the samples filtered, the frame at t = 1 s would carry the
// straddling difference (vx = +-1.5, vy = 1 mm/s) and both checks would fail.
TEST_F(StatsCommand, TimeWindowKeepsOnlyItsPart) {
  fs::create_directories(tmp / "kink");
  ptv::io::write_tracks_csv(tmp / "kink" / "tracks.csv", kinked());
  const std::string in = "stats '" + (tmp / "kink/tracks.csv").string() + "' --exit-px 416,860 --fps 10 -q ";
  ASSERT_EQ(ptv_cmd(in + "--t-min-s 0.95 --t-max-s 2.5 -o '" + (tmp / "after").string() + "'"), 0)
      << ptv::read_text(tmp / "last.log");
  auto j = read_json(tmp / "after/stats.json");
  EXPECT_NEAR(j["tgx_mm2_s2"].get<double>(), 9.0, 1e-9);
  EXPECT_NEAR(j["mean_vx_mm_s"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["mean_vy_mm_s"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["tgy_mm2_s2"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(j["n_samples"].get<std::int64_t>(), 9 * 20);  // frames 11..19: the window's end frames have no neighbour
  EXPECT_EQ(j["n_frames"].get<std::int64_t>(), 11);       // phi over frames 10..20
  EXPECT_DOUBLE_EQ(j["time_window_s"]["t_min_s"].get<double>(), 0.95);
  EXPECT_DOUBLE_EQ(j["time_window_s"]["t_max_s"].get<double>(), 2.5);
  EXPECT_EQ(j["time_window_s"]["frames_kept"].get<std::int64_t>(), 11);
  EXPECT_EQ(j["time_window_s"]["points_total"].get<std::int64_t>(), 21 * 20);

  // Upper bound alone, from a config file: the part at rest.
  ptv::write_text_atomic(tmp / "kink" / "window.toml", "[stats]\nt_max_s = 1.05\n");
  ASSERT_EQ(ptv_cmd(in + "--config '" + (tmp / "kink/window.toml").string() + "' -o '" + (tmp / "before").string() +
                    "'"),
            0)
      << ptv::read_text(tmp / "last.log");
  j = read_json(tmp / "before/stats.json");
  EXPECT_NEAR(j["tgx_mm2_s2"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["mean_vy_mm_s"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(j["n_samples"].get<std::int64_t>(), 9 * 20);  // frames 1..9
  EXPECT_TRUE(j["time_window_s"]["t_min_s"].is_null());

  // A flag overrides the config's bound; no window: every point, t_min/t_max null.
  ASSERT_EQ(ptv_cmd(in + "--config '" + (tmp / "kink/window.toml").string() + "' --t-max-s 2.5 --t-min-s 0.95 -o '" +
                    (tmp / "override").string() + "'"),
            0)
      << ptv::read_text(tmp / "last.log");
  EXPECT_NEAR(read_json(tmp / "override/stats.json")["tgx_mm2_s2"].get<double>(), 9.0, 1e-9);
  ASSERT_EQ(ptv_cmd(in + "-o '" + (tmp / "all").string() + "'"), 0) << ptv::read_text(tmp / "last.log");
  j = read_json(tmp / "all/stats.json");
  EXPECT_EQ(j["n_samples"].get<std::int64_t>(), 19 * 20);
  EXPECT_TRUE(j["time_window_s"]["t_max_s"].is_null());
}

TEST_F(StatsCommand, BadTimeWindowIsRefusedByName) {
  const std::string in = "stats '" + (tmp / "run/tracks.csv").string() + "' --exit-px 416,860 -q ";
  EXPECT_NE(ptv_cmd(in + "--t-min-s 0.05 --t-max-s 0.01 -o '" + (tmp / "reversed").string() + "'"), 0);
  EXPECT_NE(ptv::read_text(tmp / "last.log").find("--t-min-s"), std::string::npos) << ptv::read_text(tmp / "last.log");
  EXPECT_FALSE(fs::exists(tmp / "reversed"));
  // The table covers 0 ... 0.118 s: a window after it keeps nothing.
  EXPECT_NE(ptv_cmd(in + "--t-min-s 5 -o '" + (tmp / "empty").string() + "'"), 0);
  EXPECT_NE(ptv::read_text(tmp / "last.log").find("no trajectory point"), std::string::npos)
      << ptv::read_text(tmp / "last.log");
  EXPECT_FALSE(fs::exists(tmp / "empty"));
  ptv::write_text_atomic(tmp / "bad.toml", "[stats]\nt_min_s = 1.0\nt_max_s = 1.0\n");
  EXPECT_NE(ptv_cmd(in + "--config '" + (tmp / "bad.toml").string() + "' -o '" + (tmp / "cfg").string() + "'"), 0);
  EXPECT_NE(ptv::read_text(tmp / "last.log").find("stats.t_min_s"), std::string::npos)
      << ptv::read_text(tmp / "last.log");
}
