#pragma once
// Track tables as CSV (trackpy column names). The CSV format itself: ptv/core/csv.hpp.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ptv/core/tables.hpp"

namespace ptv::io {

/// Header: frame,particle,x,y,r[,time_s,x_mm,y_mm] ; x, y, r in px, time_s in s,
/// x_mm, y_mm in mm (physical frame); full double precision (%.17g); rows as
/// given (sorted by frame, particle). `physical` may be null; if given it must
/// be parallel (same rows, same order: to_physical sorts by (frame,id) like
/// PixelTracks) — checked, InputError otherwise. The file is written atomically.
/// PixelTrackPoint::quality is not written (not part of the trackpy table).
void write_tracks_csv(const std::filesystem::path& path, const PixelTracks& tracks,
                      const Trajectories* physical = nullptr);

/// The same file written as its rows arrive (write_tracks_csv is this writer
/// given the whole table): rows go out through a 1 MB buffer into PATH.tmp-*,
/// renamed into place by commit(); a writer destroyed before commit() removes
/// the temporary, so no file that looks complete is left by a failed run.
class TracksCsvWriter {
 public:
  /// `physical`: with the time_s,x_mm,y_mm columns.
  TracksCsvWriter(const std::filesystem::path& path, bool physical);
  ~TracksCsvWriter();
  TracksCsvWriter(const TracksCsvWriter&) = delete;
  TracksCsvWriter& operator=(const TracksCsvWriter&) = delete;

  /// The next rows of the table (the caller keeps them sorted by (frame,
  /// particle)); `physical` parallel to `points`, given iff the writer has the
  /// physical columns (same size as `points`). InputError naming the file and the row (counted from
  /// the first row written) on non-finite values or tables not parallel.
  void append(const PixelTrackPoint* points, std::size_t n, const TrajectoryPoint* physical = nullptr);
  void append(const PixelTracks& points, const std::vector<TrajectoryPoint>* physical = nullptr);
  /// Rows written so far.
  std::size_t rows() const;
  /// Writes what is buffered and renames the file into place.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct TracksCsv {
  PixelTracks pixels;
  std::optional<Trajectories> physical;  ///< when time_s,x_mm,y_mm columns present
  std::vector<std::string> columns;      ///< the header as read ("" for pandas' unnamed index column)
  bool has_radius = true;                ///< false: no r column (trackpy), PixelTrackPoint::r left 0
};

/// Reads columns by name: frame, particle, x, y required; r optional (trackpy
/// writes none); extra columns (trackpy's mass, size, ...; pandas' unnamed
/// index column) ignored; a "quality" column is read if present. physical->frame_interval_s is the smallest positive time step per
/// frame step found (0 if it cannot be known). physical radius r_mm is left 0
/// (the CSV has no mm radius). Errors name file, line, column.
TracksCsv read_tracks_csv(const std::filesystem::path& path);

}  // namespace ptv::io
