#include "cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/pipeline/track.hpp"

namespace ptv::cli {

std::string as_flags(const std::string& library_text) {
  return spell_options(library_text, [](const std::string& key) {
    if (key == "output") return std::string("-o");
    std::string flag = "--" + key;
    std::replace(flag.begin(), flag.end(), '_', '-');
    return flag;
  });
}

namespace {
constexpr double kMinFps = 1e-3;     // frames per second
constexpr double kMaxExitPx = 1e6;   // px: 60 times the largest frame side (16384)
}  // namespace

std::vector<Command>& commands() {
  static std::vector<Command> list;
  return list;
}

Registrar::Registrar(Command c) { commands().push_back(std::move(c)); }

const CLI::Validator ExistingInputFile(
    [](std::string& path) -> std::string {
      if (auto why = unreadable_reason(path); !why.empty()) return path + ": " + why;
      if (auto why = not_regular_reason(path); !why.empty()) return path + ": " + why;
      return "";
    },
    "FILE", "ExistingInputFile");

void add_calibration_flags(CLI::App& sub, CalibrationFlags& f) {
  sub.add_option("--config", f.config_path, "TOML config (camera, cell, detection, linking)")->check(ptv::cli::ExistingInputFile);
  sub.add_option("--mm-per-px", f.mm_per_px, "image scale, mm per pixel (default 0.26)");
  sub.add_option("--fps", f.fps, "frame rate, frames per second (default 500)");
  sub.add_option("--diameter-mm", f.diameter_mm, "bead diameter, mm (default 6.35)");
  sub.add_option("--exit-px", f.exit_px, "exit centre in pixels, X,Y (default: bottom centre of the frame)");
}

calib::CalibrationOverrides CalibrationFlags::overrides() const {
  calib::CalibrationOverrides o;
  o.mm_per_px = mm_per_px;
  // Named here, not later as a symptom in tracks.h5 (1e-308 fps: a frame interval of 1e308 s).
  if (fps && *fps > 0 && *fps < kMinFps)
    throw ConfigError(describe("--fps", "must be at least " + format_exact(kMinFps) +
                                            " frames per second (one frame in 1000 s), got " + format_exact(*fps)));
  o.fps = fps;
  o.diameter_mm = diameter_mm;
  if (!exit_px.empty()) {
    o.exit_px = calib::parse_point(exit_px, "--exit-px");
    for (double v : *o.exit_px)
      if (!(std::abs(v) <= kMaxExitPx))
        throw ConfigError(describe("--exit-px", "each coordinate must be within " + format_exact(kMaxExitPx) +
                                                    " px of the frame's corner, got " + quoted_text(exit_px)));
  }
  return o;
}

Calibration CalibrationFlags::calibration(Config& config_out) const {
  config_out = config_path.empty() ? Config() : Config::load(config_path);
  config_out.reject_unknown_keys(pipeline::config_keys());
  return calib::apply(calib::load_calibration(config_out), overrides());
}

void add_frame_size_flag(CLI::App& sub, std::string& text, const std::string& default_text) {
  auto* o = sub.add_option("--frame-size-px", text,
                           "size W,H in px of the frames the pixel coordinates refer to; its bottom centre is the "
                           "default exit");
  if (!default_text.empty()) o->default_val(default_text);
}

std::optional<std::array<int, 2>> parse_frame_size(const std::string& text) {
  if (text.empty()) return std::nullopt;
  int w = 0, h = 0;
  char comma = 0, tail = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &comma, &h, &tail) != 3 || comma != ',' || w <= 0 || h <= 0)
    throw ConfigError(describe("--frame-size-px", "expected W,H in px, positive integers, got '" + text + "'"));
  return std::array<int, 2>{w, h};
}

void add_output_flags(CLI::App& sub, OutputFlags& f) {
  sub.add_option("-o,--output", f.outdir, "output folder (refused if it exists, unless --overwrite)")->required();
  sub.add_flag("--overwrite", f.overwrite, "replace an existing output folder");
  sub.add_flag("-q,--quiet", f.quiet, "no progress lines or notes on stderr (results still go to stdout)");
}


}  // namespace ptv::cli
