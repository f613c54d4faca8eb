// ptv tune: detection and linking settings chosen from the footage (config.toml, tune.json, overlay).
#include <cstdio>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/pipeline/tune.hpp"
#include "track_flags.hpp"

namespace {
struct Options {
  std::string input;
  ptv::cli::CalibrationFlags calibration;
  std::string channel, frames, on_bad_frame = "error", radius_px, methods = "outline,centroid,model";
  ptv::cli::OutputFlags out;
} opt;

std::vector<std::string> split_methods(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ','))
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw ptv::ConfigError(ptv::describe("--methods", "expected e.g. outline,centroid,model, got '" + text + "'"));
  for (const auto& m : out) ptv::imaging::parse_refinement(m, "--methods");
  return out;
}

ptv::cli::Registrar reg{{"tune", "Choose detection and linking settings from the footage: config.toml, tune.json", [](CLI::App& sub) {
  sub.add_option("FOOTAGE", opt.input, "image folder, image file, video file, or Photron .cih/.cihx")->required();
  ptv::cli::add_calibration_flags(sub, opt.calibration);
  sub.add_option("--channel", opt.channel, "colour input: grey|red|green|blue (default grey)");
  sub.add_option("--frames", opt.frames, "frames to tune on, FIRST[:LAST[:STEP]] (inclusive; default the first 10; >= 5)");
  sub.add_option("--on-bad-frame", opt.on_bad_frame, "a frame that cannot be decoded: error (default) or skip");
  sub.add_option("--radius-px", opt.radius_px,
                 "radius range MIN,MAX in px scanned in the first frame (default: the bead size given, else octaves)");
  sub.add_option("--methods", opt.methods, "refinement methods tried, comma-separated (default outline,centroid,model)");
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback([] {
    ptv::pipeline::TuneOptions o;
    o.input = opt.input;
    o.config = opt.calibration.config_path.empty() ? ptv::Config() : ptv::Config::load(opt.calibration.config_path);
    o.calibration = opt.calibration.overrides();
    o.channel = opt.channel;
    o.frames = opt.frames;
    o.on_bad_frame = ptv::io::parse_on_bad_frame(opt.on_bad_frame, "--on-bad-frame");
    ptv::cli::DetectFlags radius;
    radius.radius_px = opt.radius_px;
    o.radius_px = radius.overrides().radius_px;
    o.methods = split_methods(opt.methods);
    o.quiet = opt.out.quiet;
    ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {o.input, opt.calibration.config_path});
    const auto result = ptv::pipeline::tune(o);
    ptv::pipeline::write_tune_outputs(result, out);
    out.commit();
    std::printf("%s\nwrote %s/{config.toml,tune.json,overlay_%06lld.png}\n", ptv::pipeline::describe_tune(result).c_str(),
                opt.out.outdir.c_str(), static_cast<long long>(result.first_frame.index));
  });
}}};
}  // namespace
