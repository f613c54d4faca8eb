#pragma once
// Subcommand registry and flags shared by several subcommands.
#include <CLI/CLI.hpp>
#include <array>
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

/// Library text (messages, descriptions) with its option references (ptv::option,
/// "`exit_px`") spelt as this command's flags: "--exit-px", the output folder "-o".
std::string as_flags(const std::string& library_text);

/// In place of CLI::ExistingFile: a readable file, else the reason in the
/// words every reader uses ("a symbolic link loop", "a broken symbolic link
/// (to ...)", "a folder, not a file", "not a regular file (a FIFO)").
extern const CLI::Validator ExistingInputFile;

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

/// --frame-size-px W,H: the size in pixels of the frames that pixel
/// coordinates refer to; its bottom centre is the default exit (`ptv stats` on
/// a tracks.csv, `ptv calib`; `ptv render` draws frames of this size).
void add_frame_size_flag(CLI::App& sub, std::string& text, const std::string& default_text = "");
/// Parses "W,H" (positive integers); nullopt for ""; ConfigError naming the flag.
std::optional<std::array<int, 2>> parse_frame_size(const std::string& text);

/// Output folder flags: -o OUTDIR (required), --overwrite, -q.
struct OutputFlags {
  std::string outdir;
  bool overwrite = false;
  bool quiet = false;
};
void add_output_flags(CLI::App& sub, OutputFlags& flags);


}  // namespace ptv::cli
