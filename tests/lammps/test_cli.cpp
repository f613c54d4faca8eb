// `ptv import-lammps` end to end: a dump written here (grains falling at a
// known constant speed through region A) -> trajectories.h5 read back by io
// with positions/times as computed by hand, then `ptv stats` on it unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "ptv/core/output_dir.hpp"
#include "ptv/io/h5md.hpp"

namespace fs = std::filesystem;

namespace {

fs::path tmp;

int ptv_cmd(const std::string& args) {
  const std::string cmd = std::string("'") + PTV_BIN + "' " + args + " >'" + (tmp / "last.log").string() + "' 2>&1";
  return std::system(cmd.c_str());
}

// 30 grains (ids 100..129) 1.2 d apart in x, falling at 0.5 sqrt(gd) (LAMMPS
// vy = -0.5) from y = 4 d, 40 frames of 197 steps at dt = 4e-4.
void write_dump(const fs::path& p) {
  std::ofstream out(p);
  for (int f = 0; f < 40; ++f) {
    const long step = 197L * f;
    const double t = step * 4e-4;  // sqrt(d/g)
    out << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n30\nITEM: BOX BOUNDS ff ff pp\n-17 17\n-4 76\n"
        << "-0.5 0.5\nITEM: ATOMS id x y vx vy radius\n";
    for (int i = 0; i < 30; ++i) {
      char row[160];
      std::snprintf(row, sizeof row, "%d %.10g %.10g 0 -0.5 0.5\n", 100 + i, -17.4 + 1.2 * i, 4.0 - 0.5 * t);
      out << row;
    }
  }
}

}  // namespace

TEST(ImportLammps, WritesTrajectoriesThatStatsReads) {
  tmp = fs::path(PTV_TEST_TMP) / "lammps_cli";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  write_dump(tmp / "dump.lammpstrj");
  const std::string out = (tmp / "imported").string();
  ASSERT_EQ(ptv_cmd("import-lammps '" + (tmp / "dump.lammpstrj").string() + "' --dt-lj 4e-4 --exit-width-mm 25 -o '" +
                    out + "'"), 0) << ptv::read_text(tmp / "last.log");
  // An existing folder is refused without --overwrite, accepted with it.
  EXPECT_NE(ptv_cmd("import-lammps '" + (tmp / "dump.lammpstrj").string() + "' --dt-lj 4e-4 -o '" + out + "'"), 0);
  ASSERT_EQ(ptv_cmd("import-lammps '" + (tmp / "dump.lammpstrj").string() + "' --dt-lj 4e-4 --exit-width-mm 25 -o '" +
                    out + "' --overwrite"), 0) << ptv::read_text(tmp / "last.log");

  const auto h = ptv::io::read_trajectories_h5(fs::path(out) / "trajectories.h5");
  const auto& t = h.trajectories;
  ASSERT_EQ(t.points.size(), 40u * 30u);
  EXPECT_EQ(t.info.source_kind, "lammps");
  ASSERT_TRUE(t.info.exit_width_mm);
  EXPECT_DOUBLE_EQ(*t.info.exit_width_mm, 25.0);
  // Hand values: frame 10 = step 1970, t = 0.788 sqrt(d/g) = 0.788 * 0.025446410262 s;
  // grain 105 at x = -17.4 + 6 = -11.4 d = -72.39 mm, y = 4 - 0.394 = 3.606 d -> -22.8981 mm.
  const auto& p = t.points[10 * 30 + 5];
  EXPECT_EQ(p.id, 105);
  EXPECT_EQ(p.frame, 10);
  EXPECT_NEAR(p.time_s, 0.788 * 0.025446410262372657, 1e-12);
  EXPECT_NEAR(p.x_mm, -72.39, 1e-8);
  EXPECT_NEAR(p.y_mm, -22.8981, 1e-8);
  EXPECT_NEAR(p.r_mm, 3.175, 1e-12);
  EXPECT_NEAR(t.frame_interval_s, 197 * 4e-4 * 0.025446410262372657, 1e-12);
  EXPECT_TRUE(fs::exists(fs::path(out) / "run.json"));

  // ptv stats on the imported file: Vy from positions = 0.5 sqrt(gd) = 124.772 mm/s downward.
  ASSERT_EQ(ptv_cmd("stats '" + out + "/trajectories.h5' -q -o '" + (tmp / "stats").string() + "'"), 0)
      << ptv::read_text(tmp / "last.log");
  const auto s = nlohmann::json::parse(ptv::read_text(tmp / "stats" / "stats.json"));
  ASSERT_TRUE(s.contains("mean_vy_mm_s") && s["mean_vy_mm_s"].is_number()) << s.dump().substr(0, 400);
  // Six grains (|x| <= 3 d) are in region A in every frame; they fall rigidly:
  // Vy = 0.5 * sqrt(9.80665 * 6.35e-3) m/s = 124.772 mm/s, Vx = 0, Tgx = 0.
  EXPECT_NEAR(s["mean_vy_mm_s"].get<double>(), 0.5 * 249.5440391994968, 1e-3);
  EXPECT_NEAR(s["mean_vx_mm_s"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(s["tgx_mm2_s2"].get<double>(), 0.0, 1e-6);
  EXPECT_EQ(s["run"]["source_kind"], "lammps");
}
