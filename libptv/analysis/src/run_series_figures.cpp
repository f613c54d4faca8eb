#include <algorithm>
#include <map>
#include <sstream>

#include "ptv/analysis/figures.hpp"
#include "ptv/core/format.hpp"
#include "ptv/plot/gnuplot.hpp"

// The series figures (write_series_figures, figures.hpp); the numbers are in
// series.cpp.
namespace ptv::analysis {
namespace fs = std::filesystem;
using plot::quote;

namespace {

// Points of one shape, sorted by x; columns x y dy [dx].
struct Group {
  std::string shape;
  std::vector<std::array<double, 4>> rows;
};

using Member = std::optional<double> RegionStats::*;

// Against L: y = `value` with error `err`; phi against Tgx when `phi_vs_tgx`.
std::vector<Group> groups(const std::vector<SeriesRun>& runs, bool phi_vs_tgx, Member value = nullptr,
                          Member err = nullptr) {
  std::map<std::string, Group> by_shape;
  for (const auto& r : runs) {
    if (r.no_obstacle()) continue;
    std::array<double, 4> row{};
    const RegionStats& o = r.observables;
    if (phi_vs_tgx) {
      if (!o.tgx_mm2_s2 || !o.phi) continue;
      row = {*o.tgx_mm2_s2, *o.phi, o.phi_stderr.value_or(0.0), o.tgx_stderr_mm2_s2.value_or(0.0)};
    } else {
      const auto& v = o.*value;
      if (!v) continue;
      row = {*r.run.obstacle_height_mm, *v, (o.*err).value_or(0.0), 0.0};
    }
    auto& g = by_shape[r.run.obstacle_shape];
    g.shape = r.run.obstacle_shape;
    g.rows.push_back(row);
  }
  std::vector<Group> out;
  for (auto& [shape, g] : by_shape) {
    std::sort(g.rows.begin(), g.rows.end());
    out.push_back(std::move(g));
  }
  return out;
}

bool series_figure(const fs::path& dir, const std::string& name, const std::vector<Group>& gs,
                   std::optional<double> level, std::optional<double> x_level, const std::string& xlabel,
                   const std::string& ylabel, const std::string& title, bool xy_errors) {
  if (gs.empty()) return false;  // no run with an obstacle has this quantity
  std::ostringstream data;
  data << "# one block per shape (gnuplot index); x y dy dx\n";
  for (const auto& g : gs) {
    data << "# shape " << g.shape << "\n";
    for (const auto& r : g.rows)
      data << format_exact(r[0]) << " " << format_exact(r[1]) << " " << format_exact(r[2]) << " "
           << format_exact(r[3]) << "\n";
    data << "\n\n";
  }
  std::ostringstream b;
  b << "set title " << quote(title) << "\nset xlabel " << quote(xlabel) << "\nset ylabel " << quote(ylabel)
    << "\nset grid\nset key outside right top\nset offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1\n";
  if (level) {
    // A dashed line at the no-obstacle level of the y quantity.
    b << "set arrow 1 from graph 0, first " << format_exact(*level) << " to graph 1, first " << format_exact(*level)
      << " nohead dt 2 lw 1.5 lc rgb 'black'\n";
  }
  if (x_level)  // and of the x quantity (phi against Tgx)
    b << "set arrow 2 from first " << format_exact(*x_level) << ", graph 0 to first " << format_exact(*x_level)
      << ", graph 1 nohead dt 2 lw 1.5 lc rgb 'black'\n";
  b << "plot ";
  bool first = true;
  int i = 0;
  for (const auto& g : gs) {
    if (!first) b << ", \\\n  ";
    first = false;
    b << quote(name + ".dat") << " index " << i << " using 1:2:" << (xy_errors ? "4:3 with xyerrorbars" : "3 with yerrorlines")
      << " pt " << (4 + 2 * i) << " ps 1.3 lw 1.5 title " << quote(plot::literal(g.shape));
    ++i;
  }
  if (level || x_level) {
    if (!first) b << ", \\\n  ";
    first = false;
    b << "NaN with lines dt 2 lw 1.5 lc rgb 'black' title 'no obstacle'";
  }
  if (first) return false;  // nothing to draw
  b << "\n";
  plot::Figure fig;
  fig.png = dir / (name + ".png");
  fig.body = b.str();
  fig.data.push_back({name + ".dat", data.str()});
  return plot::render(fig);
}

}  // namespace

std::vector<fs::path> write_series_figures(const fs::path& dir, const std::vector<SeriesRun>& runs) {
  std::vector<fs::path> out;
  std::string w_note;
  {
    std::map<double, int> widths;
    for (const auto& r : runs)
      if (r.run.exit_width_mm) ++widths[*r.run.exit_width_mm];
    if (widths.size() == 1) w_note = " at W = " + format_sig(widths.begin()->first, 4) + " mm";
  }
  const auto tgx0 = no_obstacle_level(runs, true), phi0 = no_obstacle_level(runs, false);
  if (series_figure(dir, "tgx_vs_L", groups(runs, false, &RegionStats::tgx_mm2_s2, &RegionStats::tgx_stderr_mm2_s2), tgx0, std::nullopt, "L (mm)", "T_{gx} (mm^2/s^2)",
                    "Horizontal granular temperature in region A" + w_note, false))
    out.push_back(dir / "tgx_vs_L.png");
  if (series_figure(dir, "phi_vs_L", groups(runs, false, &RegionStats::phi, &RegionStats::phi_stderr), phi0, std::nullopt, "L (mm)", "packing fraction {/Symbol f}",
                    "Packing fraction in region A" + w_note, false))
    out.push_back(dir / "phi_vs_L.png");
  if (series_figure(dir, "phi_vs_tgx", groups(runs, true), phi0, tgx0, "T_{gx} (mm^2/s^2)",
                    "packing fraction {/Symbol f}", "{/Symbol f} against T_{gx}" + w_note, true))
    out.push_back(dir / "phi_vs_tgx.png");
  // No no-obstacle level: order is compared between shapes.
  if (series_figure(dir, "psi6_vs_L", groups(runs, false, &RegionStats::psi6_abs, &RegionStats::psi6_abs_stderr),
                    std::nullopt, std::nullopt, "L (mm)", "mean |{/Symbol y}_6|",
                    "Bond-orientational order in region A" + w_note, false))
    out.push_back(dir / "psi6_vs_L.png");
  return out;
}

}  // namespace ptv::analysis
