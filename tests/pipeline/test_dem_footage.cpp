// DEM -> rendered footage -> PTV -> statistics (label validation, ~5 min on a
// busy machine): docs/validation.md's commands as a test. A short discharge
// of sample_data/scenes/silo_W25_none.toml (2.4 s instead of up to 40 s: the
// same seed gives the same first 2.4 s), frames 1000-1149 rendered as
// 832 x 880 footage with noise 0.01 and blur 0.5 px, the floor 100 px above
// the image bottom; `ptv analyze` on the pixels, `ptv stats` on the rendered
// truth (the DEM's own positions at those frames), `ptv compare` between them.
//
// Targets (the issue's): phi in region A within 0.01, Tgx within 5 %.
// Guards (measured 2026-12-22, 150 frames, 5265 truth samples in region A:
// phi 0.76853 both (difference 6e-7; each +- 0.0053), Tgx 10164 vs 10181
// mm^2/s^2 (-0.17 %; each +- 700), PDF Kolmogorov distances 0.0009):
// |phi difference| <= 0.0005 (a tenth of phi's standard error; 1.5x the
// measured value would be below what the statistic resolves), |Tgx| 1.5x,
// Kolmogorov distances 1.5x (no target).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "ptv/core/output_dir.hpp"
#include "../common/ptv_cli.hpp"
#include "../common/tiers.hpp"

namespace ptv::test {
namespace {

const std::string kExit = "--exit-px 415.5,780";

/// `ptv ARGS` in `dir`; a failure (with its output) when it does not exit 0.
bool ptv_ok(const std::filesystem::path& dir, const std::string& args) {
  const auto r = run_ptv(dir, args);
  EXPECT_EQ(r.status, 0) << "ptv " << args << "\n" << r.output;
  return r.status == 0;
}

TEST(DemFootage, PtvOfTheRenderedDischargeReproducesTheDemStatistics) {
  const auto dir = fresh_folder("dem_footage", "W25_none");
  const std::string scene = std::string(PTV_SOURCE_DIR) + "/sample_data/scenes/silo_W25_none.toml";
  ASSERT_TRUE(ptv_ok(dir, "simulate -q " + q(scene) + " --max-time-s 2.4 -o sim"));
  const auto summary = nlohmann::json::parse(read_text(dir / "sim/summary.json"));
  const std::string fps = std::to_string(summary.at("effective_fps").get<double>());  // 501.25 fps
  ASSERT_TRUE(ptv_ok(dir, "render -q sim/trajectories.h5 --frames 1000:1149 " + kExit +
                              " --noise 0.01 --blur-px 0.5 -o render"));
  ASSERT_TRUE(ptv_ok(dir, "analyze -q render/frames " + kExit + " --fps " + fps + " -o ptv"));
  ASSERT_TRUE(ptv_ok(dir, "stats -q render/truth.csv " + kExit + " --fps " + fps + " -o truth"));
  ASSERT_TRUE(ptv_ok(dir, "compare -q truth ptv/stats --label dem --label ptv -o compare"));

  const auto truth = nlohmann::json::parse(read_text(dir / "truth/stats.json"));
  const auto ptv = nlohmann::json::parse(read_text(dir / "ptv/stats/stats.json"));
  const auto cmp = nlohmann::json::parse(read_text(dir / "compare/compare.json"));
  const double phi_t = truth.at("phi"), phi_p = ptv.at("phi");
  const double tgx_t = truth.at("tgx_mm2_s2"), tgx_p = ptv.at("tgx_mm2_s2");
  const double ks_vx = cmp.at("pdf_kolmogorov_distance_vs_reference").at("vx").at(0);
  const double ks_vy = cmp.at("pdf_kolmogorov_distance_vs_reference").at("vy").at(0);
  std::printf("[dem footage] %d frames, %d truth samples: phi %.5f (PTV) vs %.5f (DEM) +- %.4f, Tgx %.0f vs %.0f "
              "mm^2/s^2 (%+.2f%%) +- %.0f, KS vx %.4f vy %.4f\n",
              truth.at("n_frames").get<int>(), truth.at("n_samples").get<int>(), phi_p, phi_t,
              truth.at("phi_stderr").get<double>(), tgx_p, tgx_t, 100 * (tgx_p / tgx_t - 1),
              truth.at("tgx_stderr_mm2_s2").get<double>(), ks_vx, ks_vy);
  EXPECT_EQ(truth.at("n_frames"), 150);
  expect_tiers("|phi_ptv - phi_dem|", std::abs(phi_p - phi_t), Better::Lower, {0.01}, 0.0005);
  expect_tiers("|Tgx_ptv / Tgx_dem - 1|", std::abs(tgx_p / tgx_t - 1), Better::Lower, {0.05}, 0.0025);
  EXPECT_LE(ks_vx, 0.0014) << "PDF vx Kolmogorov distance (regression guard)";
  EXPECT_LE(ks_vy, 0.0014) << "PDF vy Kolmogorov distance (regression guard)";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ptv::test
