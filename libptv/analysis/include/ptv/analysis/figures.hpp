#pragma once
// Figures of the statistics through ptv::plot (gnuplot; PNG + .gp + data).
// Axes in mm with y down as in the paper (the y axis is drawn reversed so the
// exit, y = 0, is at the bottom).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ptv/analysis/field.hpp"
#include "ptv/analysis/region_stats.hpp"

namespace ptv::analysis {

/// A raw frame to draw under the quiver plot: pixel (col j, row i) is at
/// x_mm = x0_mm + j * mm_per_px, y_mm = y0_mm + i * mm_per_px (pixel centres).
struct BackgroundImage {
  std::filesystem::path png;
  double x0_mm = 0, y0_mm = 0;  ///< position of pixel (0, 0), mm
  double mm_per_px = 0.26;
};

/// pdf_vx.png and pdf_vy.png in `dir`: semilog PDFs with a Gaussian of the same
/// mean and variance for reference. Returns the figures written (none when
/// there are no samples or gnuplot is missing; scripts and data still written).
std::vector<std::filesystem::path> write_pdf_figures(const std::filesystem::path& dir, const RegionStats& s,
                                                     const std::string& title);

/// field_quiver.png (mean-velocity arrows, optionally over `background`),
/// field_speed.png, field_tgx.png, field_phi.png colour maps; region A drawn.
std::vector<std::filesystem::path> write_field_figures(const std::filesystem::path& dir, const VelocityField& f,
                                                       const Rect& region_mm, const std::string& title,
                                                       const std::optional<BackgroundImage>& background = {});

}  // namespace ptv::analysis
