#pragma once
// Inside ptv_pipeline: the stages of `ptv tradeoff` that run the DEM
// (tradeoff_velocity.cpp, tradeoff_dem.cpp) and the silo run they share
// (tradeoff_silo.cpp). tradeoff.cpp calls them; they do not call it.
#include <cstddef>
#include <string>
#include <vector>

#include "ptv/core/output_dir.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/tradeoff/tradeoff.hpp"

namespace ptv::tradeoff::detail {

/// t_c/dt of the velocity stage's silo, and the DEM stage's recording rate
/// (the paper's camera): used by the stages and named in tradeoff.json.
inline constexpr double kVelocityStepsPerCollision = 50;
inline constexpr double kDemStageFps = 500;

/// One finished silo run of the tradeoff stages.
struct SiloRunResult {
  double kn = 0, dt_s = 0, t_c_over_dt = 0;
  double simulated_s = 0;        ///< fill + discharge, s
  double cpu_s = 0, wall_s = 0;  ///< construction + run, this process, one thread
  double grain_steps = 0;
  std::int64_t frames = 0;       ///< recorded frames
  double frame_interval_s = 0;   ///< exact, s
  double q_grains_s = TradeoffRow::kNaN, q_stderr_grains_s = TradeoffRow::kNaN;
  double phi = TradeoffRow::kNaN, phi_stderr = TradeoffRow::kNaN;
  double tgx_mm2_s2 = TradeoffRow::kNaN, tgx_stderr_mm2_s2 = TradeoffRow::kNaN;
  int clogs = 0;                 ///< clogs met (each followed by an unclog kick)
  /// With `keep_frames`: the recorded frames inside the flow windows, with the
  /// DEM's instantaneous velocities (vx/vy_instantaneous_mm_s).
  Trajectories frames_in_window;
};

/// Runs `silo` at Hertz `kn` (m g/d^2) and t_c/dt = steps_per_collision,
/// recording at `fps`, in a temporary work folder removed afterwards; Q, phi
/// and Tgx as `ptv simulate`'s summary.json has them (dem::summarise).
SiloRunResult run_silo(const TradeoffSilo& silo, double kn, double steps_per_collision, double fps,
                       double discharge_s, std::uint64_t seed, bool keep_frames);

std::vector<TradeoffRow> measure_velocity_stage(const VelocityStageOptions& o, bool quiet);
std::vector<TradeoffRow> measure_dem_stage(const DemStageOptions& o, bool quiet);

/// Pareto marks of rows [begin, end) of one stage and appearance (definitions in tradeoff.hpp).
void mark_pareto_velocity(std::vector<TradeoffRow>& rows, std::size_t begin, std::size_t end);
void mark_pareto_dem(std::vector<TradeoffRow>& rows, std::size_t begin, std::size_t end);

/// OUT/tradeoff_velocity.png and OUT/tradeoff_dem.png (nothing when the stage has no rows).
void plot_velocity_stage(const std::vector<TradeoffRow>& rows, const OutputDir& out);
void plot_dem_stage(const std::vector<TradeoffRow>& rows, const OutputDir& out);

}  // namespace ptv::tradeoff::detail
