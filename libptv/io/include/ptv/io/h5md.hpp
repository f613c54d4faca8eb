#pragma once
// HDF5 output and input following H5MD 1.1 (https://www.nongnu.org/h5md/).
// This module is the only one that includes HDF5; the headers here do not.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/tables.hpp"

namespace ptv::io {

struct H5mdOptions {
  std::string author = "libptv user";
  std::string creator = "libptv";
  std::string creator_version = "0.1.0";
  /// s; the nominal interval (1/fps), stored as attribute `frame_interval_s` on
  /// /particles/grains. step and time are written per frame (H5MD explicit
  /// mode), so irregular times (a frame selection, DEM sampling) are exact.
  double frame_interval_s = 0.002;
  bool with_pixels = false;         ///< adds /particles/grains/position_px (px)
  bool with_instantaneous_velocity = false;  ///< adds velocity_instantaneous (mm/s), labelled
  std::array<double, 2> box_mm{0, 0};        ///< mm; edges of the field, informational
};

/// Streaming H5MD 1.1 writer: /h5md (version [1,1], author, creator, the units
/// module); /particles/grains/{box, position (mm, physical frame), radius (mm),
/// id (int64, fill -1), [position_px, radius_px (px), quality],
/// [velocity_instantaneous (mm/s)]} each with step/time/value; time-dependent
/// value datasets are chunked and extensible [n_frames, n_slots(, 2)]; slots
/// reused: a particle keeps its slot while it is in view, a freed slot is
/// reused by a new id, id/value maps slot->track id (fill -1), so memory and
/// file size follow particles in view (docs/io.md says how to read a track
/// back). Units in a `unit` attribute on value and time ("mm", "s", "mm s-1");
/// pixel elements have none (px is not an H5MD unit) and say px in a
/// `description`. Writes to PATH.tmp-* and renames on close() (a writer
/// destroyed without close() removes the temporary).
class H5mdWriter {
 public:
  H5mdWriter(const std::filesystem::path& path, const H5mdOptions& options);
  ~H5mdWriter();
  H5mdWriter(const H5mdWriter&) = delete;
  H5mdWriter& operator=(const H5mdWriter&) = delete;

  /// /parameters: the JSON object is written as nested groups with scalar/array
  /// datasets (strings as strings), AND the whole JSON text as /parameters/json
  /// (string dataset) so it round-trips exactly.
  void set_parameters(const nlohmann::json& parameters);
  /// One frame: points all share frame and time_s (s). px (optional) parallel to
  /// points; vx/vy (mm/s) optional parallel. Frames must increase.
  void append_frame(std::int64_t frame, double time_s, const std::vector<TrajectoryPoint>& points,
                    const std::vector<PixelTrackPoint>* px = nullptr,
                    const std::vector<double>* vx_inst_mm_s = nullptr,
                    const std::vector<double>* vy_inst_mm_s = nullptr);
  /// A time-independent observable: the dataset /observables/NAME (an H5MD
  /// element; NAME may contain '/' for subgroups, and no part of it may be
  /// step, time or value). values row-major with the given shape ({} = scalar);
  /// unit in the H5MD units module's notation ("mm s-1", "g", "" for none).
  void write_observable(const std::string& name, const std::vector<double>& values,
                        const std::vector<std::size_t>& shape, const std::string& unit);
  /// A time-dependent observable: /observables/NAME/{step, time (s), value
  /// (unit)}, one value per time (e.g. the load-cell mass, the grains out).
  /// Times must not decrease; step defaults to the sample index 0, 1, ...
  void write_observable_series(const std::string& name, const std::vector<double>& time_s,
                               const std::vector<double>& values, const std::string& unit,
                               const std::vector<std::int64_t>& step = {});
  void write_observable_series(const std::string& name, const std::vector<double>& time_s,
                               const std::vector<std::int64_t>& values, const std::string& unit,
                               const std::vector<std::int64_t>& step = {});
  /// Flushes, closes and renames the temporary into place. Throws on failure.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes a whole Trajectories (sorted by (frame, id)); `pixels` optional and
/// parallel to t.points (adds position_px). Instantaneous velocities are written
/// when present in t and options.with_instantaneous_velocity is set.
void write_trajectories_h5(const std::filesystem::path& path, const Trajectories& t, const PixelTracks* pixels,
                           const nlohmann::json& parameters, const H5mdOptions& options);

struct H5Trajectories {
  Trajectories trajectories;
  PixelTracks pixels;         ///< empty if none stored
  nlohmann::json parameters;  ///< from /parameters/json
};

/// Reads what the writer wrote (and h5py-written files of the same layout).
/// Errors name file and dataset. Sets trajectories.info from parameters["run"]
/// if present (run_info_from_json), frame_interval_s from the time step.
H5Trajectories read_trajectories_h5(const std::filesystem::path& path);

/// A results file (e.g. stats.h5), H5MD 1.1: /h5md (author and creator from
/// `options`), /parameters like above, then each dataset at its path, which
/// must be under observables/ (e.g. "observables/region_a/tgx": a
/// time-independent H5MD element) with shape and a unit attribute (units
/// module notation); scalars have shape {}.
struct H5Dataset {
  std::string path;
  std::vector<double> values;
  std::vector<std::size_t> shape;
  std::string unit;
};
void write_results_h5(const std::filesystem::path& path, const nlohmann::json& parameters,
                      const std::vector<H5Dataset>& datasets, const H5mdOptions& options = {});

/// Reads back the datasets of a results file (all numeric datasets outside
/// /parameters), for tests and the compare step. Errors name file and dataset.
std::vector<H5Dataset> read_results_h5(const std::filesystem::path& path, nlohmann::json* parameters = nullptr);

/// An h5dump -H style outline of any HDF5 file: groups, datasets with type and
/// shape, attributes with their values (short ones). For `ptv probe` and docs.
std::string h5_outline(const std::filesystem::path& path);

}  // namespace ptv::io
