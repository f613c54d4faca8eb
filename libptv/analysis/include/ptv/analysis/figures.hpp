#pragma once
// Figures of the statistics and of series over runs through ptv::plot
// (gnuplot; PNG + .gp + data beside it). Target ptv::analysis_figures: a user
// of the numbers alone links ptv::analysis, without the plot module.
// Axes in mm with y down as in the paper (the y axis is drawn reversed so the
// exit, y = 0, is at the bottom).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/analysis/field.hpp"
#include "ptv/core/cell_outline.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/analysis/run_series.hpp"

namespace ptv::analysis {

/// A raw frame to draw under the quiver plot: pixel (col j, row i) is at
/// x_mm = x0_mm + j * mm_per_px, y_mm = y0_mm + i * mm_per_px (pixel centres).
/// The image is copied beside the figure (field_quiver_background.png), so the
/// script re-makes the figure from its own folder.
struct BackgroundImage {
  std::filesystem::path png;
  double x0_mm = 0, y0_mm = 0;  ///< position of pixel (0, 0), mm
  double mm_per_px = 0.26;
};


/// pdf_vx.png and pdf_vy.png in `dir`: semilog PDFs with their block standard
/// errors as error bars, and a Gaussian of the same mean and variance for
/// reference; psi6_hist.png, the histogram of |psi6| in region A (order.hpp);
/// alternation.png (runs with an obstacle, alternation.hpp): the left share of
/// the flux past the obstacle against time with its switches, and the
/// histogram of the times between switches.
/// `title` is plain text (shown as written). Returns the figures
/// written (none when there are no samples or gnuplot is missing; scripts and
/// data still written).
std::vector<std::filesystem::path> write_pdf_figures(const std::filesystem::path& dir, const RegionStats& s,
                                                     const std::string& title);

/// field_quiver.png (mean-velocity arrows with a scale arrow of a round
/// speed, optionally over `background`), field_speed.png, field_tgx.png,
/// field_phi.png colour maps; region A and `outline` drawn. `title` is plain text.
std::vector<std::filesystem::path> write_field_figures(const std::filesystem::path& dir, const VelocityField& f,
                                                       const Rect& region_mm, const std::string& title,
                                                       const std::optional<BackgroundImage>& background = {},
                                                       const CellOutline& outline = {});

/// tgx_vs_L.png, phi_vs_L.png, phi_vs_tgx.png, psi6_vs_L.png in `dir`: one symbol per shape,
/// error bars (standard errors), the no-obstacle level as a dashed line.
std::vector<std::filesystem::path> write_series_figures(const std::filesystem::path& dir,
                                                        const std::vector<SeriesRun>& runs);

}  // namespace ptv::analysis
