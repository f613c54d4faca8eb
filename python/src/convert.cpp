#include "convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <variant>

#include <toml++/toml.h>

#include "interop.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"

namespace ptvpy {

using ptv::ConfigError;
using ptv::InputError;
using ptv::describe;

py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(ptv::json_text(j)); }

nlohmann::json from_python(py::handle o, const std::string& what) {
  if (o.is_none()) return nullptr;
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(o).cast<std::string>();
  } catch (const py::error_already_set& e) {
    throw ConfigError(describe(what, std::string("not JSON-serialisable: ") + e.what()));
  }
  return nlohmann::json::parse(text);
}

// The path's bytes (os.fsencode): a str holding a name that is not UTF-8 (surrogate
// escapes, as os.listdir gives it) is those bytes, not an encoding error.
std::string path_of(py::handle o) { return py::module_::import("os").attr("fsencode")(o).cast<std::string>(); }

namespace {

double as_double(py::handle v) { return py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>(); }
std::int64_t as_int(py::handle v) { return py::int_(py::reinterpret_borrow<py::object>(v)).cast<std::int64_t>(); }

std::string type_name(py::handle v) { return py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>(); }

bool is_bool(py::handle v) {
  return py::isinstance<py::bool_>(v) || py::isinstance(v, py::module_::import("numpy").attr("bool_"));
}
bool is_integer(py::handle v) { return py::isinstance(v, py::module_::import("numbers").attr("Integral")); }
bool is_real(py::handle v) { return py::isinstance(v, py::module_::import("numbers").attr("Real")); }
bool is_sequence(py::handle v) {
  return py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) ||
         py::isinstance(v, py::module_::import("numpy").attr("ndarray"));
}

void merge_into(toml::table& t, const py::dict& d, const std::string& where);

// A Python value as a TOML value (not a template: nested lists recurse on this).
using Value = std::variant<bool, std::int64_t, double, std::string, toml::array, toml::table>;

Value toml_value(py::handle v, const std::string& where) {
  if (is_bool(v)) return v.cast<bool>();
  if (is_integer(v)) return as_int(v);
  if (is_real(v)) return as_double(v);
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::dict>(v)) {
    toml::table sub;
    merge_into(sub, py::reinterpret_borrow<py::dict>(v), where);
    return sub;
  }
  if (is_sequence(v)) {
    toml::array a;
    std::size_t k = 0;
    for (auto item : py::iter(v))
      std::visit([&](auto&& x) { a.push_back(std::move(x)); }, toml_value(item, where + "[" + std::to_string(k++) + "]"));
    return a;
  }
  throw ConfigError(describe(where, "a " + type_name(v) + " cannot be a config value (numbers, strings, booleans, "
                                                          "lists and dicts can)"));
}

void merge_into(toml::table& t, const py::dict& d, const std::string& where) {
  for (auto [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    const std::string here = where.empty() ? key : where + "." + key;
    if (py::isinstance<py::dict>(v)) {
      if (!t.contains(key) || !t[key].is_table()) t.insert_or_assign(key, toml::table{});
      merge_into(*t[key].as_table(), py::reinterpret_borrow<py::dict>(v), here);
    } else {
      std::visit([&](auto&& x) { t.insert_or_assign(key, std::move(x)); }, toml_value(v, here));
    }
  }
}

}  // namespace

ptv::Config make_config(py::handle config, const py::dict& overlay) {
  const bool from_file = !config.is_none() && !py::isinstance<py::dict>(config);
  if (from_file) require_exists(path_of(config));
  if (from_file && overlay.empty()) return ptv::Config::load(path_of(config));
  if (config.is_none() && overlay.empty()) return ptv::Config();
  toml::table t;
  std::string name;
  if (from_file) {
    const std::string path = path_of(config);
    t = ptv::Config::load(path).table();
    name = path;
  } else if (!config.is_none()) {
    merge_into(t, py::reinterpret_borrow<py::dict>(config), "config");
    name = "(config dict)";
  }
  if (!overlay.empty()) {
    merge_into(t, overlay, "");
    name = name.empty() ? "(keyword arguments)" : name + " + keyword arguments";
  }
  std::ostringstream text;
  text << t;
  return ptv::Config::parse(text.str(), name);
}

py::handle Flags::get(const char* name) {
  used_.insert(name);
  if (!d_.contains(name)) return py::handle();
  py::handle v = d_[name];
  return v.is_none() ? py::handle() : v;
}

std::optional<double> Flags::number(const char* name) {
  auto v = get(name);
  if (!v) return std::nullopt;
  if (is_bool(v) || !is_real(v)) throw ConfigError(describe(name, "expected a number (got a " + type_name(v) + ")"));
  return as_double(v);
}

std::optional<std::int64_t> Flags::integer(const char* name) {
  auto v = get(name);
  if (!v) return std::nullopt;
  if (is_bool(v) || !is_integer(v)) throw ConfigError(describe(name, "expected an integer (got a " + type_name(v) + ")"));
  return as_int(v);
}

std::optional<std::string> Flags::text(const char* name) {
  auto v = get(name);
  if (!v) return std::nullopt;
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "__fspath__")) return path_of(v);
  throw ConfigError(describe(name, "expected a string (got a " + type_name(v) + ")"));
}

std::optional<std::array<double, 2>> Flags::pair(const char* name) {
  auto v = get(name);
  if (!v) return std::nullopt;
  std::vector<double> xy;
  if (py::isinstance<py::str>(v)) {
    std::string s = v.cast<std::string>();
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream in(s);
    double x = 0;
    while (in >> x) xy.push_back(x);
    if (!in.eof()) xy.clear();
  } else if (is_sequence(v)) {
    for (auto item : py::iter(v)) {
      if (is_bool(item) || !is_real(item)) throw ConfigError(describe(name, "expected two numbers (X, Y)"));
      xy.push_back(as_double(item));
    }
  }
  if (xy.size() != 2 || !std::isfinite(xy[0]) || !std::isfinite(xy[1]))
    throw ConfigError(describe(name, "expected two finite numbers, as (X, Y) or \"X,Y\" (got " +
                                         py::repr(v).cast<std::string>() + ")"));
  return std::array<double, 2>{xy[0], xy[1]};
}

bool Flags::flag(const char* name, bool fallback) {
  auto v = get(name);
  if (!v) return fallback;
  if (!is_bool(v)) throw ConfigError(describe(name, "expected True or False (got a " + type_name(v) + ")"));
  return v.cast<bool>();
}

void Flags::done() const {
  for (auto [k, v] : d_) {
    const std::string key = py::str(k).cast<std::string>();
    if (!used_.count(key)) throw std::logic_error("ptv extension: keyword '" + key + "' was not used");
  }
}

Columns::Columns(py::dict d, std::string where) : d_(std::move(d)), where_(std::move(where)) {
  bool first = true;
  for (auto [k, v] : d_) {
    const auto n = static_cast<std::size_t>(py::len(v));
    if (first) rows_ = n;
    else if (n != rows_)
      throw InputError(describe(where_, "column '" + py::str(k).cast<std::string>() + "' has " + std::to_string(n) +
                                            " rows, the others " + std::to_string(rows_)));
    first = false;
  }
}

std::vector<double> Columns::numbers(const char* name, std::optional<double> fallback) const {
  if (!d_.contains(name)) {
    if (fallback) return std::vector<double>(rows_, *fallback);
    throw InputError(describe(where_, std::string("missing column '") + name + "'"));
  }
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array a;
  try {
    a = Array::ensure(d_[name]);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw InputError(describe(where_, std::string("column '") + name + "' is not numeric"));
  if (a.ndim() != 1) throw InputError(describe(where_, std::string("column '") + name + "' is not one-dimensional"));
  std::vector<double> out(a.data(), a.data() + a.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i])) {
      std::ostringstream v;
      v << out[i];
      throw InputError(describe(where_, std::string("column '") + name + "' row " + std::to_string(i) +
                                            ": not a finite number (" + v.str() + ")"));
    }
  return out;
}

std::vector<std::int64_t> Columns::integers(const char* name, std::int64_t min_value) const {
  const auto v = numbers(name);
  std::vector<std::int64_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] != std::floor(v[i]) || std::fabs(v[i]) > 9.0e15) {
      std::ostringstream s;
      s.precision(17);
      s << v[i];
      throw InputError(describe(where_, std::string("column '") + name + "' row " + std::to_string(i) +
                                            ": not a whole number (" + s.str() + ")"));
    }
    out[i] = static_cast<std::int64_t>(v[i]);
    if (out[i] < min_value)
      throw InputError(describe(where_, std::string("column '") + name + "' row " + std::to_string(i) + ": must be >= " +
                                            std::to_string(min_value) + " (" + std::to_string(out[i]) + ")"));
  }
  return out;
}

namespace {
std::vector<std::size_t> order_by(const std::vector<std::int64_t>& frame, const std::vector<std::int64_t>& id) {
  std::vector<std::size_t> order(frame.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return frame[a] != frame[b] ? frame[a] < frame[b] : id[a] < id[b];
  });
  return order;
}
}  // namespace

ptv::PixelTracks pixel_tracks(const Columns& c) {
  const auto frame = c.integers("frame", 0), particle = c.integers("particle", 0);
  const auto x = c.numbers("x"), y = c.numbers("y"), r = c.numbers("r", 0.0), q = c.numbers("quality", 0.0);
  ptv::PixelTracks out;
  out.reserve(c.rows());
  for (auto i : order_by(frame, particle)) out.push_back({frame[i], particle[i], x[i], y[i], r[i], q[i]});
  return out;
}

std::vector<ptv::TrajectoryPoint> trajectory_points(const Columns& c) {
  const auto frame = c.integers("frame", 0), particle = c.integers("particle", 0);
  const auto t = c.numbers("time_s"), x = c.numbers("x_mm"), y = c.numbers("y_mm"), r = c.numbers("r_mm", 0.0);
  std::vector<ptv::TrajectoryPoint> out;
  out.reserve(c.rows());
  for (auto i : order_by(frame, particle)) out.push_back({frame[i], t[i], particle[i], x[i], y[i], r[i]});
  return out;
}

py::array_t<double> array_of(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(double));
  return a;
}

py::array_t<std::int64_t> array_of(const std::vector<std::int64_t>& v) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(std::int64_t));
  return a;
}

py::dict columns_of(const ptv::PixelTracks& t) {
  std::vector<std::int64_t> frame, particle;
  std::vector<double> x, y, r, q;
  for (const auto& p : t) {
    frame.push_back(p.frame), particle.push_back(p.particle);
    x.push_back(p.x), y.push_back(p.y), r.push_back(p.r), q.push_back(p.quality);
  }
  py::dict d;
  d["frame"] = array_of(frame), d["particle"] = array_of(particle), d["x"] = array_of(x), d["y"] = array_of(y);
  d["r"] = array_of(r), d["quality"] = array_of(q);
  return d;
}

py::dict columns_of(const ptv::Trajectories& t) {
  std::vector<std::int64_t> frame, particle;
  std::vector<double> time, x, y, r;
  for (const auto& p : t.points) {
    frame.push_back(p.frame), particle.push_back(p.id);
    time.push_back(p.time_s), x.push_back(p.x_mm), y.push_back(p.y_mm), r.push_back(p.r_mm);
  }
  py::dict d;
  d["frame"] = array_of(frame), d["particle"] = array_of(particle), d["time_s"] = array_of(time);
  d["x_mm"] = array_of(x), d["y_mm"] = array_of(y), d["r_mm"] = array_of(r);
  if (!t.vx_instantaneous_mm_s.empty()) {
    d["vx_instantaneous_mm_s"] = array_of(t.vx_instantaneous_mm_s);
    d["vy_instantaneous_mm_s"] = array_of(t.vy_instantaneous_mm_s);
  }
  return d;
}

cv::Mat image_of(py::handle h) {
  py::array a = py::array::ensure(h);
  if (!a) throw InputError(describe("image", "expected a numpy array (got a " + type_name(h) + ")"));
  const bool u8 = a.dtype().is(py::dtype::of<std::uint8_t>()), u16 = a.dtype().is(py::dtype::of<std::uint16_t>());
  if (a.ndim() != 2 || !(u8 || u16)) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw InputError(describe("image", "expected a 2-D uint8 or uint16 array (one grey frame), got " +
                                           py::str(a.dtype()).cast<std::string>() + " with shape (" + shape + ")"));
  }
  const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
  cv::Mat out(rows, cols, u8 ? CV_8U : CV_16U);
  const auto elem = static_cast<py::ssize_t>(u8 ? 1 : 2);
  const auto* base = static_cast<const unsigned char*>(a.data());
  for (int i = 0; i < rows; ++i) {
    const unsigned char* row = base + i * a.strides(0);
    if (a.strides(1) == elem) {
      std::memcpy(out.ptr(i), row, static_cast<std::size_t>(cols * elem));
      continue;
    }
    for (int j = 0; j < cols; ++j)
      std::memcpy(out.ptr(i) + j * elem, row + j * a.strides(1), static_cast<std::size_t>(elem));
  }
  return out;
}

py::array images_array(const std::vector<cv::Mat>& images, int width, int height, int bit_depth) {
  const bool u8 = bit_depth == 8;
  py::array out = u8 ? py::array(py::dtype::of<std::uint8_t>(), {static_cast<py::ssize_t>(images.size()),
                                                                   static_cast<py::ssize_t>(height),
                                                                   static_cast<py::ssize_t>(width)})
                     : py::array(py::dtype::of<std::uint16_t>(), {static_cast<py::ssize_t>(images.size()),
                                                                    static_cast<py::ssize_t>(height),
                                                                    static_cast<py::ssize_t>(width)});
  const std::size_t row_bytes = static_cast<std::size_t>(width) * (u8 ? 1 : 2);
  auto* dst = static_cast<unsigned char*>(out.mutable_data());
  for (std::size_t n = 0; n < images.size(); ++n)
    for (int i = 0; i < height; ++i)
      std::memcpy(dst + (n * static_cast<std::size_t>(height) + static_cast<std::size_t>(i)) * row_bytes,
                  images[n].ptr(i), row_bytes);
  return out;
}

}  // namespace ptvpy
