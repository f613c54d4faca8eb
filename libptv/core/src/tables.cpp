#include "ptv/core/tables.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"

namespace ptv {

const std::vector<std::string>& obstacle_shapes() {
  static const std::vector<std::string> shapes = {"none", "circle", "triangle", "inverted_triangle", "bar"};
  return shapes;
}

void validate(const RunInfo& info, const std::string& where) {
  const auto& shapes = obstacle_shapes();
  if (std::find(shapes.begin(), shapes.end(), info.obstacle_shape) == shapes.end()) {
    std::string list;
    for (const auto& s : shapes) list += (list.empty() ? "" : ", ") + s;
    throw ConfigError(describe(where, "obstacle shape must be one of " + list + ", got '" + info.obstacle_shape + "'"));
  }
  if (info.exit_width_mm) require_positive(*info.exit_width_mm, describe(where, "exit width W (mm)"));
  if (info.obstacle_height_mm) require_positive(*info.obstacle_height_mm, describe(where, "obstacle height L (mm)"));
}

const KnownKeys& run_info_known_keys() {
  static const KnownKeys keys = {"run.obstacle_shape", "run.exit_width_mm", "run.obstacle_height_mm"};
  return keys;
}

RunInfo run_info_from_config(const Config& config) {
  config.reject_unknown_keys(run_info_known_keys(), KeyScope::own_sections);
  RunInfo run;
  // Each value checked under its own key, so that the message names it.
  if (auto s = config.get_string("run.obstacle_shape")) {
    run.obstacle_shape = *s;
    validate(run, config.where("run.obstacle_shape"));
  }
  if (auto w = config.get_double("run.exit_width_mm"))
    run.exit_width_mm = require_positive(*w, config.where("run.exit_width_mm") + ": exit width W (mm)");
  if (auto l = config.get_double("run.obstacle_height_mm"))
    run.obstacle_height_mm = require_positive(*l, config.where("run.obstacle_height_mm") + ": obstacle height L (mm)");
  return run;
}

nlohmann::json to_json(const RunInfo& info) {
  nlohmann::json j;
  j["source_kind"] = info.source_kind;
  j["source"] = info.source;
  j["obstacle_shape"] = info.obstacle_shape;
  j["exit_width_mm"] = json_or_null(info.exit_width_mm);
  j["obstacle_height_mm"] = json_or_null(info.obstacle_height_mm);
  j["seed"] = json_or_null(info.seed);
  j["extra"] = info.extra;
  return j;
}

RunInfo run_info_from_json(const nlohmann::json& j, const std::string& where) {
  RunInfo info;
  if (!j.is_object()) throw InputError(describe(where, "run metadata is not a JSON object"));
  auto get_string = [&](const char* key, std::string& out) {
    if (!j.contains(key) || j[key].is_null()) return;
    if (!j[key].is_string()) throw InputError(describe(where, std::string("field '") + key + "' must be a string"));
    out = j[key].get<std::string>();
  };
  auto get_number = [&](const char* key, std::optional<double>& out) {
    if (!j.contains(key) || j[key].is_null()) return;
    if (!j[key].is_number()) throw InputError(describe(where, std::string("field '") + key + "' must be a number"));
    out = j[key].get<double>();
    if (!std::isfinite(*out)) throw InputError(describe(where, std::string("field '") + key + "' is not finite"));
  };
  get_string("source_kind", info.source_kind);
  get_string("source", info.source);
  get_string("obstacle_shape", info.obstacle_shape);
  get_number("exit_width_mm", info.exit_width_mm);
  get_number("obstacle_height_mm", info.obstacle_height_mm);
  if (j.contains("seed") && !j["seed"].is_null()) {
    if (!j["seed"].is_number_unsigned()) throw InputError(describe(where, "field 'seed' must be an integer >= 0"));
    info.seed = j["seed"].get<std::uint64_t>();
  }
  if (j.contains("extra")) info.extra = j["extra"];
  try {
    validate(info, where);
  } catch (const ConfigError& e) {
    throw InputError(e.what());  // a file's content, not a setting
  }
  return info;
}

void sort_canonical(Trajectories& t) {
  const auto n = t.points.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto& pa = t.points[a];
    const auto& pb = t.points[b];
    return pa.frame != pb.frame ? pa.frame < pb.frame : pa.id < pb.id;
  });
  auto permute = [&](auto& v) {
    if (v.size() != n) return;
    auto copy = v;
    for (std::size_t i = 0; i < n; ++i) v[i] = copy[order[i]];
  };
  permute(t.points);
  permute(t.vx_instantaneous_mm_s);
  permute(t.vy_instantaneous_mm_s);
}

void validate(const Trajectories& t, const std::string& where) {
  try {
    validate(t.info, where + ": run metadata");
  } catch (const ConfigError& e) {
    throw InputError(e.what());
  }
  if (!(t.frame_interval_s > 0) || !std::isfinite(t.frame_interval_s)) {
    std::ostringstream s;
    s << "frame interval must be a positive number of seconds, got " << t.frame_interval_s;
    throw InputError(describe(where, s.str()));
  }
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const auto& p = t.points[i];
    auto bad = [&](const std::string& what) {
      std::ostringstream s;
      s << "row " << i << " (frame " << p.frame << ", id " << p.id << "): " << what;
      throw InputError(describe(where, s.str()));
    };
    if (!std::isfinite(p.time_s)) bad("time_s is not finite");
    if (!std::isfinite(p.x_mm) || !std::isfinite(p.y_mm)) bad("position is not finite");
    if (std::fabs(p.x_mm) > kMaxCoordinateMm || std::fabs(p.y_mm) > kMaxCoordinateMm) {
      std::ostringstream s;
      s << "position (" << p.x_mm << ", " << p.y_mm << ") mm is beyond " << kMaxCoordinateMm
        << " mm (wrong units or calibration?)";
      bad(s.str());
    }
    if (!std::isfinite(p.r_mm) || p.r_mm < 0) bad("radius is negative or not finite");
    if (p.id < 0) bad("negative id");
    if (i > 0) {
      const auto& q = t.points[i - 1];
      if (q.frame > p.frame || (q.frame == p.frame && q.id >= p.id))
        bad(q.frame == p.frame && q.id == p.id ? "duplicate (frame, id)" : "rows not sorted by (frame, id)");
      if (q.frame == p.frame && q.time_s != p.time_s) bad("time_s differs within one frame");
      if (q.frame < p.frame && !(q.time_s < p.time_s)) bad("time_s does not increase with frame");
    }
  }
  const auto n = t.points.size();
  if ((!t.vx_instantaneous_mm_s.empty() && t.vx_instantaneous_mm_s.size() != n) ||
      (!t.vy_instantaneous_mm_s.empty() && t.vy_instantaneous_mm_s.size() != n))
    throw InputError(describe(where, "instantaneous velocity columns do not match the number of rows"));
}

}  // namespace ptv
