#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "ptv/compare/compare.hpp"
#include "ptv/compare/figures.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

using namespace ptv;

namespace {
nlohmann::json stats(double phi, double se_phi, double tgx, double se_tgx, std::vector<double> density) {
  nlohmann::json j;
  j["phi"] = phi;
  j["phi_stderr"] = se_phi;
  j["tgx_mm2_s2"] = tgx;
  j["tgx_stderr_mm2_s2"] = se_tgx;
  j["tgy_mm2_s2"] = nullptr;  // undefined on this run
  j["n_samples"] = 100;
  std::vector<double> edges;
  for (std::size_t i = 0; i <= density.size(); ++i) edges.push_back(-10.0 + 10.0 * static_cast<double>(i));
  j["pdf_vx"] = {{"edges_mm_s", edges}, {"density", density}};
  return j;
}
}  // namespace

TEST(Compare, DifferencesInUnitsAndCombinedSigma) {
  // phi 0.80 +- 0.03 vs 0.84 +- 0.04: diff 0.04, z = 0.04 / 0.05 = 0.8.
  std::vector<compare::Run> runs = {{"footage", stats(0.80, 0.03, 100, 3, {0.05, 0.05}), "a"},
                                    {"dem", stats(0.84, 0.04, 112, 4, {0.05, 0.05}), "b"}};
  auto c = compare::compare_runs(runs);
  const auto& phi = c.quantities[0];
  ASSERT_EQ(phi.name, "phi");
  EXPECT_NEAR(*phi.diff[0], 0.04, 1e-12);
  EXPECT_NEAR(*phi.z[0], 0.8, 1e-12);
  const auto& tgx = c.quantities[1];
  EXPECT_NEAR(*tgx.z[0], 12.0 / 5.0, 1e-12);
  EXPECT_FALSE(c.quantities[2].value[0].has_value());  // Tgy null stays undefined, not NaN
  EXPECT_FALSE(c.quantities[2].diff[0].has_value());
  EXPECT_TRUE(to_json(c)["quantities"]["Tgy"]["diff_vs_reference"][0].is_null());
  // Identical PDFs: Kolmogorov distance 0.
  EXPECT_NEAR(*c.pdfs[0].ks[0], 0.0, 1e-12);
}

TEST(Compare, KolmogorovDistanceOfShiftedUniforms) {
  // U(-10, 0) vs U(0, 10) on bins of 10 mm/s: the CDFs differ by 1 at v = 0.
  std::vector<compare::Run> runs = {{"a", stats(0.8, 0.01, 1, 0.1, {0.1, 0.0}), "a"},
                                    {"b", stats(0.8, 0.01, 1, 0.1, {0.0, 0.1}), "b"}};
  auto c = compare::compare_runs(runs);
  EXPECT_NEAR(*c.pdfs[0].ks[0], 1.0, 1e-12);
  // Half-overlapping: U(-10, 10) vs U(0, 10): max |F_a - F_b| = 0.5 at v = 0.
  runs[0].stats = stats(0.8, 0.01, 1, 0.1, {0.05, 0.05});
  c = compare::compare_runs(runs);
  EXPECT_NEAR(*c.pdfs[0].ks[0], 0.5, 1e-12);
}

TEST(Compare, NeedsTwoRunsAndStatsFiles) {
  EXPECT_THROW(compare::compare_runs({{"a", stats(0.8, 0.01, 1, 0.1, {0.1}), "a"}}), ConfigError);
  EXPECT_THROW(compare::load_run("/nonexistent/stats.json", "x"), InputError);
}

TEST(Compare, UnitsAreThoseOfTheObservablesTable) {
  std::vector<compare::Run> runs = {{"a", stats(0.8, 0.01, 1, 0.1, {0.1}), "a"}, {"b", stats(0.8, 0.01, 1, 0.1, {0.1}), "b"}};
  const auto c = compare::compare_runs(runs);
  EXPECT_EQ(c.quantities[1].name, "Tgx");
  EXPECT_EQ(c.quantities[1].unit, "mm+2 s-2");  // as in stats.h5 (H5MD notation), not "mm^2/s^2"
  EXPECT_NE(compare::table(c).find("mm+2 s-2"), std::string::npos);
  // A value that is neither a number nor null is an error naming the file and key.
  runs[1].stats["tgx_mm2_s2"] = "warm";
  try {
    compare::compare_runs(runs);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tgx_mm2_s2"), std::string::npos) << e.what();
  }
}

TEST(Compare, FiguresShowLabelsAsWrittenWithErrorBars) {
  const auto dir = std::filesystem::path(PTV_TEST_TMP) / "compare_figures";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto a = stats(0.8, 0.01, 1, 0.1, {0.06, 0.04});
  a["pdf_vx"]["density_stderr"] = {0.01, 0.005};
  std::vector<compare::Run> runs = {{"sim_stats", a, "a"}, {"too_short", stats(0.8, 0.01, 1, 0.1, {0.05, 0.05}), "b"}};
  compare::write_figures(dir, runs);
  const std::string gp = ptv::read_text(dir / "pdf_vx_compare.gp");
  EXPECT_NE(gp.find("title 'sim\\_stats'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("title 'too\\_short'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set format y '10^{%L}'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("with yerrorbars"), std::string::npos) << gp;
  // The standard errors reach the data file (NaN where a run has none).
  EXPECT_NE(ptv::read_text(dir / "pdf_vx_compare_0.dat").find(" 0.01\n"), std::string::npos);
  EXPECT_NE(ptv::read_text(dir / "pdf_vx_compare_1.dat").find(" NaN\n"), std::string::npos);
}
