#pragma once
// The data tables that flow between modules (see ARCHITECTURE.md).
//
//   Detection        one particle found in one frame, pixels
//   PixelTracks      detections linked into tracks, pixels and frame numbers
//   Trajectories     physical trajectories, mm and s, PTV and DEM alike
//
// Pixel and physical tables are distinct types so that mixing units is a
// compile error. Velocities are never stored as the primary data: analysis
// derives them from positions and time_s, the only thing footage has, so a
// simulation goes through the same estimator as footage (compare like with like).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/config.hpp"

namespace ptv {

/// One detected particle in one frame. Pixel convention: pixel (row i, col j)
/// has its centre at x = j, y = i; origin top-left, y down.
struct Detection {
  double x = 0;        ///< column, px
  double y = 0;        ///< row, px
  double r = 0;        ///< radius, px
  double quality = 0;  ///< detector-specific score in [0, 1]; higher is better
};

/// All detections of one frame.
struct FrameDetections {
  std::int64_t frame = 0;  ///< frame number in the source sequence
  std::vector<Detection> detections;
};

/// One row of a pixel track table (trackpy's columns: frame, particle, x, y).
struct PixelTrackPoint {
  std::int64_t frame = 0;
  std::int64_t particle = 0;  ///< track id, stable over the track's life, >= 0
  double x = 0;               ///< px
  double y = 0;               ///< px
  double r = 0;               ///< px
  double quality = 0;
  bool operator==(const PixelTrackPoint&) const = default;  ///< every field equal (exactly)
};

/// Rows sorted by (frame, particle).
using PixelTracks = std::vector<PixelTrackPoint>;

/// Metadata of a run, written with every output (run.json and /parameters), so
/// later steps (series figures, comparisons) read shape, W and L from there.
struct RunInfo {
  std::string source_kind;              ///< "footage", "dem", "synthetic", "lammps"
  std::string source;                   ///< footage path or scene file
  std::string obstacle_shape = "none";  ///< none, circle, triangle, inverted_triangle, bar
  std::optional<double> exit_width_mm;       ///< W
  std::optional<double> obstacle_height_mm;  ///< L (gap exit -> obstacle's lowest point)
  std::optional<std::uint64_t> seed;
  nlohmann::json extra = nlohmann::json::object();  ///< kn, dt, ... free-form, echoed verbatim
};

/// The obstacle shapes a run may have (none, circle, triangle, inverted_triangle, bar).
const std::vector<std::string>& obstacle_shapes();

nlohmann::json to_json(const RunInfo& info);
/// Throws InputError naming `where` and the field when a field has the wrong type
/// or an impossible value (validate below).
RunInfo run_info_from_json(const nlohmann::json& j, const std::string& where);
/// [run] obstacle_shape, exit_width_mm (W), obstacle_height_mm (L) of a
/// config, validated (ConfigError naming the key). Absent keys keep the defaults.
RunInfo run_info_from_config(const Config& config);
/// The [run] keys above, for Config::reject_unknown_keys.
const KnownKeys& run_info_known_keys();
/// Throws ConfigError naming `where` and the field unless the shape is one of
/// obstacle_shapes() and W and L, when known, are finite and > 0 mm.
void validate(const RunInfo& info, const std::string& where);

/// One sample of a physical trajectory. Physical frame (as in the paper): mm,
/// origin at the exit centre on the bottom wall, x right, y positive DOWNWARD
/// (gravity), so everything inside the silo has y < 0.
struct TrajectoryPoint {
  std::int64_t frame = 0;  ///< sample index (camera frame, or DEM record index)
  double time_s = 0;       ///< actual time of the sample, s
  std::int64_t id = 0;     ///< particle / track id, >= 0
  double x_mm = 0;
  double y_mm = 0;
  double r_mm = 0;
  bool operator==(const TrajectoryPoint&) const = default;  ///< every field equal (exactly)
};

/// A table of physical trajectories: what PTV and DEM both produce and the
/// statistics consume. `points` sorted by (frame, id); a frame's points share
/// one time_s.
struct Trajectories {
  std::vector<TrajectoryPoint> points;
  double frame_interval_s = 0;  ///< nominal sampling interval (1/fps), s; > 0
  RunInfo info;
  /// Optional instantaneous velocities from a simulation, parallel to points
  /// (mm/s, same frame). Labelled as instantaneous wherever reported; never used
  /// for the camera-comparable statistics.
  std::vector<double> vx_instantaneous_mm_s, vy_instantaneous_mm_s;
};

/// Sorts by (frame, id), keeping any instantaneous-velocity columns aligned.
void sort_canonical(Trajectories& t);

/// Largest |x_mm|, |y_mm| a table may hold (1000 km): far beyond any silo, and
/// small enough that differences over any frame interval stay finite.
inline constexpr double kMaxCoordinateMm = 1e9;

/// Throws InputError (prefixed by `where`) on NaN/inf or absurd (> kMaxCoordinateMm) coordinates or times,
/// negative ids, duplicate (frame, id), non-positive frame interval, unsorted
/// rows, or a frame whose points disagree on time_s.
void validate(const Trajectories& t, const std::string& where);

}  // namespace ptv
