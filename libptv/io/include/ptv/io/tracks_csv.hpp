#pragma once
// Track tables as CSV (trackpy column names) and a small generic CSV reader.
#include <cstddef>
#include <filesystem>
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

struct TracksCsv {
  PixelTracks pixels;
  std::optional<Trajectories> physical;  ///< when time_s,x_mm,y_mm columns present
};

/// Reads columns by name (extra columns ignored; a "quality" column is read if
/// present). physical->frame_interval_s is the smallest positive time step per
/// frame step found (0 if it cannot be known). physical radius r_mm is left 0
/// (the CSV has no mm radius). Errors name file, line, column.
TracksCsv read_tracks_csv(const std::filesystem::path& path);

/// Generic numeric CSV (header row, comma separated): used by load-cell and runs tables.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  ///< each row has columns.size() cells
  std::string where;                           ///< file name
  /// Index of a column; throws InputError naming file and column.
  std::size_t column(const std::string& name) const;
  /// Parses cell (row, col) as a double (whole cell must parse, finite);
  /// throws InputError naming file, line, column, value. Empty -> throws (no NaN).
  double number(std::size_t row, std::size_t col) const;
  /// File line number (1-based) of data row `row`.
  std::size_t line_of(std::size_t row) const;
  std::vector<std::size_t> lines;  ///< file line of each row (blank lines and comments skipped)
};

/// Reads a comma separated file: first non-empty line is the header; blank
/// lines and lines starting with '#' are skipped; cells are trimmed; quotes are
/// not supported (a cell containing '"' is an error). A row with a different
/// number of cells than the header throws InputError naming file and line.
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace ptv::io
