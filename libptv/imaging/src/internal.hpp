#pragma once
// Stages of detect(), exposed to the module's own sources (and white-box tests).
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "ptv/imaging/detect.hpp"

namespace ptv::imaging::detail {

/// A candidate circle, px. `contrast` is the typical edge strength (intensity per px).
struct Candidate {
  double x = 0, y = 0, r = 0;
  double quality = 0;
  double contrast = 0;
  bool ok = false;
};

/// A frame ready for detection.
struct Prepared {
  cv::Mat unit;   // CV_32F, stretched to ~[0,1], illumination flattened (if asked); unsmoothed
  cv::Mat fit;    // CV_32F, stretched, flattened only over many disks (model fits: local shading kept)
  cv::Mat saturated;  // CV_8U, 255 where the sensor clipped (the frame's maximum, when common); empty: none
  cv::Mat hough;  // the same, smoothed for Hough
  cv::Mat edges;  // the same, lightly smoothed, for edges and centroids
};
Prepared prepare(const cv::Mat& image, const DetectParams& p);

/// A circle fitted to edge points, px; ok = false when the points do not
/// determine one (fewer than 6 used, collinear, singular, non-finite).
struct CircleFit {
  double x = 0, y = 0, r = 0;
  bool ok = false;
};
/// Weighted algebraic (Kasa) fit of the points with use[i] and w[i] > 0,
/// centred on `start` for conditioning, then Gauss-Newton on the geometric
/// distances. Never returns start's ok: a failed fit is ok = false.
CircleFit fit_circle(const std::vector<Eigen::Vector2d>& pts, const std::vector<double>& w, const std::vector<char>& use,
                     const CircleFit& start);
/// One round of the outline fits' outlier trim (refine_outline, refine_near):
/// of the points in use, those farther from the fitted circle than 3.5 x
/// 1.4826 x the median distance (a robust 3.5 sigma, clamped to [min_px,
/// max_px]) are dropped. dist[k] = |distance of point k to the circle - r|,
/// read where use[k]; scratch holds >= n doubles. Returns the points kept and
/// their rms distance (px).
struct Trim {
  int kept = 0;
  double rms_px = 0;
};
Trim mad_trim(const double* dist, char* use, int n, double min_px, double max_px, double* scratch);

/// Pixels at the frame's maximum when there are many (a clipped sensor), else empty.
cv::Mat saturation_mask(const cv::Mat& image);

/// Hough seeds (and extra seeds) refined by the outline fit, suppressed, filtered.
struct OutlineStage {
  std::vector<Candidate> accepted;  ///< passed quality, contrast and hole tests (no masks)
  Polarity polarity = Polarity::DarkOnBright;
  bool hole_test = false;
  int edge_sign = 1;  ///< +1 / -1: the outline's edge sign the stage used (see refine_outline)
};
OutlineStage outline_stage(const Prepared& prep, const DetectParams& p, const std::vector<Detection>& extra_seeds);

/// Candidates as a frame's detections: outside the masks dropped, quality
/// clamped to [0, 1], ordered by row then column (deterministic).
FrameDetections to_frame_detections(const std::vector<Candidate>& cands, std::int64_t frame, const calib::Masks* masks);

/// Greedy suppression, best quality first: closer than min_dist or
/// overlapping by more than max_overlap_frac of the radii.
std::vector<Candidate> suppress_overlaps(std::vector<Candidate> cands, double min_dist, double max_overlap_frac);

struct Appearance;
/// detect() for Refinement::Model (detect_model.cpp). `appearance`: learned
/// earlier in the sequence (kept and updated), or nullptr: learned from this
/// frame. `prepared_fit`, if given, receives the image the particles were
/// fitted to (prepare()'s `fit`).
FrameDetections detect_model(const cv::Mat& image, std::int64_t frame, const DetectParams& p, const calib::Masks* masks,
                             const std::vector<Detection>& extra_seeds, Appearance* appearance,
                             cv::Mat* prepared_fit = nullptr);

/// Input checks + conversion to CV_32F, stretched so the 1st percentile maps
/// to 0 and the 99th to 1 (independent of bit depth and exposure).
cv::Mat to_unit_float(const cv::Mat& image);

/// Divides out a slowly varying illumination: the upper envelope of the image
/// (grey dilation over ~3 radii, then a wide blur) is the local brightest level
/// (background when back-lit, highlights when front-lit). Result re-stretched.
cv::Mat flatten_illumination(const cv::Mat& unit, double r_px, double reach_radii = 3.0);

/// Bilinear sample at (x, y) (pixel convention x = column); false outside.
bool sample(const cv::Mat& f32, double x, double y, float& value);

/// HoughCircles seeds on an 8-bit version of `unit` (float [0,1]);
/// accumulator threshold hough_param2 * param2_scale.
std::vector<Candidate> hough_seeds(const cv::Mat& unit, const DetectParams& p, double param2_scale = 1.0);

/// Mean grey level in a ring just outside the circle (1.1 r .. 1.4 r) minus
/// the mean inside it (rho < 0.6 r): > 0 for a dark disk on a brighter surround.
double surround_minus_inside(const cv::Mat& unit, const Candidate& c);

/// A majority decision over seeds and how clear it was.
struct Vote {
  int winner = 0;          ///< +1 / -1 (edge sign), or the Polarity as int
  double agreement = 1.0;  ///< fraction of the votes cast for the winner, in [0.5, 1]
};

/// Disk polarity from the seeds: mean inside (rho < 0.6 r) vs a ring outside
/// (1.1 r .. 1.4 r), majority over seeds. `agreement`, if given, receives the
/// fraction of seeds that voted for the winner.
Polarity polarity_from_seeds(const cv::Mat& unit, const std::vector<Candidate>& seeds, double* agreement = nullptr);

/// Sign (+1 / -1) of the intensity change going outward across the outer edge
/// of the disks: for each seed the strongest extremum of the azimuthally
/// averaged radial derivative in the search window, majority over seeds.
int outer_edge_sign(const cv::Mat& smooth, const std::vector<Candidate>& seeds, const DetectParams& p,
                    double* agreement = nullptr);

/// Outline refinement: edges along rays + robust circle fit (see outline.cpp).
Candidate refine_outline(const cv::Mat& smooth, const Candidate& seed, int edge_sign, const DetectParams& p);

/// Intensity-weighted centroid in a disk window of radius r + 1 (iterated).
/// `weights`: float image, large inside disks, ~0 on the background.
Candidate refine_centroid(const cv::Mat& weights, const Candidate& seed);

}  // namespace ptv::imaging::detail
