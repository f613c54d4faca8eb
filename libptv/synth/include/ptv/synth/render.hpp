#pragma once
// Synthetic footage: renders disks with known centres into grey-level frames.
//
// Anti-aliasing: each pixel value blends disk and background by the exact
// fraction of the pixel's square the disk covers (closed-form disk/rectangle
// area, coverage.hpp), i.e. an ideal sensor with 100% fill factor. Optionally
// (supersample = n > 0) the fraction is counted on n x n subpixel centres
// instead. With exact coverage the intensity centroid of an isolated disk
// equals its true centre to ~1e-3 px or better (tests/synth, docs/synth.md).
//
// Pixel convention (core/tables.hpp): pixel (row i, col j) has its centre at
// x = j, y = i, so the pixel covers [j-0.5, j+0.5] x [i-0.5, i+0.5].
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ptv/core/tables.hpp"

namespace ptv::synth {

enum class Lighting {
  BackLit,           ///< dark disks on a bright background (shadowgraph)
  FrontLitSpecular,  ///< grey steel disks with a dark rim and a specular highlight on a dark-ish background
  /// Spheres shaded by a point light at a finite distance (Lambert diffuse +
  /// Blinn-Phong specular, orthographic camera looking down -z): the highlight
  /// sits where the sphere's normal halves the light and view directions, so
  /// its offset from the centre changes across the field, and the rim (normal
  /// nz -> 0) falls to ambient + the little diffuse light that grazes it.
  FrontLitPointLight,
};

/// How rendered footage looks: lighting, grey levels, optics, noise (the
/// appearance drawn, not imaging's appearance learned from footage).
/// Intensities are in [0, 1] (scaled to the bit depth on output).
struct RenderedAppearance {
  Lighting lighting = Lighting::BackLit;
  double background = 0.85;  ///< background intensity, [0,1]
  double disk = 0.15;        ///< disk body intensity, [0,1] (back-lit: darker than background)
  double rim = 0.05;         ///< front-lit: intensity of the dark rim at the outline, [0,1]
  double rim_width_px = 2.0; ///< front-lit: rim width inward from the outline, px
  double highlight = 1.0;    ///< front-lit: peak intensity of the specular highlight, [0,1]
  double highlight_radius_frac = 0.25;  ///< front-lit: highlight radius as a fraction of the disk radius
  /// front-lit: highlight centre offset (x, y) as a fraction of the disk radius
  /// (off-centre when the light is off-axis).
  std::array<double, 2> highlight_offset_frac{0.25, -0.2};
  /// point light: position (x, y, z) px; x, y in pixel coordinates of the
  /// frame (may lie outside it), z the height above the plane of the sphere
  /// centres, toward the camera (> 0).
  std::array<double, 3> light_px{416.0, 440.0, 1500.0};
  double ambient = 0.05;    ///< point light: intensity of a surface lit by nothing, [0,1]
  double diffuse = 0.3;    ///< point light: Lambert term weight (intensity at n.l = 1), >= 0
  double specular = 0.6;    ///< point light: Blinn-Phong term weight (intensity at n.h = 1), >= 0
  double shininess = 40.0;  ///< point light: Blinn-Phong exponent (larger = smaller highlight), > 0
  double gradient = 0.0;            ///< illumination gradient: relative change across the frame (0.2 = 20%)
  double gradient_angle_rad = 0.0;  ///< direction of increasing illumination (0 = +x, pi/2 = +y down), rad
  double noise_sigma = 0.0;         ///< additive Gaussian noise sigma, intensity units [0,1]
  double blur_sigma_px = 0.0;       ///< optical blur: Gaussian PSF sigma, px (0 = none)
  /// Motion blur: the shutter is open for this fraction of a frame interval,
  /// centred on the frame time (so the truth position is the mid-exposure
  /// position); disks are smeared along their velocity. 0 = instantaneous.
  double exposure_frames = 0.0;
  int bit_depth = 8;  ///< 8 (CV_8U) or 16 (CV_16U)
};

/// A static obstacle drawn over the background (under the disks): a filled
/// polygon or a filled circle, in pixels.
struct Obstacle {
  std::vector<double> polygon_px;                 ///< x0,y0,x1,y1,... (px), filled; empty if circle
  std::optional<std::array<double, 3>> circle_px; ///< (x, y, r) in px
  double intensity = 0.3;                         ///< fill intensity, [0,1]
};

struct RenderOptions {
  int width = 832;   ///< frame width, px
  int height = 880;  ///< frame height, px
  RenderedAppearance appearance;
  std::vector<Obstacle> obstacles;
  /// 0 (default): exact analytic area coverage; n > 0: n x n subpixel samples
  /// per pixel instead (n >= 4 for accurate centres). Polygon obstacles always
  /// use max(n, 8) x max(n, 8) subpixels. FrontLitPointLight: the shading
  /// (which varies inside a pixel) is averaged over max(n, 8) x max(n, 8)
  /// subpixel centres inside the disk in the outline's pixels, max(n, 4) x
  /// max(n, 4) in pixels wholly inside it; the outline's coverage stays as above.
  int supersample = 0;
  std::uint64_t seed = 1; ///< noise seed (combined with the frame index)
};

/// One disk in one frame, pixels. vx, vy in px/frame (used only for motion blur).
struct Disk {
  double x = 0, y = 0, r = 0;
  double vx = 0, vy = 0;
};

/// The appearance a lighting starts from (`ptv render --lighting`, ptv.render):
/// BackLit is RenderedAppearance{}; FrontLitSpecular is grey steel (0.55) with a dark
/// rim (0.08) and a highlight (0.95) on a dark background (0.25);
/// FrontLitPointLight is a light 1500 px above the 832 x 880 frame's centre,
/// ambient 0.05, diffuse 0.3, specular 0.6 (a highlight facing the light peaks
/// at 0.95, unsaturated), shininess 40 on a dark background (0.1), so the rim
/// ends near the background level.
RenderedAppearance default_appearance(Lighting lighting);

/// Throws ConfigError naming the field when an option is out of range.
void validate(const RenderOptions& options);

/// Renders one frame. Returns a single-channel CV_8U or CV_16U image
/// (height x width). frame_index seeds the noise together with options.seed,
/// so a frame is reproducible on its own.
cv::Mat render_frame(const std::vector<Disk>& disks, const RenderOptions& options,
                     std::int64_t frame_index);

/// The disks of one frame of a track table, with velocities (px/frame) from
/// central differences of neighbouring frames of the same particle (one-sided
/// at track ends, zero for a single point). Frame gaps are divided out.
std::vector<std::vector<Disk>> disks_by_frame(const PixelTracks& truth,
                                              std::vector<std::int64_t>* frames_out = nullptr);

/// Renders every frame of a pixel track table into folder/frame_NNNNNN.png
/// (NNNNNN = the frame number) and folder/truth.csv (frame,particle,x,y,r).
/// The folder is created if missing; existing files are overwritten.
void render_sequence(const PixelTracks& truth, const RenderOptions& options,
                     const std::filesystem::path& folder);

/// "frame_NNNNNN.png" (six digits, zero-padded) for a frame number.
std::string frame_file_name(std::int64_t frame);

/// Writes a frame as PNG (8 or 16 bit as the image, zlib level 6). Throws
/// InputError naming the file when it cannot.
void write_png(const cv::Mat& image, const std::filesystem::path& path);

/// Writes frame,particle,x,y,r (full double precision) to path.
void write_truth_csv(const PixelTracks& truth, const std::filesystem::path& path);

}  // namespace ptv::synth
