#pragma once
// A run's PDF of V_x or V_y from its stats.json, shared by the comparison
// (compare.cpp) and its figures (figures.cpp).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptv::compare::detail {

struct Pdf {
  std::vector<double> edges, density, density_stderr;  ///< density_stderr empty when the stats.json has none
};

/// The PDF under `key` (pdf_vx, pdf_vy); absent when missing, malformed or of
/// no positive mass.
std::optional<Pdf> pdf_of(const nlohmann::json& stats, const std::string& key);

}  // namespace ptv::compare::detail
