#pragma once
// The scalar results of region A, described once. Each row gives the key (the
// schema: the stats.json key, the stats.h5 /observables name and the
// series.csv column are all this string), a short label for tables, the unit
// (one spelling everywhere, as in the stats.h5 unit attributes), the standard
// error that goes with it, and the RegionStats members holding both.
//
// stats.json, stats.h5, series.csv, `ptv compare`, `ptv stats`' summary and the
// DEM summary walk this table; a new observable is one new row.
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "ptv/analysis/region_stats.hpp"

namespace ptv::analysis {

struct Observable {
  std::string_view key;    ///< "tgx_mm2_s2"
  std::string_view label;  ///< "Tgx"
  std::string_view unit;   ///< H5MD units notation: "mm+2 s-2", "mm s-1" ("1" for a pure number)
  std::optional<double> RegionStats::*value;
  std::string_view stderr_key;                          ///< "tgx_stderr_mm2_s2"; "" when there is none
  std::optional<double> RegionStats::*stderr_ = nullptr;  ///< nullptr when there is none
};

inline constexpr std::array<Observable, 6> kObservables{{
    {"phi", "phi", "1", &RegionStats::phi, "phi_stderr", &RegionStats::phi_stderr},
    {"tgx_mm2_s2", "Tgx", "mm+2 s-2", &RegionStats::tgx_mm2_s2, "tgx_stderr_mm2_s2", &RegionStats::tgx_stderr_mm2_s2},
    {"tgy_mm2_s2", "Tgy", "mm+2 s-2", &RegionStats::tgy_mm2_s2, "tgy_stderr_mm2_s2", &RegionStats::tgy_stderr_mm2_s2},
    {"psi6_abs", "|psi6|", "1", &RegionStats::psi6_abs, "psi6_abs_stderr", &RegionStats::psi6_abs_stderr},
    {"mean_vx_mm_s", "<Vx>", "mm s-1", &RegionStats::mean_vx_mm_s, "", nullptr},
    {"mean_vy_mm_s", "<Vy>", "mm s-1", &RegionStats::mean_vy_mm_s, "", nullptr},
}};

/// {key: value, stderr_key: standard error} for every row; absent or
/// non-finite values are JSON null.
nlohmann::json observables_json(const RegionStats& s);

/// The rows read back from a stats.json (or DEM summary) object into a
/// RegionStats (other members left at their defaults). A missing key or null
/// is absent; anything else that is not a number is an InputError naming
/// `where` and the key.
RegionStats observables_from_json(const nlohmann::json& j, const std::string& where);

/// "phi = 0.7531 +- 0.0015, Tgx = 9950 +- 280 mm+2 s-2, ..." (4 significant
/// digits, 2 for standard errors; "undefined" for an absent value).
std::string describe_observables(const RegionStats& s);

}  // namespace ptv::analysis
