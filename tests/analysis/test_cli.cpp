// `ptv stats` and `ptv series` end to end on a small tracks.csv written here:
// the command's numbers must equal the library's on the same calibrated table,
// empty results must be JSON null, and outputs must be complete.
#include <gtest/gtest.h>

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
  EXPECT_TRUE(fs::exists(tmp / "out/stats.h5"));
  // Figures need gnuplot (a side output); their scripts and data are always written.
  const bool gnuplot = std::system("gnuplot --version >/dev/null 2>&1") == 0;
  for (const char* f : {"pdf_vx", "pdf_vy", "field_quiver", "field_speed", "field_tgx", "field_phi"}) {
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
}
