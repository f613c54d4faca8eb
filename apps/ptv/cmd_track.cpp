// ptv track: footage -> sub-pixel detections -> tracks (tracks.csv, tracks.h5, run.json).
#include <cstdio>

#include "pipeline_track.hpp"

namespace {
struct Options {
  ptv::cli::TrackFlags track;
  ptv::cli::OutputFlags out;
} opt;

ptv::cli::Registrar reg{{"track", "Detect and link particles in footage: tracks.csv, tracks.h5", [](CLI::App& sub) {
  ptv::cli::add_track_flags(sub, opt.track);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback([] {
    ptv::OutputDir out(opt.out.outdir, opt.out.overwrite);
    auto result = ptv::cli::run_tracking(opt.track, opt.out.quiet);
    ptv::cli::write_track_outputs(result, out);
    out.commit();
    std::printf("%s\nwrote %s/{tracks.csv,tracks.h5,run.json}\n", ptv::cli::describe_tracking(result).c_str(),
                opt.out.outdir.c_str());
  });
}}};
}  // namespace
