#include "ptv/imaging/scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ptv/core/order_stats.hpp"
#include "ptv/core/units.hpp"

namespace ptv::imaging {

namespace {

/// Detections this confident make the scan.
constexpr double kScanMinQuality = 0.5;
/// Radius spread (relative) at which the consistency factor is 1/2.
constexpr double kSpreadScale = 0.15;
/// The guess is kept without scanning other bands when its disks cover at
/// least this share of the frame with at most this spread of radii.
constexpr double kTiledCoverage = 0.25, kTiledSpread = 0.1;

double round_to(double v, double step) { return std::round(v / step) * step; }

RadiusBand scan_band(const cv::Mat& image, std::int64_t frame, DetectParams p, const calib::Masks* masks, double lo,
                     double hi, bool guess) {
  RadiusBand b;
  b.r_min_px = lo;
  b.r_max_px = hi;
  b.guess = guess;
  p.r_min_px = lo;
  p.r_max_px = hi;
  p.refinement = Refinement::Outline;
  double area = 0;
  for (const auto& d : detect(image, frame, p, masks).detections) {
    if (d.quality < kScanMinQuality) continue;
    b.radii.push_back(d.r);
    area += units::pi * d.r * d.r;
  }
  b.confident = b.radii.size();
  if (b.confident == 0) return b;
  b.median_radius_px = median(b.radii);
  b.coverage = std::min(1.0, area / (static_cast<double>(image.cols) * image.rows));
  b.spread = b.median_radius_px > 0
                 ? (quantile(b.radii, 0.84) - quantile(b.radii, 0.16)) / (2 * b.median_radius_px)
                 : 0;
  const double consistency = 1 / (1 + (b.spread / kSpreadScale) * (b.spread / kSpreadScale));
  b.score = static_cast<double>(b.confident) * b.coverage * consistency;
  return b;
}

}  // namespace

std::array<double, 2> radius_range_of(const std::vector<double>& radii) {
  if (radii.empty()) return {0, 0};
  const double m = median(radii);
  return {round_to(std::min(quantile(radii, 0.05) / 1.1, m * 0.87), 0.25),
          round_to(std::max(quantile(radii, 0.95) * 1.1, m * 1.15), 0.25)};
}

RadiusScan scan_radius(const cv::Mat& image, std::int64_t frame, const DetectParams& base, const calib::Masks* masks,
                       bool with_guess, double keep_guess_share) {
  RadiusScan s;
  char line[400];
  if (with_guess) {
    s.bands.push_back(scan_band(image, frame, base, masks, base.r_min_px, base.r_max_px, true));
    // A guess whose disks tile the frame at one size needs no other band.
    const RadiusBand& g = s.bands.front();
    if (g.confident >= 3 && g.median_radius_px >= g.r_min_px && g.median_radius_px <= g.r_max_px &&
        g.coverage >= kTiledCoverage && g.spread <= kTiledSpread) {
      s.enough = s.kept_guess = true;
      s.r_min_px = g.r_min_px;
      s.r_max_px = g.r_max_px;
      std::snprintf(line, sizeof line,
                    "kept the given radius range %.4g..%.4g px: %zu confident disks of median radius %.3g px cover "
                    "%.2f of the frame at one size (spread %.2f)",
                    g.r_min_px, g.r_max_px, g.confident, g.median_radius_px, g.coverage, g.spread);
      s.reason = line;
      return s;
    }
  }
  const double r_cap = std::min(image.cols, image.rows) / 6.0;
  for (double lo = 4; lo * 1.5 < r_cap; lo *= 2)
    s.bands.push_back(scan_band(image, frame, base, masks, lo, std::min(lo * 2.25, r_cap), false));
  std::size_t best = 0;
  for (std::size_t k = 1; k < s.bands.size(); ++k)
    if (s.bands[k].score > s.bands[best].score) best = k;
  if (s.bands.empty() || s.bands[best].confident < 3) {
    s.r_min_px = with_guess ? base.r_min_px : 0;
    s.r_max_px = with_guess ? base.r_max_px : 0;
    s.kept_guess = with_guess;
    std::snprintf(line, sizeof line, "fewer than 3 confident disks at any radius from 4 to %.0f px in frame %lld%s",
                  r_cap, static_cast<long long>(frame), with_guess ? ": the given range stands" : "");
    s.reason = line;
    return s;
  }
  s.enough = true;
  if (with_guess) {
    const RadiusBand& g = s.bands.front();
    const bool inside = g.median_radius_px >= g.r_min_px && g.median_radius_px <= g.r_max_px;
    if (g.confident >= 3 && inside && g.score >= keep_guess_share * s.bands[best].score) {
      s.chosen = 0;
      s.kept_guess = true;
      s.r_min_px = g.r_min_px;
      s.r_max_px = g.r_max_px;
      std::snprintf(line, sizeof line,
                    "kept the given radius range %.4g..%.4g px: %zu confident disks of median radius %.3g px, score "
                    "%.3g (the best band's %.3g)",
                    g.r_min_px, g.r_max_px, g.confident, g.median_radius_px, g.score, s.bands[best].score);
      s.reason = line;
      return s;
    }
  }
  s.chosen = best;
  const RadiusBand& b = s.bands[best];
  const auto range = radius_range_of(b.radii);
  s.r_min_px = range[0];
  s.r_max_px = range[1];
  std::snprintf(line, sizeof line,
                "radius range %.4g..%.4g px from the band %.4g..%.4g px: %zu confident disks of median radius %.3g px, "
                "coverage %.2f, spread %.2f, score %.3g",
                s.r_min_px, s.r_max_px, b.r_min_px, b.r_max_px, b.confident, b.median_radius_px, b.coverage, b.spread,
                b.score);
  s.reason = line;
  if (with_guess) {
    const RadiusBand& g = s.bands.front();
    std::snprintf(line, sizeof line,
                  "; the given range %.4g..%.4g px scored %.3g (%zu confident disks of median radius %.3g px)",
                  g.r_min_px, g.r_max_px, g.score, g.confident, g.median_radius_px);
    s.reason += line;
  }
  return s;
}

nlohmann::json to_json(const RadiusScan& s) {
  nlohmann::json bands = nlohmann::json::array();
  for (const auto& b : s.bands)
    bands.push_back({{"r_min_px", b.r_min_px},
                     {"r_max_px", b.r_max_px},
                     {"given", b.guess},
                     {"confident_detections", b.confident},
                     {"median_radius_px", b.median_radius_px},
                     {"coverage", b.coverage},
                     {"spread", b.spread},
                     {"score", b.score}});
  return {{"bands", bands},
          {"chosen", s.chosen},
          {"enough_disks", s.enough},
          {"radius_px", {s.r_min_px, s.r_max_px}},
          {"kept_given", s.kept_guess},
          {"reason", s.reason},
          {"rule",
           "score = n x coverage / (1 + (spread / 0.15)^2) over the confident (quality >= 0.5) outline detections of "
           "each band (n: their count; coverage: their disks' area over the frame's; spread: (p84 - p16) / (2 median) "
           "of their radii); the given range is kept at once when its disks' median radius lies inside it, they "
           "cover >= 0.25 of the frame and their spread is <= 0.1, else when they score at least half the best "
           "band; else the best band's range [min(p05 / 1.1, 0.87 median), max(p95 x 1.1, 1.15 "
           "median)]"}};
}

}  // namespace ptv::imaging
