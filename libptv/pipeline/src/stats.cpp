#include "ptv/pipeline/stats.hpp"

#include <cstdio>
#include <sstream>

#include "ptv/analysis/export.hpp"
#include "ptv/analysis/figures.hpp"
#include "ptv/analysis/velocity.hpp"
#include "ptv/core/error.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/plot/gnuplot.hpp"

namespace fs = std::filesystem;

namespace ptv::pipeline {

namespace {

bool any_override(const calib::CalibrationOverrides& o) { return o.mm_per_px || o.fps || o.diameter_mm || o.exit_px; }

std::array<int, 2> frame_size_from(const nlohmann::json& calibration) {
  if (!calibration.contains("frame_size_px")) return {0, 0};
  const auto& s = calibration["frame_size_px"];  // from a file: anything may be there
  auto side = [&](std::size_t k) {
    return s[k].is_number_integer() && s[k].get<std::int64_t>() > 0 && s[k].get<std::int64_t>() <= 1 << 20
               ? static_cast<int>(s[k].get<std::int64_t>())
               : 0;
  };
  if (s.is_array() && s.size() == 2 && side(0) > 0 && side(1) > 0) return {side(0), side(1)};
  return {0, 0};
}

// run.json beside a tracks.csv (as {"run": {...}} or the run object itself).
std::optional<RunInfo> run_json_beside(const fs::path& tracks) {
  const fs::path p = tracks.parent_path() / "run.json";
  if (!fs::exists(p)) return std::nullopt;
  const auto j = nlohmann::json::parse(read_text(p), nullptr, false);
  if (j.is_discarded()) throw InputError(describe(p.string(), "not valid JSON"));
  return run_info_from_json(j.contains("run") ? j["run"] : j, p.string());
}

struct Loaded {
  Trajectories t;
  calib::Calibration c;
  nlohmann::json calibration_json;
  std::string calibration_source;
};

Loaded load_tracks(const StatsOptions& o) {
  const fs::path& path = o.tracks;
  if (!fs::exists(path)) throw InputError(describe(path.string(), "no such file"));
  Loaded l;
  const std::string ext = path.extension().string();
  if (ext == ".h5" || ext == ".hdf5") {
    auto h = io::read_trajectories_h5(path);
    const nlohmann::json stored =
        h.parameters.contains("calibration") ? h.parameters["calibration"] : nlohmann::json::object();
    l.c = calib::calibration_from_json(stored, path.string() + ": /parameters/calibration");
    const auto size = frame_size_from(stored);
    if (any_override(o.calibration)) {
      if (h.pixels.empty())
        throw InputError(
            describe(path.string(), "calibration flags given but the file has no pixel positions to recalibrate"));
      l.c = calib::apply(l.c, o.calibration);
      l.t = calib::to_physical(h.pixels, l.c, size[0], size[1], h.trajectories.info);
      l.calibration_source = "stored in " + path.filename().string() + ", overridden by flags";
    } else {
      l.t = std::move(h.trajectories);
      l.calibration_source = "stored in " + path.filename().string();
    }
    l.calibration_json = calib::to_json(l.c, size[0], size[1]);
  } else if (ext == ".csv") {
    auto csv = io::read_tracks_csv(path);
    l.c = calib::apply(calib::load_calibration(o.config), o.calibration);
    const std::array<int, 2> size = o.run.frame_size_px.value_or(std::array<int, 2>{0, 0});
    if (!l.c.exit_px && size[0] <= 0)
      throw ConfigError(describe(path.string(),
                                 "a tracks.csv has no frame size: give --exit-px X,Y (or cell.exit_px in the "
                                 "config) or --frame-size W,H for the bottom-centre default"));
    RunInfo info = run_json_beside(path).value_or(RunInfo{});
    if (info.source.empty()) info.source = path.string();
    l.t = calib::to_physical(csv.pixels, l.c, size[0], size[1], info);
    l.calibration_json = calib::to_json(l.c, size[0], size[1]);
    l.calibration_source = o.config_path.empty() ? "flags and defaults" : "config " + o.config_path + " and flags";
  } else {
    throw InputError(describe(path.string(), "expected tracks.h5 or tracks.csv (extension '" + ext + "')"));
  }
  return l;
}

}  // namespace

StatsResult compute_stats(const StatsOptions& o) {
  o.config.reject_unknown_keys(config_keys());  // a typo anywhere in a PTV config, not only under [stats]
  Loaded l = load_tracks(o);
  Trajectories& t = l.t;
  if (!o.run.shape.empty()) t.info.obstacle_shape = o.run.shape;
  if (o.run.shape == "none") t.info.obstacle_height_mm.reset();  // no obstacle: no L
  if (o.run.exit_width_mm) t.info.exit_width_mm = o.run.exit_width_mm;
  if (o.run.obstacle_height_mm) t.info.obstacle_height_mm = o.run.obstacle_height_mm;
  validate(t, o.tracks.string());

  StatsResult r;
  r.calibration = l.c;
  r.frame_size_px = frame_size_from(l.calibration_json);
  r.params = analysis::stats_params(o.config, t.info);
  // Nominal disks use the calibration's bead diameter (flags included).
  if (r.params.disk_diameter_mm) r.params.disk_diameter_mm = l.c.diameter_mm;
  // Time window: flags override the config, each bound on its own.
  r.window = analysis::time_window_params(o.config);
  if (o.run.t_min_s) r.window.t_min_s = o.run.t_min_s;
  if (o.run.t_max_s) r.window.t_max_s = o.run.t_max_s;
  r.window.validate(o.run.t_min_s ? "--t-min-s" : o.config.where("stats.t_min_s"),
                    o.run.t_max_s ? "--t-max-s" : o.config.where("stats.t_max_s"));
  nlohmann::json window_json;
  if (r.window.active()) {
    // Before the velocities: no difference may reach outside the window (time_window.hpp).
    Trajectories kept = analysis::select_time_window(t, r.window, o.tracks.string());
    window_json = analysis::time_window_json(r.window, t, kept);
    t = std::move(kept);
  } else {
    window_json = analysis::time_window_json(r.window, t, t);
  }
  const auto samples = analysis::compute_velocities(t, r.params.velocity);
  r.stats = analysis::region_stats(t, samples, r.params);
  r.field = analysis::velocity_field(t, samples, r.params);

  nlohmann::json& j = r.json;
  j = analysis::stats_json(r.stats, r.params, t.info);
  j["source"] = o.tracks.string();
  j["time_window_s"] = window_json;
  j["calibration"] = l.calibration_json;
  j["calibration_source"] = l.calibration_source;
  j["config"] = o.config.to_json();
  j["field"] = {{"bin_mm", r.field.bin_mm}, {"nx", r.field.nx},       {"ny", r.field.ny},
                {"x0_mm", r.field.x0_mm},   {"y0_mm", r.field.y0_mm}, {"file", "stats.h5:/observables/field"}};
  r.trajectories = std::move(t);
  return r;
}

void write_stats_outputs(const StatsResult& r, const StatsOptions& o, const OutputDir& out) {
  const nlohmann::json& j = r.json;
  const auto& info = r.trajectories.info;
  write_text_atomic(out.file("stats.json"), j.dump(2) + "\n");
  std::vector<io::H5Dataset> datasets;
  for (auto& a : analysis::region_arrays(r.stats)) datasets.push_back({a.path, a.values, a.shape, a.unit});
  for (auto& a : analysis::field_arrays(r.field)) datasets.push_back({a.path, a.values, a.shape, a.unit});
  nlohmann::json parameters{{"stats", j}};
  parameters["stats"].erase("pdf_vx");  // arrays live under /observables
  parameters["stats"].erase("pdf_vy");
  parameters["calibration"] = j["calibration"];
  parameters["run"] = to_json(info);
  io::write_results_h5(out.file("stats.h5"), parameters, datasets);

  std::string title = info.obstacle_shape;
  if (info.exit_width_mm) title += ", W = " + plot::num(*info.exit_width_mm) + " mm";
  if (info.obstacle_height_mm) title += ", L = " + plot::num(*info.obstacle_height_mm) + " mm";
  analysis::write_pdf_figures(out.staging(), r.stats, title);
  std::optional<analysis::BackgroundImage> bg;
  if (!o.run.background_png.empty()) {
    if (!fs::exists(o.run.background_png))
      throw InputError(describe(o.run.background_png.string(), "no such file (--background)"));
    const auto e = j["calibration"]["exit_px"];
    const double s = r.calibration.mm_per_px;
    bg = analysis::BackgroundImage{fs::absolute(o.run.background_png), -e[0].get<double>() * s,
                                   -e[1].get<double>() * s, s};
  }
  analysis::write_field_figures(out.staging(), r.field, r.params.region_mm, title, bg);
}

std::string describe_stats(const StatsResult& r) {
  auto show = [](const std::optional<double>& v, const std::optional<double>& e) {
    if (!v) return std::string("undefined");
    return plot::num(*v).substr(0, 8) + " +- " + (e ? plot::num(*e).substr(0, 6) : std::string("?"));
  };
  const auto& s = r.stats;
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%s\nregion A x [%g, %g] y [%g, %g] mm: %lld samples in %lld frames\n",
                calib::summary(r.calibration, r.frame_size_px[0], r.frame_size_px[1]).c_str(), s.region_mm.x0,
                s.region_mm.x1, s.region_mm.y0, s.region_mm.y1, static_cast<long long>(s.n_samples),
                static_cast<long long>(s.n_frames));
  out << line;
  if (r.window.active()) {
    const auto& w = r.json["time_window_s"];
    std::snprintf(line, sizeof line, "time window %s ... %s s: %lld of %lld points\n",
                  r.window.t_min_s ? plot::num(*r.window.t_min_s).c_str() : "-inf",
                  r.window.t_max_s ? plot::num(*r.window.t_max_s).c_str() : "inf",
                  static_cast<long long>(w["points_kept"].get<std::int64_t>()),
                  static_cast<long long>(w["points_total"].get<std::int64_t>()));
    out << line;
  }
  out << "phi = " << show(s.phi, s.phi_stderr) << ", Tgx = " << show(s.tgx_mm2_s2, s.tgx_stderr_mm2_s2)
      << " mm^2/s^2, Tgy = " << show(s.tgy_mm2_s2, s.tgy_stderr_mm2_s2) << " mm^2/s^2";
  for (const auto& w : s.warnings) out << "\nwarning: " << w;
  return out.str();
}

}  // namespace ptv::pipeline
