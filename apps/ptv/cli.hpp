#pragma once
// Subcommand registry and flags shared by several subcommands.
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"

namespace ptv::cli {

using calib::Calibration;

struct Command {
  std::string name;
  std::string description;
  /// Adds options to `sub` and sets its callback (which does the work).
  std::function<void(CLI::App& sub)> setup;
};

/// Static-initialisation registration: `static ptv::cli::Registrar r{{"stats", "...", setup}};`
struct Registrar {
  explicit Registrar(Command c);
};

std::vector<Command>& commands();

/// --config FILE, --mm-per-px, --fps, --diameter-mm, --exit-px X,Y
struct CalibrationFlags {
  std::string config_path;
  std::optional<double> mm_per_px, fps, diameter_mm;
  std::string exit_px;
  /// Loads the config (or the empty one) and applies the flags on top.
  Calibration calibration(Config& config_out) const;
  /// The flags alone, to apply over a calibration read from elsewhere (tracks.h5).
  calib::CalibrationOverrides overrides() const;
};
void add_calibration_flags(CLI::App& sub, CalibrationFlags& flags);

/// Output folder flags: -o OUTDIR (required), --overwrite.
struct OutputFlags {
  std::string outdir;
  bool overwrite = false;
  bool quiet = false;
};
void add_output_flags(CLI::App& sub, OutputFlags& flags);

}  // namespace ptv::cli
