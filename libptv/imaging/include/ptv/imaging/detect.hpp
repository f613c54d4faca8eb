#pragma once
// Particle detection: OpenCV HoughCircles seeds, then sub-pixel refinement.
//
//   image -> grey [0,1] -> polarity (Auto: decided from the image)
//         -> HoughCircles seeds (radius bounds from the calibration)
//         -> non-maximum suppression (seeds closer than min_dist)
//         -> refinement (None | Centroid | Outline | Model) + quality score
//         -> optional second pass for misses, on the image with found disks painted out
//         -> masks, min_quality
//
// Units: pixels. Pixel convention of core/tables.hpp: pixel (row i, col j) has
// its centre at x = j, y = i (origin top-left, y down). See docs/imaging.md.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/tables.hpp"

namespace ptv::imaging {

enum class Refinement {
  None,      ///< Hough centre and radius as they are (0.5-2 px off)
  Centroid,  ///< intensity-weighted centroid in a disk window (biased by highlights on front-lit footage)
  Outline,   ///< radial edge crossings + robust least-squares circle fit (the default)
  Model,     ///< least-squares fit of a blurred-disk intensity model, started from the outline fit
};

/// The particle image the model refinement learns (docs/imaging.md).
enum class ModelAppearance {
  Auto,      ///< by polarity: dark-on-bright -> Radial, bright-on-dark -> Shaded
  Radial,    ///< a radial profile learned from the footage (back-lit disks, any blur)
  Shaded,    ///< front-lit spheres: light position, shading, rim, radius and blur fitted to the footage
};

enum class ModelGuidedFrames { Never, Radial, Always };

enum class Polarity {
  Auto,          ///< decided per frame from the image (see estimate_polarity)
  DarkOnBright,  ///< disks darker than the background (back-lit shadowgraph)
  BrightOnDark,  ///< disks brighter than the background (front-lit steel)
};

/// Which way the grey level steps going outward across a disk's outline.
enum class OutlineEdge {
  Auto,     ///< decided per frame from the seeds (the strongest radial edge, majority)
  Rising,   ///< darker inside, brighter outside (back-lit disks)
  Falling,  ///< brighter inside, darker outside (front-lit disks; bright rings/rims on a dark gap)
};

/// Presets of detection settings: what accuracy costs in time (docs/imaging.md
/// "Modes"; `ptv tradeoff` measures them). A mode is applied to the defaults
/// first; every explicit [detect] key or command-line flag is applied after it
/// and wins (e.g. mode = "fast" with method = "model" fits the model).
enum class DetectMode {
  Auto,      ///< the default: the first frame decides the radius range and outline or model; track-guided frames
  Fast,      ///< as auto with 24 rays and one Hough pass, full detections further apart, guided model frames
  Balanced,  ///< outline with 64 rays, two Hough passes, a full detection in every frame, nothing decided from the footage
  Accurate,  ///< method = "model": the learned appearance fitted to every disk in every frame
};

struct DetectParams {
  double r_min_px = 11;  ///< smallest disk radius searched, px
  double r_max_px = 14;  ///< largest disk radius searched, px
  Refinement refinement = Refinement::Outline;
  Polarity polarity = Polarity::Auto;
  /// Outline edge sign. Auto suits disks with one edge; disks seen as a bright
  /// ring (tubes, rims) have two of opposite sign whose strengths trade places
  /// when the inside lights up (photoelastic fringes), so Auto can follow the
  /// inner edge in one frame and the outer in the next: fix it (Falling).
  OutlineEdge outline_edge = OutlineEdge::Auto;
  /// Polarity Auto: the inside-vs-surround "hole" test is applied only when at
  /// least this fraction of the frame's seeds agree on the polarity; below it
  /// the footage has no inside/outside polarity (rings, fringes) and the test
  /// would reject disks, not holes. In [0.5, 1]; 1.01 or more disables it.
  double hole_test_min_agreement = 0.95;
  /// Sequences (ptv detect / track): the previous frame's detections are
  /// refined as extra seeds in the next frame (see detect() with extra seeds),
  /// so a disk whose Hough vote drops in one frame is still found when its
  /// outline is. Off by default.
  bool seed_from_previous = false;
  /// Sequences with tracks (Detector::detect_guided; `ptv track`), method
  /// outline only: a full detection every this many frames; in the frames
  /// between, each particle is refined where its track expects it and new
  /// particles are looked for only where particle-like pixels are left
  /// unexplained (docs/imaging.md "Track-guided frames"). A full detection also
  /// runs when nothing is expected and after a frame that lost > 10% of the
  /// expected particles. 0: a full detection in every frame (modes balanced,
  /// accurate; auto: 100, fast: 250). 1 is the same as 0. Method model: see
  /// model_guided_frames (docs/imaging.md "Track-guided frames").
  int full_detect_every = 0;
  /// Sequences (Detector): the first frame decides the radius range from the
  /// footage (scan_radius, scale.hpp), the range above being the first guess,
  /// kept when the footage agrees with it. Modes auto and fast; off when a
  /// radius is given (detect.radius_px, --radius-px, --diameter-mm).
  bool choose_radius = false;
  /// Sequences (Detector): the first frame decides the refinement, outline or
  /// model: the model when it finds disks the outline misses or places them
  /// differently (docs/imaging.md "Right by default"). Modes auto and fast;
  /// off when a method is given (detect.method, --method).
  bool choose_refinement = false;
  /// choose_refinement on bright-on-dark footage (front-lit steel): the model's
  /// shading fit costs ~a minute to learn, so mode fast does not try it.
  bool choose_shaded_model = true;
  /// Method model with full_detect_every > 1: which frames between full
  /// detections fit the learned appearance where the tracks expect the
  /// particles (docs/imaging.md "Track-guided frames") instead of a full model
  /// detection. Radial (mode auto): the radial profile of back-lit footage,
  /// fitted on rays through each particle's edge; front-lit footage (the
  /// shaded sphere) is detected in full in every frame. Always (mode fast):
  /// also the shaded sphere, fitted on every pixel of its window, which lags
  /// behind a sudden change of motion. Never (modes balanced, accurate).
  ModelGuidedFrames model_guided_frames = ModelGuidedFrames::Never;
  /// Minimum distance between two centres as a fraction of 2 * r_min_px
  /// (< 1 so that touching disks, 2 r apart, are both kept). Also the
  /// non-maximum-suppression distance after refinement.
  double min_dist_frac = 0.7;
  /// Disks are hard: of two detections whose circles overlap, i.e. whose
  /// centre distance is below (1 - max_overlap_frac) * (r1 + r2), only the
  /// better-quality one is kept. 1 disables the check.
  double max_overlap_frac = 0.2;
  /// HoughCircles (HOUGH_GRADIENT) upper Canny threshold, on the image
  /// stretched to 0..255 (1st-99th percentile).
  double hough_param1 = 100;
  /// HoughCircles accumulator threshold (votes); lower finds more (and more false) seeds.
  double hough_param2 = 15;
  /// Large disks: Hough runs on the image reduced (area averaging) by the
  /// largest integer factor (<= 8) that keeps r_min_px at least this, px; the
  /// outline fit stays at full resolution. Disks below 2x this are unaffected.
  double hough_min_radius_px = 16;
  /// Detections with quality below this are dropped, [0,1].
  double min_quality = 0.3;
  /// Gaussian smoothing of the image Hough sees, px (0 = none); at least
  /// 0.08 * r_min_px is used (large disks: texture and noise are not edges).
  double hough_smooth_sigma_px = 1.0;
  /// Gaussian smoothing of the image edges are searched in, px (0 = none); at
  /// least 0.04 * r_min_px is used. Light: more blur merges an edge with a
  /// neighbour's across narrow gaps.
  double edge_smooth_sigma_px = 0.5;
  /// Divide out a slowly varying illumination (large-scale background estimate)
  /// before detection; removes gradients across the frame.
  bool normalise_background = true;
  /// Run Hough a second time on the image with the found disks painted with
  /// the background level, to recover seeds that the first pass missed.
  bool second_pass = true;
  /// Outline: number of rays cast from the seed centre, [8, 360].
  int n_rays = 64;
  /// Outline: a ray's edge is searched from (1 - f) * r_min to (1 + f) * r_max, px.
  double edge_search_frac = 0.3;
  /// Outline: rays whose edge radius deviates from the robust fit by more than
  /// this (px) are dropped before the final fit (neighbours, contacts, highlights).
  /// For disks larger than r = 12 px this and the other outline tolerances grow
  /// as r / 12.
  double edge_outlier_px = 1.5;
  /// Outline: rays whose edge strength is below this fraction of the disk's
  /// typical (75th percentile) ray edge strength are not used (contacts, narrow gaps).
  double edge_min_strength_frac = 0.7;

  // Model refinement (method = "model"; docs/imaging.md "The particle's appearance").
  ModelAppearance model_appearance = ModelAppearance::Auto;
  /// Shaded appearance: rendered per tile (tiles per side), blended by position.
  int model_tiles = 5;
  /// Template support radius, px (0: nominal radius + 3 px).
  double model_rmax_px = 0;
  /// Normalised cross-correlation a template seed must reach, in (0, 1).
  double model_seed_threshold = 0.5;
  /// Model fits see the image flattened over this many radii (slow illumination
  /// changes, vignetting) when normalise_background; 0: not flattened. The
  /// outline stage's flattening (3 radii) would bend the disks' own profiles.
  double model_flatten_radii = 0;
  /// Sequences (Detector): relearn the appearance every this many frames;
  /// 0: learn once, on the first frame with enough confident disks.
  int model_relearn_frames = 0;
};

/// Detect disks in one frame (CV_8U or CV_16U, single channel). Detections
/// outside the mask (calib::Masks::allows, nullptr: no mask) are dropped.
/// Pixel convention of core/tables.hpp; quality in [0,1]. Throws InputError on
/// an empty/multi-channel/unsupported image and ConfigError on bad params.
FrameDetections detect(const cv::Mat& image, std::int64_t frame, const DetectParams& params,
                       const calib::Masks* masks = nullptr);

/// As above, with extra seeds: each (x, y, r) is refined with the outline like
/// a Hough seed and competes in the same suppression and filters, so a seed
/// with no outline near it yields nothing. Typical use: the previous frame's
/// detections, for slow motion (a centre may move up to ~r between frames).
FrameDetections detect(const cv::Mat& image, std::int64_t frame, const DetectParams& params, const calib::Masks* masks,
                       const std::vector<Detection>& extra_seeds);

/// Keys under [detect] (all optional):
///   mode = "auto"|"fast"|"balanced"|"accurate" (a preset, applied before the other keys),
///   method = "outline"|"centroid"|"none"|"model", polarity = "auto"|"dark-on-bright"|"bright-on-dark",
///   outline_edge = "auto"|"rising"|"falling", hole_test_min_agreement, seed_from_previous, hough_min_radius_px,
///   min_quality, min_dist_frac, max_overlap_frac, hough_param1, hough_param2, hough_smooth_sigma_px,
///   edge_smooth_sigma_px, normalise_background, second_pass, n_rays, edge_search_frac,
///   edge_outlier_px, edge_min_strength_frac, full_detect_every,
///   radius_tolerance (fraction, default 0.15), radius_px = [min, max] (overrides the calibration).
/// Radius range otherwise from the calibration (diameter_mm / mm_per_px / 2,
/// or its diameter_range_mm), widened by +-radius_tolerance.
/// `mode` = "auto"|"fast"|"balanced"|"accurate" (default auto) is applied first;
/// `mode_override` (a --mode flag) replaces the config's mode.
DetectParams detect_params(const Config& config, const calib::Calibration& calibration,
                           std::optional<DetectMode> mode_override = std::nullopt);
/// The [detect] keys above, for Config::reject_unknown_keys.
const KnownKeys& known_keys();

/// Throws ConfigError naming the field and value when a parameter is impossible.
void validate(const DetectParams& params);

/// Decides whether disks are darker or brighter than the background: Hough
/// seeds (polarity-blind) are found with `params`, and the mean grey level inside
/// each seed is compared with a ring just outside it; majority vote. Never
/// returns Auto. `params.polarity` is ignored.
Polarity estimate_polarity(const cv::Mat& image, const DetectParams& params);

/// "auto", "radial", "shaded"; parse throws ConfigError naming `where`.
std::string to_string(ModelAppearance a);
ModelAppearance parse_model_appearance(const std::string& text, const std::string& where);

/// "auto", "rising", "falling"; parse throws ConfigError naming `where`.
std::string to_string(OutlineEdge e);
OutlineEdge parse_outline_edge(const std::string& text, const std::string& where);

/// Sets the fields a mode decides (refinement, second_pass, n_rays, full_detect_every,
/// choose_radius, choose_refinement) to the mode's values; every other field is left as it is.
void apply_mode(DetectParams& params, DetectMode mode);
/// "auto", "fast", "balanced", "accurate"; parse throws ConfigError naming `where` and the value.
std::string to_string(DetectMode m);
DetectMode parse_detect_mode(const std::string& text, const std::string& where);

/// "outline", "centroid", "none", "model"; parse throws ConfigError naming `where`.
std::string to_string(Refinement r);
Refinement parse_refinement(const std::string& text, const std::string& where);
/// "auto", "dark-on-bright", "bright-on-dark"
std::string to_string(Polarity p);
Polarity parse_polarity(const std::string& text, const std::string& where);

}  // namespace ptv::imaging
