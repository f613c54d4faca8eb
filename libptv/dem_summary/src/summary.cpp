#include "ptv/dem_summary/summary.hpp"

#include <cstdio>
#include <map>
#include <sstream>

#include "ptv/analysis/accumulate.hpp"
#include "ptv/analysis/observables.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/calib/calibration.hpp"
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
                {"dt", s.dt_sqrt_d_g},
                {"t_c", s.t_c_sqrt_d_g},
                {"reference_speed", s.reference_speed_sqrt_g_d},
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

nlohmann::json clogs_json(const RunResult& r) {
  nlohmann::json clogs = nlohmann::json::array();
  for (const auto& c : r.clogs)
    clogs.push_back({{"time_s", c.time_s}, {"last_exit_s", c.last_exit_s}, {"type", c.type},
                     {"grains_left", c.grains_left}, {"kicked", c.kicked}});
  return clogs;
}

nlohmann::json flow_windows_json(const RunResult& r) {
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : r.windows) windows.push_back({{"t0_s", w.t0_s}, {"t1_s", w.t1_s}, {"exits", w.exits}});
  return windows;
}

namespace {

// Region A statistics of the camera-rate positions inside the flow windows
// (a crop around A keeps the table small), and the instantaneous Vx beside them.
struct RegionA {
  analysis::StatsParams params;
  std::optional<analysis::RegionStats> stats;  ///< absent without samples
  analysis::Welford inst_vx;
};

RegionA region_a_of(const SiloRun& run, const RunInfo& info) {
  const Scene& scene = run.scene();
  RegionA a;
  analysis::StatsParams& sp = a.params;
  sp = analysis::stats_params(Config(), info);
  sp.disk_diameter_mm = scene.diameter_mm;
  const double m = 3 * scene.diameter_mm;
  RecordedSelection in_crop;
  in_crop.flow_windows_only = true;
  in_crop.crop_mm = Rect{sp.region_mm.x0 - m, sp.region_mm.x1 + m, sp.region_mm.y0 - m, sp.region_mm.y1 + m};
  Trajectories t = recorded_trajectories(run, in_crop);
  t.info = info;
  for (std::size_t k = 0; k < t.points.size(); ++k)
    if (sp.region_mm.contains(t.points[k].x_mm, t.points[k].y_mm)) a.inst_vx.add(t.vx_instantaneous_mm_s[k]);
  if (!t.points.empty()) a.stats = analysis::region_stats(t, sp);
  return a;
}

// The run's numerics: contact law, time step, cost.
void add_numerics(nlohmann::json& s, const Scene& scene, const RunResult& r, const RunInfo& info, int threads) {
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
  s["dt"] = scene.dt_sqrt_d_g;
  s["dt_s"] = scene.dt_sqrt_d_g * scene.t_unit_s();
  s["t_c"] = scene.t_c_sqrt_d_g;
  s["t_c_over_dt"] = scene.t_c_sqrt_d_g / scene.dt_sqrt_d_g;
  s["restitution"] =
      two_body_collision(scene.contact.law, scene.contact.kn, scene.contact.gn, 0.5, 0.25, scene.reference_speed_sqrt_g_d).e;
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
}

}  // namespace

nlohmann::json summarise(const SiloRun& run) {
  const Scene& scene = run.scene();
  const RunResult& r = run.result();
  const int threads = run.control().threads;
  const RunInfo info = run_info(scene, threads);
  const RegionA a = region_a_of(run, info);
  const analysis::StatsParams& sp = a.params;
  const std::optional<analysis::RegionStats>& stats = a.stats;
  const analysis::Welford& inst_vx = a.inst_vx;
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
  s["flow_windows"] = flow_windows_json(r);
  s["flow_window_total_s"] = q.window_total_s;
  std::map<std::string, int> types;
  for (const auto& c : r.clogs) ++types[c.type];
  s["n_clogs"] = r.clogs.size();
  s["clogs"] = clogs_json(r);
  s["clog_types"] = types;
  s["first_clog_type"] = r.clogs.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.clogs.front().type);
  s["first_clog_s"] = r.clogs.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.clogs.front().time_s);
  add_numerics(s, scene, r, info, threads);
  const NominalCamera cam = nominal_camera(scene, r.frame_interval_s);
  s["camera"] = {{"mm_per_px", cam.mm_per_px}, {"width_px", cam.width_px}, {"height_px", cam.height_px},
                 {"fps", cam.fps}, {"note", "nominal camera (scene [camera]); the exit centre at the frame's bottom centre"}};
  s["exit_px"] = {cam.exit_px[0], cam.exit_px[1]};
  s["run"] = to_json(info);
  s["scene"] = scene.as_json;
  s["set"] = scene.overrides;
  return s;
}

nlohmann::json trajectories_parameters(const SiloRun& run, const RunInfo& info) {
  const Scene& scene = run.scene();
  const RunResult& r = run.result();
  nlohmann::json params;
  params["run"] = to_json(info);
  params["scene"] = scene.as_json;
  params["dem"] = {{"frame_steps", r.frame_steps}, {"frame_interval_s", r.frame_interval_s},
                   {"effective_fps", 1.0 / r.frame_interval_s}, {"t_unit_s", scene.t_unit_s()},
                   {"v_unit_mm_s", scene.v_unit_mm_s()},
                   {"velocity_instantaneous", "DEM velocities at the sample instant, NOT camera-comparable"}};
  // The summary's flow windows, so that `ptv stats` uses the same ones by default.
  nlohmann::json flow_windows = nlohmann::json::array();
  for (const auto& w : r.windows) flow_windows.push_back({w.t0_s, w.t1_s});
  params["dem"]["flow_windows_s"] = flow_windows;
  params["geometry_mm"] = to_json(cell_outline(scene));
  // The nominal camera at the DEM's exact sampling rate, so `ptv render` and
  // `ptv stats` use the right frame rate, bead size and exit position.
  const NominalCamera nc = nominal_camera(scene, r.frame_interval_s);
  calib::Calibration cam;
  cam.fps = nc.fps;
  cam.mm_per_px = nc.mm_per_px;
  cam.diameter_mm = nc.diameter_mm;
  params["calibration"] = calib::to_json(cam, nc.width_px, nc.height_px);
  return params;
}

std::string loadcell_csv(const RunResult& r) {
  std::ostringstream lc;
  lc << "time_s,mass_g\n";
  for (const auto& s : r.loadcell) lc << number(s[0]) << ',' << number(s[1]) << '\n';
  return lc.str();
}

std::string exit_counts_csv(const RunResult& r) {
  std::ostringstream ec;
  ec << "time_s,grain_id,exited\n";
  for (std::size_t k = 0; k < r.exit_times_s.size(); ++k)
    ec << number(r.exit_times_s[k]) << ',' << r.exit_ids[k] << ',' << (k + 1) << '\n';
  return ec.str();
}

// Walls, floor and obstacle spheres in the physical frame (mm, y down, origin at
// the exit centre on the floor surface), for the field figures of `ptv stats`.
CellOutline cell_outline(const Scene& s) {
  const auto g = silo_geometry(s);
  const double d = s.diameter_mm;
  CellOutline c;
  c.walls_x_mm = std::array<double, 2>{-g.x_axis * d, (s.box_width_d - g.x_axis) * d};
  c.exit_width_mm = 2 * g.exit_half_width * d;
  for (const auto& p : obstacle_centres(s, g))
    c.obstacle_circles_mm.push_back({(p[0] - g.x_axis) * d, -(p[1] - g.y_floor_surface) * d, 0.5 * d});
  return c;
}

}  // namespace ptv::dem
