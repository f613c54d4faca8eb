// ptv analyze: the main job in one command, footage -> tracks -> statistics and figures.
//
//   ptv analyze FOOTAGE -o OUTDIR [--config F] [calibration flags] [--shape bar --obstacle-height-mm 45]
//
// OUTDIR/tracks.{csv,h5}, run.json, frame_first.png, and OUTDIR/stats/ (as `ptv stats`);
// with --report also OUTDIR/report.html (as `ptv report OUTDIR`).
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stats_flags.hpp"
#include "track_flags.hpp"
#include "ptv/core/error.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/pipeline/report.hpp"

namespace {
struct Options {
  ptv::cli::TrackFlags track;
  ptv::cli::RunFlags run;
  ptv::cli::OutputFlags out;
  bool report = false;
} opt;

// The first selected frame as an 8-bit PNG, stretched to its own range: the
// background of the quiver plot.
void write_first_frame(const ptv::pipeline::TrackOptions& options, const std::string& path) {
  auto source = ptv::io::open_frames(options.input, ptv::pipeline::frame_options(options));
  ptv::io::Frame frame;
  if (!source->next(frame)) return;
  cv::Mat out;
  cv::normalize(frame.image, out, 0, 255, cv::NORM_MINMAX, CV_8U);
  if (!cv::imwrite(path, out)) throw ptv::InputError(ptv::describe(path, "cannot write PNG"));
}

ptv::cli::Registrar reg{{"analyze", "Footage to tracks, region A statistics and figures in one command",
                         [](CLI::App& sub) {
  ptv::cli::add_track_flags(sub, opt.track);
  ptv::cli::add_output_flags(sub, opt.out);
  ptv::cli::add_run_flags(sub, opt.run, /*all=*/false);
  sub.add_flag("--report", opt.report, "also write report.html: the page of `ptv report` for this run");
  sub.callback([] {
    auto options = opt.track.options(opt.out.quiet);
    options.run.obstacle_shape = opt.run.shape;
    options.run.exit_width_mm = opt.run.exit_width_mm;
    options.run.obstacle_height_mm = opt.run.obstacle_height_mm;
    ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {options.input, opt.track.calibration.config_path});
    // Tracks stream to the files (no table kept); the statistics below read
    // tracks.h5 back, which holds the whole physical table while they run.
    const auto result = ptv::pipeline::track_footage_to(options, out, ptv::cli::overlay_writer(opt.track.detect, out));
    const auto background = out.file("frame_first.png");
    write_first_frame(options, background.string());

    // Statistics from the file just written: the same path a user takes with `ptv stats`.
    ptv::cli::CalibrationFlags stored;  // no flags: the calibration stored in tracks.h5 is used
    stored.config_path = opt.track.calibration.config_path;
    ptv::cli::RunFlags run = opt.run;
    run.background = background.string();
    const auto stats_options = ptv::cli::stats_options(out.file("tracks.h5").string(), stored, run);
    const auto stats = ptv::pipeline::compute_stats(stats_options);
    ptv::OutputDir stats_out(out.file("stats"), false);
    ptv::pipeline::write_stats_outputs(stats, stats_options, stats_out);
    stats_out.commit();
    if (opt.report) {
      ptv::pipeline::ReportOptions report;
      report.runs = {out.staging()};
      report.labels = {opt.out.outdir};  // the folder it will be, not the staging one
      report.version = PTV_VERSION;
      ptv::write_text_atomic(out.file("report.html"), ptv::pipeline::report_html(report));
    }
    out.commit();
    std::printf("%s\n%s\nwrote %s/{tracks.csv,tracks.h5,run.json,frame_first.png,stats/}\n",
                ptv::cli::as_flags(ptv::pipeline::describe_stats(stats)).c_str(),
                ptv::cli::as_flags(ptv::pipeline::describe_tracking(result)).c_str(),
                opt.out.outdir.c_str());
  });
}}};
}  // namespace
