#pragma once
// Figures of a comparison through ptv::plot (gnuplot; PNG + .gp + data beside
// it). Target ptv::compare_figures: the numbers alone are ptv::compare.
#include <filesystem>
#include <vector>

#include "ptv/compare/compare.hpp"

namespace ptv::compare {

/// pdf_vx_compare.png, pdf_vy_compare.png (semilog, one curve per run) in dir.
std::vector<std::filesystem::path> write_figures(const std::filesystem::path& dir, const std::vector<Run>& runs);

}  // namespace ptv::compare
