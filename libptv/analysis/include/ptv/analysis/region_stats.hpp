#pragma once
// Region A statistics of the paper ("Analyses of particle motions"): PDFs of
// Vx and Vy, granular temperatures Tgx and Tgy, packing fraction phi, each
// with a standard error from block averaging over frames.
//
// Input is only ptv::Trajectories (mm, s, y down): the same code serves
// footage (PTV) and simulation (DEM). See docs/analysis.md for formulas.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/analysis/alternation.hpp"
#include "ptv/analysis/velocity.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/geometry.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/core/units.hpp"

namespace ptv::analysis {

struct StatsParams {
  /// Region A, mm, physical frame: x in [-25, 25], y in [-h, 0] (y down).
  Rect region_mm{-25.0, 25.0, -30.0, 0.0};
  VelocityParams velocity;
  double pdf_bin_mm_s = 10.0;  ///< PDF bin width, mm/s; one bin is centred on 0
  /// PDF range [lo, hi] mm/s (widened to whole bins); absent: covers the data.
  std::optional<std::array<double, 2>> pdf_range_mm_s;
  /// Disk diameter for phi, mm. Set: every disk has this diameter (nominal
  /// monodisperse beads; detected radii are biased by the detector). Absent:
  /// each point's r_mm is used (must be > 0).
  std::optional<double> disk_diameter_mm = units::paper_diameter_mm;
  /// Field bin, mm; absent: one disk diameter (nominal, else median 2 r_mm).
  std::optional<double> field_bin_mm;
  /// Field extent, mm; absent: the data extent, edges on multiples of the bin from 0.
  std::optional<Rect> field_extent_mm;
  /// Standard errors: frames are cut into about this many blocks of consecutive frames.
  int n_blocks = 16;
  /// Overrides n_blocks: frames per block.
  std::optional<std::int64_t> block_frames;
  /// Alternate flow past the obstacle (alternation.hpp); set when the run has an obstacle.
  std::optional<AlternationParams> alternation;
  /// How the region was chosen (e.g. "height = L = 20 mm < 30 mm"); echoed in the output.
  std::vector<std::string> notes;
  /// Throws ConfigError naming the field on impossible values.
  void validate() const;
};

/// Reads [stats] keys (see docs/analysis.md) and the run's L:
///   stats.region_half_width_mm (25), stats.region_height_mm (30; h = min(h, L)
///   when L is known and stats.region_follows_L (true)), stats.pdf_bin_mm_s (10),
///   stats.pdf_range_mm_s = [lo, hi], stats.field_bin_mm, stats.smoothing
///   ("none" | "savitzky_golay"), stats.sg_window (5), stats.sg_order (2),
///   stats.max_gap_frames (3), stats.n_blocks (16), stats.block_frames,
///   stats.disk_radius ("nominal" | "measured"; nominal uses particles.diameter_mm, 6.35),
///   stats.alternation_line_y_mm (-L), stats.alternation_bin_s (0.1), stats.alternation_hysteresis (0.1).
/// Unknown stats.* keys are refused.
StatsParams stats_params(const Config& config, const RunInfo& run);
/// The [stats] keys (these and the time window's, time_window.hpp), for Config::reject_unknown_keys.
const KnownKeys& known_keys();

/// Histogram normalised to unit area over the samples inside its range.
struct Histogram {
  std::vector<double> edges_mm_s;      ///< bins + 1 edges, mm/s
  std::vector<std::int64_t> counts;    ///< samples per bin
  std::vector<double> density;         ///< counts / (n_in_range * width), s/mm
  /// Standard error of each density, s/mm, from block averaging over frames
  /// (as Tgx's); NaN where undefined (fewer than 2 blocks); empty when unknown.
  std::vector<double> density_stderr;
  std::int64_t n_outside_range = 0;    ///< samples beyond the edges (not in density)
};

struct RegionStats {
  Rect region_mm;
  std::int64_t n_samples = 0;            ///< velocity samples inside A, all frames
  std::int64_t n_frames = 0;             ///< frames of the table (phi average)
  std::int64_t n_frames_with_samples = 0;
  std::int64_t n_velocity_samples_total = 0;  ///< everywhere
  std::optional<double> mean_vx_mm_s, mean_vy_mm_s;
  std::optional<double> tgx_mm2_s2, tgx_stderr_mm2_s2;  ///< <(Vx - <Vx>)^2> over A and frames
  std::optional<double> tgy_mm2_s2, tgy_stderr_mm2_s2;
  std::optional<double> phi, phi_stderr;  ///< mean over frames of disk area in A / area(A)
  /// Mean |psi6| (order.hpp) over the grains whose centre is in A, all frames;
  /// standard error from blocks of frames. Absent without grains in A.
  std::optional<double> psi6_abs, psi6_abs_stderr;
  std::optional<double> psi6_neighbours_mean;  ///< mean |N_j| (0..6) over the same grains
  std::int64_t n_psi6_grains = 0;              ///< (grain, frame) pairs behind psi6_abs
  Histogram psi6_hist;                         ///< |psi6|, bins of 0.05 centred on 0, 0.05, ..., 1 (edges unitless)
  std::optional<Alternation> alternation;      ///< left/right passage past the obstacle (runs with an obstacle)
  Histogram pdf_vx, pdf_vy;
  std::vector<std::int64_t> frames;       ///< frame numbers, ascending
  std::vector<double> phi_per_frame;      ///< parallel to frames
  std::int64_t block_frames = 0;          ///< frames per block used for standard errors
  std::int64_t n_blocks = 0;
  double velocity_noise_gain = 0.5;       ///< G: Tgx bias = G sigma^2 / dt^2 (see velocity.hpp)
  double frame_interval_s = 0;
  std::vector<std::string> warnings;      ///< data-quality outcomes (empty region, ...)
};

/// The whole region-A analysis: velocities from positions, then statistics.
RegionStats region_stats(const Trajectories& t, const StatsParams& p);
/// Same, with velocity samples already computed (they must come from `t`'s
/// frames; samples of other frames are ignored with a warning).
RegionStats region_stats(const Trajectories& t, const std::vector<VelocitySample>& samples,
                         const StatsParams& p);

/// Packing fraction of one frame's disks in `region` (exact areas).
double packing_fraction(const std::vector<TrajectoryPoint>& frame_points, const Rect& region,
                        std::optional<double> disk_diameter_mm);

/// Histogram of values with bins of `bin` centred on multiples of `bin`,
/// covering `range` (widened to whole bins) or the data. With `block_of`
/// (parallel to values: the block of frames each value belongs to, < n_blocks)
/// the densities get block standard errors.
Histogram histogram(const std::vector<double>& values, double bin, std::optional<std::array<double, 2>> range,
                    const std::vector<std::size_t>* block_of = nullptr, std::size_t n_blocks = 0);

/// stats.json content: the observables (observables.hpp: phi, phi_stderr,
/// tgx_mm2_s2, ...), counts, region_mm, pdf_vx, pdf_vy, block settings,
/// method, notes, warnings, and "run" (to_json(RunInfo)). Absent values are JSON null.
nlohmann::json stats_json(const RegionStats& s, const StatsParams& p, const RunInfo& run);

}  // namespace ptv::analysis
