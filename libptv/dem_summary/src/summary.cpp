#include "ptv/dem_summary/summary.hpp"

#include <cstdio>
#include <map>

#include "ptv/analysis/accumulate.hpp"
#include "ptv/analysis/observables.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/json.hpp"
#include "ptv/dem/collision.hpp"
#include "ptv/dem/silo.hpp"

namespace ptv::dem {

namespace {
std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

RunInfo run_info(const Scene& s, int threads) {
  RunInfo info;
  info.source_kind = "dem";
  info.source = s.source;
  info.obstacle_shape = to_string(s.obstacle);
  info.exit_width_mm = s.exit_spheres * s.diameter_mm;
  if (s.obstacle != ObstacleShape::none) info.obstacle_height_mm = s.obstacle_height_mm;
  info.seed = s.seed;
  info.extra = {{"law", s.contact.law == Law::hertz ? "hertz" : "hooke"},
                {"kn", s.contact.kn},
                {"kt", s.contact.kt},
                {"gn", s.contact.gn},
                {"gt", s.contact.gt},
                {"friction", s.contact.friction},
                {"mu", s.contact.mu_grain},
                {"mu_wall", s.contact.mu_wall},
                {"mu_fixed", s.contact.mu_fixed},
                {"kn_reference", s.kn_reference},
                {"gn_reference", s.gn_reference},
                {"dt", s.dt},
                {"t_c", s.t_c},
                {"reference_speed", s.reference_speed},
                {"n_grains", s.n_grains},
                {"diameter_mm", s.diameter_mm},
                {"threads", threads},
                {"unclog", s.unclog}};
  return info;
}

NominalCamera nominal_camera(const Scene& s, double frame_interval_s) {
  NominalCamera c;
  c.mm_per_px = s.camera_mm_per_px;
  c.width_px = s.camera_width_px;
  c.height_px = s.camera_height_px;
  c.exit_px = {(c.width_px - 1) / 2.0, c.height_px - 0.5};
  c.fps = frame_interval_s > 0 ? 1.0 / frame_interval_s : s.fps;
  c.diameter_mm = s.diameter_mm;
  return c;
}

FlowRate flow_rate(const RunResult& r, double grain_mass_g) {
  FlowRate f;
  for (const auto& w : r.windows) {
    f.window_total_s += w.t1_s - w.t0_s;
    f.window_exits += w.exits;
  }
  if (f.window_total_s > 0) {
    f.q_grains_s = static_cast<double>(f.window_exits) / f.window_total_s;
    f.q_g_s = *f.q_grains_s * grain_mass_g;
  }
  return f;
}

nlohmann::json summarise(const SiloRun& run) {
  const Scene& scene = run.scene();
  const RunResult& r = run.result();
  const int threads = run.control().threads;
  const RunInfo info = run_info(scene, threads);
  auto in_window = [&](double t) {
    for (const auto& w : r.windows)
      if (t >= w.t0_s && t <= w.t1_s) return true;
    return false;
  };

  // Region A statistics of the camera-rate positions inside the flow windows
  // (a crop around A keeps the table small); the instantaneous Vx beside them.
  analysis::StatsParams sp = analysis::stats_params(Config(), info);
  sp.disk_diameter_mm = scene.diameter_mm;
  const double m = 3 * scene.diameter_mm;
  const Rect crop{sp.region_mm.x0 - m, sp.region_mm.x1 + m, sp.region_mm.y0 - m, sp.region_mm.y1 + m};
  Trajectories t;
  t.frame_interval_s = r.frame_interval_s;
  t.info = info;
  analysis::Welford inst_vx;
  {
    FrameLogReader log(run.frame_log_path());
    PhysicalFrame f;
    while (log.next(f)) {
      if (!in_window(f.time_s)) continue;
      for (std::size_t k = 0; k < f.points.size(); ++k) {
        const auto& p = f.points[k];
        if (crop.contains(p.x_mm, p.y_mm)) t.points.push_back(p);
        if (!f.vx_mm_s.empty() && sp.region_mm.contains(p.x_mm, p.y_mm)) inst_vx.add(f.vx_mm_s[k]);
      }
    }
  }
  std::optional<analysis::RegionStats> stats;
  if (!t.points.empty()) stats = analysis::region_stats(t, sp);
  const FlowRate q = flow_rate(r, scene.grain_mass_g());
  auto opt = [](const std::optional<double>& v) { return v ? json_or_null(*v) : nlohmann::json(nullptr); };

  nlohmann::json s;
  s["q_grains_s"] = opt(q.q_grains_s);
  s["q_g_s"] = opt(q.q_g_s);
  // Every row of the observables table, keyed as in stats.json (null without
  // samples); psi6 is exact here: the crop margin 3 d > the 1.2 d neighbour reach.
  s.update(analysis::observables_json(stats ? *stats : analysis::RegionStats{}));
  s["tgx_method"] = "region A, velocities by the analysis module from positions sampled at " +
                    number(1.0 / r.frame_interval_s) + " fps, flow windows only";
  s["tgx_instantaneous_mm2_s2"] = opt(inst_vx.variance_population());
  s["tgx_instantaneous_note"] = "from the DEM's instantaneous velocities: NOT comparable with footage";
  s["region_mm"] = {sp.region_mm.x0, sp.region_mm.x1, sp.region_mm.y0, sp.region_mm.y1};
  s["stats_samples"] = stats ? stats->n_samples : 0;
  s["stats_frames"] = stats ? stats->n_frames : 0;
  s["stats_warnings"] = stats ? nlohmann::json(stats->warnings) : nlohmann::json::array();
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : r.windows) windows.push_back({{"t0_s", w.t0_s}, {"t1_s", w.t1_s}, {"exits", w.exits}});
  s["flow_windows"] = windows;
  s["flow_window_total_s"] = q.window_total_s;
  nlohmann::json clogs = nlohmann::json::array();
  std::map<std::string, int> types;
  for (const auto& c : r.clogs) {
    clogs.push_back({{"time_s", c.time_s}, {"last_exit_s", c.last_exit_s}, {"type", c.type},
                     {"grains_left", c.grains_left}, {"kicked", c.kicked}});
    ++types[c.type];
  }
  s["n_clogs"] = r.clogs.size();
  s["clogs"] = clogs;
  s["clog_types"] = types;
  s["first_clog_type"] = r.clogs.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.clogs.front().type);
  s["first_clog_s"] = r.clogs.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.clogs.front().time_s);
  s["n_exited"] = r.exit_times_s.size();
  s["n_grains"] = scene.n_grains;
  s["fill_method"] = to_string(scene.fill_method);
  s["end_reason"] = r.end_reason;
  s["law"] = info.extra["law"];
  s["friction"] = scene.contact.friction;
  s["kn"] = scene.contact.kn;
  s["gn"] = scene.contact.gn;
  s["kn_reference"] = scene.kn_reference;
  s["gn_reference"] = scene.gn_reference;
  s["dt"] = scene.dt;
  s["dt_s"] = scene.dt * scene.t_unit_s();
  s["t_c"] = scene.t_c;
  s["t_c_over_dt"] = scene.t_c / scene.dt;
  s["restitution"] =
      two_body_collision(scene.contact.law, scene.contact.kn, scene.contact.gn, 0.5, 0.25, scene.reference_speed).e;
  s["softening_note"] = "statistics of a run at kn = " + number(scene.contact.kn) + " (paper: " +
                        number(scene.kn_reference) + "); Tgx falls with stiffer kn";
  s["frame_interval_s"] = r.frame_interval_s;
  s["effective_fps"] = 1.0 / r.frame_interval_s;
  s["frames"] = r.frames;
  s["settled"] = r.settled;
  s["fill_time_s"] = r.fill_time * scene.t_unit_s();
  s["steps"] = r.steps;
  s["grain_steps"] = r.grain_steps;
  s["wall_s"] = r.wall_s;
  s["grain_steps_per_s"] = r.wall_s > 0 ? r.grain_steps / r.wall_s : 0.0;
  s["threads"] = threads;
  s["seed"] = scene.seed;
  const NominalCamera cam = nominal_camera(scene, r.frame_interval_s);
  s["camera"] = {{"mm_per_px", cam.mm_per_px}, {"width_px", cam.width_px}, {"height_px", cam.height_px},
                 {"fps", cam.fps}, {"note", "nominal camera (scene [camera]); the exit centre at the frame's bottom centre"}};
  s["exit_px"] = {cam.exit_px[0], cam.exit_px[1]};
  s["run"] = to_json(info);
  s["scene"] = scene.as_json;
  s["set"] = scene.overrides;
  return s;
}

// Walls, floor and obstacle spheres in the physical frame (mm, y down, origin at
// the exit centre on the floor surface), for the field figures of `ptv stats`.
CellOutline cell_outline(const Scene& s) {
  const auto g = silo_geometry(s);
  const double d = s.diameter_mm;
  CellOutline c;
  c.walls_x_mm = std::array<double, 2>{-g.x_axis * d, (s.box_width - g.x_axis) * d};
  c.exit_width_mm = 2 * g.exit_half_width * d;
  for (const auto& p : obstacle_centres(s, g))
    c.obstacle_circles_mm.push_back({(p[0] - g.x_axis) * d, -(p[1] - g.y_floor_surface) * d, 0.5 * d});
  return c;
}

}  // namespace ptv::dem
