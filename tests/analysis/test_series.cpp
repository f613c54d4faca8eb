// Series over runs: reading stats.json objects, the table, the no-obstacle level.
#include <gtest/gtest.h>

#include "ptv/analysis/run_series.hpp"
#include "ptv/core/error.hpp"

using namespace ptv::analysis;

namespace {
nlohmann::json stats(const std::string& shape, std::optional<double> L, double phi, std::optional<double> tgx) {
  ptv::RunInfo r;
  r.obstacle_shape = shape;
  r.exit_width_mm = 25.0;
  r.obstacle_height_mm = L;
  nlohmann::json j{{"phi", phi}, {"phi_stderr", 0.01}, {"tgx_mm2_s2", tgx ? nlohmann::json(*tgx) : nlohmann::json()},
                   {"tgx_stderr_mm2_s2", 10.0}, {"n_samples", 100}, {"n_frames", 50}, {"run", ptv::to_json(r)}};
  return j;
}
}  // namespace

TEST(Series, TableAndNoObstacleLevel) {
  std::vector<SeriesRun> runs{series_run_from_json(stats("triangle", 40.0, 0.6, 900.0), "b", "b/stats.json"),
                              series_run_from_json(stats("triangle", 20.0, 0.5, std::nullopt), "a", "a/stats.json"),
                              series_run_from_json(stats("none", std::nullopt, 0.8, 300.0), "n1", "n1/stats.json"),
                              series_run_from_json(stats("none", std::nullopt, 0.7, 500.0), "n2", "n2/stats.json")};
  EXPECT_TRUE(runs[2].no_obstacle());
  EXPECT_NEAR(*no_obstacle_level(runs, false), 0.75, 1e-15);
  EXPECT_NEAR(*no_obstacle_level(runs, true), 400.0, 1e-12);
  const auto csv = series_csv(runs);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "name,shape,W_mm,L_mm,phi,phi_stderr,tgx_mm2_s2,tgx_stderr_mm2_s2,tgy_mm2_s2,tgy_stderr_mm2_s2,"
            "psi6_abs,psi6_abs_stderr,mean_vx_mm_s,mean_vy_mm_s,n_samples,n_frames");
  // Sorted by shape then L; an absent Tgx is an empty cell, not NaN.
  EXPECT_NE(csv.find("\na,triangle,25,20,0.5,0.01,,10,,,,,,,100,50\nb,triangle,25,40,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("NaN"), std::string::npos);
}

TEST(Series, BadStatsJsonIsAnError) {
  EXPECT_THROW(series_run_from_json(nlohmann::json{{"phi", 0.5}}, "x", "x/stats.json"), ptv::InputError);
  auto j = stats("circle", 30.0, 0.6, 100.0);
  j["phi"] = "high";
  EXPECT_THROW(series_run_from_json(j, "x", "x/stats.json"), ptv::InputError);
}
