#pragma once
// Reader of LAMMPS text dumps (`dump custom ... id x y vx vy radius`) of the
// silo of bench/lammps/silo.in, converted to the physical frame (mm, origin at the exit centre, y down; ARCHITECTURE.md).
//
// LAMMPS runs in units lj with d = m = g = 1 and y up, the floor surface at
// y = 0 and the exit centred on x = 0. The conversion (bench/lammps/README.md):
//
//   time_s = step * dt * sqrt(d/g)          sqrt(d/g) = sqrt(d_mm 1e-3 / g) s
//   x_mm   =  x * d_mm
//   y_mm   = -y * d_mm                      (physical y points down)
//   r_mm   = radius * d_mm
//   vx_mm_s = vx * sqrt(g d),  vy_mm_s = -vy * sqrt(g d)   (instantaneous)
//
// Parsing streams line by line; every error (truncated block, wrong atom count,
// missing column, NaN) is an InputError naming file, line and value.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "ptv/core/tables.hpp"
#include "ptv/core/units.hpp"

namespace ptv::lammps {

struct DumpOptions {
  double dt = 0;                  ///< LAMMPS time step, sqrt(d/g) (not in the dump: from the log or input); > 0
  double d_mm = units::paper_diameter_mm;             ///< the grain diameter d in mm (LAMMPS length unit)
  double g_m_s2 = 9.80665;        ///< gravity, m/s^2 (sets the time unit sqrt(d/g))
  /// s; nominal sampling interval. Absent: from the first two frames' steps
  /// (a dump with a single frame then needs it).
  std::optional<double> frame_interval_s;

  double time_unit_s() const;     ///< sqrt(d/g), s
  double velocity_unit_mm_s() const;  ///< sqrt(g d), mm/s
};

/// One dump block converted to the physical frame, rows sorted by id.
struct DumpFrame {
  std::int64_t step = 0;          ///< LAMMPS TIMESTEP
  double time_s = 0;              ///< step * dt * sqrt(d/g), s
  std::vector<TrajectoryPoint> points;  ///< frame = block index (0, 1, ...), id = LAMMPS atom id
  /// Instantaneous DEM velocities, mm/s, parallel to points; empty when the
  /// dump has no vx/vy columns. Not camera-comparable: a camera sees displacements between frames, not instantaneous velocities.
  std::vector<double> vx_mm_s, vy_mm_s;
};

/// Streaming reader: one block per next().
class DumpReader {
 public:
  /// Throws InputError when the file cannot be opened, ConfigError on bad options.
  DumpReader(const std::filesystem::path& path, const DumpOptions& options);
  /// Reads the next block into `frame`; false at a clean end of file.
  bool next(DumpFrame& frame);
  const std::filesystem::path& path() const { return path_; }
  /// Whether the ATOMS header had vx and vy (known after the first next()).
  bool has_velocities() const { return col_vx_ >= 0 && col_vy_ >= 0; }

 private:
  bool getline_(std::string& line);  // counts lines
  [[noreturn]] void fail_(const std::string& what) const;
  std::string expect_item_(const std::string& item);
  void parse_atoms_header_(const std::string& line);
  /// TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS and ATOMS of the next block; false at a clean end of file.
  bool read_block_header_(std::int64_t& step, std::int64_t& n_atoms);
  /// The block's n atom rows into frame (points, velocities), in file order.
  void read_atoms_(std::int64_t n, DumpFrame& frame);

  std::filesystem::path path_;
  DumpOptions options_;
  std::ifstream in_;
  std::int64_t line_no_ = 0;
  std::int64_t block_ = 0;
  std::int64_t last_step_ = -1;
  std::string header_;  // the first ATOMS header (all blocks must agree)
  int n_cols_ = 0, col_id_ = -1, col_x_ = -1, col_y_ = -1, col_r_ = -1, col_vx_ = -1, col_vy_ = -1;
};

/// Reads a whole dump into physical trajectories (sorted by (frame, id),
/// info.source_kind "lammps", info.source = path, info.extra with dt, d_mm,
/// time and velocity units). Instantaneous velocities go into
/// vx/vy_instantaneous_mm_s when the dump has them. Throws InputError on an
/// empty dump or any malformed block.
Trajectories read_dump(const std::filesystem::path& path, const DumpOptions& options);

}  // namespace ptv::lammps
