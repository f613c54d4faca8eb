// The learned radial appearance fitted on its edge band (fit_edge_band, white-box:
// libptv/imaging/src/model.hpp) on images made from a known appearance, so
// the true centres and gains are exact: isolated and touching particles,
// started off by a coherent shift plus scatter, one thread and two.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../../libptv/imaging/src/model.hpp"
#include "ptv/core/thread_pool.hpp"

using namespace ptv::imaging::detail;

namespace {

// A dark disk of radius 12 px on a bright background, its edge an erf of
// width sigma (the back-lit profile), support 15 px.
Appearance disk_appearance(double sigma = 1.0) {
  Appearance a;
  a.h = 0.25;
  a.n_knots = static_cast<int>(15.0 / a.h) + 1;
  a.coef.resize(static_cast<std::size_t>(a.n_knots));
  for (int i = 0; i < a.n_knots; ++i) {
    const double rho = i * a.h;
    a.coef[static_cast<std::size_t>(i)] = -0.5 * std::erfc((rho - 12.0) / (std::sqrt(2.0) * sigma));
  }
  a.coef.back() = 0.0;
  a.background = 0.9;
  a.contrast = 1.0;
  a.radius_px = 12.0;
  a.edge_width_px = 2.56 * sigma;
  return a;
}

// Touching particles on a triangular lattice (spacing 24.2 px) filling w x h.
std::vector<ModelParticle> crystal(int w, int h) {
  std::vector<ModelParticle> ps;
  const double d = 24.2;
  int row = 0;
  for (double y = 20; y < h - 20; y += d * std::sqrt(3.0) / 2, ++row)
    for (double x = 20 + (row % 2) * d / 2; x < w - 20; x += d) ps.push_back({x + 0.137 * row, y, 1.0});
  return ps;
}

std::vector<ModelParticle> started_off(const std::vector<ModelParticle>& truth, double dx, double dy, double scatter,
                                       unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scatter, scatter);
  std::vector<ModelParticle> out = truth;
  for (auto& p : out) {
    p.x += dx + u(rng);
    p.y += dy + u(rng);
  }
  return out;
}

double rms_error(const std::vector<ModelParticle>& a, const std::vector<ModelParticle>& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += std::pow(a[k].x - b[k].x, 2) + std::pow(a[k].y - b[k].y, 2);
  return std::sqrt(s / static_cast<double>(a.size()));
}

double max_error(const std::vector<ModelParticle>& a, const std::vector<ModelParticle>& b) {
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::hypot(a[k].x - b[k].x, a[k].y - b[k].y));
  return m;
}

// The guided frames' schedule, converged further (exact images: no noise floor).
FitSchedule schedule() {
  FitSchedule f = edge_band_schedule();
  f.converged_px = 0.001;
  return f;
}

}  // namespace

TEST(EdgeBand, WhereTheProfileHasASlope) {
  const Appearance a = disk_appearance();
  const EdgeBand band = edge_band(a);
  // The slope of an erf of sigma 1 px is 5 % of its peak at 2.45 sigma from
  // the edge; the band is widened by 0.5 px (knots every 0.25 px).
  EXPECT_NEAR(band.rho_lo, 12.0 - 2.45 - 0.5, 0.3);
  EXPECT_NEAR(band.rho_hi, 12.0 + 2.45 + 0.5, 0.3);
  EXPECT_TRUE(edge_band(Appearance{}).empty());
}

TEST(FitEdgeBand, AnIsolatedParticleFromOneAndAHalfPixelsOff) {
  const Appearance a = disk_appearance();
  const std::vector<ModelParticle> truth{{40.3, 38.7, 1.1}};
  const cv::Mat image = model_image(cv::Size(80, 80), a, truth);
  std::vector<ModelParticle> ps = started_off(truth, 1.2, -0.9, 0.0, 1);
  ps[0].g = 1.0;
  fit_edge_band(image, a, edge_band(a), ps, schedule());
  std::printf("isolated, started 1.5 px off: error %.2g px, gain %.4f (true 1.1)\n", max_error(ps, truth), ps[0].g);
  EXPECT_LT(max_error(ps, truth), 1e-3);
  EXPECT_NEAR(ps[0].g, 1.1, 1e-3);
  EXPECT_GT(ps[0].quality, 0.999);
}

TEST(FitEdgeBand, TouchingParticlesOfACrystalMovedTogether) {
  const Appearance a = disk_appearance();
  const std::vector<ModelParticle> truth = crystal(300, 280);
  const cv::Mat image = model_image(cv::Size(300, 280), a, truth);
  std::vector<ModelParticle> ps = started_off(truth, 1.5, -1.0, 0.5, 2);
  fit_edge_band(image, a, edge_band(a), ps, schedule());
  std::printf("%zu touching particles started 1.5 px off: rms error %.2g px, max %.2g px\n", ps.size(),
              rms_error(ps, truth), max_error(ps, truth));
  // Exact images: what is left is the sweeps' convergence (at most 10; the
  // slowest particles sit at the border, where part of their band is cut).
  EXPECT_LT(rms_error(ps, truth), 1e-3);
  EXPECT_LT(max_error(ps, truth), 5e-3);
}

TEST(FitEdgeBand, TwoThreadsGiveTheOneThreadAnswer) {
  const Appearance a = disk_appearance();
  const std::vector<ModelParticle> truth = crystal(400, 300);
  const cv::Mat image = model_image(cv::Size(400, 300), a, truth);
  std::vector<ModelParticle> one = started_off(truth, 0.7, 0.4, 0.3, 3), two = one;
  // (blocks of 64 particles: this crystal has 2.5 of them.)
  fit_edge_band(image, a, edge_band(a), one, schedule());
  ptv::ThreadPool pool(2, "test");
  fit_edge_band(image, a, edge_band(a), two, schedule(), &pool);
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].x, two[k].x);
    EXPECT_EQ(one[k].y, two[k].y);
  }
}
