#pragma once
// Which disk radius a frame shows, from the frame alone: the outline
// detection is run over bands of radius and the band where many disks of one
// size tile the frame wins (docs/imaging.md "Choosing the scale").
//
//   score(band) = n x coverage x consistency
//     n           confident detections (quality >= 0.5)
//     coverage    their disks' area / the frame's area (at most 1)
//     consistency 1 / (1 + (spread / 0.15)^2), spread = (p84 - p16) / (2 median) of their radii
//
// A handful of huge circles covers the frame but has a small n; a crowd of
// tiny blobs in texture or noise has a small coverage and, being no one size,
// a wide spread. Units: pixels.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ptv/calib/calibration.hpp"
#include "ptv/imaging/detect.hpp"

namespace ptv::imaging {

struct RadiusBand {
  double r_min_px = 0, r_max_px = 0;  ///< the radius range searched
  bool guess = false;                 ///< the caller's first guess (the calibration's range)
  std::size_t confident = 0;          ///< detections with quality >= 0.5
  double median_radius_px = 0;        ///< of those (0 when none)
  double coverage = 0;                ///< their disks' area over the frame's, [0, 1]
  double spread = 0;                  ///< (p84 - p16) / (2 median) of their radii
  double score = 0;                   ///< n x coverage x consistency (see the file comment)
  std::vector<double> radii;          ///< the confident radii, px
};

struct RadiusScan {
  std::vector<RadiusBand> bands;
  std::size_t chosen = 0;  ///< index into bands
  /// The radius range the chosen band's disks call for:
  /// [min(p05 / 1.1, 0.87 median), max(p95 x 1.1, 1.15 median)], px, rounded to 0.25.
  double r_min_px = 0, r_max_px = 0;
  bool kept_guess = false;  ///< the guess band was chosen (its range is kept as given)
  /// Some band found at least 3 confident disks. Otherwise nothing was
  /// decided: the range is the guess's (or {0, 0} without one).
  bool enough = false;
  std::string reason;       ///< one line: what was chosen and why
  const RadiusBand& best() const { return bands[chosen]; }
};

/// Scans `image` over octave bands of radius from 4 px to a sixth of the
/// frame's smaller side, plus the caller's guess [base.r_min_px, base.r_max_px]
/// when `with_guess` (the calibration's bead size). A guess whose disks (median
/// radius inside it) cover a quarter of the frame at one size (spread <= 0.1) is
/// kept at once, no other band scanned. Otherwise the guess is kept when its
/// score is at least `keep_guess_share` of the best band's and its disks' median
/// radius lies inside it; otherwise the best band wins and the range is measured
/// from its disks. `base` supplies every other detection setting (its method is
/// replaced by the outline). When no band finds 3 confident disks (an empty
/// frame), `enough` is false and the guess stands.
RadiusScan scan_radius(const cv::Mat& image, std::int64_t frame, const DetectParams& base, const calib::Masks* masks,
                       bool with_guess, double keep_guess_share = 0.5);

/// The radius range [min(p05 / 1.1, 0.87 median), max(p95 x 1.1, 1.15 median)] of
/// radii (px, rounded to 0.25 px); {0, 0} when empty.
std::array<double, 2> radius_range_of(const std::vector<double>& radii);

/// {"bands": [...], "chosen", "radius_px", "kept_guess", "reason", "rule"}.
nlohmann::json to_json(const RadiusScan& s);

}  // namespace ptv::imaging
