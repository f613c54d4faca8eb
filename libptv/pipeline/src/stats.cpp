#include "ptv/pipeline/stats.hpp"
#include "ptv/core/json.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "ptv/analysis/named_arrays.hpp"
#include "ptv/analysis/observables.hpp"
#include "ptv/analysis/velocity.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/format.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/plot/gnuplot.hpp"

namespace fs = std::filesystem;

namespace ptv::pipeline {

namespace {

const char* const kRecalibrate = "give `recalibrate` (recalibrate = true) to recompute the positions from the pixel "
                                 "columns with the flags";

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

bool differs(double a, double b) { return std::fabs(a - b) > 1e-6 * std::max({std::fabs(a), std::fabs(b), 1e-9}); }

// What the input says about each part of the calibration (absent: it does not say).
struct Said {
  std::optional<double> mm_per_px, fps, diameter_mm;
  std::optional<std::array<double, 2>> exit_px;
};

Said said_by(const calib::Calibration& c) { return {c.mm_per_px, c.fps, c.diameter_mm, c.exit_px}; }

Said said_by(const calib::ColumnCalibration& c) { return {c.mm_per_px, c.fps, std::nullopt, c.exit_px}; }

// "--fps 500 (tracks.h5 says 1000)" for each flag that disagrees with the input.
std::vector<std::string> contradictions(const calib::CalibrationOverrides& f, const Said& s, const std::string& who) {
  std::vector<std::string> out;
  auto check = [&](const char* key, const std::optional<double>& given, const std::optional<double>& known) {
    if (given && known && differs(*given, *known))
      out.push_back(option(key) + " " + format_exact(*given) + " (" + who + " says " + format_exact(*known) + ")");
  };
  check("mm_per_px", f.mm_per_px, s.mm_per_px);
  check("fps", f.fps, s.fps);
  check("diameter_mm", f.diameter_mm, s.diameter_mm);
  if (f.exit_px && s.exit_px &&
      (std::fabs((*f.exit_px)[0] - (*s.exit_px)[0]) > 1e-6 || std::fabs((*f.exit_px)[1] - (*s.exit_px)[1]) > 1e-6))
    out.push_back(option("exit_px") + " " + format_exact((*f.exit_px)[0]) + "," + format_exact((*f.exit_px)[1]) + " (" + who +
                  " says " + format_sig((*s.exit_px)[0], 9) + "," + format_sig((*s.exit_px)[1], 9) + ")");
  return out;
}

std::string joined(const std::vector<std::string>& v, const std::string& sep = "; ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

void refuse(const std::vector<std::string>& clash, const std::string& where) {
  if (!clash.empty()) throw ConfigError(describe(where, "flags contradict the input: " + joined(clash) + "; " + kRecalibrate));
}

// A flag that moves positions (scale, frame rate, exit) rather than only the bead size.
bool moves_positions(const calib::CalibrationOverrides& f) { return f.mm_per_px || f.fps || f.exit_px; }

// run.json beside a tracks.csv: {"run": {...}, "calibration": {...}} as `ptv track` writes it
// (or the run object itself).
struct Beside {
  std::optional<RunInfo> run;
  std::optional<calib::Calibration> calibration;
  std::array<int, 2> frame_size_px{0, 0};
};

Beside run_json_beside(const fs::path& tracks) {
  Beside b;
  const fs::path p = tracks.parent_path() / "run.json";
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(p, ec))) return b;  // a link (a loop, /dev/zero) is read_text's to name
  const auto j = nlohmann::json::parse(read_text(p), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(describe(p.string(), "not a JSON object"));
  b.run = run_info_from_json(j.contains("run") ? j["run"] : j, p.string());
  if (j.contains("calibration")) {
    b.calibration = calib::calibration_from_json(j["calibration"], p.string() + ": calibration");
    b.frame_size_px = frame_size_from(j["calibration"]);
  }
  return b;
}


// Columns of a tracks CSV that the statistics do not use (trackpy's mass, size, ...).
std::vector<std::string> ignored_columns(const io::TracksCsv& csv) {
  static const std::set<std::string> used = {"frame", "particle", "x", "y", "r", "quality", "time_s", "x_mm", "y_mm"};
  std::vector<std::string> out;
  for (const auto& c : csv.columns)
    if (!used.count(c)) out.push_back(c.empty() ? "(the unnamed index column)" : c);
  return out;
}

// Parts of the calibration that nothing gave (no flag, no config key): their defaults.
std::vector<std::string> defaults_used(const Config& config, const calib::CalibrationOverrides& f,
                                       const calib::Calibration& c) {
  std::vector<std::string> out;
  if (!f.mm_per_px && !config.has("camera.mm_per_px")) out.push_back(format_sig(c.mm_per_px, 6) + " mm/px");
  if (!f.fps && !config.has("camera.fps")) out.push_back(format_sig(c.fps, 6) + " fps");
  if (!f.diameter_mm && !config.has("particles.diameter_mm")) out.push_back("bead diameter " + format_sig(c.diameter_mm, 6) + " mm");
  return out;
}

// Pixel tracks -> trajectories with a calibration stored with them (`who` says
// where, for messages; nullptr: the config's) and the flags on top.
StatsInput calibrate_pixels(PixelTracks pixels, const calib::Calibration* stored, std::array<int, 2> stored_size,
                            const std::string& who, RunInfo info, const StatsOptions& o, const std::string& where,
                            bool has_radius) {
  if (stored && !o.recalibrate) refuse(contradictions(o.calibration, said_by(*stored), who), where);
  StatsInput in;
  auto& said = in.assumptions;
  in.calibration = calib::apply(stored ? *stored : calib::load_calibration(o.config), o.calibration);
  const calib::Calibration& c = in.calibration;
  in.frame_size_px = stored_size[0] > 0 ? stored_size : o.run.frame_size_px.value_or(std::array<int, 2>{0, 0});
  const bool overridden = stored && o.recalibrate && !contradictions(o.calibration, said_by(*stored), who).empty();
  if (stored) {
    in.calibration_source = "stored with the tracks" + std::string(overridden ? ", overridden by flags (`recalibrate`)" : "");
  } else {
    in.calibration_source = o.config_path.empty() ? "flags and defaults" : "config " + o.config_path + " and flags";
    if (const auto d = defaults_used(o.config, o.calibration, c); !d.empty())
      said.push_back("defaults (no flag or config key gave them): " + joined(d, ", "));
  }
  if (!has_radius) {  // trackpy: the bead radius
    for (auto& p : pixels) p.r = c.diameter_mm / 2 / c.mm_per_px;
    said.push_back("no r column: every disk has the calibration's bead diameter " + format_sig(c.diameter_mm, 6) + " mm");
  }
  if (!c.exit_px && in.frame_size_px[0] <= 0)
    throw ConfigError(describe(where, "tracks in pixels without a frame size or an exit position: give `exit_px` X,Y "
                                      "(or cell.exit_px in the config) or `frame_size_px` W,H for the bottom-centre "
                                      "default (a tracks.csv: or keep the run.json that ptv track writes beside it)"));
  if (info.source.empty()) info.source = where;
  in.trajectories = calib::to_physical(pixels, c, in.frame_size_px[0], in.frame_size_px[1], info);
  said.push_back(overridden ? "positions recomputed from the pixel positions with the flags (`recalibrate`)"
                            : "positions from the pixel columns x, y and the calibration");
  return in;
}

// Trajectories in mm with a calibration stored with them (nullptr: the
// config's): it gives the bead diameter and, when unknown, the frame interval.
StatsInput physical_input(Trajectories t, const calib::Calibration* stored, std::array<int, 2> stored_size,
                          const std::string& who, const StatsOptions& o, const std::string& where) {
  calib::CalibrationOverrides position_flags = o.calibration;
  position_flags.diameter_mm.reset();
  std::vector<std::string> moved = stored ? contradictions(position_flags, said_by(*stored), who) : std::vector<std::string>{};
  if (!stored && moves_positions(o.calibration)) moved.push_back("`mm_per_px`, `fps` or `exit_px`");
  if (!moved.empty())
    throw InputError(describe(where, "calibration flags given but the tracks have no pixel positions to recalibrate "
                                     "(they are in mm already): " + joined(moved)));
  if (stored && !o.recalibrate) {
    const auto clash = contradictions(o.calibration, said_by(*stored), who);
    if (!clash.empty())
      throw ConfigError(describe(where, "flags contradict the input: " + joined(clash) +
                                            "; give `recalibrate` (recalibrate = true) to use the flags"));
  }
  StatsInput in;
  in.calibration = calib::apply(stored ? *stored : calib::load_calibration(o.config), o.calibration);
  in.frame_size_px = stored_size;
  if (!(t.frame_interval_s > 0)) t.frame_interval_s = 1.0 / in.calibration.fps;
  if (t.info.source.empty()) t.info.source = where;
  in.trajectories = std::move(t);
  in.calibration_source = stored ? "stored with the tracks" : o.config_path.empty() ? "defaults" : "config " + o.config_path;
  if (stored && o.calibration.diameter_mm) in.calibration_source += ", bead diameter from `diameter_mm`";
  return in;
}

StatsInput load_h5(const StatsOptions& o) {
  const fs::path& path = o.tracks;
  const std::string name = path.filename().string(), where = path.string();
  auto h = io::read_trajectories_h5(path);
  const bool stored = h.parameters.contains("calibration");
  const nlohmann::json calibration_json = stored ? h.parameters["calibration"] : nlohmann::json::object();
  const calib::Calibration c = calib::calibration_from_json(calibration_json, where + ": /parameters/calibration");
  const std::array<int, 2> size = frame_size_from(calibration_json);
  // With pixels stored, a contradiction can be resolved by --recalibrate;
  // without (a DEM run), physical_input says why not.
  if (!o.recalibrate && !h.pixels.empty()) refuse(contradictions(o.calibration, stored ? said_by(c) : Said{}, name), where);
  calib::CalibrationOverrides position_flags = o.calibration;
  position_flags.diameter_mm.reset();
  const bool recompute = o.recalibrate && moves_positions(o.calibration) &&
                         (!stored || !contradictions(position_flags, said_by(c), name).empty());
  StatsInput l;
  if (recompute) {
    if (h.pixels.empty())
      throw InputError(describe(where, "`recalibrate` with `mm_per_px`, `fps` or `exit_px`, but the file has no pixel "
                                       "positions to recompute"));
    l = calibrate_pixels(h.pixels, stored ? &c : nullptr, size, name, h.trajectories.info, o, where, true);
  } else {
    l = physical_input(std::move(h.trajectories), stored ? &c : nullptr, size, name, o, where);
  }
  l.calibration_source.replace(0, std::string("stored with the tracks").size(),
                               stored ? "stored in " + name : "defaults (" + name + " stores none)");
  l.default_window = dem_flow_windows(h.parameters, where);
  if (h.parameters.contains("geometry_mm"))
    l.outline = cell_outline_from_json(h.parameters["geometry_mm"], where + ": /parameters/geometry_mm");
  return l;
}

// Without --recalibrate, a flag must agree with run.json and with the columns,
// and run.json with the columns.
void check_csv_flags(const StatsOptions& o, const Beside& beside, const std::optional<calib::ColumnCalibration>& columns) {
  const std::string where = o.tracks.string();
  const std::string the_columns = "its time_s, x_mm, y_mm columns";
  if (beside.calibration) refuse(contradictions(o.calibration, said_by(*beside.calibration), "run.json"), where);
  if (!columns) return;
  refuse(contradictions(o.calibration, said_by(*columns), the_columns), where);
  const auto& f = o.calibration;
  if ((f.mm_per_px && !columns->mm_per_px) || (f.exit_px && !columns->exit_px) || (f.fps && !columns->fps))
    throw ConfigError(describe(where, "a calibration flag cannot be checked against the time_s, x_mm, y_mm columns (" +
                                          joined(columns->problems) + "), and the positions come from them; " +
                                          kRecalibrate));
  if (beside.calibration) {
    const calib::Calibration& b = *beside.calibration;
    const auto clash = contradictions(calib::CalibrationOverrides{b.mm_per_px, b.fps, std::nullopt, b.exit_px},
                                      said_by(*columns), the_columns);
    if (!clash.empty())
      throw InputError(describe(where, "the calibration in " + (o.tracks.parent_path() / "run.json").string() +
                                           " disagrees with the file's columns: " + joined(clash) + "; " + kRecalibrate));
  }
}

// The calibration of a CSV whose columns are used: run.json beside it (which
// agrees with them), else what the columns imply over the config; then the flags.
void csv_calibration(const StatsOptions& o, const Beside& beside, const calib::ColumnCalibration& columns,
                     StatsInput& l) {
  const std::string name = o.tracks.filename().string();
  calib::Calibration base = beside.calibration ? *beside.calibration : calib::load_calibration(o.config);
  l.frame_size_px = beside.calibration ? beside.frame_size_px : o.run.frame_size_px.value_or(std::array<int, 2>{0, 0});
  if (!beside.calibration) {
    if (columns.mm_per_px) base.mm_per_px = *columns.mm_per_px;
    if (columns.fps) base.fps = *columns.fps;
    if (columns.exit_px) base.exit_px = columns.exit_px;
  }
  l.calibration_source = "time_s, x_mm, y_mm columns of " + name + (beside.calibration ? " (agree with run.json)" : "");
  l.calibration = calib::apply(base, o.calibration);
}

// The columns as they are, with radii from the pixel column and the scale.
Trajectories columns_as_trajectories(io::TracksCsv& csv, const StatsInput& l, RunInfo info) {
  const calib::Calibration& c = l.calibration;
  Trajectories t = std::move(*csv.physical);
  for (std::size_t k = 0; k < t.points.size(); ++k) t.points[k].r_mm = csv.pixels[k].r * c.mm_per_px;
  if (!(t.frame_interval_s > 0)) t.frame_interval_s = 1.0 / c.fps;
  info.extra["calibration"] = calib::to_json(c, l.frame_size_px[0], l.frame_size_px[1]);
  t.info = std::move(info);
  sort_canonical(t);
  return t;
}

StatsInput load_csv(const StatsOptions& o) {
  const fs::path& path = o.tracks;
  const std::string name = path.filename().string();
  auto csv = io::read_tracks_csv(path);
  const Beside beside = run_json_beside(path);
  std::optional<calib::ColumnCalibration> columns;
  if (csv.physical) columns = calib::calibration_of_columns(csv.pixels, *csv.physical);
  if (!o.recalibrate) check_csv_flags(o, beside, columns);
  RunInfo info = beside.run.value_or(RunInfo{});
  if (info.source.empty()) info.source = path.string();

  StatsInput l;
  if (columns && !o.recalibrate) {  // the columns as they are
    csv_calibration(o, beside, *columns, l);
    const calib::Calibration& c = l.calibration;
    if (!csv.has_radius) {
      for (auto& p : csv.pixels) p.r = c.diameter_mm / 2 / c.mm_per_px;
      l.assumptions.push_back("no r column: every disk has the calibration's bead diameter " +
                              format_sig(c.diameter_mm, 6) + " mm");
    }
    l.trajectories = columns_as_trajectories(csv, l, std::move(info));
    std::string what = "positions and times from the time_s, x_mm, y_mm columns";
    if (columns->mm_per_px && columns->fps)
      what += " (they imply " + format_sig(*columns->mm_per_px, 6) + " mm/px, " + format_sig(*columns->fps, 6) + " fps)";
    for (const auto& p : columns->problems) what += "; " + p;
    l.assumptions.push_back(what);
  } else {  // the pixels, calibrated by run.json (or the config) and the flags
    l = calibrate_pixels(std::move(csv.pixels), beside.calibration ? &*beside.calibration : nullptr,
                         beside.frame_size_px, "run.json", std::move(info), o, path.string(), csv.has_radius);
    if (beside.calibration)
      l.calibration_source.replace(0, std::string("stored with the tracks").size(), "run.json beside " + name);
  }
  if (const auto ignored = ignored_columns(csv); !ignored.empty())
    l.assumptions.insert(l.assumptions.begin(), "columns ignored: " + joined(ignored, ", "));
  return l;
}

// The window: flags (each bound on its own) over the config, else the input's default.
analysis::TimeWindow resolve_window(const StatsInput& l, const StatsOptions& o) {
  analysis::TimeWindow w = analysis::time_window_params(o.config);
  if (w.active()) w.source = "config " + o.config.name();
  if (o.run.t_min_s) w.t_min_s = o.run.t_min_s;
  if (o.run.t_max_s) w.t_max_s = o.run.t_max_s;
  if (o.run.t_min_s || o.run.t_max_s) w.source = "flags";
  w.validate(o.run.t_min_s ? option("t_min_s") : o.config.where("stats.t_min_s"),
             o.run.t_max_s ? option("t_max_s") : o.config.where("stats.t_max_s"));
  if (!w.active() && !o.run.all_times && l.default_window) return *l.default_window;
  return w;
}

// The config's [run] (checked, whichever values a flag overrides) comes between
// the input's stored metadata and the flags, as for ptv track; the same for
// the command and the Python module.
void apply_config_run(RunInfo& info, const Config& config) {
  const RunInfo configured = run_info_from_config(config);
  if (config.has("run.obstacle_shape")) {
    info.obstacle_shape = configured.obstacle_shape;
    if (configured.obstacle_shape == "none") info.obstacle_height_mm.reset();
  }
  if (configured.exit_width_mm) info.exit_width_mm = configured.exit_width_mm;
  if (configured.obstacle_height_mm) info.obstacle_height_mm = configured.obstacle_height_mm;
}

void apply_run_overrides(RunInfo& info, const StatsOverrides& run) {
  if (!run.shape.empty()) info.obstacle_shape = run.shape;
  if (run.shape == "none") info.obstacle_height_mm.reset();  // no obstacle: no L
  if (run.exit_width_mm) info.exit_width_mm = run.exit_width_mm;
  if (run.obstacle_height_mm) info.obstacle_height_mm = run.obstacle_height_mm;
}

}  // namespace

StatsInput calibrate_pixel_tracks(PixelTracks pixels, const nlohmann::json* stored, RunInfo info,
                                  const StatsOptions& o, const std::string& where, bool has_radius) {
  std::optional<calib::Calibration> c;
  if (stored) c = calib::calibration_from_json(*stored, where + ": calibration");
  return calibrate_pixels(std::move(pixels), c ? &*c : nullptr, stored ? frame_size_from(*stored) : std::array<int, 2>{0, 0},
                          "the stored calibration", std::move(info), o, where, has_radius);
}

std::optional<analysis::TimeWindow> dem_flow_windows(const nlohmann::json& parameters, const std::string& where) {
  if (!parameters.contains("dem") || !parameters["dem"].contains("flow_windows_s")) return std::nullopt;
  const auto& w = parameters["dem"]["flow_windows_s"];
  if (!w.is_array()) throw InputError(describe(where, "/parameters/dem/flow_windows_s is not an array"));
  analysis::TimeWindow t;
  for (const auto& e : w) {
    if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number() || !(e[0].get<double>() <= e[1].get<double>()))
      throw InputError(describe(where, "/parameters/dem/flow_windows_s: expected [t0, t1] pairs with t0 <= t1"));
    t.intervals_s.push_back({e[0].get<double>(), e[1].get<double>()});
  }
  t.source = "the flow windows of the DEM run (/parameters/dem/flow_windows_s), as its summary.json";
  return t;
}

StatsInput physical_stats_input(Trajectories t, const nlohmann::json* stored, const StatsOptions& o,
                                const std::string& where) {
  std::optional<calib::Calibration> c;
  if (stored) c = calib::calibration_from_json(*stored, where + ": calibration");
  return physical_input(std::move(t), c ? &*c : nullptr, stored ? frame_size_from(*stored) : std::array<int, 2>{0, 0},
                        "the stored calibration", o, where);
}

StatsInput load_stats_input(const StatsOptions& o) {
  o.config.reject_unknown_keys(config_keys());  // a typo anywhere in a PTV config, not only under [stats]
  const fs::path& path = o.tracks;
  if (const auto why = unreadable_reason(path); !why.empty()) throw InputError(describe(path.string(), why));
  const std::string ext = path.extension().string();
  if (ext == ".h5" || ext == ".hdf5") return load_h5(o);
  if (ext == ".csv") return load_csv(o);
  throw InputError(describe(path.string(), "expected tracks.h5, trajectories.h5 or tracks.csv (extension '" + ext + "')"));
}

StatsResult compute_stats(const StatsOptions& o) { return compute_stats(load_stats_input(o), o); }

StatsResult compute_stats(StatsInput l, const StatsOptions& o) {
  Trajectories& t = l.trajectories;
  apply_config_run(t.info, o.config);
  apply_run_overrides(t.info, o.run);
  validate(t, o.tracks.string());

  StatsResult r;
  r.calibration = l.calibration;
  r.frame_size_px = l.frame_size_px;
  r.outline = l.outline;
  r.assumptions = l.assumptions;
  r.params = analysis::stats_params(o.config, t.info);
  // Nominal disks use the calibration's bead diameter (flags included).
  if (r.params.disk_diameter_mm) r.params.disk_diameter_mm = l.calibration.diameter_mm;
  r.window = resolve_window(l, o);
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
  j["calibration"] = calib::to_json(l.calibration, l.frame_size_px[0], l.frame_size_px[1]);
  j["calibration_source"] = l.calibration_source;
  j["assumptions"] = l.assumptions;
  j["config"] = o.config.to_json();
  j["field"] = {{"bin_mm", r.field.bin_mm}, {"nx", r.field.nx},       {"ny", r.field.ny},
                {"x0_mm", r.field.x0_mm},   {"y0_mm", r.field.y0_mm}, {"file", "stats.h5:/observables/field"}};
  r.trajectories = std::move(t);
  return r;
}

void write_stats_outputs(const StatsResult& r, const StatsOptions& o, const OutputDir& out) {
  const nlohmann::json& j = r.json;
  const auto& info = r.trajectories.info;
  write_text_atomic(out.file("stats.json"), ptv::json_text(j, 2) + "\n");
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
  if (info.exit_width_mm) title += ", W = " + format_sig(*info.exit_width_mm, 4) + " mm";
  if (info.obstacle_height_mm) title += ", L = " + format_sig(*info.obstacle_height_mm, 4) + " mm";
  analysis::write_pdf_figures(out.staging(), r.stats, title);
  std::optional<analysis::BackgroundImage> bg;
  if (!o.run.background_png.empty()) {
    if (std::error_code ec; !fs::exists(o.run.background_png, ec))
      throw InputError(describe(o.run.background_png.string(), "no such file (`background`)"));
    const auto e = calib::resolve_exit_px(r.calibration, r.frame_size_px[0], r.frame_size_px[1]);
    const double s = r.calibration.mm_per_px;
    bg = analysis::BackgroundImage{fs::absolute(o.run.background_png), -e[0] * s, -e[1] * s, s};
  }
  analysis::write_field_figures(out.staging(), r.field, r.params.region_mm, title, bg, r.outline);
}

std::string describe_stats(const StatsResult& r) {
  const auto& s = r.stats;
  std::ostringstream out;
  out << calib::summary(r.calibration, r.frame_size_px[0], r.frame_size_px[1]) << "\n"
      << "region A x [" << format_sig(s.region_mm.x0, 6) << ", " << format_sig(s.region_mm.x1, 6) << "] y ["
      << format_sig(s.region_mm.y0, 6) << ", " << format_sig(s.region_mm.y1, 6) << "] mm: " << s.n_samples
      << " samples in " << s.n_frames << " frames\n";
  if (r.window.active()) {
    const auto& w = r.json["time_window_s"];
    out << "time window";
    if (r.window.t_min_s || r.window.t_max_s)
      out << " " << (r.window.t_min_s ? format_sig(*r.window.t_min_s, 6) : "-inf") << " ... "
          << (r.window.t_max_s ? format_sig(*r.window.t_max_s, 6) : "inf") << " s";
    if (!r.window.intervals_s.empty()) out << " " << r.window.intervals_s.size() << " interval(s)";
    if (!r.window.source.empty()) out << " (" << r.window.source << ")";
    out << ": " << w["points_kept"].get<std::int64_t>() << " of " << w["points_total"].get<std::int64_t>()
        << " points\n";
  }
  out << analysis::describe_observables(s);
  for (const auto& w : s.warnings) out << "\nwarning: " << w;
  return out.str();
}

}  // namespace ptv::pipeline
