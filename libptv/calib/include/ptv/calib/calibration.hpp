#pragma once
// Camera and cell calibration: the one place where pixels become millimetres.
//
// The calibration is one point and two numbers: the exit centre in pixels (the
// bottom wall is the horizontal line through it; it is the origin of the
// physical frame), mm per pixel (one scale for x and y: square pixels), and
// frames per second. Image y and physical y both point down, so
//   x_mm = (x_px - exit_x) * mm_per_px,   y_mm = (y_px - exit_y) * mm_per_px,
//   time_s = frame / fps.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/config.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/core/units.hpp"

namespace ptv::calib {

/// Regions of the image in pixels. Detections inside an exclusion (obstacle,
/// screws, labels) or outside the cell polygon are ignored.
struct Masks {
  std::vector<std::array<double, 3>> exclude_circles_px;   ///< {cx, cy, r}
  std::vector<std::vector<double>> exclude_polygons_px;    ///< {x0, y0, x1, y1, ...}
  std::vector<double> cell_polygon_px;                     ///< empty: whole frame
  bool empty() const { return exclude_circles_px.empty() && exclude_polygons_px.empty() && cell_polygon_px.empty(); }
  /// True if the pixel point (x, y) is usable (inside the cell, outside exclusions).
  bool allows(double x, double y) const;
};

struct Calibration {
  double mm_per_px = 0.26;   ///< image scale, mm per pixel (paper: 0.26)
  double fps = 500;          ///< frame rate, frames per second
  double diameter_mm = units::paper_diameter_mm; ///< bead diameter, mm (monodisperse)
  /// Polydisperse footage: detect radii in this diameter range (mm) instead.
  std::optional<std::array<double, 2>> diameter_range_mm;
  /// Exit centre in pixels; absent: bottom centre of the frame (reported).
  std::optional<std::array<double, 2>> exit_px;
  Masks masks;

  /// Expected radius range in pixels for the detector: [min, max].
  std::array<double, 2> radius_range_px() const;
  /// Throws ConfigError (naming the field and value) on impossible values.
  void validate(const std::string& where) const;
};

/// Overrides from the command line (--mm-per-px, --fps, --diameter-mm, --exit-px X,Y).
struct CalibrationOverrides {
  std::optional<double> mm_per_px, fps, diameter_mm;
  std::optional<std::array<double, 2>> exit_px;
};

/// Keys read (all optional, defaults above):
///   camera.mm_per_px, camera.fps, particles.diameter_mm, particles.diameter_range_mm = [lo, hi],
///   cell.exit_px = [x, y], cell.polygon_px = [x0, y0, ...],
///   mask.exclude_circles_px = [[cx, cy, r], ...], mask.exclude_polygons_px = [[x0, y0, ...], ...]
Calibration load_calibration(const Config& config);
/// The keys above ([camera], [particles], [cell], [mask]), for Config::reject_unknown_keys.
const KnownKeys& known_keys();
Calibration apply(Calibration c, const CalibrationOverrides& o);
/// Parses "X,Y" (pixels); throws ConfigError naming the flag.
std::array<double, 2> parse_point(const std::string& text, const std::string& flag);

/// Exit centre used for a frame of the given size: the configured one, or the
/// bottom centre ((width - 1) / 2, height - 0.5), i.e. the bottom edge of the image.
std::array<double, 2> resolve_exit_px(const Calibration& c, int frame_width, int frame_height);

/// Pixel tracks -> physical trajectories (mm, s). `frame_width/height` resolve a
/// missing exit position. info.extra gets the calibration actually used.
Trajectories to_physical(const PixelTracks& tracks, const Calibration& c, int frame_width, int frame_height,
                         RunInfo info);

/// Physical trajectories -> pixel tracks (inverse of to_physical; frame numbers
/// kept, ids become particle numbers). Used to render DEM runs as footage.
PixelTracks to_pixels(const Trajectories& t, const Calibration& c, int frame_width, int frame_height);

/// Calibration as JSON (for /parameters and run.json); `exit_px` resolved and
/// flagged "exit_px_source": "config" or "bottom-centre default".
nlohmann::json to_json(const Calibration& c, int frame_width, int frame_height);
/// Reads back what to_json wrote (e.g. from tracks.h5 /parameters).
Calibration calibration_from_json(const nlohmann::json& j, const std::string& where);

/// What the physical columns of a track table say its calibration was: the
/// rows fitted to x_mm = s (x - exit_x), y_mm = s (y - exit_y) with one scale
/// s (from whichever axis has a spread; both must agree) and
/// time_s = t0 + frame / fps (the law of to_physical, where t0 = 0). A part is
/// absent when the rows cannot tell it (a single frame; no spread in x nor y)
/// or do not follow the law (a residual above 1e-6 of the column's range);
/// `problems` says which and why.
struct ColumnCalibration {
  std::optional<double> mm_per_px, fps;
  std::optional<std::array<double, 2>> exit_px;
  double t0_s = 0;  ///< time_s of frame 0 on the fitted line (0 as to_physical writes it)
  std::vector<std::string> problems;
};
/// `mm` parallel to `px` (same rows, same order, as read_tracks_csv returns them).
ColumnCalibration calibration_of_columns(const PixelTracks& px, const Trajectories& mm);

/// Auto-scale: mm_per_px = diameter_mm / median detected diameter (px).
/// Throws InputError when there are no detections.
double auto_scale_mm_per_px(const std::vector<double>& radii_px, double diameter_mm);

/// One-line human summary, printed by every command ("scale 0.26 mm/px, 500 fps, ...").
std::string summary(const Calibration& c, int frame_width, int frame_height);

}  // namespace ptv::calib
