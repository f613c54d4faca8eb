#pragma once
// Conversions between Python objects and libptv types for the extension
// module: JSON, configs, keyword flags, table columns, images. Everything here
// runs with the GIL held; the results are plain C++ values that the bindings
// then hand to the library with the GIL released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ptv/core/config.hpp"
#include "ptv/core/tables.hpp"

namespace ptvpy {

namespace py = pybind11;

/// JSON text -> Python objects (json.loads), Python objects -> JSON (json.dumps).
py::object to_python(const nlohmann::json& j);
nlohmann::json from_python(py::handle o, const std::string& what);

/// A path from str or os.PathLike (os.fspath).
std::string path_of(py::handle o);

/// The configuration a call uses: `config` is None, a TOML file path or a dict
/// of TOML tables; `overlay` (a dict, may be empty) is laid over it key by key
/// (nested dicts merge). Messages name the file, "(config dict)" or
/// "... + keyword arguments". Bad values give ptv::ConfigError.
ptv::Config make_config(py::handle config, const py::dict& overlay);

/// Keyword flags passed down from the Python wrappers (None values already
/// dropped). Getters convert and name the keyword in a ConfigError.
class Flags {
 public:
  explicit Flags(py::dict d) : d_(std::move(d)) {}
  std::optional<double> number(const char* name);
  std::optional<std::int64_t> integer(const char* name);
  std::optional<std::string> text(const char* name);
  std::optional<std::array<double, 2>> pair(const char* name);
  bool flag(const char* name, bool fallback = false);
  /// Throws std::logic_error for keywords no getter asked for (a wrapper bug).
  void done() const;

 private:
  py::handle get(const char* name);
  py::dict d_;
  std::set<std::string> used_;
};

/// Columns (name -> 1-D array-like) of a track table, each of length `rows`.
class Columns {
 public:
  Columns(py::dict d, std::string where);
  bool has(const char* name) const { return d_.contains(name); }
  std::size_t rows() const { return rows_; }
  /// Finite doubles; a missing optional column gives `fallback` everywhere.
  std::vector<double> numbers(const char* name, std::optional<double> fallback = std::nullopt) const;
  /// Whole numbers (3.0 accepted, 3.5 refused), >= min_value.
  std::vector<std::int64_t> integers(const char* name, std::int64_t min_value) const;

 private:
  py::dict d_;
  std::string where_;
  std::size_t rows_ = 0;
};

/// frame, particle, x, y (px) [, r, quality]: sorted by (frame, particle).
ptv::PixelTracks pixel_tracks(const Columns& c);
/// frame, particle, time_s, x_mm, y_mm [, r_mm]: sorted by (frame, particle).
std::vector<ptv::TrajectoryPoint> trajectory_points(const Columns& c);

/// Owning numpy arrays (copies).
py::array_t<double> array_of(const std::vector<double>& v);
py::array_t<std::int64_t> array_of(const std::vector<std::int64_t>& v);

/// Columns of pixel tracks: frame, particle, x, y, r, quality.
py::dict columns_of(const ptv::PixelTracks& t);
/// Columns of trajectories: frame, particle, time_s, x_mm, y_mm, r_mm
/// [, vx_instantaneous_mm_s, vy_instantaneous_mm_s].
py::dict columns_of(const ptv::Trajectories& t);

/// A 2-D uint8 or uint16 numpy array as a CV_8U / CV_16U image (a copy).
/// InputError otherwise.
cv::Mat image_of(py::handle array);
/// Images of equal size and type as one (n, height, width) array (a copy).
py::array images_array(const std::vector<cv::Mat>& images, int width, int height, int bit_depth);

}  // namespace ptvpy
