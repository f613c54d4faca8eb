#include "ptv/analysis/figures.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "ptv/plot/gnuplot.hpp"

namespace ptv::analysis {
namespace fs = std::filesystem;
using plot::num;
using plot::quote;

namespace {

std::string region_object(const Rect& r) {
  std::ostringstream s;
  s << "set object 1 rect from " << num(r.x0) << "," << num(r.y0) << " to " << num(r.x1) << "," << num(r.y1)
    << " front fillstyle empty border lc rgb '#e6c300' lw 2\n"
    << "set label 1 'region A' at " << num(r.x1) << "," << num(r.y0)
    << " right offset 0,0.7 front tc rgb '#b39700'\n";
  return s.str();
}

bool pdf_figure(const fs::path& dir, const std::string& name, const Histogram& h, std::optional<double> mean,
                std::optional<double> var, const std::string& axis, const std::string& title) {
  if (h.density.empty()) return false;
  std::ostringstream data;
  data << "# " << axis << " bin centre (mm/s), density (s/mm), count\n";
  for (std::size_t i = 0; i < h.density.size(); ++i)
    data << num(0.5 * (h.edges_mm_s[i] + h.edges_mm_s[i + 1])) << " " << num(h.density[i]) << " " << h.counts[i]
         << "\n";
  const auto n = std::accumulate(h.counts.begin(), h.counts.end(), std::int64_t{0});
  std::ostringstream b;
  b << "set title " << quote(title) << "\n"
    << "set xlabel " << quote(axis + " (mm/s)") << "\nset ylabel 'PDF (s/mm)'\n"
    << "set logscale y\nset format y '10^{%L}'\nset grid\nset key top right\n"
    << "set samples 400\n";
  // Empty bins have no logarithm: drawn as gaps.
  b << "plot " << quote(name + ".dat") << " using 1:($2 > 0 ? $2 : 1/0) with linespoints pt 7 ps 0.6 lw 1.5 title "
    << quote("measured, " + std::to_string(n) + " samples");
  if (mean && var && *var > 0) {
    std::ostringstream g;
    g << "Gaussian, mean " << std::lround(*mean) << " mm/s, variance " << std::lround(*var) << " mm^2/s^2";
    b << ", \\\n  exp(-(x - (" << num(*mean) << "))**2 / (2 * " << num(*var) << ")) / sqrt(2 * pi * " << num(*var)
      << ") with lines dt 2 lw 1.5 lc rgb 'gray40' title " << quote(g.str());
  }
  b << "\n";
  plot::Figure fig;
  fig.png = dir / (name + ".png");
  fig.body = b.str();
  fig.data.push_back({name + ".dat", data.str()});
  return plot::render(fig);
}

std::string field_axes(const VelocityField& f, const Rect& region, const std::string& title) {
  const Rect e = f.extent_mm();
  std::ostringstream b;
  b << "set title " << quote(title) << "\n"
    << "set xlabel 'x (mm)'\nset ylabel 'y (mm, downward)'\n"
    << "set size ratio -1\n"
    << "set xrange [" << num(e.x0) << ":" << num(e.x1) << "]\n"
    // Reversed: y grows downward, the exit (y = 0) at the bottom as in the paper.
    << "set yrange [" << num(e.y1) << ":" << num(e.y0) << "]\n"
    << region_object(region);
  return b.str();
}

std::string grid_data(const VelocityField& f) {
  std::ostringstream d;
  d << "# x_mm y_mm mean_vx_mm_s mean_vy_mm_s speed_mm_s count tgx_mm2_s2 phi (NaN: no data)\n";
  for (std::size_t iy = 0; iy < f.ny; ++iy) {
    for (std::size_t ix = 0; ix < f.nx; ++ix) {
      const std::size_t c = iy * f.nx + ix;
      const double vx = f.mean_vx_mm_s[c], vy = f.mean_vy_mm_s[c];
      d << num(f.x_center(ix)) << " " << num(f.y_center(iy)) << " " << num(vx) << " " << num(vy) << " "
        << num(std::hypot(vx, vy)) << " " << f.count[c] << " " << num(f.tgx_mm2_s2[c]) << " " << num(f.phi[c])
        << "\n";
    }
    d << "\n";
  }
  return d.str();
}

bool colour_map(const fs::path& dir, const std::string& name, const VelocityField& f, const Rect& region,
                const std::string& title, int column, const std::string& label, const std::string& palette) {
  plot::Figure fig;
  fig.png = dir / (name + ".png");
  std::ostringstream b;
  b << field_axes(f, region, title) << "set cblabel " << quote(label) << "\n"
    << palette << "\n"
    << "plot 'field_grid.dat' using 1:2:" << column << " with image notitle\n";
  fig.body = b.str();
  fig.data.push_back({"field_grid.dat", grid_data(f)});
  return plot::render(fig);
}

}  // namespace

std::vector<fs::path> write_pdf_figures(const fs::path& dir, const RegionStats& s, const std::string& title) {
  std::vector<fs::path> out;
  if (pdf_figure(dir, "pdf_vx", s.pdf_vx, s.mean_vx_mm_s, s.tgx_mm2_s2, "V_x", title + " - V_x in region A"))
    out.push_back(dir / "pdf_vx.png");
  if (pdf_figure(dir, "pdf_vy", s.pdf_vy, s.mean_vy_mm_s, s.tgy_mm2_s2, "V_y", title + " - V_y in region A"))
    out.push_back(dir / "pdf_vy.png");
  return out;
}

std::vector<fs::path> write_field_figures(const fs::path& dir, const VelocityField& f, const Rect& region,
                                          const std::string& title, const std::optional<BackgroundImage>& bg) {
  std::vector<fs::path> out;
  if (f.nx == 0 || f.ny == 0) return out;
  // Arrows: the fastest cell's arrow is 0.9 bin long.
  double vmax = 0;
  std::ostringstream arrows;
  arrows << "# x_mm y_mm mean_vx_mm_s mean_vy_mm_s count (cells with samples)\n";
  for (std::size_t iy = 0; iy < f.ny; ++iy)
    for (std::size_t ix = 0; ix < f.nx; ++ix) {
      const std::size_t c = iy * f.nx + ix;
      if (f.count[c] == 0) continue;
      vmax = std::max(vmax, std::hypot(f.mean_vx_mm_s[c], f.mean_vy_mm_s[c]));
      arrows << num(f.x_center(ix)) << " " << num(f.y_center(iy)) << " " << num(f.mean_vx_mm_s[c]) << " "
             << num(f.mean_vy_mm_s[c]) << " " << f.count[c] << "\n";
    }
  const double k = vmax > 0 ? 0.9 * f.bin_mm / vmax : 0.0;
  {
    plot::Figure fig;
    fig.png = dir / "field_quiver.png";
    std::ostringstream b;
    std::ostringstream t;
    t << title << " - mean velocity (longest arrow " << std::lround(vmax) << " mm/s)";
    b << field_axes(f, region, t.str()) << "unset colorbox\nset key outside bottom center horizontal\n";
    b << "plot ";
    if (bg) {
      b << quote(bg->png.string()) << " binary filetype=png flipy dx=" << num(bg->mm_per_px)
        << " dy=" << num(bg->mm_per_px) << " origin=(" << num(bg->x0_mm) << "," << num(bg->y0_mm)
        << ") with rgbimage notitle, \\\n  ";
    }
    b << "'field_arrows.dat' using 1:2:($3*" << num(k) << "):($4*" << num(k)
      << ") with vectors head filled size screen 0.008,20 lw 1.5 lc rgb "
      << (bg ? "'#00e5ff'" : "'#1f4e9c'") << " title 'mean velocity'\n";
    fig.body = b.str();
    fig.data.push_back({"field_arrows.dat", arrows.str()});
    if (plot::render(fig)) out.push_back(fig.png);
  }
  const std::string seq = "set palette defined (0 '#fffbe6', 1 '#fdae61', 2 '#d7301f', 3 '#7f0000')";
  if (colour_map(dir, "field_speed", f, region, title + " - mean speed", 5, "|<v>| (mm/s)", seq))
    out.push_back(dir / "field_speed.png");
  if (colour_map(dir, "field_tgx", f, region, title + " - local T_{gx}", 7, "T_{gx} (mm^2/s^2)", seq))
    out.push_back(dir / "field_tgx.png");
  if (colour_map(dir, "field_phi", f, region, title + " - local packing fraction", 8, "{/Symbol f}",
                 "set palette defined (0 'white', 1 '#9ecae1', 2 '#08519c')\nset cbrange [0:1]"))
    out.push_back(dir / "field_phi.png");
  return out;
}

}  // namespace ptv::analysis
