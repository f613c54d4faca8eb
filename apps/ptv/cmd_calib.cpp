// ptv calib: print the calibration a config and flags resolve to.
#include <cstdio>

#include "cli.hpp"
#include "ptv/core/json.hpp"

namespace {
struct Options {
  ptv::cli::CalibrationFlags cal;
  std::string frame_size_px = "832,880";
  bool quiet = false;
} opt;

ptv::cli::Registrar reg{{"calib", "Show the calibration resolved from --config and flags", [](CLI::App& sub) {
  ptv::cli::add_calibration_flags(sub, opt.cal);
  ptv::cli::add_frame_size_flag(sub, opt.frame_size_px, "832,880");
  sub.add_flag("-q,--quiet", opt.quiet, "accepted as by every command (calib prints results only, on stdout)");
  sub.callback([] {
    ptv::Config config;
    auto c = opt.cal.calibration(config);
    const auto size = ptv::cli::parse_frame_size(opt.frame_size_px).value_or(std::array<int, 2>{832, 880});
    std::printf("%s\n%s\n", ptv::calib::summary(c, size[0], size[1]).c_str(),
                ptv::json_text(ptv::calib::to_json(c, size[0], size[1]), 2).c_str());
  });
}}};
}  // namespace
