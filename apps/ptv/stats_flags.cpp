#include "stats_flags.hpp"

#include "ptv/core/error.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/io/frames.hpp"

namespace ptv::cli {

void add_run_flags(CLI::App& sub, RunFlags& f, bool all) {
  sub.add_option("--shape", f.shape, "obstacle shape: none|circle|triangle|inverted_triangle|bar (overrides the run metadata)");
  sub.add_option("--exit-width-mm", f.exit_width_mm, "exit width W, mm (overrides the run metadata)");
  sub.add_option("--obstacle-height-mm", f.obstacle_height_mm,
                 "obstacle height L, mm (overrides the run metadata; sets region A's height when < 30 mm)");
  if (!all) return;
  add_frame_size_flag(sub, f.frame_size_px);
  sub.add_option("--t-min-s", f.t_min_s, "keep points with time_s >= T0, s, before velocities (overrides stats.t_min_s)");
  sub.add_option("--t-max-s", f.t_max_s, "keep points with time_s <= T1, s, before velocities (overrides stats.t_max_s)");
  sub.add_flag("--all-times", f.all_times,
               "every point, even where the input has a default window (a DEM run's flow windows)");
  sub.add_flag("--recalibrate", f.recalibrate,
               "let --mm-per-px, --fps, --exit-px, --diameter-mm override the input's calibration "
               "(positions recomputed from its pixel columns); without it a contradicting flag is refused");
  sub.add_option("--background", f.background, "PNG frame drawn under the quiver plot")->check(ptv::cli::ExistingInputFile);
}

pipeline::StatsOptions stats_options(const std::string& tracks, const CalibrationFlags& cal, const RunFlags& run) {
  pipeline::StatsOptions o;
  o.tracks = tracks;
  o.config_path = cal.config_path;
  o.config = cal.config_path.empty() ? Config() : Config::load(cal.config_path);
  o.calibration = cal.overrides();
  o.recalibrate = run.recalibrate;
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
  o.run.frame_size_px = parse_frame_size(run.frame_size_px);
  o.run.t_min_s = run.t_min_s;
  o.run.t_max_s = run.t_max_s;
  o.run.all_times = run.all_times;
  if (!run.background.empty()) {  // by its header, before gnuplot decodes it (20000 x 20000 px took 23.7 GB)
    const auto header = io::read_image_header(run.background);
    if (header.format != "png")
      throw InputError(describe(run.background, "--background: expected a PNG image, the file is " + header.format));
  }
  o.run.background_png = run.background;
  return o;
}

}  // namespace ptv::cli
