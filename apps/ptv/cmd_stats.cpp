// ptv stats: region A statistics (PDFs, Tgx, Tgy, phi) and the velocity field
// of a track table, as stats.json, stats.h5 and figures in OUTDIR. Results on
// stdout; what was assumed about the input on stderr (and in stats.json).
//
//   ptv stats run1/tracks.h5 -o run1/stats
//   ptv stats run1/tracks.csv -o run1/stats          (calibration from run1/run.json)
//   ptv stats tracks.csv --exit-px 416,860 --mm-per-px 0.26 --fps 500 -o stats
#include <cstdio>

#include "cli.hpp"
#include "ptv/pipeline/stats.hpp"
#include "stats_flags.hpp"

namespace {
struct Options {
  std::string tracks;
  ptv::cli::CalibrationFlags cal;
  ptv::cli::OutputFlags out;
  ptv::cli::RunFlags run;
} opt;

void stats() {
  const auto options = ptv::cli::stats_options(opt.tracks, opt.cal, opt.run);
  // Refuses an existing OUTDIR before any work, and one holding the input.
  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.tracks, opt.cal.config_path});
  const auto result = ptv::pipeline::compute_stats(options);
  if (!opt.out.quiet)
    for (const auto& a : result.assumptions) std::fprintf(stderr, "assumed: %s\n", a.c_str());
  ptv::pipeline::write_stats_outputs(result, options, out);
  out.commit();
  std::printf("%s\nwrote %s\n", ptv::cli::as_flags(ptv::pipeline::describe_stats(result)).c_str(), opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"stats", "Region A statistics (PDFs, Tgx, phi) and velocity field of tracks.h5 or tracks.csv",
                         [](CLI::App& sub) {
  sub.add_option("TRACKS", opt.tracks,
                 "tracks.h5, trajectories.h5 (their calibration is used), tracks.csv (run.json beside it, its "
                 "time_s/x_mm/y_mm columns, or the flags) or a trackpy CSV (frame, particle, x, y)")
      ->required();
  ptv::cli::add_calibration_flags(sub, opt.cal);
  ptv::cli::add_output_flags(sub, opt.out);
  ptv::cli::add_run_flags(sub, opt.run);
  sub.callback(stats);
}}};
}  // namespace
