// A run.json, as `ptv stats` reads the one beside a tracks.csv: JSON, the run
// metadata and the stored calibration (pipeline/src/stats.cpp run_json_beside).
#include <nlohmann/json.hpp>

#include "../common.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/core/tables.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ptv::fuzz::expect_clean([&] {
    const auto j = nlohmann::json::parse(ptv::fuzz::as_text(data, size), nullptr, false);
    if (j.is_discarded() || !j.is_object()) return;  // refused as "not a JSON object"
    (void)ptv::run_info_from_json(j.contains("run") ? j["run"] : j, "fuzz/run.json");
    if (j.contains("calibration")) (void)ptv::calib::calibration_from_json(j["calibration"], "fuzz/run.json: calibration");
  });
  return 0;
}
