// Runs table (shape, W_mm, L_mm, repeat, outcome[, q_g_s]) and the clogging diagram built from it.
#include "../common.hpp"
#include "ptv/flow/runs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ptv::fuzz::expect_clean([&] {
    const auto t = ptv::flow::parse_runs_table(ptv::fuzz::as_text(data, size), "runs.csv");
    (void)ptv::flow::to_json(ptv::flow::clogging_diagram(t));
  });
  return 0;
}
