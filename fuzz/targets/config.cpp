// A TOML config as `ptv track`, `ptv stats` and `ptv flowrate` read it: every
// module's reader of its sections, each on its own (a refusal by one must not
// hide a crash in another).
#include "../common.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/analysis/time_window.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/flow/beverloo.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/mass_series.hpp"
#include "ptv/flow/synthetic.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/tracking/link.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using ptv::fuzz::expect_clean;
  expect_clean([&] {
    const auto c = ptv::Config::parse(ptv::fuzz::as_text(data, size), "fuzz.toml");
    (void)c.to_json();
    expect_clean([&] { c.reject_unknown_keys(ptv::pipeline::config_keys()); });
    expect_clean([&] { c.reject_unknown_keys(ptv::flow::known_keys()); });
    expect_clean([&] {
      const auto cal = ptv::calib::load_calibration(c);
      expect_clean([&] { (void)ptv::imaging::detect_params(c, cal); });
      expect_clean([&] { (void)ptv::tracking::link_params(c, cal); });
    });
    expect_clean([&] { (void)ptv::run_info_from_config(c); });
    expect_clean([&] { (void)ptv::analysis::stats_params(c, ptv::RunInfo{}); });
    expect_clean([&] { (void)ptv::analysis::time_window_params(c); });
    expect_clean([&] { (void)ptv::flow::flow_options_from_config(c); });
    expect_clean([&] { (void)ptv::flow::series_options_from_config(c); });
    expect_clean([&] { (void)ptv::flow::synthetic_params_from_config(c); });
    expect_clean([&] { (void)ptv::flow::beverloo_options_from_config(c); });
  });
  return 0;
}
