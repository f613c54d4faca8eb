// ptv calib: print the calibration a config and flags resolve to.
#include <cstdio>

#include "cli.hpp"

namespace {
struct Options {
  ptv::cli::CalibrationFlags cal;
  int width = 832, height = 880;
} opt;

ptv::cli::Registrar reg{{"calib", "Show the calibration resolved from --config and flags", [](CLI::App& sub) {
  ptv::cli::add_calibration_flags(sub, opt.cal);
  sub.add_option("--frame-size", opt.width, "frame width (px) used to resolve a default exit")->default_val(832);
  sub.callback([] {
    ptv::Config config;
    auto c = opt.cal.calibration(config);
    std::printf("%s\n%s\n", ptv::calib::summary(c, opt.width, opt.height).c_str(),
                ptv::calib::to_json(c, opt.width, opt.height).dump(2).c_str());
  });
}}};
}  // namespace
