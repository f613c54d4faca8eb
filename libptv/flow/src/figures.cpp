#include "ptv/flow/figures.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ptv/core/format.hpp"
#include "ptv/core/units.hpp"
#include "ptv/plot/decimate.hpp"
#include "ptv/plot/gnuplot.hpp"

namespace ptv::flow {

namespace {

// "time value" rows of the samples `keep`, in their order.
void write_rows(std::ostringstream& out, const std::vector<double>& t, const std::vector<double>& v,
                const std::vector<std::size_t>& keep) {
  for (std::size_t i : keep) out << format_exact(t[i]) << ' ' << format_exact(v[i]) << '\n';
}

// Which samples of a line go into the figure's data: all, or what `columns` px show.
std::vector<std::size_t> figure_rows(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1,
                                     int columns, bool full_data) {
  if (!full_data) return plot::min_max_per_column(t, v, t0, t1, columns);
  std::vector<std::size_t> all(std::min(t.size(), v.size()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

std::string rows_note(std::size_t kept, std::size_t of, int columns, bool full_data) {
  if (full_data || kept == of) return "";
  return "# " + std::to_string(kept) + " of " + std::to_string(of) + " samples: first, last, min and max of each of " +
         std::to_string(columns) + " pixel columns (ptv flowrate --full-figure-data keeps all)\n";
}

}  // namespace

bool plot_flow_series(const MassSeries& s, const FlowResult& r, const std::filesystem::path& png, bool full_data) {
  plot::Figure fig;
  fig.png = png;
  fig.width_px = 1000;
  const std::string stem = png.stem().string();
  const double t0 = s.time_s.front(), t1 = s.time_s.back();
  std::ostringstream series, fit, clogs, restarts;
  const auto kept = figure_rows(s.time_s, s.mass_g, t0, t1, fig.width_px, full_data);
  series << "# time_s mass_g\n" << rows_note(kept.size(), s.size(), fig.width_px, full_data);
  write_rows(series, s.time_s, s.mass_g, kept);
  fit << "# time_s fitted_mass_g (steady window of the main episode; then each episode's fit)\n";
  for (const auto& e : r.episodes) {
    if (!e.fit) continue;
    fit << format_exact(e.start_s) << ' ' << format_exact(e.fit->at(e.start_s)) << '\n'
        << format_exact(e.end_s) << ' ' << format_exact(e.fit->at(e.end_s)) << "\n\n";
  }
  clogs << "# clog_time_s plateau_mass_g\n";
  restarts << "# restart_time_s mass_g\n";
  for (const auto& c : r.clogs) {
    clogs << format_exact(c.time_s) << ' ' << format_exact(c.mass_g) << '\n';
    if (c.restart_s) restarts << format_exact(*c.restart_s) << ' ' << format_exact(c.mass_g) << '\n';
  }
  // Residuals about each episode's fit (noise, ringing, spikes made visible), one block per episode.
  std::ostringstream resid;
  resid << "# time_s residual_g (mass minus its episode's robust fit, inside episodes)\n";
  for (const auto& e : r.episodes) {
    if (!e.fit) continue;
    // Only the episode's own samples (time is sorted): linear in the series, however many episodes.
    std::vector<double> t, v;
    auto i = static_cast<std::size_t>(std::lower_bound(s.time_s.begin(), s.time_s.end(), e.start_s) - s.time_s.begin());
    for (; i < s.size() && s.time_s[i] <= e.end_s; ++i)
      if (!s.saturated[i]) {
        t.push_back(s.time_s[i]);
        v.push_back(s.mass_g[i] - e.fit->at(s.time_s[i]));
      }
    const auto rows = figure_rows(t, v, t0, t1, fig.width_px, full_data);
    resid << rows_note(rows.size(), t.size(), fig.width_px, full_data);
    write_rows(resid, t, v, rows);
    resid << '\n';
  }
  const double scale = r.fit ? std::max(r.fit->residual_scale_g, 1e-6) : 1.0;
  fig.height_px = 800;
  fig.data = {{stem + "_residuals.dat", resid.str()},
              {stem + "_series.dat", series.str()},
              {stem + "_fit.dat", fit.str()},
              {stem + "_clogs.dat", clogs.str()},
              {stem + "_restarts.dat", restarts.str()}};
  std::ostringstream b;
  std::string title = "Load-cell series";
  if (r.q_g_s)
    title += ": Q = " + format_fixed(*r.q_g_s, 3) + " {/Symbol \\261} " + format_sig(*r.q_g_s_stderr, 2) + " g/s (" +
             format_fixed(*r.q_grains_s, 1) + " grains/s)";
  else
    title += " (" + plot::literal(r.status) + ")";
  b << "set multiplot\nset lmargin 12\nset rmargin 4\nset xrange [" << format_exact(t0) << ":" << format_exact(t1) << "]\n"
    << "set size 1,0.68\nset origin 0,0.32\n"
    << "set title " << plot::quote(title) << "\n"
    << "set xlabel ''\nset ylabel 'discharged mass (g)'\nset key top left\nset grid\n";
  if (r.window_start_s && r.window_end_s)
    b << "set object 1 rect from " << format_exact(*r.window_start_s) << ", graph 0 to " << format_exact(*r.window_end_s)
      << ", graph 1 fc rgb '#dde8ff' fs solid 1.0 noborder behind\n";
  int a = 1;
  for (const auto& c : r.clogs)
    b << "set arrow " << a++ << " from " << format_exact(c.time_s) << ", graph 0 to " << format_exact(c.time_s)
      << ", graph 1 nohead dt 2 lc rgb '#cc0000'\n";
  b << "plot " << plot::quote(stem + "_series.dat") << " using 1:2 with lines lc rgb '#444444' title 'load cell', \\\n"
    << "  " << plot::quote(stem + "_fit.dat") << " using 1:2 with lines lw 2 lc rgb '#0055cc' title 'robust fit per episode', \\\n"
    << "  " << plot::quote(stem + "_clogs.dat") << " using 1:2 with points pt 9 ps 2 lc rgb '#cc0000' title 'clog', \\\n"
    << "  " << plot::quote(stem + "_restarts.dat") << " using 1:2 with points pt 6 ps 2 lc rgb '#008800' title 'restart', \\\n"
    << "  NaN with boxes fs solid 1.0 fc rgb '#dde8ff' title 'steady window (Q)'\n";
  b << "set size 1,0.32\nset origin 0,0\nunset title\nset xlabel 'time (s)'\nset ylabel 'residual (g)'\n"
    << "set yrange [" << format_exact(-8 * scale) << ":" << format_exact(8 * scale) << "]\nunset key\n"
    << "plot " << plot::quote(stem + "_residuals.dat") << " using 1:2 with lines lc rgb '#444444'\n"
    << "unset multiplot\n";
  fig.body = b.str();
  return plot::render(fig);
}

bool plot_beverloo(const std::vector<BeverlooPoint>& pts, const BeverlooFit& f, const BeverlooOptions& o,
                   const std::filesystem::path& png, const std::string& title) {
  plot::Figure fig;
  fig.png = png;
  const std::string stem = png.stem().string();
  std::ostringstream data, curve;
  data << "# W_mm q_grains_s sigma_grains_s(0: unknown)\n";
  double wmax = 0;
  for (const auto& p : pts) {
    data << format_exact(p.W_mm) << ' ' << format_exact(p.q_grains_s) << ' ' << format_exact(p.sigma.value_or(0.0)) << '\n';
    wmax = std::max(wmax, p.W_mm);
  }
  curve << "# W_mm beverloo_q_grains_s (C = " << format_exact(f.C) << ", k = " << format_exact(f.k) << ")\n";
  const double w0 = f.k * o.diameter_mm, w1 = 1.1 * wmax;
  for (int i = 0; i <= 200; ++i) {
    const double w = w0 + (w1 - w0) * i / 200.0;
    curve << format_exact(w) << ' ' << format_exact(beverloo_q_grains_s(w, f.C, f.k, o)) << '\n';
  }
  fig.data = {{stem + "_points.dat", data.str()}, {stem + "_curve.dat", curve.str()}};
  std::ostringstream b;
  b << "set title " << plot::quote(title) << "\n"
    << "set xlabel 'exit width W (mm)'\nset ylabel 'flow rate Q (grains/s)'\nset key top left Left reverse\nset grid\n"
    << "set xrange [0:" << format_exact(w1) << "]\nset yrange [0:*]\n"
    << "plot " << plot::quote(stem + "_points.dat") << " using 1:2 with points pt 7 lc rgb '#333333' title 'runs', \\\n"
    << "  " << plot::quote(stem + "_curve.dat") << " using 1:2 with lines lw 2 lc rgb '#0055cc' title "
    << plot::quote("Beverloo: C = " + format_fixed(f.C, 3) + " {/Symbol \\261} " + format_sig(f.C_stderr, 2) +
                   ", k = " + format_fixed(f.k, 2) + " {/Symbol \\261} " + format_sig(f.k_stderr, 2))
    << "\n";
  fig.body = b.str();
  return plot::render(fig);
}

bool plot_clogmap(const std::vector<ClogCondition>& conds, double d_mm, const std::filesystem::path& png) {
  std::vector<Shape> panels;
  for (Shape s : {Shape::circle, Shape::triangle, Shape::inverted_triangle, Shape::bar})
    if (std::any_of(conds.begin(), conds.end(), [&](const auto& c) { return c.shape == s; })) panels.push_back(s);
  if (panels.empty()) panels.push_back(Shape::none);
  double lmax = 0, wmax = 0;
  for (const auto& c : conds) {
    if (c.L_mm) lmax = std::max(lmax, *c.L_mm);
    wmax = std::max(wmax, c.W_mm);
  }
  const double l_inf = std::ceil((lmax + 20) / 10) * 10;  // the "L = infinity" row
  const std::string stem = png.stem().string();
  std::ostringstream data;
  data << "# panel W_mm L_plot_mm outcome_code (0 no_clog, 1 clog_exit, 2 clog_obstacle, 3 no_flow); "
          "L_plot = " << format_exact(l_inf) << " stands for L = infinity (no obstacle)\n";
  for (std::size_t p = 0; p < panels.size(); ++p)
    for (const auto& c : conds)
      if (c.shape == panels[p] || c.shape == Shape::none)
        data << p << ' ' << format_exact(c.W_mm) << ' ' << format_exact(c.L_mm ? *c.L_mm : l_inf) << ' '
             << static_cast<int>(c.summary) << '\n';
  plot::Figure fig;
  fig.png = png;
  fig.width_px = 420 * static_cast<int>(panels.size()) + 80;
  fig.height_px = 520;
  fig.data = {{stem + ".dat", data.str()}};
  const double w6 = 6 * d_mm;
  std::ostringstream b;
  b << "set multiplot layout 1," << panels.size() << " title 'Clogging diagram (a condition clogs if any repeat clogged)'\n"
    << "set xlabel 'exit width W (mm)'\nset ylabel 'obstacle height L (mm)'\nset grid\n"
    << "set xrange [" << format_exact(std::max(0.0, std::min(w6, 20.0) - 5)) << ":" << format_exact(std::max(wmax, w6) + 5) << "]\n"
    << "set yrange [-5:" << format_exact(l_inf + 10) << "]\n"
    << "set ytics add ('{/:Italic L} = ∞' " << format_exact(l_inf) << ")\n"
    << "set arrow 1 from graph 0, first " << format_exact(l_inf - 10) << " to graph 1, first " << format_exact(l_inf - 10)
    << " nohead lc rgb '#999999'\n"
    << "set arrow 2 from " << format_exact(w6) << ", graph 0 to " << format_exact(w6) << ", graph 1 nohead dt 2 lc rgb '#555555'\n"
    << "set label 1 'W = 6D' at " << format_exact(w6) << ", graph 0.96 offset 0.5,0 font ',9'\n"
    << "set key outside bottom center horizontal font ',9'\n";
  const std::string dat = plot::quote(stem + ".dat");
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const std::string name = panels[p] == Shape::none ? "no obstacle" : to_string(panels[p]);
    std::string label = name;
    std::replace(label.begin(), label.end(), '_', ' ');
    b << "set title " << plot::quote(label) << "\n"
      << "plot " << dat << " using 2:(($1==" << p << " && $4==0) ? $3 : 1/0) with points pt 6 ps 2 lc rgb '#008800' title 'no clog', \\\n"
      << "  " << dat << " using 2:(($1==" << p << " && $4==1) ? $3 : 1/0) with points pt 9 ps 2 lc rgb '#cc0000' title 'exit arch', \\\n"
      << "  " << dat << " using 2:(($1==" << p << " && $4==2) ? $3 : 1/0) with points pt 5 ps 1.7 lc rgb '#0044bb' title 'obstacle arch', \\\n"
      << "  " << dat << " using 2:(($1==" << p << " && $4==3) ? $3 : 1/0) with points pt 2 ps 2 lw 2 lc rgb '#000000' title 'no flow'\n";
  }
  b << "unset multiplot\n";
  fig.body = b.str();
  return plot::render(fig);
}

bool plot_clog_probability(const std::vector<ClogCondition>& conds, const std::filesystem::path& png) {
  if (conds.empty()) return false;
  double lmax = 0;
  for (const auto& c : conds)
    if (c.L_mm) lmax = std::max(lmax, *c.L_mm);
  const double l_inf = std::ceil((lmax + 20) / 10) * 10;
  // One gnuplot index block per (shape, W), in the conditions' order (sorted by shape, W, L).
  std::ostringstream data;
  data << "# blocks per (shape, W): L_plot_mm p_clog wilson_lo wilson_hi n; L_plot = " << format_exact(l_inf)
       << " stands for L = infinity\n";
  std::vector<std::string> titles;
  for (std::size_t i = 0; i < conds.size(); ++i) {
    const auto& c = conds[i];
    if (i == 0 || c.shape != conds[i - 1].shape || c.W_mm != conds[i - 1].W_mm) {
      if (i > 0) data << "\n\n";
      std::string t = to_string(c.shape) + ", W = " + format_sig(c.W_mm, 4) + " mm";
      std::replace(t.begin(), t.end(), '_', ' ');
      titles.push_back(t);
      data << "# " << titles.back() << "\n";
    }
    data << format_exact(c.L_mm ? *c.L_mm : l_inf) << ' ' << format_exact(c.clogged.p) << ' '
         << format_exact(c.clogged.lo) << ' ' << format_exact(c.clogged.hi) << ' ' << c.n_runs << '\n';
  }
  const std::string stem = png.stem().string(), dat = plot::quote(stem + ".dat");
  std::ostringstream b;
  b << "set title 'Fraction of runs that clogged (bars: 95 % Wilson intervals; labels: n)'\n"
    << "set xlabel 'obstacle height L (mm)'\nset ylabel 'P(clog)'\nset yrange [-0.05:1.05]\nset grid\n"
    << "set xrange [-5:" << format_exact(l_inf + 10) << "]\nset xtics add ('{/:Italic L} = ∞' " << format_exact(l_inf)
    << ")\nset key outside right top\nplot ";
  // Series side by side (0.8 mm apart) so that equal points keep their own bars.
  static const char* colours[] = {"#000000", "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9"};
  for (std::size_t i = 0; i < titles.size(); ++i) {
    const std::string x = "($1 + " + format_exact(0.8 * (static_cast<double>(i) - 0.5 * (titles.size() - 1.0))) + ")";
    b << (i ? ", \\\n  " : "") << dat << " index " << i << " using " << x << ":2:3:4 with yerrorlines pt " << (4 + 2 * i)
      << " ps 1.3 lw 1.5 lc rgb '" << colours[i % 7] << "' title " << plot::quote(titles[i]) << ", \\\n  " << dat
      << " index " << i << " using " << x << ":4:(sprintf('%d', $5)) with labels offset 0,0.8 font ',8' tc rgb '"
      << colours[i % 7] << "' notitle";
  }
  b << "\n";
  plot::Figure fig;
  fig.png = png;
  fig.width_px = 900;
  fig.height_px = 520;
  fig.data = {{stem + ".dat", data.str()}};
  fig.body = b.str();
  return plot::render(fig);
}

}  // namespace ptv::flow
