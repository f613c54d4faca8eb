// Stage `dem` of `ptv tradeoff`: what the DEM's softening and time step cost
// in accuracy. The paper's kn = 2e8 (Hertz, m g/d^2) needs ~16x the steps of
// the sample scenes' 2e5 (t_c ~ kn^-0.4); gn follows the softening rule, so
// the restitution is the paper's at every kn (docs/dem.md, "Time step and
// softening"). Each setting runs the same silo (fill, discharge) from the same
// seed; Q, phi and Tgx (summary.json's, camera-rate positions) are compared
// with the reference: the stiffest kn of the grid at t_c/dt = 50. The
// reference again at another seed gives the run-to-run scatter: a granular
// discharge is chaotic, so differences below that row's are not resolved.
// The paper's kn itself is affordable only over a short discharge: a second
// group compares the grid's stiffest and softest kn with it there (and the
// paper's kn at another seed: that window's scatter).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/plot/gnuplot.hpp"
#include "tradeoff_stages.hpp"

namespace ptv::tradeoff::detail {

namespace {

// 2e5, 6.32e5, 2e8: kn as the docs write it.
std::string sci(double v) {
  const int e = static_cast<int>(std::floor(std::log10(v) + 1e-9));
  return format_sig(v / std::pow(10.0, e), 3) + "e" + std::to_string(e);
}

struct Planned {
  std::string appearance, setting;
  double kn, steps_per_collision, discharge_s;
  std::uint64_t seed;
  bool reference = false;
};

TradeoffRow row_of(const Planned& p, const SiloRunResult& r) {
  TradeoffRow row;
  row.stage = "dem";
  row.appearance = p.appearance;
  row.setting = p.setting;
  row.frames = static_cast<int>(r.frames);
  row.fps = r.frame_interval_s > 0 ? 1.0 / r.frame_interval_s : TradeoffRow::kNaN;
  row.kn_mg_per_d2 = r.kn;
  row.dt_over_tc = 1.0 / r.t_c_over_dt;
  row.dt_s = r.dt_s;
  row.simulated_s = r.simulated_s;
  if (r.simulated_s > 0) {
    row.cpu_s_per_sim_s = r.cpu_s / r.simulated_s;
    row.wall_s_per_sim_s = r.wall_s / r.simulated_s;
    row.grain_steps_per_sim_s = r.grain_steps / r.simulated_s;
  }
  row.q_grains_s = r.q_grains_s;
  row.q_stderr_grains_s = r.q_stderr_grains_s;
  row.phi = r.phi;
  row.phi_stderr = r.phi_stderr;
  row.tgx_mm2_s2 = r.tgx_mm2_s2;
  row.tgx_stderr_mm2_s2 = r.tgx_stderr_mm2_s2;
  row.clogs = r.clogs;
  return row;
}

// Differences of rows [begin, end) to the reference among them. NaN where the
// reference or the row lacks a value (no flow window, no samples in A).
void compare_with_reference(std::vector<TradeoffRow>& rows, std::size_t begin, std::size_t end, std::size_t ref) {
  const TradeoffRow r0 = rows[ref];
  for (std::size_t k = begin; k < end; ++k) {
    TradeoffRow& r = rows[k];
    r.q_rel_diff = r0.q_grains_s > 0 ? (r.q_grains_s - r0.q_grains_s) / r0.q_grains_s : TradeoffRow::kNaN;
    r.phi_diff = r.phi - r0.phi;
    r.tgx_rel_diff = r0.tgx_mm2_s2 > 0 ? (r.tgx_mm2_s2 - r0.tgx_mm2_s2) / r0.tgx_mm2_s2 : TradeoffRow::kNaN;
    const double phi_rel = r0.phi > 0 ? r.phi_diff / r0.phi : TradeoffRow::kNaN;
    r.deviation = std::max({std::abs(r.q_rel_diff), std::abs(phi_rel), std::abs(r.tgx_rel_diff)});
    // std::max drops a NaN depending on its position: say it explicitly.
    if (!std::isfinite(r.q_rel_diff) || !std::isfinite(phi_rel) || !std::isfinite(r.tgx_rel_diff))
      r.deviation = TradeoffRow::kNaN;
  }
}

}  // namespace

std::vector<TradeoffRow> measure_dem_stage(const DemStageOptions& o, bool quiet) {
  if (o.kn.empty()) throw ConfigError("tradeoff dem: no kn");
  for (double kn : o.kn) require_positive(kn, "tradeoff dem kn");
  for (double n : o.steps_per_collision) require_positive(n, "tradeoff dem steps_per_collision");
  require_positive(o.reference_steps_per_collision, "tradeoff dem reference_steps_per_collision");
  std::vector<double> kn = o.kn;
  std::sort(kn.begin(), kn.end());
  const double n_ref = o.reference_steps_per_collision;
  const auto label = [&](double k, double n) { return "kn " + sci(k) + ", tc/dt " + format_sig(n, 3); };

  // The plan: every kn at t_c/dt = n_ref; the cheapest kn at each other t_c/dt;
  // the reference (stiffest kn, n_ref) again at seed + 1; the short window.
  const std::string main = "kn and dt", shortw = "short window";
  std::vector<Planned> plan;
  for (double k : kn)
    plan.push_back({main, label(k, n_ref) + (k == kn.back() ? " (reference)" : ""), k, n_ref, o.silo.discharge_s,
                    o.silo.seed, k == kn.back()});
  for (double n : o.steps_per_collision)
    if (n != n_ref) plan.push_back({main, label(kn.front(), n), kn.front(), n, o.silo.discharge_s, o.silo.seed});
  plan.push_back({main, label(kn.back(), n_ref) + ", seed " + std::to_string(o.silo.seed + 1) + " (run-to-run scatter)",
                  kn.back(), n_ref, o.silo.discharge_s, o.silo.seed + 1});
  if (o.short_window_kn) {
    require_positive(*o.short_window_kn, "tradeoff dem short_window_kn");
    require_positive(o.short_window_s, "tradeoff dem short_window_s");
    for (double k : {kn.front(), kn.back()})
      if (k != *o.short_window_kn) plan.push_back({shortw, label(k, n_ref), k, n_ref, o.short_window_s, o.silo.seed});
    plan.push_back({shortw, label(*o.short_window_kn, n_ref) + " (reference)", *o.short_window_kn, n_ref,
                    o.short_window_s, o.silo.seed, true});
    plan.push_back({shortw,
                    label(*o.short_window_kn, n_ref) + ", seed " + std::to_string(o.silo.seed + 1) + " (run-to-run scatter)",
                    *o.short_window_kn, n_ref, o.short_window_s, o.silo.seed + 1});
  }

  std::vector<TradeoffRow> rows;
  Progress progress("tradeoff dem", static_cast<std::int64_t>(plan.size()), "runs", !quiet, 0.0);
  for (const auto& p : plan) {
    progress.update(static_cast<std::int64_t>(rows.size()), p.appearance + ": " + p.setting);
    rows.push_back(row_of(p, run_silo(o.silo, p.kn, p.steps_per_collision, kDemStageFps, p.discharge_s, p.seed, false)));
  }
  progress.update(static_cast<std::int64_t>(rows.size()));
  progress.finish();

  for (const std::string& group : {main, shortw}) {
    std::size_t begin = rows.size(), end = 0, ref = rows.size();
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (plan[k].appearance == group) {
        begin = std::min(begin, k);
        end = k + 1;
        if (plan[k].reference) ref = k;
      }
    if (ref == rows.size()) continue;  // group not run
    compare_with_reference(rows, begin, end, ref);
    mark_pareto_dem(rows, begin, end);
  }
  return rows;
}

// Cheaper: CPU s per simulated s. More accurate: smaller deviation from the
// reference (its own is 0). A row with a NaN measure is not on the front and
// dominates nothing.
void mark_pareto_dem(std::vector<TradeoffRow>& rows, std::size_t begin, std::size_t end) {
  const auto finite = [](const TradeoffRow& r) { return std::isfinite(r.cpu_s_per_sim_s) && std::isfinite(r.deviation); };
  const auto dominates = [&](const TradeoffRow& a, const TradeoffRow& b) {
    if (a.appearance != b.appearance || !finite(a)) return false;
    return a.cpu_s_per_sim_s <= b.cpu_s_per_sim_s && a.deviation <= b.deviation &&
           (a.cpu_s_per_sim_s < b.cpu_s_per_sim_s || a.deviation < b.deviation);
  };
  for (std::size_t k = begin; k < end; ++k) {
    rows[k].pareto = finite(rows[k]);
    for (std::size_t m = begin; m < end && rows[k].pareto; ++m)
      if (m != k && dominates(rows[m], rows[k])) rows[k].pareto = false;
  }
}

// Deviation from the reference (%) against CPU s per simulated s, one colour
// per group, its front dashed; the run-to-run scatter as a dotted level.
void plot_dem_stage(const std::vector<TradeoffRow>& rows, const OutputDir& out) {
  std::vector<std::string> groups;
  for (const auto& r : rows)
    if (r.stage == "dem" && std::find(groups.begin(), groups.end(), r.appearance) == groups.end())
      groups.push_back(r.appearance);
  if (groups.empty()) return;
  std::ostringstream dat, body;
  std::vector<std::string> plots;
  const char* colours[] = {"#0055cc", "#cc5500"};
  int block = 0;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const std::string& g = groups[gi];
    const std::string c = colours[gi % 2];
    std::vector<const TradeoffRow*> all, front;
    for (const auto& r : rows)
      if (r.stage == "dem" && r.appearance == g && std::isfinite(r.deviation) && std::isfinite(r.cpu_s_per_sim_s)) {
        all.push_back(&r);
        if (r.pareto) front.push_back(&r);
      }
    std::sort(front.begin(), front.end(),
              [](const TradeoffRow* x, const TradeoffRow* y) { return x->cpu_s_per_sim_s < y->cpu_s_per_sim_s; });
    dat << "# " << g << ": cpu_s_per_sim_s deviation_percent setting\n";
    for (const auto* r : all)
      dat << format_exact(r->cpu_s_per_sim_s) << " " << format_exact(100 * r->deviation) << " \""
          << r->setting.substr(0, r->setting.find(" (run-to-run")) << "\"\n";
    dat << "\n\n# Pareto front: cpu_s_per_sim_s deviation_percent\n";
    for (const auto* r : front) dat << format_exact(r->cpu_s_per_sim_s) << " " << format_exact(100 * r->deviation) << "\n";
    dat << "\n\n";
    plots.push_back("'tradeoff_dem.dat' index " + std::to_string(block) + " using 1:2 with points pt 7 ps 1.4 lc rgb '" + c +
                    "' title " + plot::quote(plot::literal(g)));
    plots.push_back("'tradeoff_dem.dat' index " + std::to_string(block + 1) + " using 1:2 with linespoints dt 2 pt 4 ps 2.2 lc rgb '" + c +
                    "' title " + plot::quote(plot::literal(g + ": Pareto front")));
    plots.push_back("'tradeoff_dem.dat' index " + std::to_string(block) +
                    " using 1:2:3 with labels offset 0.8,0.6 left font ',8' tc rgb '" + c + "' notitle");
    for (const auto& r : rows)
      if (r.stage == "dem" && r.appearance == g && r.setting.find("scatter") != std::string::npos &&
          std::isfinite(r.deviation))
        plots.push_back(format_exact(100 * r.deviation) + " with lines dt 3 lc rgb '" + c + "' title " +
                        plot::quote(plot::literal(g + ": run-to-run scatter (another seed)")));
    block += 2;
  }
  body << "set logscale x\nset grid\nset yrange [0:*]\n"
       << "set xlabel 'CPU s per simulated s (one thread, fill + discharge)'\n"
       << "set ylabel 'largest deviation of Q, phi, T_{gx} from the reference (%)'\n"
       << "set title " << plot::quote(plot::literal("DEM: softening and time step against the stiffest reference"))
       << "\nset key below\nset offsets graph 0, graph 0.3, graph 0.05, 0\nplot ";
  for (std::size_t k = 0; k < plots.size(); ++k) body << (k ? ", \\\n  " : "") << plots[k];
  body << "\n";
  plot::Figure fig;
  fig.png = out.file("tradeoff_dem.png");
  fig.width_px = 1000;
  fig.data.push_back({"tradeoff_dem.dat", dat.str()});
  fig.body = body.str();
  plot::render(fig);
}

}  // namespace ptv::tradeoff::detail
