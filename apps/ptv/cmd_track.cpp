// ptv track: footage -> sub-pixel detections -> tracks (tracks.csv, tracks.h5, run.json).
#include <cstdio>

#include "track_flags.hpp"

namespace {
struct Options {
  ptv::cli::TrackFlags track;
  ptv::cli::OutputFlags out;
} opt;

ptv::cli::Registrar reg{{"track", "Detect and link particles in footage: tracks.csv, tracks.h5", [](CLI::App& sub) {
  ptv::cli::add_track_flags(sub, opt.track);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback([] {
    const auto options = opt.track.options(opt.out.quiet);
    ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {options.input, opt.track.calibration.config_path});
    // Rows go to the files as they become final: memory does not grow with the frames.
    const auto result = ptv::pipeline::track_footage_to(options, out, ptv::cli::overlay_writer(opt.track.detect, out));
    out.commit();
    std::printf("%s\nwrote %s/{tracks.csv,tracks.h5,run.json}\n", ptv::cli::as_flags(ptv::pipeline::describe_tracking(result)).c_str(),
                opt.out.outdir.c_str());
  });
}}};
}  // namespace
