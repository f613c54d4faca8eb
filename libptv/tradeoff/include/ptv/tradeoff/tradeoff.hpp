#pragma once
// What accuracy costs in time (`ptv tradeoff`): footage with known truth is
// rendered here (libptv/synth: a flowing dense packing, back-lit and
// front-lit) or given, each detection mode runs the detect+link chain on it,
// and each is scored against the truth and timed (CPU and wall, this machine,
// this run); then the linker alone, with prediction and memory on and off, at
// the footage's frame rate and a half and a third of it. Times are compared as
// ratios to `balanced` in the same run.
//
// Two more stages need no footage: `velocity` (the velocity estimator against
// a DEM discharge's own instantaneous velocities, at the camera's frame rate
// and lower ones; src/tradeoff_velocity.cpp) and `dem` (the DEM's contact
// stiffness and time step against the stiffest affordable reference;
// src/tradeoff_dem.cpp). Every stage writes rows of the one TradeoffRow table;
// a field a stage does not measure is NaN (null in JSON, empty in CSV).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/output_dir.hpp"

namespace ptv::tradeoff {

/// A small silo of the embedded DEM (docs/dem.md; lengths in grain diameters d,
/// d = 6.35 mm), Hertz law with the paper's friction; gn follows the softening
/// rule (restitution kept when kn changes), dt = t_c / steps_per_collision;
/// unclog kicks on (a clog costs a kick, counted in the row, not the run).
struct TradeoffSilo {
  int grains = 1000;
  double box_width_d = 20, box_height_d = 70;
  int exit_spheres = 4;          ///< floor spheres removed: W = 4 d = 25.4 mm (the paper's W = 25 mm)
  double discharge_s = 4.0;      ///< simulated seconds after the exit opens
  double skip_initial_s = 0.3;   ///< s after opening left out of the flow window (start-up)
  std::uint64_t seed = 3;
};

/// Stage `velocity`: one DEM discharge recorded at `fps` with the DEM's
/// instantaneous velocities (the truth); positions kept every `frame_steps`
/// frame (a slower camera), without and with Gaussian position noise; each
/// estimator (central differences, Savitzky-Golay windows of order 2) scored
/// against the instantaneous velocities at the same samples.
struct VelocityStageOptions {
  TradeoffSilo silo;
  double kn = 2e5;                        ///< Hertz kn, m g/d^2 (the sample scenes'; paper 2e8)
  double fps = 500;                       ///< recording rate (the paper's camera)
  std::vector<int> frame_steps{1, 2, 4, 10};  ///< 500, 250, 125, 50 fps
  std::vector<int> sg_windows{5, 7, 9};   ///< Savitzky-Golay windows (points), order 2
  /// Position noise levels, px at mm_per_px, per coordinate, besides none:
  /// detection RMSEs of `ptv tradeoff`'s detection stage (fast/balanced ~0.05 px,
  /// Hough alone ~0.5 px).
  std::vector<double> noise_px{0.05, 0.5};
  double mm_per_px = 0.26;                ///< the paper's camera
};

/// Stage `dem`: the same silo (same seed) at each kn at t_c/dt =
/// reference_steps_per_collision, and at the cheapest kn at each other t_c/dt;
/// all compared with the reference, the stiffest kn at
/// reference_steps_per_collision (at t_c/dt = 50 the time step's own error is
/// small: docs/dem.md), and the reference again at seed + 1 (the run-to-run
/// scatter: differences below it are not resolved).
struct DemStageOptions {
  TradeoffSilo silo;
  std::vector<double> kn{2e5, 6.32e5, 2e6, 6.32e6, 2e7};  ///< Hertz kn, m g/d^2, at reference_steps_per_collision
  std::vector<double> steps_per_collision{10, 20, 100};   ///< t_c/dt, at kn.front() (the cheapest)
  double reference_steps_per_collision = 50;              ///< t_c/dt of the kn rows (the sample scenes' 50)
  /// The paper's kn over a short discharge only (its cost): kn.front() and
  /// kn.back() against short_window_kn (and it at seed + 1) over
  /// short_window_s; empty: not run.
  std::optional<double> short_window_kn = 2e8;
  double short_window_s = 0.7;
};

struct TradeoffOptions {
  int width_px = 832, height_px = 880;  ///< rendered frame size
  int n_frames = 10;                    ///< frames per appearance
  double r_px = 12.2;                   ///< disk radius (the default calibration's 6.35 mm at 0.26 mm/px)
  double phi = 0.80;                    ///< area fraction of the packing
  double max_speed_px_per_frame = 2.0;  ///< flow speed near the exit
  double noise_sigma = 0.01;            ///< additive noise, intensity units [0, 1]
  std::uint64_t seed = 1;
  bool quiet = false;                   ///< no progress on stderr
  /// Given footage instead of rendered (`--footage DIR --truth CSV`): any
  /// frame source open_frames reads, and its true positions (a tracks CSV:
  /// frame, particle, x, y px; the frame numbers of the source). Both or
  /// neither; the rendered-scene fields above are then unused but n_frames
  /// (at most this many frames are measured).
  std::filesystem::path footage, truth;
  /// Stages measured, in this order: detection, linking, velocity, dem.
  std::vector<std::string> stages{"detection", "linking", "velocity", "dem"};
  VelocityStageOptions velocity;
  DemStageOptions dem;
  /// --quick: 320 x 320 px, 4 frames; a 300-grain silo (12 d wide), 1.6 s of
  /// discharge; estimators central, sg5, sg9; kn 2e5 / 2e6 / 2e7 and t_c/dt
  /// 20 / 100 at 2e5; no short window (~25 CPU s, for the test suite).
  static TradeoffOptions quick();
};

/// The stage names: detection, linking, velocity, dem.
const std::vector<std::string>& tradeoff_stages();
/// "velocity,dem" -> {"velocity", "dem"}, in tradeoff_stages()' order.
/// ConfigError naming --stages and the value on an unknown or empty name.
std::vector<std::string> parse_stages(const std::string& list);

/// One setting of one stage: accuracy against the truth and its cost.
/// Stage "detection": a mode's detect+link per frame. Stage "linking": the
/// linker alone (prediction and memory on or off) on `balanced`'s detections
/// of the same footage, every frame or every 2nd / 3rd (a slower camera: larger
/// displacements). Stage "velocity" and "dem": see the fields below and
/// VelocityStageOptions / DemStageOptions. A field a stage does not measure
/// is NaN (absent identity_switches) and is written as null / empty.
struct TradeoffRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string stage = "detection";  ///< what is varied: detection | linking | velocity | dem
  /// detection, linking: back-lit | front-lit | the given footage's file name;
  /// velocity: "dem discharge, noise 0 px" | "..., noise 0.05 px" | ...; dem: "kn and dt" | "short window"
  std::string appearance;
  /// detection: fast | balanced | accurate | hough-only (method none, one pass:
  /// the baseline of Hough alone); velocity: central@500fps, sg5@250fps, ...;
  /// dem: "kn 2e+06, tc/dt 50", ... (" (reference)" on the reference)
  std::string setting;
  int frames = 0;                   ///< frames measured (dem: frames recorded at 500 fps)
  double particles_per_frame = kNaN;  ///< true particles in view (mean)
  double cpu_ms_per_frame = kNaN;   ///< process CPU time (all threads) of the stage's work, per frame
  double wall_ms_per_frame = kNaN;  ///< wall time in detect+link, per frame
  double first_frame_wall_ms = kNaN;  ///< the first frame alone (accurate learns the appearance there)
  double frames_per_s = kNaN;       ///< 1000 / wall_ms_per_frame
  double recall = kNaN, precision = kNaN;
  double rmse_px = kNaN;            ///< centre RMSE over matches, px
  double bias_x_px = kNaN, bias_y_px = kNaN;
  double cpu_time_vs_balanced = kNaN;  ///< cpu_ms_per_frame / balanced's on the same appearance (detection stage)
  int frame_step = 1;               ///< linking, velocity: every this many frames of the footage / recording (null for dem)
  double link_recall = kNaN;        ///< true links reproduced (synth::score_links), [0, 1]
  std::optional<std::size_t> identity_switches;  ///< detection, linking

  // Stage velocity (and the Tgx of stage dem).
  double fps = kNaN;                 ///< the positions' sampling rate, frames/s (exact, from the DEM's frame interval)
  double position_noise_mm = kNaN;   ///< Gaussian noise added to each coordinate, mm (standard deviation)
  std::int64_t velocity_samples = 0; ///< velocity samples in region A (velocity), scored
  double velocity_rmse_mm_s = kNaN;  ///< sqrt(<(vx - vx_inst)^2 + (vy - vy_inst)^2>) over region A samples, mm/s
  /// Tgx = <(Vx - <Vx>)^2> over region A and frames (analysis::region_stats),
  /// mm^2/s^2: velocity: from the estimator; dem: from positions at 500 fps, central differences
  double tgx_mm2_s2 = kNaN;
  double tgx_instantaneous_mm2_s2 = kNaN;  ///< velocity: the same samples with the DEM's instantaneous vx
  double tgx_bias = kNaN;            ///< velocity: tgx / tgx_instantaneous - 1 (dimensionless; < 0: the camera sees less)

  // Stage dem.
  double kn_mg_per_d2 = kNaN;        ///< Hertz kn in the DEM's units, m g / d^2 (the paper's 2e8)
  double dt_over_tc = kNaN;          ///< time step / collision time (grain-grain at 3 sqrt(g d))
  double dt_s = kNaN;                ///< time step, s
  double simulated_s = kNaN;         ///< fill + discharge, s of simulated time
  double cpu_s_per_sim_s = kNaN;     ///< process CPU s (one thread) per simulated s, fill + discharge
  double wall_s_per_sim_s = kNaN;    ///< wall s per simulated s (the machine's load shows here; compare CPU)
  double grain_steps_per_sim_s = kNaN;  ///< grains x steps per simulated s: the work, independent of the machine
  double q_grains_s = kNaN;          ///< flow rate over the flow window, grains/s
  double q_stderr_grains_s = kNaN;   ///< sqrt(exits) / window: Poisson counting error (an upper bound for a steady flow)
  double phi = kNaN, phi_stderr = kNaN;  ///< packing fraction in region A (block standard error)
  double tgx_stderr_mm2_s2 = kNaN;   ///< block standard error of tgx_mm2_s2
  double q_rel_diff = kNaN;          ///< (q - q_ref) / q_ref
  double phi_diff = kNaN;            ///< phi - phi_ref (absolute)
  double tgx_rel_diff = kNaN;        ///< (tgx - tgx_ref) / tgx_ref
  /// max(|q_rel_diff|, |phi_diff| / phi_ref, |tgx_rel_diff|): the dem stage's
  /// accuracy measure (0 for the reference), dimensionless
  double deviation = kNaN;
  std::optional<int> clogs;          ///< dem: clogs met, each followed by an unclog kick (0 in a clean run)

  /// On the Pareto front of its appearance and stage: no other row there is
  /// both cheaper and more accurate, each stage by its own measures:
  ///   detection: CPU ms/frame, centre RMSE at no lower recall;
  ///   linking: CPU ms/frame, link recall at no more switches, same frame step;
  ///   velocity: CPU ms/frame of the estimator, velocity RMSE at no larger
  ///     |tgx_bias|, same frame step (the camera's rate is given, the estimator chosen);
  ///   dem: CPU s per simulated s, deviation from the reference.
  /// "Dominated": another row is no worse in every measure and better in one.
  bool pareto = false;
};

/// Measures each selected stage: renders the footage (or reads the given one)
/// for detection and linking, runs the DEM for velocity and dem. ConfigError
/// when only one of footage / truth is given, or footage without the
/// detection or linking stage.
std::vector<TradeoffRow> run_tradeoff(const TradeoffOptions& options);

nlohmann::json to_json(const TradeoffRow& row);

/// OUT/tradeoff.csv, OUT/tradeoff.json (options and rows) and one figure per
/// stage measured: tradeoff.png (detection: centre RMSE against CPU ms/frame),
/// tradeoff_velocity.png, tradeoff_dem.png (skipped with a warning without gnuplot).
void write_tradeoff(const std::vector<TradeoffRow>& rows, const TradeoffOptions& options, const OutputDir& out);

}  // namespace ptv::tradeoff
