#pragma once
// The "model" refinement: the particle's image is learned from the footage and
// fitted to every particle by least squares, neighbours modelled jointly.
//
// Image model (prepared grey levels, px):
//   I(x) ~ b + sum_k g_k T_k(x - c_k),      T_k(u) = 0 for |u| >= rmax,
// b the background, c_k the centre, g_k a gain (particle-to-particle contrast,
// vignetting). Back-lit shadows and front-lit spheres both add linearly like
// this because the disks do not overlap: each pixel sees the background or one
// disk, and the optics' blur is linear.
//
// T is a radial profile learned from the footage (back-lit disks look the same
// from every side, however blurred), or for front-lit spheres an image rendered
// from a shaded-sphere model whose parameters are fitted to the footage, per
// tile of the frame and blended by position (the highlight moves with the
// direction to the light). Learning the profile is a linear least-squares
// problem for its knots given the centres; fitting is Gauss-Newton on (x, y, g)
// per particle, Gauss-Seidel over particles, with Tukey weights so that walls,
// obstacles and other unmodelled things do not pull.
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

#include "internal.hpp"

namespace ptv {
class ThreadPool;
}

namespace ptv::imaging::detail {

struct AppearanceOptions {
  double radius_px = 12;       ///< nominal disk radius (calibration), px
  double rmax_px = 0;          ///< template support radius, px; 0: radius + 3 px
  int tiles = 1;               ///< shaded spheres: tiles per side (the look varies over the field)
  int learn_rounds = 3;        ///< least-squares rounds (the later ones robustly weighted)
};

/// Front-lit sphere, shaded (see shaded.cpp): inside the disk of radius R the
/// grey level is
///   (1 - rim (1 - n_z)^rim_power) ambient
///   + (1 - rim_diffuse (1 - n_z)^rim_diffuse_power) diffuse max(0, n.l)
///   + specular max(0, n.h)^shininess,
/// two darkenings towards the limb (n_z -> 0), each with its own strength and
/// profile: the ambient light and the diffuse reflection of the light fade
/// differently towards a real sphere's rim, and since the diffuse term is
/// lopsided (brighter towards the light) a shared profile tilts the sphere's
/// image and with it the fitted centre. Both fade to zero, the frame's black
/// level (which noise moves: docs/imaging.md). n the surface normal, l the unit
/// vector to a point light at (light_x, light_y, light_z) px (z towards the
/// camera, image plane at 0), h the half vector of l and the view direction;
/// outside it the background. Then a Gaussian blur and the pixel's box.
struct ShadedParams {
  double light_x = 0, light_y = 0, light_z = 2000;  ///< px, image coordinates; z > 0 in front
  double ambient = 0.2, diffuse = 0.4, specular = 0.5, shininess = 50;
  double rim = 0.5, rim_power = 2;
  double radius = 12;      ///< px
  double blur = 0.7;       ///< Gaussian sigma, px
  double background = 0.1;
  double rim_diffuse = 0.5, rim_diffuse_power = 2;  ///< the diffuse term's own darkening (as rim, rim_power)
  static constexpr int kCount = 14;
  std::array<double, kCount> to_array() const;
  static ShadedParams from_array(const std::array<double, kCount>& v);
};

/// A learned particle appearance (see the file comment).
struct Appearance {
  double h = 0.25;   ///< px between radial knots; knot i at rho = i h
  int n_knots = 0;   ///< the last knot (rho = rmax) is 0
  int tiles = 1;
  double frame_w = 0, frame_h = 0;  ///< px, for the tile grid
  /// The radial profile at the knots.
  std::vector<double> coef;
  double background = 0;  ///< b, prepared grey level
  double contrast = 0;    ///< largest |T| of the radial part: the robust-weight scale
  double radius_px = 0;   ///< where the radial part crosses half its centre value, px
  double edge_width_px = 0;  ///< 10-90% width of the radial part's edge, px
  /// Rendered kind (front-lit spheres): per tile a grid of T on a fine lattice
  /// (spacing grid_h px, origin at the centre), rendered from `shaded`. When
  /// non-empty these replace the profiles; the radial profile (coef) stays for
  /// seeding and reporting.
  std::vector<cv::Mat> grids;
  double grid_h = 0.25;
  bool has_shaded = false;
  ShadedParams shaded;
  bool empty() const { return n_knots == 0; }
  double rmax() const { return h * (n_knots - 1); }
};

/// The radial profile's lookup, for the loops that evaluate it per pixel:
/// T(rho) linear between the knots around rho (px), and its slope dT/drho
/// (1/px), both 0 from the last knot on; selects, no branch. Needs n_knots >= 2.
struct RadialLookup {
  const double* coef;
  double inv_h;  ///< 1 / the knots' spacing, 1/px
  double last;   ///< index of the last knot
  explicit RadialLookup(const Appearance& a) : coef(a.coef.data()), inv_h(1 / a.h), last(a.n_knots - 1) {}
  double value(double rho, double& slope) const {
    const double t = rho * inv_h;
    const bool inside = t < last;
    const double tc = inside ? t : 0.0;
    const int k = static_cast<int>(tc);
    const double k0 = coef[k], dk = coef[k + 1] - k0;
    slope = inside ? dk * inv_h : 0.0;
    return inside ? k0 + (tc - k) * dk : 0.0;
  }
};

/// The radial profile at rho (px), linear between knots, 0 beyond the
/// support (and for an appearance without knots); `slope` (optional)
/// receives dT/drho (1/px) of that segment.
inline double radial_profile(const Appearance& a, double rho, double* slope = nullptr) {
  double d = 0;
  const double v = a.n_knots >= 2 ? RadialLookup(a).value(rho, d) : 0.0;
  if (slope) *slope = d;
  return v;
}

/// Tukey's biweight of residual r at scale c: the fits' robust weights.
inline double tukey_weight(double r, double c) {
  const double u = r / c;
  return std::abs(u) < 1 ? (1 - u * u) * (1 - u * u) : 0.0;
}

/// One particle's template: the radial profile, or the tile blend of the rendered grids at its position.
struct ParticleTemplate {
  const Appearance* a = nullptr;
  std::array<std::pair<int, double>, 4> grid_weights{};  ///< rendered kind: tiles and weights
  int n_grids = 0;
  /// T(u) and its gradient d T / d u at offset u = (dx, dy) from the centre.
  double eval(double dx, double dy, double* gx = nullptr, double* gy = nullptr) const;
};
ParticleTemplate particle_template(const Appearance& a, double x, double y);

/// A particle in the fit: centre (px), gain, and its quality after the fit.
struct ModelParticle {
  double x = 0, y = 0, g = 1;
  double quality = 0;  ///< normalised cross-correlation of its window with its template, [-1, 1]
  bool fixed = false;  ///< modelled but not moved (e.g. cut by the image border)
};

/// Learns the appearance from particles at known (approximate) centres, with
/// their gains (empty: all 1). `image`: prepared CV_32F. Returns an empty
/// Appearance when there are too few particles (< 10).
Appearance learn_appearance(const cv::Mat& image, const std::vector<Candidate>& particles,
                            const AppearanceOptions& o, const std::vector<double>& gains = {});

/// How fit_particles iterates: `sweeps` Gauss-Seidel sweeps over the
/// particles, `steps` Gauss-Newton steps per particle per sweep; residuals are
/// weighted by Tukey's biweight with scale robust_scale x the template's
/// contrast, first_robust_scale in the first sweep (wider when the start may be
/// a pixel off: a misplaced edge's residuals are then large and would be
/// rejected as outliers); a particle that moved less than converged_px in a
/// sweep is not moved again.
struct FitSchedule {
  int sweeps = 3, steps = 2;
  double robust_scale = 0.3, first_robust_scale = 0.3;
  double converged_px = 1e-3;
  double max_step_px = 1.0;  ///< a Gauss-Newton step longer than this is shortened to it
  /// fit_edge_band only: in the first decoupled_sweeps sweeps, a pixel where the
  /// neighbours' templates add more than decoupled_below x the contrast is left
  /// out. When a whole packing moved otherwise than predicted, each particle's
  /// neighbours are misplaced too, and subtracting them where they are not
  /// holds it back (each sweep then recovers only part of the shift); fitted
  /// on the pixels no neighbour reaches, the particles first move
  /// independently, then the coupled sweeps refine them with every sample.
  int decoupled_sweeps = 0;
  double decoupled_below = 0.01;
};

/// The guided frames' schedule (detect_model_guided): started where the
/// tracks expect the particles, up to a pixel off, so the first sweep weighs
/// residuals widely; a particle whose sweep moved it by less than 0.01 px is done.
inline FitSchedule guided_schedule() {
  FitSchedule f;
  f.sweeps = 4;
  f.steps = 2;
  f.first_robust_scale = 1.0;
  f.converged_px = 0.01;
  return f;
}

/// The edge-band fit's schedule (guided frames of the radial model): started where the tracks expect the particles; the
/// first sweep weighs residuals nearly as least squares (a misplaced edge's
/// residuals are as large as the contrast), steps up to 2 px; two decoupled
/// sweeps (FitSchedule), then coupled ones until every particle moves by less
/// than 0.003 px in a sweep, at most 10. Measured on the independent crystal
/// (tests/data/independent/backlit_dense) played forward and backward, so
/// that the prediction is 2 px off typically and up to 13 px at the reversals:
/// 4 coupled sweeps of one 1-px step left 0.54 px rms, this schedule 0.07 px
/// (bench_imaging GuidedModelCrystal: 2.9 steps per particle from 0.36 px off,
/// against 9.4 without the decoupled sweeps). The stopping rule trades time
/// for a bias: a fit stopped early stays nearer its prediction, which damps
/// the velocity fluctuations. On the crystal's frames in order (no flags) Tgx
/// came out -0.84 % with 0.01 px, -0.70 % with 0.003 px, -0.55 % with 0.001 px
/// (the full model in every frame: -0.49 %), at ~1, 1.4 and 2.2 times the cost.
inline FitSchedule edge_band_schedule() {
  FitSchedule f;
  f.sweeps = 10;
  f.steps = 2;
  f.first_robust_scale = 3.0;
  f.robust_scale = 0.3;
  f.converged_px = 0.003;
  f.max_step_px = 2.0;
  f.decoupled_sweeps = 2;
  f.decoupled_below = 0.01;
  return f;
}

/// Joint fit of all particles (centres and gains) to `image` (see
/// FitSchedule). Fills ModelParticle::quality.
/// `model_out` (optional) receives the model image of the fitted particles.
void fit_particles(const cv::Mat& image, const Appearance& a, std::vector<ModelParticle>& particles,
                   const FitSchedule& schedule = {}, cv::Mat* model_out = nullptr);

/// The pixels fit_edge_band reads: rho_lo <= |pixel - centre| <= rho_hi, where
/// the radial profile's slope is at least 5 % of its steepest, widened by
/// 0.5 px. Empty for the rendered (shaded) kind.
struct EdgeBand {
  double rho_lo = 0, rho_hi = 0;  ///< px
  bool empty() const { return !(rho_hi > rho_lo); }
};
EdgeBand edge_band(const Appearance& a);

/// The joint fit of fit_particles (Gauss-Newton on x, y, g; Tukey weights),
/// on the pixels of each particle's edge band instead of its whole window,
/// the neighbours' templates subtracted where they reach (computed, not read
/// from a model image); Gauss-Seidel sweeps within blocks of particles,
/// Jacobi between blocks, shared among `pool`'s threads (the answer does not
/// depend on them). Radial appearance only (band empty: nothing is fitted).
/// Fills quality: the band's normalised cross-correlation with the template.
void fit_edge_band(const cv::Mat& image, const Appearance& a, const EdgeBand& band, std::vector<ModelParticle>& ps,
                   const FitSchedule& schedule, ThreadPool* pool = nullptr);

/// model_image at half resolution (each pixel the template at the centre of
/// the 2 x 2 full pixels it stands for): the unexplained residual of a guided frame.
cv::Mat model_image_half(const cv::Size& full, const Appearance& a, const std::vector<ModelParticle>& particles);

/// Normalised cross-correlation of a and b from their sums over n pairs
/// (sum a, sum b, sum a^2, sum b^2, sum ab); 0 when either does not vary.
inline double ncc_from_sums(int n, double sa, double sb, double saa, double sbb, double sab) {
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n, cab = sab - sa * sb / n;
  return va > 0 && vb > 0 ? cab / std::sqrt(va * vb) : 0.0;
}

/// model += sum g_k T_k over `particles` (CV_32F; a negative gain takes one out).
void add_to_model(cv::Mat& model, const Appearance& a, const std::vector<ModelParticle>& particles);

/// b + sum g_k T_k: the model image of `particles` (for residuals and tests).
cv::Mat model_image(const cv::Size& size, const Appearance& a, const std::vector<ModelParticle>& particles);

/// Seeds where the image (or a residual) correlates with the radial template:
/// local maxima of the normalised cross-correlation above `threshold`, at
/// least `min_dist` px apart. Sub-pixel by a parabola through the peak.
std::vector<Candidate> template_seeds(const cv::Mat& image, const Appearance& a, double threshold, double min_dist);

/// Front-lit spheres: a first guess of the shading from confident detections
/// (the light's position triangulated from where the highlights sit).
ShadedParams initial_shaded(const cv::Mat& image, const std::vector<Candidate>& particles, double radius_px);

/// Least-squares fit of the shading parameters, jointly with the centres and
/// gains of `subset` (indices into `particles`, updated), to the subset's
/// windows; the other particles' light is subtracted with the model `others`
/// (the image model without the subset's own contributions, background excluded).
ShadedParams fit_shaded(const cv::Mat& image, std::vector<ModelParticle>& particles, const std::vector<int>& subset,
                        const cv::Mat& others, const ShadedParams& start, bool fix_radius = false,
                        int iterations = 15);

/// Renders `s` into tile grids (tiles x tiles over the frame) as an Appearance
/// usable by fit_particles and model_image; the radial profile is the grids'
/// azimuthal mean.
Appearance rendered_appearance(const ShadedParams& s, const cv::Size& frame, int tiles, double rmax_px);

}  // namespace ptv::imaging::detail
