#pragma once
// A load-cell series: discharged mass (g) against time (s), as read from CSV.
//
// Input is either a calibrated series (columns time_s, mass_g) or a raw
// load-cell signal with a linear calibration mass_g = gain * (raw - offset).
// Rows with a NaN or empty time/mass cell are dropped and counted (never
// passed on as numbers); time must increase strictly (InputError naming the
// line otherwise).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ptv/core/config.hpp"

namespace ptv::flow {

struct SeriesReadOptions {
  std::string time_column = "time_s";  ///< time column name (values in s)
  std::string mass_column = "mass_g";  ///< calibrated mass column (g); used when signal_column is empty
  std::string signal_column;           ///< raw load-cell column (any unit); when set, mass = gain*(raw-offset)
  double offset = 0.0;                 ///< raw reading at zero load (raw units)
  double gain = 1.0;                   ///< g per raw unit (must be finite and non-zero)
  /// Raw reading at which the load cell saturates (flat top); samples with
  /// raw >= saturation_raw (gain > 0) are flagged saturated. Unset: none.
  std::optional<double> saturation_raw;
  /// Calibrated mass (g) at which the cell saturates; samples >= it are flagged.
  std::optional<double> saturation_g;
};

struct MassSeries {
  std::vector<double> time_s;           ///< s, strictly increasing
  std::vector<double> mass_g;           ///< g, finite
  std::vector<unsigned char> saturated;  ///< 1 where the reading is at the saturation level
  std::vector<std::size_t> lines;       ///< source line of each sample (0 when not from a file)
  std::size_t dropped_nan = 0;          ///< rows dropped for a NaN/empty time or mass
  std::vector<std::size_t> dropped_lines;  ///< their file lines (first 20)
  std::string source;                   ///< file name or "synthetic", for messages
  std::size_t size() const { return time_s.size(); }
};

/// Reads a series from CSV (see file comment). Throws InputError naming the
/// file, line and value for unparsable cells, decreasing or repeated time,
/// missing columns, fewer than 2 valid rows, or more than half the rows NaN.
MassSeries read_mass_series(const std::filesystem::path& path, const SeriesReadOptions& options = {});

/// Builds a series from arrays (same validation and NaN dropping as the reader).
MassSeries make_series(std::vector<double> time_s, std::vector<double> mass_g, std::string source = "series",
                       std::optional<double> saturation_g = std::nullopt);

/// [loadcell] time_column, mass_column, signal_column, offset, gain,
/// saturation_raw, saturation_g. Absent keys keep the defaults above.
SeriesReadOptions series_options_from_config(const Config& config);

/// Writes time_s,mass_g at full precision (atomically).
void write_mass_series(const std::filesystem::path& path, const MassSeries& series);

}  // namespace ptv::flow
