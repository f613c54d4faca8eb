#include "ptv/analysis/figures.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/plot/gnuplot.hpp"

namespace ptv::analysis {
namespace fs = std::filesystem;
using plot::literal;
using plot::quote;

namespace {


std::string region_object(const Rect& r) {
  std::ostringstream s;
  s << "set object 1 rect from " << format_exact(r.x0) << "," << format_exact(r.y0) << " to " << format_exact(r.x1) << "," << format_exact(r.y1)
    << " front fillstyle empty border lc rgb '#e6c300' lw 2\n"
    << "set label 1 'region A' at " << format_exact(r.x1) << "," << format_exact(r.y0)
    << " right offset 0,0.7 front tc rgb '#b39700'\n";
  return s.str();
}

// Walls (vertical lines), the floor on both sides of the exit, the obstacle's spheres.
std::string outline_objects(const CellOutline& c) {
  std::ostringstream s;
  const std::string style = " nohead front lw 2.5 lc rgb 'gray25'\n";
  int arrow = 10;
  if (c.walls_x_mm)
    for (double x : *c.walls_x_mm)
      s << "set arrow " << arrow++ << " from first " << format_exact(x) << ", graph 0 to first " << format_exact(x) << ", graph 1"
        << style;
  if (c.exit_width_mm) {
    const double h = 0.5 * *c.exit_width_mm;
    const std::string left = c.walls_x_mm ? "first " + format_exact((*c.walls_x_mm)[0]) : "graph 0";
    const std::string right = c.walls_x_mm ? "first " + format_exact((*c.walls_x_mm)[1]) : "graph 1";
    s << "set arrow " << arrow++ << " from " << left << ", first 0 to first " << format_exact(-h) << ", first 0" << style;
    s << "set arrow " << arrow++ << " from first " << format_exact(h) << ", first 0 to " << right << ", first 0" << style;
  }
  int object = 10;
  for (const auto& o : c.obstacle_circles_mm)
    s << "set object " << object++ << " circle at first " << format_exact(o[0]) << "," << format_exact(o[1]) << " size first "
      << format_exact(o[2]) << " front fillstyle solid 1.0 border lc rgb 'gray25' fc rgb 'gray60'\n";
  return s.str();
}

bool pdf_figure(const fs::path& dir, const std::string& name, const Histogram& h, std::optional<double> mean,
                std::optional<double> var, const std::string& axis, const std::string& title) {
  if (h.density.empty()) return false;
  const bool bars = h.density_stderr.size() == h.density.size();
  std::ostringstream data;
  data << "# " << axis << " bin centre (mm/s), density (s/mm), count, density standard error (s/mm; NaN: undefined)\n";
  double lowest = 0;  // smallest positive density: the bottom of the logarithmic axis
  for (std::size_t i = 0; i < h.density.size(); ++i) {
    data << format_exact(0.5 * (h.edges_mm_s[i] + h.edges_mm_s[i + 1])) << " " << format_exact(h.density[i]) << " " << h.counts[i]
         << " " << format_exact(bars ? h.density_stderr[i] : std::nan("")) << "\n";
    if (h.density[i] > 0 && (lowest == 0 || h.density[i] < lowest)) lowest = h.density[i];
  }
  const auto n = std::accumulate(h.counts.begin(), h.counts.end(), std::int64_t{0});
  const std::string floor = format_exact(lowest / 3);
  std::ostringstream b;
  b << "set title " << quote(title) << "\n"
    << "set xlabel " << quote(axis + " (mm/s)") << "\nset ylabel 'PDF (s/mm)'\n"
    << "set logscale y\nset format y '10^{%L}'\nset yrange [" << floor << ":*]\nset grid\nset key top right\n"
    << "set samples 400\n";
  // Empty bins have no logarithm: drawn as gaps. An error bar reaching below
  // the axis (density consistent with zero) is drawn to the axis.
  const std::string file = quote(name + ".dat");
  b << "plot " << file << " using 1:($2 > 0 ? $2 : 1/0) with lines lw 1.5 lc rgb '#1f4e9c' notitle, \\\n  " << file
    << " using 1:($2 > 0 ? $2 : 1/0):($2 - $4 > " << floor << " ? $2 - $4 : " << floor
    << "):($2 + $4) with yerrorbars pt 7 ps 0.6 lc rgb '#1f4e9c' title "
    << quote("measured, " + std::to_string(n) + " samples (bars: standard errors)");
  if (mean && var && *var > 0) {
    const std::string g = "Gaussian, mean " + format_sig(*mean, 3) + " mm/s, variance " + format_sig(*var, 3) +
                          " mm^2/s^2";
    b << ", \\\n  exp(-(x - (" << format_exact(*mean) << "))**2 / (2 * " << format_exact(*var) << ")) / sqrt(2 * pi * " << format_exact(*var)
      << ") with lines dt 2 lw 1.5 lc rgb 'gray40' title " << quote(g);
  }
  b << "\n";
  plot::Figure fig;
  fig.png = dir / (name + ".png");
  fig.body = b.str();
  fig.data.push_back({name + ".dat", data.str()});
  return plot::render(fig);
}

// Histogram of |psi6| in region A (linear axes, bars: block standard errors).
bool psi6_figure(const fs::path& dir, const RegionStats& s, const std::string& title) {
  const Histogram& h = s.psi6_hist;
  if (h.density.empty() || !s.psi6_abs) return false;
  const bool bars = h.density_stderr.size() == h.density.size();
  std::ostringstream data;
  data << "# |psi6| bin centre, density, count, density standard error (NaN: undefined)\n";
  for (std::size_t i = 0; i < h.density.size(); ++i)
    data << format_exact(0.5 * (h.edges_mm_s[i] + h.edges_mm_s[i + 1])) << " " << format_exact(h.density[i]) << " "
         << h.counts[i] << " " << format_exact(bars ? h.density_stderr[i] : std::nan("")) << "\n";
  std::ostringstream b;
  b << "set title " << quote(title) << "\nset xlabel '|{/Symbol y}_6|'\nset ylabel 'PDF'\nset xrange [0:1.05]\n"
    << "set yrange [0:*]\nset grid\nset key top left\nset style fill solid 0.4\n"
    << "plot 'psi6_hist.dat' using 1:2 with boxes lc rgb '#1f4e9c' title "
    << quote("mean " + format_sig(*s.psi6_abs, 3) + (s.psi6_abs_stderr ? " +- " + format_sig(*s.psi6_abs_stderr, 2) : "") +
             ", " + std::to_string(s.n_psi6_grains) + " grain-frames")
    << ", \\\n  'psi6_hist.dat' using 1:2:4 with yerrorbars pt 0 lc rgb 'black' notitle\n";
  plot::Figure fig;
  fig.png = dir / "psi6_hist.png";
  fig.body = b.str();
  fig.data.push_back({"psi6_hist.dat", data.str()});
  return plot::render(fig);
}

// Alternate flow: the left share against time with the switches (top), the
// dwell times between switches (bottom).
bool alternation_figure(const fs::path& dir, const Alternation& a, const std::string& title) {
  if (a.bin_start_s.empty()) return false;
  std::ostringstream data, dwell;
  data << "# bin centre (s), left share (NaN: no crossing), left, right crossings\n";
  for (std::size_t k = 0; k < a.bin_start_s.size(); ++k)
    data << format_exact(a.bin_start_s[k] + 0.5 * a.params.bin_s) << " " << format_exact(a.share_left[k]) << " "
         << a.left[k] << " " << a.right[k] << "\n";
  dwell << "# dwell time between consecutive switches (s)\n";
  for (double d : a.dwell_s) dwell << format_exact(d) << "\n";
  std::ostringstream b;
  const double hi = 0.5 + a.params.hysteresis, lo = 0.5 - a.params.hysteresis;
  b << "set multiplot layout 2,1 title " << quote(title) << "\n"
    << "set xlabel 'time after opening (s)'\nset ylabel 'left share of the flux past the obstacle'\n"
    << "set yrange [-0.05:1.05]\nset grid\nset key outside right top font ',9'\n";
  int arrow = 1;
  for (double t : a.switch_times_s)
    b << "set arrow " << arrow++ << " from first " << format_exact(t) << ", graph 0 to first " << format_exact(t)
      << ", graph 1 nohead lc rgb '#cc0000' dt 3\n";
  b << "plot 'alternation.dat' using 1:2 with linespoints pt 7 ps 0.5 lc rgb '#1f4e9c' title "
    << quote(std::to_string(a.n_left) + " left, " + std::to_string(a.n_right) + " right crossings") << ", \\\n  "
    << format_exact(hi) << " with lines dt 2 lc rgb 'gray40' title 'thresholds', " << format_exact(lo)
    << " with lines dt 2 lc rgb 'gray40' notitle, \\\n  NaN with lines dt 3 lc rgb '#cc0000' title "
    << quote(std::to_string(a.switch_times_s.size()) + " switches" +
             (a.null_switches_mean ? " (by chance: " + format_sig(*a.null_switches_mean, 2) + " +- " +
                                         format_sig(a.null_switches_sd.value_or(0.0), 2) + ")"
                                   : std::string()))
    << "\n";
  b << "unset arrow\nset yrange [0:*]\nset xlabel 'time between switches (s)'\nset ylabel 'count'\n";
  if (a.dwell_s.empty()) {
    b << "set label 1 'fewer than 2 switches: no dwell time' at graph 0.5, graph 0.5 center\n"
      << "plot [0:1] [0:1] -1 notitle\n";  // an empty frame (NaN alone is an error)
  } else {
    const double bin = a.params.bin_s;
    b << "set style fill solid 0.4\nbin(x) = " << format_exact(bin) << " * floor(x / " << format_exact(bin) << ") + "
      << format_exact(0.5 * bin) << "\nplot 'alternation_dwell.dat' using (bin($1)):(1.0) smooth frequency with boxes "
      << "lc rgb '#1f4e9c' title "
      << quote("n = " + std::to_string(a.dwell_s.size()) + ", mean " + format_sig(*a.dwell_mean_s, 3) + " s" +
               (a.dwell_stderr_s ? " +- " + format_sig(*a.dwell_stderr_s, 2) : ""))
      << "\n";
  }
  b << "unset multiplot\n";
  plot::Figure fig;
  fig.png = dir / "alternation.png";
  fig.height_px = 760;
  fig.body = b.str();
  fig.data.push_back({"alternation.dat", data.str()});
  fig.data.push_back({"alternation_dwell.dat", dwell.str()});
  return plot::render(fig);
}

// The plotted area: the field's extent, widened to the walls and the floor when they are drawn.
Rect plot_extent(const VelocityField& f, const CellOutline& c) {
  Rect e = f.extent_mm();
  if (c.walls_x_mm) {
    e.x0 = std::min(e.x0, (*c.walls_x_mm)[0] - 0.5 * f.bin_mm);
    e.x1 = std::max(e.x1, (*c.walls_x_mm)[1] + 0.5 * f.bin_mm);
  }
  if (c.exit_width_mm) e.y1 = std::max(e.y1, 0.5 * f.bin_mm);
  return e;
}

// `top_margin_mm`: room above the field (the quiver's scale arrow).
std::string field_axes(const Rect& e, const Rect& region, const CellOutline& outline, const std::string& title,
                       double top_margin_mm = 0) {
  std::ostringstream b;
  b << "set title " << quote(title) << "\n"
    << "set xlabel 'x (mm)'\nset ylabel 'y (mm, downward)'\n"
    << "set size ratio -1\n"
    << "set xrange [" << format_exact(e.x0) << ":" << format_exact(e.x1) << "]\n"
    // Reversed: y grows downward, the exit (y = 0) at the bottom as in the paper.
    << "set yrange [" << format_exact(e.y1) << ":" << format_exact(e.y0 - top_margin_mm) << "]\n"
    << region_object(region) << outline_objects(outline);
  return b.str();
}

std::string grid_data(const VelocityField& f) {
  std::ostringstream d;
  d << "# x_mm y_mm mean_vx_mm_s mean_vy_mm_s speed_mm_s count tgx_mm2_s2 phi (NaN: no data)\n";
  for (std::size_t iy = 0; iy < f.ny; ++iy) {
    for (std::size_t ix = 0; ix < f.nx; ++ix) {
      const std::size_t c = iy * f.nx + ix;
      const double vx = f.mean_vx_mm_s[c], vy = f.mean_vy_mm_s[c];
      d << format_exact(f.x_center(ix)) << " " << format_exact(f.y_center(iy)) << " " << format_exact(vx) << " " << format_exact(vy) << " "
        << format_exact(std::hypot(vx, vy)) << " " << f.count[c] << " " << format_exact(f.tgx_mm2_s2[c]) << " " << format_exact(f.phi[c])
        << "\n";
    }
    d << "\n";
  }
  return d.str();
}

bool colour_map(const fs::path& dir, const std::string& name, const VelocityField& f, const Rect& region,
                const CellOutline& outline, const std::string& title, int column, const std::string& label,
                const std::string& palette) {
  plot::Figure fig;
  fig.png = dir / (name + ".png");
  std::ostringstream b;
  b << field_axes(plot_extent(f, outline), region, outline, title) << "set cblabel " << quote(label) << "\n"
    << palette << "\n"
    << "plot 'field_grid.dat' using 1:2:" << column << " with image notitle\n";
  fig.body = b.str();
  fig.data.push_back({"field_grid.dat", grid_data(f)});
  return plot::render(fig);
}

// The largest of 1, 2, 5 x 10^k not above v (v > 0): the scale arrow's speed.
double round_speed_below(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= v) return m * p;
  return p;
}

// The background frame, copied beside the figure so that its script needs nothing outside the folder.
std::string background_plot(const fs::path& dir, const BackgroundImage& bg) {
  if (!fs::exists(bg.png)) throw InputError(describe(bg.png.string(), "no such file (background of the quiver plot)"));
  const std::string name = "field_quiver_background.png";
  std::error_code ec;
  if (!fs::equivalent(bg.png, dir / name, ec)) fs::copy_file(bg.png, dir / name, fs::copy_options::overwrite_existing);
  std::ostringstream b;
  b << quote(name) << " binary filetype=png flipy dx=" << format_exact(bg.mm_per_px) << " dy=" << format_exact(bg.mm_per_px)
    << " origin=(" << format_exact(bg.x0_mm) << "," << format_exact(bg.y0_mm) << ") with rgbimage notitle, \\\n  ";
  return b.str();
}

bool quiver_figure(const fs::path& dir, const VelocityField& f, const Rect& region, const CellOutline& outline,
                   const std::string& title, const std::optional<BackgroundImage>& bg) {
  // Arrows: the fastest cell's arrow is 0.9 bin long.
  double vmax = 0;
  std::ostringstream arrows;
  arrows << "# x_mm y_mm mean_vx_mm_s mean_vy_mm_s count (cells with samples)\n";
  for (std::size_t iy = 0; iy < f.ny; ++iy)
    for (std::size_t ix = 0; ix < f.nx; ++ix) {
      const std::size_t c = iy * f.nx + ix;
      if (f.count[c] == 0) continue;
      vmax = std::max(vmax, std::hypot(f.mean_vx_mm_s[c], f.mean_vy_mm_s[c]));
      arrows << format_exact(f.x_center(ix)) << " " << format_exact(f.y_center(iy)) << " " << format_exact(f.mean_vx_mm_s[c]) << " "
             << format_exact(f.mean_vy_mm_s[c]) << " " << f.count[c] << "\n";
    }
  const double k = vmax > 0 ? 0.9 * f.bin_mm / vmax : 0.0;  // mm of arrow per mm/s
  const Rect e = plot_extent(f, outline);
  const double margin = 1.5 * f.bin_mm;  // a strip above the field for the scale arrow
  std::ostringstream b;
  b << field_axes(e, region, outline, title + " - mean velocity", margin) << "unset colorbox\nunset key\n";
  if (vmax > 0) {
    // Scale: an arrow of a round speed, drawn like the data, with its magnitude.
    const double vref = round_speed_below(vmax), y = e.y0 - 0.75 * f.bin_mm, x0 = e.x0 + 0.5 * f.bin_mm;
    b << "set arrow 2 from first " << format_exact(x0) << ", first " << format_exact(y) << " to first " << format_exact(x0 + vref * k)
      << ", first " << format_exact(y) << " front head filled size screen 0.008,20 lw 1.5 lc rgb '#1f4e9c'\n"
      << "set label 2 " << quote(format_sig(vref, 3) + " mm/s") << " at first " << format_exact(x0 + vref * k + 0.3 * f.bin_mm)
      << ", first " << format_exact(y) << " left front\n";
  }
  b << "plot ";
  if (bg) b << background_plot(dir, *bg);
  b << "'field_arrows.dat' using 1:2:($3*" << format_exact(k) << "):($4*" << format_exact(k)
    << ") with vectors head filled size screen 0.008,20 lw 1.5 lc rgb " << (bg ? "'#00e5ff'" : "'#1f4e9c'")
    << " notitle\n";
  plot::Figure fig;
  fig.png = dir / "field_quiver.png";
  fig.body = b.str();
  fig.data.push_back({"field_arrows.dat", arrows.str()});
  return plot::render(fig);
}


}  // namespace

std::vector<fs::path> write_pdf_figures(const fs::path& dir, const RegionStats& s, const std::string& title) {
  std::vector<fs::path> out;
  const std::string t = literal(title);
  if (pdf_figure(dir, "pdf_vx", s.pdf_vx, s.mean_vx_mm_s, s.tgx_mm2_s2, "V_x", t + " - V_x in region A"))
    out.push_back(dir / "pdf_vx.png");
  if (pdf_figure(dir, "pdf_vy", s.pdf_vy, s.mean_vy_mm_s, s.tgy_mm2_s2, "V_y", t + " - V_y in region A"))
    out.push_back(dir / "pdf_vy.png");
  if (psi6_figure(dir, s, t + " - |{/Symbol y}_6| in region A")) out.push_back(dir / "psi6_hist.png");
  if (s.alternation && alternation_figure(dir, *s.alternation, t + " - alternate flow past the obstacle"))
    out.push_back(dir / "alternation.png");
  return out;
}

std::vector<fs::path> write_field_figures(const fs::path& dir, const VelocityField& f, const Rect& region,
                                          const std::string& title, const std::optional<BackgroundImage>& bg,
                                          const CellOutline& outline) {
  std::vector<fs::path> out;
  if (f.nx == 0 || f.ny == 0) return out;
  const std::string t = literal(title);
  if (quiver_figure(dir, f, region, outline, t, bg)) out.push_back(dir / "field_quiver.png");
  const std::string seq = "set palette defined (0 '#fffbe6', 1 '#fdae61', 2 '#d7301f', 3 '#7f0000')";
  if (colour_map(dir, "field_speed", f, region, outline, t + " - mean speed", 5, "|<v>| (mm/s)", seq))
    out.push_back(dir / "field_speed.png");
  if (colour_map(dir, "field_tgx", f, region, outline, t + " - local T_{gx}", 7, "T_{gx} (mm^2/s^2)", seq))
    out.push_back(dir / "field_tgx.png");
  if (colour_map(dir, "field_phi", f, region, outline, t + " - local packing fraction", 8, "{/Symbol f}",
                 "set palette defined (0 'white', 1 '#9ecae1', 2 '#08519c')\nset cbrange [0:1]"))
    out.push_back(dir / "field_phi.png");
  return out;
}

}  // namespace ptv::analysis
