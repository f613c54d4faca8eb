#include "stats_flags.hpp"

#include "ptv/core/error.hpp"

namespace ptv::cli {

void add_run_flags(CLI::App& sub, RunFlags& f, bool all) {
  sub.add_option("--shape", f.shape, "obstacle shape: none|circle|triangle|inverted_triangle|bar (overrides the run metadata)");
  sub.add_option("--exit-width-mm", f.exit_width_mm, "exit width W, mm (overrides the run metadata)");
  sub.add_option("--obstacle-height-mm", f.obstacle_height_mm,
                 "obstacle height L, mm (overrides the run metadata; sets region A's height when < 30 mm)");
  if (!all) return;
  sub.add_option("--frame-size", f.frame_size, "frame size W,H in px (tracks.csv without --exit-px)");
  sub.add_option("--t-min-s", f.t_min_s, "keep points with time_s >= T0, s, before velocities (overrides stats.t_min_s)");
  sub.add_option("--t-max-s", f.t_max_s, "keep points with time_s <= T1, s, before velocities (overrides stats.t_max_s)");
  sub.add_option("--background", f.background, "PNG frame drawn under the quiver plot")->check(CLI::ExistingFile);
}

pipeline::StatsOptions stats_options(const std::string& tracks, const CalibrationFlags& cal, const RunFlags& run) {
  pipeline::StatsOptions o;
  o.tracks = tracks;
  o.config_path = cal.config_path;
  o.config = cal.config_path.empty() ? Config() : Config::load(cal.config_path);
  o.calibration = cal.overrides();
  // Checked here, with the flags' names: the stored metadata is checked where it is read.
  if (!run.shape.empty()) {
    RunInfo shape_only;
    shape_only.obstacle_shape = run.shape;
    validate(shape_only, "--shape");
  }
  if (run.exit_width_mm) require_positive(*run.exit_width_mm, "--exit-width-mm");
  if (run.obstacle_height_mm) require_positive(*run.obstacle_height_mm, "--obstacle-height-mm");
  o.run.shape = run.shape;
  o.run.exit_width_mm = run.exit_width_mm;
  o.run.obstacle_height_mm = run.obstacle_height_mm;
  if (!run.frame_size.empty()) {
    const auto s = calib::parse_point(run.frame_size, "--frame-size");
    o.run.frame_size_px = std::array<int, 2>{static_cast<int>(s[0]), static_cast<int>(s[1])};
  }
  o.run.t_min_s = run.t_min_s;
  o.run.t_max_s = run.t_max_s;
  o.run.background_png = run.background;
  return o;
}

}  // namespace ptv::cli
