#include "ptv/calib/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/order_stats.hpp"

namespace ptv::calib {

namespace {

bool inside_polygon(const std::vector<double>& poly, double x, double y) {
  // Even-odd rule; poly is x0, y0, x1, y1, ...
  const std::size_t n = poly.size() / 2;
  bool in = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = poly[2 * i], yi = poly[2 * i + 1], xj = poly[2 * j], yj = poly[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

std::vector<double> numbers(const toml::array& a, const std::string& where) {
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& e = a[i];
    if (e.is_floating_point()) out.push_back(e.as_floating_point()->get());
    else if (e.is_integer()) out.push_back(static_cast<double>(e.as_integer()->get()));
    else throw ConfigError(describe(where, "element " + std::to_string(i) + " must be a number"));
    if (!std::isfinite(out.back())) throw ConfigError(describe(where, "element " + std::to_string(i) + " is not finite"));
  }
  return out;
}

std::vector<std::vector<double>> nested_numbers(const Config& config, std::string_view key) {
  std::vector<std::vector<double>> out;
  const auto* n = config.table().at_path(key).node();
  if (!n) return out;
  const auto* outer = n->as_array();
  if (!outer) throw ConfigError(describe(config.where(key), "must be an array of arrays of numbers"));
  for (std::size_t i = 0; i < outer->size(); ++i) {
    const auto* inner = (*outer)[i].as_array();
    const std::string where = config.where(key) + " element " + std::to_string(i);
    if (!inner) throw ConfigError(describe(where, "must be an array of numbers"));
    out.push_back(numbers(*inner, where));
  }
  return out;
}

// Fits v = a + b u through the rows of smallest and largest u and checks every
// row against it: the law is exact up to the text precision of the columns.
struct LineOfColumns {
  std::optional<double> a, b;
  std::string problem;
};

// Tolerance of a column against its law: 1e-6 of its range, 1e-12 of its size.
double column_tolerance(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return 1e-6 * (*hi - *lo) + 1e-12 * std::max(std::fabs(*lo), std::fabs(*hi));
}

// The first row (if any) off v = a + b u by more than the tolerance.
std::string off_the_line(const std::vector<double>& u, const std::vector<double>& v, double a, double b,
                         const std::string& what) {
  const double tol = column_tolerance(v);
  for (std::size_t k = 0; k < u.size(); ++k)
    if (std::fabs(v[k] - (a + b * u[k])) > tol)
      return what + ": row " + std::to_string(k) + " is off the line through the others by " +
             format_sig(v[k] - (a + b * u[k]), 3);
  return "";
}

LineOfColumns line_of_columns(const std::vector<double>& u, const std::vector<double>& v, const std::string& what) {
  LineOfColumns l;
  if (u.empty()) return l;
  const auto [lo, hi] = std::minmax_element(u.begin(), u.end());
  const auto i = static_cast<std::size_t>(lo - u.begin()), j = static_cast<std::size_t>(hi - u.begin());
  if (!(u[j] > u[i])) return l;  // no spread: the slope is unknown (not a problem by itself)
  const double b = (v[j] - v[i]) / (u[j] - u[i]), a = v[i] - b * u[i];
  l.problem = off_the_line(u, v, a, b, what);
  if (l.problem.empty()) l.a = a, l.b = b;
  return l;
}

// v = s (u - e) with a known scale s: e from the first row, every row checked.
std::optional<double> offset_for_scale(const std::vector<double>& u, const std::vector<double>& v, double s,
                                       const std::string& what, std::vector<std::string>& problems) {
  if (u.empty()) return std::nullopt;
  const double e = u[0] - v[0] / s;
  const std::string p = off_the_line(u, v, -s * e, s, what);
  if (!p.empty()) {
    problems.push_back(p);
    return std::nullopt;
  }
  return e;
}

// 1 ns a frame: beyond any camera, and 1/fps stays a normal double, so that a
// typo ("--fps 1e308") is named here, not later as an absurd velocity.
constexpr double kMaxFps = 1e9;

double checked_fps(double fps, const std::string& where) {
  require_positive(fps, where);
  if (fps > kMaxFps)
    throw ConfigError(describe(where, "must be at most " + format_sig(kMaxFps) + " frames per second, got " + format_sig(fps)));
  return fps;
}

}  // namespace

bool Masks::allows(double x, double y) const {
  if (!cell_polygon_px.empty() && !inside_polygon(cell_polygon_px, x, y)) return false;
  for (const auto& c : exclude_circles_px)
    if ((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) <= c[2] * c[2]) return false;
  for (const auto& p : exclude_polygons_px)
    if (inside_polygon(p, x, y)) return false;
  return true;
}

std::array<double, 2> Calibration::radius_range_px() const {
  if (diameter_range_mm) return {(*diameter_range_mm)[0] / 2 / mm_per_px, (*diameter_range_mm)[1] / 2 / mm_per_px};
  const double r = diameter_mm / 2 / mm_per_px;
  return {r, r};
}

void Calibration::validate(const std::string& where) const {
  require_positive(mm_per_px, describe(where, "mm_per_px"));
  checked_fps(fps, describe(where, "fps"));
  require_positive(diameter_mm, describe(where, "diameter_mm"));
  if (diameter_range_mm) {
    const auto& r = *diameter_range_mm;
    require_positive(r[0], describe(where, "diameter_range_mm[0]"));
    require_positive(r[1], describe(where, "diameter_range_mm[1]"));
    if (r[0] > r[1])
      throw ConfigError(describe(where, "diameter_range_mm = [" + format_sig(r[0], 6) + ", " + format_sig(r[1], 6) + "]: lower bound exceeds upper"));
  }
  if (exit_px) {
    require_finite((*exit_px)[0], describe(where, "exit_px x"));
    require_finite((*exit_px)[1], describe(where, "exit_px y"));
  }
  if (!masks.cell_polygon_px.empty() && (masks.cell_polygon_px.size() < 6 || masks.cell_polygon_px.size() % 2))
    throw ConfigError(describe(where, "cell polygon needs at least 3 (x, y) vertices"));
  for (const auto& p : masks.exclude_polygons_px)
    if (p.size() < 6 || p.size() % 2) throw ConfigError(describe(where, "exclusion polygon needs at least 3 (x, y) vertices"));
  for (const auto& c : masks.exclude_circles_px) require_positive(c[2], describe(where, "exclusion circle radius"));
}

const KnownKeys& known_keys() {
  static const KnownKeys keys = {"camera.mm_per_px",        "camera.fps",        "particles.diameter_mm",
                                 "particles.diameter_range_mm", "cell.exit_px",  "cell.polygon_px",
                                 "mask.exclude_circles_px", "mask.exclude_polygons_px"};
  return keys;
}

Calibration load_calibration(const Config& config) {
  config.reject_unknown_keys(known_keys(), KeyScope::own_sections);
  Calibration c;
  c.mm_per_px = config.get_positive("camera.mm_per_px", c.mm_per_px);
  if (auto fps = config.get_double("camera.fps")) c.fps = checked_fps(*fps, config.where("camera.fps"));
  c.diameter_mm = config.get_positive("particles.diameter_mm", c.diameter_mm);
  if (auto r = config.get_doubles("particles.diameter_range_mm")) {
    if (r->size() != 2) throw ConfigError(describe(config.where("particles.diameter_range_mm"), "needs [min, max]"));
    c.diameter_range_mm = std::array<double, 2>{(*r)[0], (*r)[1]};
  }
  if (auto e = config.get_doubles("cell.exit_px")) {
    if (e->size() != 2) throw ConfigError(describe(config.where("cell.exit_px"), "needs [x, y] in pixels"));
    c.exit_px = std::array<double, 2>{(*e)[0], (*e)[1]};
  }
  if (auto p = config.get_doubles("cell.polygon_px")) c.masks.cell_polygon_px = *p;
  for (auto& v : nested_numbers(config, "mask.exclude_circles_px")) {
    if (v.size() != 3) throw ConfigError(describe(config.where("mask.exclude_circles_px"), "each circle needs [cx, cy, r]"));
    c.masks.exclude_circles_px.push_back({v[0], v[1], v[2]});
  }
  c.masks.exclude_polygons_px = nested_numbers(config, "mask.exclude_polygons_px");
  c.validate(config.name());
  return c;
}

Calibration apply(Calibration c, const CalibrationOverrides& o) {
  if (o.mm_per_px) c.mm_per_px = require_positive(*o.mm_per_px, option("mm_per_px"));
  if (o.fps) c.fps = checked_fps(*o.fps, option("fps"));
  if (o.diameter_mm) {
    c.diameter_mm = require_positive(*o.diameter_mm, option("diameter_mm"));
    c.diameter_range_mm.reset();
  }
  if (o.exit_px) c.exit_px = o.exit_px;
  return c;
}

std::array<double, 2> parse_point(const std::string& text, const std::string& flag) {
  std::array<double, 2> p{};
  char comma = 0;
  std::istringstream s(text);
  if (!(s >> p[0] >> comma >> p[1]) || comma != ',' || !(s >> std::ws).eof() || !std::isfinite(p[0]) ||
      !std::isfinite(p[1]))
    throw ConfigError(describe(flag, "expected X,Y in pixels, got '" + text + "'"));
  return p;
}

std::array<double, 2> resolve_exit_px(const Calibration& c, int frame_width, int frame_height) {
  if (c.exit_px) return *c.exit_px;
  return {(frame_width - 1) / 2.0, frame_height - 0.5};
}

Trajectories to_physical(const PixelTracks& tracks, const Calibration& c, int frame_width, int frame_height,
                         RunInfo info) {
  c.validate("calibration");
  const auto exit = resolve_exit_px(c, frame_width, frame_height);
  Trajectories t;
  t.frame_interval_s = 1.0 / c.fps;
  t.points.reserve(tracks.size());
  for (const auto& p : tracks) {
    t.points.push_back({p.frame, static_cast<double>(p.frame) / c.fps, p.particle, (p.x - exit[0]) * c.mm_per_px,
                        (p.y - exit[1]) * c.mm_per_px, p.r * c.mm_per_px});
  }
  info.extra["calibration"] = to_json(c, frame_width, frame_height);
  t.info = std::move(info);
  sort_canonical(t);
  return t;
}

PixelTracks to_pixels(const Trajectories& t, const Calibration& c, int frame_width, int frame_height) {
  c.validate("calibration");
  const auto exit = resolve_exit_px(c, frame_width, frame_height);
  PixelTracks out;
  out.reserve(t.points.size());
  for (const auto& p : t.points)
    out.push_back({p.frame, p.id, p.x_mm / c.mm_per_px + exit[0], p.y_mm / c.mm_per_px + exit[1], p.r_mm / c.mm_per_px, 1.0});
  return out;
}

nlohmann::json to_json(const Calibration& c, int frame_width, int frame_height) {
  nlohmann::json j;
  j["mm_per_px"] = c.mm_per_px;
  j["fps"] = c.fps;
  j["diameter_mm"] = c.diameter_mm;
  if (c.diameter_range_mm) j["diameter_range_mm"] = {(*c.diameter_range_mm)[0], (*c.diameter_range_mm)[1]};
  const auto e = resolve_exit_px(c, frame_width, frame_height);
  j["exit_px"] = {e[0], e[1]};
  j["exit_px_source"] = c.exit_px ? "config" : "bottom-centre default";
  j["frame_size_px"] = {frame_width, frame_height};
  return j;
}

Calibration calibration_from_json(const nlohmann::json& j, const std::string& where) {
  // Read back from files anyone can write: every field's type is checked.
  if (!j.is_object()) throw InputError(describe(where, "calibration is not a JSON object"));
  Calibration c;
  auto num = [&](const char* key, double fallback) {
    if (!j.contains(key)) return fallback;
    if (!j[key].is_number()) throw InputError(describe(where, std::string("calibration field '") + key + "' is not a number"));
    return j[key].get<double>();
  };
  auto pair = [&](const char* key) {
    const auto& v = j[key];
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      throw InputError(describe(where, std::string("calibration field '") + key + "' is not a pair of numbers"));
    return std::array<double, 2>{v[0].get<double>(), v[1].get<double>()};
  };
  c.mm_per_px = num("mm_per_px", c.mm_per_px);
  c.fps = num("fps", c.fps);
  c.diameter_mm = num("diameter_mm", c.diameter_mm);
  if (j.contains("diameter_range_mm")) c.diameter_range_mm = pair("diameter_range_mm");
  // A bottom-centre default was resolved from the frame size when written:
  // keep it a default (resolve_exit_px gives the same point) so that the
  // outputs made from this file say where it came from.
  const bool defaulted = j.contains("exit_px_source") && j["exit_px_source"] == "bottom-centre default" &&
                         j.contains("frame_size_px") && j["frame_size_px"].is_array() &&
                         j["frame_size_px"].size() == 2 && j["frame_size_px"][0].is_number_integer() &&
                         j["frame_size_px"][1].is_number_integer() && j["frame_size_px"][0].get<std::int64_t>() > 0 &&
                         j["frame_size_px"][1].get<std::int64_t>() > 0;
  if (j.contains("exit_px") && !defaulted) c.exit_px = pair("exit_px");
  c.validate(where);
  return c;
}

ColumnCalibration calibration_of_columns(const PixelTracks& px, const Trajectories& mm) {
  if (px.size() != mm.points.size())
    throw InputError(describe("calibration_of_columns", "pixel and physical tables differ in length"));
  std::vector<double> x, y, f, xm, ym, t;
  for (std::size_t k = 0; k < px.size(); ++k) {
    x.push_back(px[k].x);
    y.push_back(px[k].y);
    f.push_back(static_cast<double>(px[k].frame));
    xm.push_back(mm.points[k].x_mm);
    ym.push_back(mm.points[k].y_mm);
    t.push_back(mm.points[k].time_s);
  }
  ColumnCalibration c;
  // One scale for x and y (square pixels), from the axes with a spread.
  const auto lx = line_of_columns(x, xm, "x_mm against x"), ly = line_of_columns(y, ym, "y_mm against y");
  for (const auto* l : {&lx, &ly})
    if (!l->problem.empty()) c.problems.push_back(l->problem);
  std::optional<double> s = lx.b ? lx.b : ly.b;
  if (lx.b && ly.b && std::fabs(*lx.b - *ly.b) > 1e-6 * std::fabs(*lx.b)) {
    c.problems.push_back("x_mm and y_mm have different scales (" + format_sig(*lx.b, 6) + " and " +
                         format_sig(*ly.b, 6) + " mm/px)");
    s.reset();
  } else if (s && !(*s > 0)) {
    c.problems.push_back("x_mm or y_mm decreases with the pixel coordinate (not the physical frame)");
    s.reset();
  } else if (!s && c.problems.empty() && !x.empty()) {
    c.problems.push_back("no spread in x or in y, so the rows cannot tell the scale");
  }
  if (s) {
    const auto ex = lx.b ? std::optional<double>(-*lx.a / *lx.b) : offset_for_scale(x, xm, *s, "x_mm against x", c.problems);
    const auto ey = ly.b ? std::optional<double>(-*ly.a / *ly.b) : offset_for_scale(y, ym, *s, "y_mm against y", c.problems);
    if (ex && ey) {
      c.mm_per_px = s;
      c.exit_px = std::array<double, 2>{*ex, *ey};
    }
  }
  const auto lt = line_of_columns(f, t, "time_s against frame");
  if (!lt.problem.empty()) c.problems.push_back(lt.problem);
  if (lt.b && *lt.b > 0) {
    c.fps = 1.0 / *lt.b;
    c.t0_s = *lt.a;
  } else if (lt.b) {
    c.problems.push_back("time_s does not increase with frame");
  } else if (lt.problem.empty() && !f.empty()) {
    c.problems.push_back("a single frame, so the rows cannot tell the frame rate");
  }
  return c;
}

double auto_scale_mm_per_px(const std::vector<double>& radii_px, double diameter_mm) {
  if (radii_px.empty()) throw InputError("auto-scale: no detections to measure the bead diameter from");
  require_positive(diameter_mm, "auto-scale: diameter_mm");
  const double r = median(radii_px);
  require_positive(r, "auto-scale: median radius (px)");
  return diameter_mm / (2.0 * r);
}

std::string summary(const Calibration& c, int frame_width, int frame_height) {
  const auto e = resolve_exit_px(c, frame_width, frame_height);
  std::string s = "scale " + format_sig(c.mm_per_px, 6) + " mm/px, " + format_sig(c.fps, 6) + " fps, bead " + format_sig(c.diameter_mm, 6) +
                  " mm (" + format_sig(c.diameter_mm / c.mm_per_px, 6) + " px), exit at (" + format_sig(e[0], 6) + ", " + format_sig(e[1], 6) + ") px";
  if (!c.exit_px) s += " [bottom-centre default: no exit position given]";
  return s;
}

}  // namespace ptv::calib
