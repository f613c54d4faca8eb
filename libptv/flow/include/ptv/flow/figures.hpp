#pragma once
// Figures of the flow module (gnuplot via ptv::plot: PNG + .gp + data beside it).
// Each returns true if the PNG was produced (false if gnuplot is missing or failed;
// the script and data are written either way). Target ptv::flow_figures: the
// numbers alone are ptv::flow.
#include <filesystem>
#include <string>
#include <vector>

#include "ptv/flow/beverloo.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/runs.hpp"
#include "ptv/flow/mass_series.hpp"

namespace ptv::flow {

/// Mass (g) against time (s) with the fitted line, the steady window shaded,
/// clogs (filled triangles) and restarts (open circles) marked. The series and
/// residual lines are decimated to what the figure's pixel columns show (first,
/// last, min, max of each; plot::min_max_per_column) unless `full_data`, which
/// writes and draws every sample (gnuplot then takes minutes for 1M samples).
bool plot_flow_series(const MassSeries& series, const FlowResult& result, const std::filesystem::path& png,
                      bool full_data = false);

/// Q (grains/s) against W (mm): points and the fitted Beverloo curve.
bool plot_beverloo(const std::vector<BeverlooPoint>& points, const BeverlooFit& fit, const BeverlooOptions& options,
                   const std::filesystem::path& png, const std::string& title);

/// The clogging diagram, one panel per obstacle shape present; x = W (mm),
/// y = L (mm) with L = infinity (no obstacle) on its own row at the top.
/// Open circle: no clog; filled triangle: exit arch; filled square: obstacle
/// arch; cross: no flow. Dashed vertical line at W = 6 d.
bool plot_clogmap(const std::vector<ClogCondition>& conditions, double diameter_mm, const std::filesystem::path& png);

/// The fraction of runs that clogged against L, one line per (shape, W), with
/// 95 % Wilson intervals as error bars and n in the key; no-obstacle
/// conditions drawn at the right edge ("L = inf").
bool plot_clog_probability(const std::vector<ClogCondition>& conditions, const std::filesystem::path& png);

}  // namespace ptv::flow
