// Load-cell series CSV: the reader (calibrated and raw-signal columns), then
// the flow-rate analysis on short series (bounded time per input).
#include "../common.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/mass_series.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ptv::fuzz::write_scratch("series.csv", data, size);
  ptv::fuzz::expect_clean([&] {
    const auto s = ptv::flow::read_mass_series(path);
    if (s.size() <= 4000) (void)ptv::flow::analyse_flow(s);
  });
  ptv::fuzz::expect_clean([&] {
    ptv::flow::SeriesReadOptions o;
    o.signal_column = "raw";
    o.gain = -2.5;
    o.saturation_raw = 4.0;
    (void)ptv::flow::read_mass_series(path, o);
  });
  return 0;
}
