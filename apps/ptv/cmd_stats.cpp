// ptv stats: region A statistics (PDFs, Tgx, Tgy, phi) and the velocity field
// of a track table, as stats.json, stats.h5 and figures in OUTDIR.
//
//   ptv stats run1/tracks.h5 -o run1/stats
//   ptv stats tracks.csv --exit-px 416,860 --mm-per-px 0.26 --fps 500 -o stats
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pipeline_stats.hpp"
#include "ptv/analysis/export.hpp"
#include "ptv/analysis/field.hpp"
#include "ptv/analysis/figures.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/analysis/time_window.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/plot/gnuplot.hpp"

namespace fs = std::filesystem;

namespace ptv::cli {


namespace {

bool any_calibration_flag(const CalibrationFlags& f) {
  return f.mm_per_px || f.fps || f.diameter_mm || !f.exit_px.empty();
}

std::array<int, 2> frame_size_from(const nlohmann::json& calibration) {
  if (calibration.contains("frame_size_px") && calibration["frame_size_px"].is_array() &&
      calibration["frame_size_px"].size() == 2)
    return {calibration["frame_size_px"][0].get<int>(), calibration["frame_size_px"][1].get<int>()};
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

}  // namespace

void run_stats(const fs::path& tracks_path, const CalibrationFlags& cal, const RunFlags& runflags,
               const fs::path& outdir, bool overwrite, bool quiet) {
  if (!fs::exists(tracks_path)) throw InputError(describe(tracks_path.string(), "no such file"));
  Config config = cal.config_path.empty() ? Config() : Config::load(cal.config_path);
  Trajectories t;
  calib::Calibration c;
  nlohmann::json calibration_json;
  std::string calibration_source;
  const std::string ext = tracks_path.extension().string();
  if (ext == ".h5" || ext == ".hdf5") {
    auto h = io::read_trajectories_h5(tracks_path);
    const nlohmann::json stored =
        h.parameters.contains("calibration") ? h.parameters["calibration"] : nlohmann::json::object();
    c = calib::calibration_from_json(stored, tracks_path.string() + ": /parameters/calibration");
    const auto size = frame_size_from(stored);
    if (any_calibration_flag(cal)) {
      if (h.pixels.empty())
        throw InputError(describe(tracks_path.string(),
                                  "calibration flags given but the file has no pixel positions to recalibrate"));
      c = calib::apply(c, cal.overrides());
      t = calib::to_physical(h.pixels, c, size[0], size[1], h.trajectories.info);
      calibration_source = "stored in " + tracks_path.filename().string() + ", overridden by flags";
    } else {
      t = std::move(h.trajectories);
      calibration_source = "stored in " + tracks_path.filename().string();
    }
    calibration_json = calib::to_json(c, size[0], size[1]);
  } else if (ext == ".csv") {
    auto csv = io::read_tracks_csv(tracks_path);
    c = cal.calibration(config);
    std::array<int, 2> size{0, 0};
    if (!runflags.frame_size.empty()) {
      const auto s = calib::parse_point(runflags.frame_size, "--frame-size");
      size = {static_cast<int>(s[0]), static_cast<int>(s[1])};
    }
    if (!c.exit_px && size[0] <= 0)
      throw ConfigError(describe(tracks_path.string(),
                                 "a tracks.csv has no frame size: give --exit-px X,Y (or cell.exit_px in the "
                                 "config) or --frame-size W,H for the bottom-centre default"));
    RunInfo info = run_json_beside(tracks_path).value_or(RunInfo{});
    if (info.source.empty()) info.source = tracks_path.string();
    t = calib::to_physical(csv.pixels, c, size[0], size[1], info);
    calibration_json = calib::to_json(c, size[0], size[1]);
    calibration_source = cal.config_path.empty() ? "flags and defaults" : "config " + cal.config_path + " and flags";
  } else {
    throw InputError(describe(tracks_path.string(), "expected tracks.h5 or tracks.csv (extension '" + ext + "')"));
  }
  if (!runflags.shape.empty()) t.info.obstacle_shape = runflags.shape;
  if (runflags.shape == "none") t.info.obstacle_height_mm.reset();  // no obstacle: no L
  if (runflags.exit_width_mm) t.info.exit_width_mm = runflags.exit_width_mm;
  if (runflags.obstacle_height_mm) t.info.obstacle_height_mm = runflags.obstacle_height_mm;
  validate(t, tracks_path.string());

  auto params = analysis::stats_params(config, t.info);
  // Nominal disks use the calibration's bead diameter (flags included).
  if (params.disk_diameter_mm) params.disk_diameter_mm = c.diameter_mm;
  // Time window: flags override the config, each bound on its own.
  analysis::TimeWindow window = analysis::time_window_params(config);
  if (runflags.t_min_s) window.t_min_s = runflags.t_min_s;
  if (runflags.t_max_s) window.t_max_s = runflags.t_max_s;
  window.validate(runflags.t_min_s ? "--t-min-s" : config.where("stats.t_min_s"),
                  runflags.t_max_s ? "--t-max-s" : config.where("stats.t_max_s"));
  nlohmann::json window_json;
  if (window.active()) {
    // Before the velocities: no difference may reach outside the window (time_window.hpp).
    Trajectories kept = analysis::select_time_window(t, window, tracks_path.string());
    window_json = analysis::time_window_json(window, t, kept);
    t = std::move(kept);
  } else {
    window_json = analysis::time_window_json(window, t, t);
  }
  const auto samples = analysis::compute_velocities(t, params.velocity);
  const auto stats = analysis::region_stats(t, samples, params);
  const auto field = analysis::velocity_field(t, samples, params);

  nlohmann::json j = analysis::stats_json(stats, params, t.info);
  j["source"] = tracks_path.string();
  j["time_window_s"] = window_json;
  j["calibration"] = calibration_json;
  j["calibration_source"] = calibration_source;
  j["config"] = config.to_json();
  j["field"] = {{"bin_mm", field.bin_mm}, {"nx", field.nx}, {"ny", field.ny}, {"x0_mm", field.x0_mm},
                {"y0_mm", field.y0_mm}, {"file", "stats.h5:/observables/field"}};

  OutputDir out(outdir, overwrite);
  write_text_atomic(out.file("stats.json"), j.dump(2) + "\n");
  std::vector<io::H5Dataset> datasets;
  for (auto& a : analysis::region_arrays(stats)) datasets.push_back({a.path, a.values, a.shape, a.unit});
  for (auto& a : analysis::field_arrays(field)) datasets.push_back({a.path, a.values, a.shape, a.unit});
  nlohmann::json parameters{{"stats", j}};
  parameters["stats"].erase("pdf_vx");  // arrays live under /observables
  parameters["stats"].erase("pdf_vy");
  parameters["calibration"] = calibration_json;
  parameters["run"] = to_json(t.info);
  io::write_results_h5(out.file("stats.h5"), parameters, datasets);

  std::string title = t.info.obstacle_shape;
  if (t.info.exit_width_mm) title += ", W = " + plot::num(*t.info.exit_width_mm) + " mm";
  if (t.info.obstacle_height_mm) title += ", L = " + plot::num(*t.info.obstacle_height_mm) + " mm";
  analysis::write_pdf_figures(out.staging(), stats, title);
  std::optional<analysis::BackgroundImage> bg;
  if (!runflags.background.empty()) {
    if (!fs::exists(runflags.background)) throw InputError(describe(runflags.background, "no such file (--background)"));
    const auto e = calibration_json["exit_px"];
    bg = analysis::BackgroundImage{fs::absolute(runflags.background), -e[0].get<double>() * c.mm_per_px,
                                   -e[1].get<double>() * c.mm_per_px, c.mm_per_px};
  }
  analysis::write_field_figures(out.staging(), field, params.region_mm, title, bg);
  out.commit();

  if (!quiet) {
    auto show = [](const std::optional<double>& v, const std::optional<double>& e) {
      if (!v) return std::string("undefined");
      return plot::num(*v).substr(0, 8) + " +- " + (e ? plot::num(*e).substr(0, 6) : std::string("?"));
    };
    std::fprintf(stderr, "%s\nregion A x [%g, %g] y [%g, %g] mm: %lld samples in %lld frames\n",
                 calib::summary(c, frame_size_from(calibration_json)[0], frame_size_from(calibration_json)[1]).c_str(),
                 stats.region_mm.x0, stats.region_mm.x1, stats.region_mm.y0, stats.region_mm.y1,
                 static_cast<long long>(stats.n_samples), static_cast<long long>(stats.n_frames));
    if (window.active())
      std::fprintf(stderr, "time window %s ... %s s: %lld of %lld points\n",
                   window.t_min_s ? plot::num(*window.t_min_s).c_str() : "-inf",
                   window.t_max_s ? plot::num(*window.t_max_s).c_str() : "inf",
                   static_cast<long long>(window_json["points_kept"].get<std::int64_t>()),
                   static_cast<long long>(window_json["points_total"].get<std::int64_t>()));
    std::fprintf(stderr, "phi = %s, Tgx = %s mm^2/s^2, Tgy = %s mm^2/s^2\n", show(stats.phi, stats.phi_stderr).c_str(),
                 show(stats.tgx_mm2_s2, stats.tgx_stderr_mm2_s2).c_str(),
                 show(stats.tgy_mm2_s2, stats.tgy_stderr_mm2_s2).c_str());
    for (const auto& w : stats.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
}

}  // namespace ptv::cli

namespace {
struct Options {
  std::string tracks;
  ptv::cli::CalibrationFlags cal;
  ptv::cli::OutputFlags out;
  ptv::cli::RunFlags run;
} opt;

ptv::cli::Registrar reg{{"stats", "Region A statistics (PDFs, Tgx, phi) and velocity field of tracks.h5 or tracks.csv",
                         [](CLI::App& sub) {
  sub.add_option("TRACKS", opt.tracks, "tracks.h5 (its calibration is used; flags override) or tracks.csv")
      ->required();
  ptv::cli::add_calibration_flags(sub, opt.cal);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.add_option("--frame-size", opt.run.frame_size, "frame size W,H in px (tracks.csv without --exit-px)");
  sub.add_option("--shape", opt.run.shape, "obstacle shape (overrides the run metadata)");
  sub.add_option("--exit-width-mm", opt.run.exit_width_mm, "exit width W, mm (overrides the run metadata)");
  sub.add_option("--obstacle-height-mm", opt.run.obstacle_height_mm,
                 "obstacle height L, mm (overrides the run metadata; sets region A's height when < 30 mm)");
  sub.add_option("--t-min-s", opt.run.t_min_s,
                 "keep points with time_s >= T0, s, before velocities (overrides stats.t_min_s)");
  sub.add_option("--t-max-s", opt.run.t_max_s,
                 "keep points with time_s <= T1, s, before velocities (overrides stats.t_max_s)");
  sub.add_option("--background", opt.run.background, "PNG frame drawn under the quiver plot")->check(CLI::ExistingFile);
  sub.callback([] {
    ptv::cli::run_stats(opt.tracks, opt.cal, opt.run, opt.out.outdir, opt.out.overwrite, opt.out.quiet);
    // Printed here, not in run_stats: under `ptv analyze` the folder is still staged.
    if (!opt.out.quiet) std::fprintf(stderr, "wrote %s\n", opt.out.outdir.c_str());
  });
}}};
}  // namespace
