#include "ptv/analysis/time_window.hpp"

#include <algorithm>
#include <cmath>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"

namespace ptv::analysis {
namespace {

std::int64_t count_frames(const Trajectories& t) {
  std::int64_t n = 0;
  for (std::size_t k = 0; k < t.points.size(); ++k) n += (k == 0 || t.points[k].frame != t.points[k - 1].frame);
  return n;
}

}  // namespace

void TimeWindow::validate(const std::string& min_name, const std::string& max_name) const {
  if (t_min_s && !std::isfinite(*t_min_s))
    throw ConfigError(describe(min_name, "must be a finite time in s, got " + format_exact(*t_min_s)));
  if (t_max_s && !std::isfinite(*t_max_s))
    throw ConfigError(describe(max_name, "must be a finite time in s, got " + format_exact(*t_max_s)));
  if (t_min_s && t_max_s && !(*t_min_s < *t_max_s))
    throw ConfigError(describe(min_name, format_exact(*t_min_s) + " s must be below " + max_name + " = " + format_exact(*t_max_s) + " s"));
}

TimeWindow time_window_params(const Config& config) {
  TimeWindow w;
  w.t_min_s = config.get_double("stats.t_min_s");
  w.t_max_s = config.get_double("stats.t_max_s");
  w.validate(config.where("stats.t_min_s"), config.where("stats.t_max_s"));
  return w;
}

Trajectories select_time_window(const Trajectories& t, const TimeWindow& w, const std::string& where) {
  Trajectories out;
  out.frame_interval_s = t.frame_interval_s;
  out.info = t.info;
  const bool inst = !t.vx_instantaneous_mm_s.empty() && t.vx_instantaneous_mm_s.size() == t.points.size() &&
                    t.vy_instantaneous_mm_s.size() == t.points.size();
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    if (!w.contains(t.points[k].time_s)) continue;
    out.points.push_back(t.points[k]);
    if (inst) {
      out.vx_instantaneous_mm_s.push_back(t.vx_instantaneous_mm_s[k]);
      out.vy_instantaneous_mm_s.push_back(t.vy_instantaneous_mm_s[k]);
    }
  }
  if (out.points.empty()) {
    std::string range = "the table is empty";
    if (!t.points.empty()) {
      const auto [lo, hi] = std::minmax_element(t.points.begin(), t.points.end(),
                                                [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
      range = "the table covers time_s " + format_exact(lo->time_s) + " ... " + format_exact(hi->time_s) + " s";
    }
    std::string window = "[";  // appended piece by piece (GCC 12 warns about "[" + string)
    window += w.t_min_s ? format_exact(*w.t_min_s) : std::string("-inf");
    window += ", ";
    window += w.t_max_s ? format_exact(*w.t_max_s) : std::string("inf");
    window += "] s";
    if (!w.intervals_s.empty())
      window += " within " + std::to_string(w.intervals_s.size()) + " interval(s) (" + w.source + ")";
    throw InputError(describe(where, "no trajectory point in the time window " + window + "; " + range));
  }
  return out;
}

nlohmann::json time_window_json(const TimeWindow& w, const Trajectories& all, const Trajectories& kept) {
  nlohmann::json intervals = nlohmann::json::array();
  for (const auto& i : w.intervals_s) intervals.push_back({i[0], i[1]});
  return {{"t_min_s", json_or_null(w.t_min_s)},
          {"t_max_s", json_or_null(w.t_max_s)},
          {"intervals_s", intervals},
          {"source", w.active() ? nlohmann::json(w.source) : nlohmann::json(nullptr)},
          {"points_total", all.points.size()},
          {"points_kept", kept.points.size()},
          {"frames_total", count_frames(all)},
          {"frames_kept", count_frames(kept)},
          {"velocities", w.active() ? "from the points inside the window only (no difference crosses its edges)"
                                    : "no window: all points"}};
}

}  // namespace ptv::analysis
