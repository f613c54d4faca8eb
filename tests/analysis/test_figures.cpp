// Figures of the statistics: scripts that re-make their figure from their own
// folder, text shown as written, error bars, the quiver's scale arrow, the
// DEM's walls and obstacle. The scripts are checked as text (always written);
// the PNGs where gnuplot is installed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "helpers.hpp"
#include "ptv/analysis/figures.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;
using namespace ptv::analysis;
using ptv::CellOutline;
using ptv::cell_outline_from_json;

namespace {

fs::path scratch() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(PTV_TEST_TMP) / "analysis_figures" / info->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool have_gnuplot() { return std::system("gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1") == 0; }

// 40 disks falling at 250 mm/s (vy) with vx = +-20 mm/s, in region A, 500 fps.
ptv::Trajectories falling() {
  return ptv::test::make_tracks(40, 30, 0.002, [](int i, double t) {
    return std::pair{-20.0 + i % 8 * 5.0 + (i % 2 ? 20.0 : -20.0) * t, -28.0 + (i / 8) * 5.0 + 250.0 * t};
  });
}

}  // namespace

TEST(Figures, PdfTitlesAreLiteralTicksArePowersOfTenAndBarsAreDrawn) {
  const auto dir = scratch();
  const auto t = falling();
  const auto s = region_stats(t, stats_params(ptv::Config(), t.info));
  ASSERT_EQ(s.pdf_vx.density_stderr.size(), s.pdf_vx.density.size());
  write_pdf_figures(dir, s, "sim_stats run");
  const std::string gp = ptv::read_text(dir / "pdf_vx.gp");
  EXPECT_NE(gp.find("sim\\_stats run - V_x in region A"), std::string::npos) << gp;  // not a subscript
  EXPECT_NE(gp.find("set format y '10^{%L}'"), std::string::npos);
  EXPECT_NE(gp.find("with yerrorbars"), std::string::npos);
  // The data file's fourth column is the standard error, as stats.json has it.
  EXPECT_NE(ptv::read_text(dir / "pdf_vx.dat").find("density standard error"), std::string::npos);
}

TEST(Figures, QuiverHasAScaleArrowOfARoundSpeed) {
  const auto dir = scratch();
  const auto t = falling();
  const auto p = stats_params(ptv::Config(), t.info);
  // Fastest cell mean speed: hypot(20, 250) = 250.8 mm/s at most -> a 200 mm/s scale arrow.
  write_field_figures(dir, velocity_field(t, p), p.region_mm, "run");
  const std::string gp = ptv::read_text(dir / "field_quiver.gp");
  EXPECT_NE(gp.find("set label 2 '200 mm/s'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set arrow 2 from first"), std::string::npos) << gp;
}

TEST(Figures, DemOutlineIsDrawn) {
  const auto dir = scratch();
  const auto t = falling();
  const auto p = stats_params(ptv::Config(), t.info);
  CellOutline c;
  c.walls_x_mm = std::array<double, 2>{-40.0, 40.0};
  c.exit_width_mm = 19.05;
  c.obstacle_circles_mm = {{0.0, -45.0, 3.175}, {6.35, -45.0, 3.175}};
  // Round trip through the JSON that trajectories.h5 stores.
  const CellOutline back = cell_outline_from_json(to_json(c), "test");
  ASSERT_EQ(back.obstacle_circles_mm.size(), 2u);
  EXPECT_DOUBLE_EQ(*back.exit_width_mm, 19.05);
  write_field_figures(dir, velocity_field(t, p), p.region_mm, "dem", std::nullopt, back);
  for (const char* name : {"field_quiver.gp", "field_speed.gp", "field_phi.gp"}) {
    const std::string gp = ptv::read_text(dir / name);
    EXPECT_NE(gp.find("from first -40, graph 0 to first -40, graph 1"), std::string::npos) << name;  // left wall
    EXPECT_NE(gp.find("to first -9.525, first 0"), std::string::npos) << name;  // floor up to the exit
    EXPECT_NE(gp.find("circle at first 6.35,-45 size first 3.175"), std::string::npos) << name;
  }
  EXPECT_THROW(cell_outline_from_json(nlohmann::json{{"walls_x_mm", {1.0}}}, "x"), ptv::InputError);
}

// The background frame is copied beside the figure: the folder can be moved
// and `gnuplot field_quiver.gp` run there still draws it.
TEST(Figures, ScriptsRemakeTheirFigureFromTheirOwnFolder) {
  const auto dir = scratch();
  const auto t = falling();
  const auto p = stats_params(ptv::Config(), t.info);
  const fs::path elsewhere = dir / "staging";
  fs::create_directories(elsewhere);
  // The frame: any PNG (made by gnuplot when it is there; the copy does not look inside).
  const bool gnuplot = have_gnuplot();
  if (gnuplot)
    ASSERT_EQ(std::system(("cd '" + elsewhere.string() +
                           "' && gnuplot -e \"set terminal pngcairo size 60,60; set output 'frame.png'; plot x\"")
                              .c_str()),
              0);
  else
    ptv::write_text_atomic(elsewhere / "frame.png", "not read without gnuplot");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  write_field_figures(out, velocity_field(t, p), p.region_mm, "run",
                      BackgroundImage{elsewhere / "frame.png", -30.0, -30.0, 0.26});
  fs::remove_all(elsewhere);  // as OutputDir removes its staging folder
  const std::string gp = ptv::read_text(out / "field_quiver.gp");
  EXPECT_NE(gp.find("'field_quiver_background.png' binary"), std::string::npos) << gp;
  EXPECT_EQ(gp.find(elsewhere.string()), std::string::npos) << gp;
  EXPECT_TRUE(fs::exists(out / "field_quiver_background.png"));
  if (!gnuplot) GTEST_SKIP() << "gnuplot not installed: the script was checked as text only";
  const fs::path moved = dir / "moved";
  fs::rename(out, moved);
  fs::remove(moved / "field_quiver.png");
  ASSERT_EQ(std::system(("cd '" + moved.string() + "' && gnuplot field_quiver.gp 2>/dev/null").c_str()), 0);
  EXPECT_GT(fs::file_size(moved / "field_quiver.png"), 1000u);
}
