#pragma once
// What a finished silo run gives its user, in physical units (mm, s, g):
// the flow rate from the flow windows, region-A statistics of the camera-rate
// positions (through ptv::analysis, the same code as footage), the
// instantaneous-velocity Tgx (labelled: not camera-comparable), clogs,
// numerics, the run's metadata and the nominal camera it is seen through.
// `ptv simulate` and the Python module only wire this to files.
//
// Target ptv::dem_summary (dem + analysis); ptv::dem itself stays core-only.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/cell_outline.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/core/units.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem/scene.hpp"

namespace ptv::dem {

/// RunInfo of a DEM run: source_kind "dem", scene, shape, W = exit spheres x d,
/// L (absent without obstacle), seed; extra = contact constants, dt, t_c, threads.
RunInfo run_info(const Scene& scene, int threads);

/// The camera the DEM is seen through (scene [camera]: the paper's 0.26 mm/px,
/// 832 x 880 px by default) at the DEM's exact frame rate. The exit centre sits
/// at the bottom centre of the frame, as the calibration assumes without an
/// exit position: exit_px = ((width - 1)/2, height - 0.5).
struct NominalCamera {
  double mm_per_px = units::paper_mm_per_px;
  int width_px = 832, height_px = 880;
  std::array<double, 2> exit_px{415.5, 879.5};  ///< px (x right, y down)
  double fps = units::paper_fps;                ///< 1 / frame interval of the run
  double diameter_mm = units::paper_diameter_mm;
};
NominalCamera nominal_camera(const Scene& scene, double frame_interval_s);

/// Flow rate over the flow windows: exits inside the windows / total window time.
struct FlowRate {
  std::optional<double> q_grains_s, q_g_s;  ///< absent without a flow window
  double window_total_s = 0;
  std::int64_t window_exits = 0;
};
FlowRate flow_rate(const RunResult& result, double grain_mass_g);

/// The run's clogs (time_s, last_exit_s, type, grains_left, kicked) and flow
/// windows (t0_s, t1_s, exits) as JSON arrays, as summary.json and the Python
/// module list them.
nlohmann::json clogs_json(const RunResult& result);
nlohmann::json flow_windows_json(const RunResult& result);

/// summary.json of a finished run (keys in docs/dem.md, "Outputs"). Reads the
/// run's frame log for the statistics; echoes the effective scene and its
/// --set overrides.
nlohmann::json summarise(const SiloRun& run);

/// The /parameters of the run's trajectories.h5 (`ptv simulate`): run, scene,
/// the DEM's sampling (frame steps and interval, units, flow windows), the cell
/// outline and the nominal camera as a calibration (no exit_px: the
/// calibration's bottom-centre default is the nominal camera's exit).
nlohmann::json trajectories_parameters(const SiloRun& run, const RunInfo& info);

/// loadcell.csv (time_s,mass_g) and exit_counts.csv (time_s,grain_id,exited)
/// of a run, numbers to 17 significant digits.
std::string loadcell_csv(const RunResult& result);
std::string exit_counts_csv(const RunResult& result);

/// Walls, floor and obstacle spheres in the physical frame (mm, y down, origin
/// at the exit centre on the floor surface), for the field figures of `ptv stats`
/// (trajectories.h5 /parameters/geometry_mm).
CellOutline cell_outline(const Scene& scene);

}  // namespace ptv::dem
