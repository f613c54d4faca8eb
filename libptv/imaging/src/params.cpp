// DetectParams: config keys, validation, enum names.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/imaging/detect.hpp"

namespace ptv::imaging {

namespace {
// Mode fast: frames between full detections. Entering and lost particles are
// found in every frame by the guided search, so the full pass is a safety net
// for what it misses; at 500 fps this is 2 per second of footage.
constexpr int kFastFullDetectEvery = 250;
// Mode auto: a full detection every 100 frames (5 per second of footage at
// 500 fps), track-guided outline frames between.
constexpr int kFullDetectEvery = 100;
constexpr double kMaxRadiusPx = 1000;      // the largest bead radius searched, px
constexpr double kMaxSmoothSigmaPx = 100;  // the widest smoothing, px
}  // namespace

std::string to_string(Refinement r) {
  switch (r) {
    case Refinement::None: return "none";
    case Refinement::Centroid: return "centroid";
    case Refinement::Outline: return "outline";
    case Refinement::Model: return "model";
  }
  return "?";
}

Refinement parse_refinement(const std::string& text, const std::string& where) {
  if (text == "none" || text == "hough") return Refinement::None;
  if (text == "centroid") return Refinement::Centroid;
  if (text == "outline") return Refinement::Outline;
  if (text == "model") return Refinement::Model;
  throw ConfigError(describe(where, "'" + text + "': expected outline, centroid, none or model"));
}

std::string to_string(Polarity p) {
  switch (p) {
    case Polarity::Auto: return "auto";
    case Polarity::DarkOnBright: return "dark-on-bright";
    case Polarity::BrightOnDark: return "bright-on-dark";
  }
  return "?";
}

Polarity parse_polarity(const std::string& text, const std::string& where) {
  if (text == "auto") return Polarity::Auto;
  if (text == "dark-on-bright" || text == "dark" || text == "backlit") return Polarity::DarkOnBright;
  if (text == "bright-on-dark" || text == "bright" || text == "frontlit") return Polarity::BrightOnDark;
  throw ConfigError(describe(where, "'" + text + "': expected auto, dark-on-bright or bright-on-dark"));
}

std::string to_string(ModelAppearance a) {
  switch (a) {
    case ModelAppearance::Auto: return "auto";
    case ModelAppearance::Radial: return "radial";
    case ModelAppearance::Shaded: return "shaded";
  }
  return "?";
}

ModelAppearance parse_model_appearance(const std::string& text, const std::string& where) {
  if (text == "auto") return ModelAppearance::Auto;
  if (text == "radial") return ModelAppearance::Radial;
  if (text == "shaded") return ModelAppearance::Shaded;
  throw ConfigError(describe(where, "'" + text + "': expected auto, radial or shaded"));
}

std::string to_string(OutlineEdge e) {
  switch (e) {
    case OutlineEdge::Auto: return "auto";
    case OutlineEdge::Rising: return "rising";
    case OutlineEdge::Falling: return "falling";
  }
  return "?";
}

OutlineEdge parse_outline_edge(const std::string& text, const std::string& where) {
  if (text == "auto") return OutlineEdge::Auto;
  if (text == "rising") return OutlineEdge::Rising;
  if (text == "falling") return OutlineEdge::Falling;
  throw ConfigError(describe(where, "'" + text + "': expected auto, rising or falling"));
}

std::string to_string(DetectMode m) {
  switch (m) {
    case DetectMode::Auto: return "auto";
    case DetectMode::Fast: return "fast";
    case DetectMode::Balanced: return "balanced";
    case DetectMode::Accurate: return "accurate";
  }
  return "?";
}

DetectMode parse_detect_mode(const std::string& text, const std::string& where) {
  if (text == "auto") return DetectMode::Auto;
  if (text == "fast") return DetectMode::Fast;
  if (text == "balanced") return DetectMode::Balanced;
  if (text == "accurate") return DetectMode::Accurate;
  throw ConfigError(describe(where, "'" + text + "': expected fast, balanced or accurate"));
}

void apply_mode(DetectParams& p, DetectMode mode) {
  const DetectParams defaults;  // balanced is the defaults
  p.refinement = defaults.refinement;
  p.second_pass = defaults.second_pass;
  p.n_rays = defaults.n_rays;
  p.full_detect_every = defaults.full_detect_every;
  p.choose_radius = p.choose_refinement = false;
  p.choose_shaded_model = true;
  p.model_guided_frames = ModelGuidedFrames::Never;
  switch (mode) {
    case DetectMode::Auto:
      p.full_detect_every = kFullDetectEvery;
      p.choose_radius = p.choose_refinement = true;
      p.model_guided_frames = ModelGuidedFrames::Radial;
      break;
    case DetectMode::Fast:
      p.second_pass = false;
      p.n_rays = 24;
      p.full_detect_every = kFastFullDetectEvery;
      p.choose_radius = p.choose_refinement = true;
      p.choose_shaded_model = false;
      p.model_guided_frames = ModelGuidedFrames::Always;
      break;
    case DetectMode::Balanced: break;
    case DetectMode::Accurate: p.refinement = Refinement::Model; break;
  }
}

void validate(const DetectParams& p) {
  const std::string w = "detect";
  require_positive(p.r_min_px, w + ".r_min_px");
  require_positive(p.r_max_px, w + ".r_max_px");
  // Hough and refinement cost grows with the radius range (OpenCV asked for 900
  // TB at [1, 1e9] px; [1, 1e5] ran past 120 s): a bead is a few to a few hundred
  // px. A narrow range around a huge bead (max <= 2 min, a 1e6 mm bead) is left
  // to the detector, which names the frame that cannot hold it.
  if (p.r_max_px > kMaxRadiusPx && p.r_max_px > 2 * p.r_min_px)
    throw ConfigError(describe(w, "radius range [" + format_exact(p.r_min_px) + ", " + format_exact(p.r_max_px) +
                                      "] px: the largest radius must be at most " + format_exact(kMaxRadiusPx) +
                                      " px (check the bead diameter and the scale)"));
  if (p.r_min_px > p.r_max_px)
    throw ConfigError(describe(w, "radius range [" + std::to_string(p.r_min_px) + ", " + std::to_string(p.r_max_px) +
                                      "] px: minimum exceeds maximum"));
  require_positive(p.min_dist_frac, w + ".min_dist_frac");
  require_positive(p.max_overlap_frac, w + ".max_overlap_frac");
  if (p.max_overlap_frac > 1)
    throw ConfigError(describe(w + ".max_overlap_frac", std::to_string(p.max_overlap_frac) + ": must be in (0, 1]"));
  require_positive(p.hough_param1, w + ".hough_param1");
  require_positive(p.hough_param2, w + ".hough_param2");
  require_positive(p.hough_min_radius_px, w + ".hough_min_radius_px");
  require_non_negative(p.min_quality, w + ".min_quality");
  if (p.min_quality > 1) throw ConfigError(describe(w + ".min_quality", std::to_string(p.min_quality) + ": must be in [0, 1]"));
  for (auto [sigma, key] : {std::pair{p.hough_smooth_sigma_px, ".hough_smooth_sigma_px"},
                            std::pair{p.edge_smooth_sigma_px, ".edge_smooth_sigma_px"}}) {
    require_non_negative(sigma, w + key);
    if (sigma > kMaxSmoothSigmaPx)  // a Gaussian of 1e5 px ran past 60 s; 1e308 px overflowed the kernel size
      throw ConfigError(describe(w + key, format_exact(sigma) + ": must be at most " + format_exact(kMaxSmoothSigmaPx) + " px"));
  }
  require_positive(p.edge_min_strength_frac, w + ".edge_min_strength_frac");
  if (p.edge_min_strength_frac >= 1)
    throw ConfigError(describe(w + ".edge_min_strength_frac", std::to_string(p.edge_min_strength_frac) + ": must be < 1"));
  if (p.full_detect_every < 0)
    throw ConfigError(describe(w + ".full_detect_every", std::to_string(p.full_detect_every) + ": must be >= 0 (frames)"));
  if (p.n_rays < 8 || p.n_rays > 360)
    throw ConfigError(describe(w + ".n_rays", std::to_string(p.n_rays) + ": must be in [8, 360]"));
  require_positive(p.edge_search_frac, w + ".edge_search_frac");
  if (p.edge_search_frac >= 0.9)
    throw ConfigError(describe(w + ".edge_search_frac", std::to_string(p.edge_search_frac) + ": must be < 0.9"));
  require_positive(p.edge_outlier_px, w + ".edge_outlier_px");
  if (!(p.hole_test_min_agreement >= 0.5))
    throw ConfigError(describe(w + ".hole_test_min_agreement", std::to_string(p.hole_test_min_agreement) +
                                                                   ": must be >= 0.5 (a majority)"));
  if (p.model_tiles < 1 || p.model_tiles > 8)
    throw ConfigError(describe(w + ".model_tiles", std::to_string(p.model_tiles) + ": must be in [1, 8]"));
  require_non_negative(p.model_rmax_px, w + ".model_rmax_px");
  require_non_negative(p.model_flatten_radii, w + ".model_flatten_radii");
  if (p.model_relearn_frames < 0)
    throw ConfigError(describe(w + ".model_relearn_frames", std::to_string(p.model_relearn_frames) + ": must be >= 0"));
  if (!(p.model_seed_threshold > 0 && p.model_seed_threshold < 1))
    throw ConfigError(describe(w + ".model_seed_threshold", std::to_string(p.model_seed_threshold) + ": must be in (0, 1)"));
}

const KnownKeys& known_keys() {
  static const KnownKeys keys = {
      "detect.mode", "detect.method", "detect.polarity", "detect.min_quality", "detect.min_dist_frac", "detect.max_overlap_frac",
      "detect.hough_param1", "detect.hough_param2", "detect.hough_smooth_sigma_px", "detect.edge_smooth_sigma_px",
      "detect.normalise_background", "detect.second_pass", "detect.n_rays", "detect.edge_search_frac",
      "detect.edge_outlier_px", "detect.edge_min_strength_frac", "detect.radius_tolerance", "detect.radius_px",
      "detect.outline_edge", "detect.hole_test_min_agreement", "detect.seed_from_previous",
      "detect.hough_min_radius_px", "detect.model_tiles", "detect.model_rmax_px",
      "detect.model_seed_threshold", "detect.model_relearn_frames", "detect.model_flatten_radii", "detect.model_appearance",
      "detect.full_detect_every"};
  return keys;
}

DetectParams detect_params(const Config& config, const calib::Calibration& calibration,
                           std::optional<DetectMode> mode_override) {
  // A typo under [detect] ("detect.methd") must not silently fall back to a default.
  config.reject_unknown_keys(known_keys(), KeyScope::own_sections);
  DetectParams p;
  const double tol = config.get_double("detect.radius_tolerance", 0.15);
  if (!(tol >= 0 && tol < 1))
    throw ConfigError(describe(config.where("detect.radius_tolerance"), std::to_string(tol) + ": must be in [0, 1)"));
  if (auto r = config.get_doubles("detect.radius_px")) {
    if (r->size() != 2 || !((*r)[0] > 0) || !((*r)[1] >= (*r)[0]))
      throw ConfigError(describe(config.where("detect.radius_px"), "expected [min, max] with 0 < min <= max (px)"));
    p.r_min_px = (*r)[0];
    p.r_max_px = (*r)[1];
  } else {
    calibration.validate("calibration");
    const auto range = calibration.radius_range_px();
    p.r_min_px = range[0] * (1 - tol);
    p.r_max_px = range[1] * (1 + tol);
  }
  // The mode first: the keys below (and the caller's flags after them) win over it.
  DetectMode mode = DetectMode::Auto;
  if (auto m = config.get_string("detect.mode")) mode = parse_detect_mode(*m, config.where("detect.mode"));
  if (mode_override) mode = *mode_override;
  apply_mode(p, mode);
  if (auto m = config.get_string("detect.method")) {
    p.refinement = parse_refinement(*m, config.where("detect.method"));
    p.choose_refinement = false;
  }
  if (config.has("detect.radius_px")) p.choose_radius = false;
  if (auto s = config.get_string("detect.polarity")) p.polarity = parse_polarity(*s, config.where("detect.polarity"));
  if (auto s = config.get_string("detect.outline_edge"))
    p.outline_edge = parse_outline_edge(*s, config.where("detect.outline_edge"));
  p.hole_test_min_agreement = config.get_double("detect.hole_test_min_agreement", p.hole_test_min_agreement);
  p.hough_min_radius_px = config.get_positive("detect.hough_min_radius_px", p.hough_min_radius_px);
  p.seed_from_previous = config.get_bool("detect.seed_from_previous", p.seed_from_previous);
  p.min_quality = config.get_double("detect.min_quality", p.min_quality);
  p.min_dist_frac = config.get_positive("detect.min_dist_frac", p.min_dist_frac);
  p.max_overlap_frac = config.get_positive("detect.max_overlap_frac", p.max_overlap_frac);
  p.hough_param1 = config.get_positive("detect.hough_param1", p.hough_param1);
  p.hough_param2 = config.get_positive("detect.hough_param2", p.hough_param2);
  p.hough_smooth_sigma_px = config.get_double("detect.hough_smooth_sigma_px", p.hough_smooth_sigma_px);
  p.edge_smooth_sigma_px = config.get_double("detect.edge_smooth_sigma_px", p.edge_smooth_sigma_px);
  p.edge_min_strength_frac = config.get_positive("detect.edge_min_strength_frac", p.edge_min_strength_frac);
  p.normalise_background = config.get_bool("detect.normalise_background", p.normalise_background);
  p.second_pass = config.get_bool("detect.second_pass", p.second_pass);
  p.n_rays = config.get_int_in("detect.n_rays", p.n_rays, 8, 360);
  if (const auto every = config.get_int("detect.full_detect_every")) {
    if (*every < 0 || *every > 1000000000)
      throw ConfigError(describe(config.where("detect.full_detect_every"),
                                 std::to_string(*every) + ": must be in [0, 1e9] (frames; 0 = every frame)"));
    p.full_detect_every = static_cast<int>(*every);
  }
  p.edge_search_frac = config.get_positive("detect.edge_search_frac", p.edge_search_frac);
  p.edge_outlier_px = config.get_positive("detect.edge_outlier_px", p.edge_outlier_px);
  if (auto s = config.get_string("detect.model_appearance"))
    p.model_appearance = parse_model_appearance(*s, config.where("detect.model_appearance"));
  p.model_tiles = config.get_int_in("detect.model_tiles", p.model_tiles, 1, 8);
  p.model_rmax_px = config.get_double("detect.model_rmax_px", p.model_rmax_px);
  p.model_seed_threshold = config.get_double("detect.model_seed_threshold", p.model_seed_threshold);
  p.model_relearn_frames =
      config.get_int_in("detect.model_relearn_frames", p.model_relearn_frames, 0, std::numeric_limits<int>::max());
  p.model_flatten_radii = config.get_double("detect.model_flatten_radii", p.model_flatten_radii);
  try {
    validate(p);
  } catch (const ConfigError& e) {
    throw ConfigError(config.name() + ": [detect]: " + e.what());
  }
  return p;
}

}  // namespace ptv::imaging
