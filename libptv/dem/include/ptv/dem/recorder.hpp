#pragma once
// The one place where DEM units become physical units (docs/dem.md, "Units and frames"):
//   x_mm = (x - x_axis) d_mm              origin at the exit centre
//   y_mm = -(y - y_floor_surface) d_mm    y DOWN, floor surface = top of the floor spheres
//   t_s  = (t - t_open) sqrt(d/g)         time 0 when the exit opens
//   v_mm_s = v sqrt(g d) (vy sign flipped), r_mm = r d_mm
// and an append-only binary log of camera-rate frames (resumable by offset).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "ptv/core/tables.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/dem/silo.hpp"
#include "ptv/dem/world.hpp"

namespace ptv::dem {

struct PhysicalFrame {
  std::int64_t frame = 0;
  double time_s = 0;
  std::vector<TrajectoryPoint> points;   ///< sorted by id
  std::vector<double> vx_mm_s, vy_mm_s;  ///< instantaneous, parallel to points
};

class Recorder {
 public:
  Recorder(const Scene& scene, const SiloGeometry& geometry);
  double x_mm(double x) const { return (x - x_axis_) * d_mm_; }
  double y_mm(double y) const { return -(y - y_floor_) * d_mm_; }
  double time_s(double t, double t_open) const { return (t - t_open) * t_unit_; }
  /// Grains in view (below view_height_mm above the floor, or all), sorted by id.
  PhysicalFrame frame(const World& world, std::int64_t index, double t_open) const;

 private:
  double x_axis_, y_floor_, d_mm_, t_unit_, v_unit_, y_view_max_;
};

/// Binary frame log: per frame int64 frame, double time_s, uint64 n, then n x
/// (int64 id, x_mm, y_mm, r_mm, vx_mm_s, vy_mm_s).
class FrameLogWriter {
 public:
  /// Opens for appending after truncating to `offset` bytes (0: a new file).
  FrameLogWriter(const std::filesystem::path& path, std::uint64_t offset);
  void append(const PhysicalFrame& f);
  void flush();
  std::uint64_t offset() const { return offset_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;
};

class FrameLogReader {
 public:
  explicit FrameLogReader(const std::filesystem::path& path);
  /// False at the end of the log.
  bool next(PhysicalFrame& f);

 private:
  std::filesystem::path path_;
  std::ifstream in_;
};

}  // namespace ptv::dem
