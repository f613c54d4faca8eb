// ptv clogmap: the clogging diagram (per obstacle shape, W against L) from a runs table,
// and per condition the fraction of runs that clogged (95 % Wilson interval, n), the
// early-clog fraction and the mean avalanche size (grains out before the clog).
//   ptv clogmap RUNS.csv -o OUTDIR [--diameter-mm 6.35] [--early-s 1]
#include <cstdio>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/units.hpp"
#include "ptv/flow/figures.hpp"
#include "ptv/flow/runs.hpp"

namespace {
struct Options {
  std::string runs;
  ptv::cli::OutputFlags out;
  double diameter_mm = ptv::units::paper_diameter_mm;
  double early_s = 1.0;
} opt;

std::string cell(const std::optional<double>& v) { return v ? ptv::format_exact(*v) : ""; }

// The probability columns of clogmap.csv for one condition.
std::string probability_cells(const ptv::flow::ClogCondition& c) {
  using ptv::format_exact;
  std::string s = std::to_string(c.clogged.k) + "," + format_exact(c.clogged.p) + "," + format_exact(c.clogged.lo) +
                  "," + format_exact(c.clogged.hi) + ",";
  if (c.early)
    s += std::to_string(c.early->k) + "," + format_exact(c.early->p) + "," + format_exact(c.early->lo) + "," +
         format_exact(c.early->hi);
  else
    s += ",,,";
  return s + "," + cell(c.avalanche_mean) + "," + cell(c.avalanche_stderr) + "," + std::to_string(c.n_avalanche) +
         "," + std::to_string(c.n_censored);
}

// "circle W 25 L 30: clogged 3/8 = 0.38 [0.14, 0.69], early 1/8 ..., avalanche 412 +- 90 (n 3)"
std::string describe(const ptv::flow::ClogCondition& c) {
  using ptv::format_sig;
  auto frac = [](const ptv::flow::Proportion& p) {
    return std::to_string(p.k) + "/" + std::to_string(p.n) + " = " + format_sig(p.p, 2) + " [" + format_sig(p.lo, 2) +
           ", " + format_sig(p.hi, 2) + "]";
  };
  std::string s = ptv::flow::to_string(c.shape) + " W " + format_sig(c.W_mm, 4) + " L " +
                  (c.L_mm ? format_sig(*c.L_mm, 4) : std::string("inf")) + ": clogged " + frac(c.clogged);
  if (c.early) s += ", early (<= " + format_sig(opt.early_s, 3) + " s) " + frac(*c.early);
  if (c.avalanche_mean)
    s += ", avalanche " + format_sig(*c.avalanche_mean, 4) +
         (c.avalanche_stderr ? " +- " + format_sig(*c.avalanche_stderr, 2) : std::string(" (n = 1: no error)")) +
         " grains (n " + std::to_string(c.n_avalanche) + ")";
  return s;
}

void run() {
  ptv::require_positive(opt.diameter_mm, "--diameter-mm");
  ptv::require_positive(opt.early_s, "--early-s");
  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.runs});
  const auto table = ptv::flow::read_runs_table(opt.runs);
  const auto conds = ptv::flow::clogging_diagram(table, opt.early_s);
  nlohmann::json j;
  j["source"] = table.source;
  j["rule"] = "a condition is clogging if any repeat clogged (clog_exit, clog_obstacle) or did not flow (no_flow)";
  j["W_6D_mm"] = 6 * opt.diameter_mm;
  j["early_s"] = opt.early_s;
  j["intervals"] = "95 % Wilson score intervals of k/n (z = 1.96); avalanche: mean grains out before the first clog over "
                   "the clogged runs, standard error s/sqrt(n); runs without a clog are censored, not averaged";
  j["conditions"] = ptv::flow::to_json(conds);
  ptv::write_text_atomic(out.file("clogmap.json"), ptv::json_text(j, 2) + "\n");
  std::string csv =
      "shape,W_mm,L_mm,n_runs,no_clog,clog_exit,clog_obstacle,no_flow,clogging,summary,n_clogged,p_clog,p_clog_lo,"
      "p_clog_hi,n_early,p_early,p_early_lo,p_early_hi,avalanche_mean,avalanche_stderr,n_avalanche,n_censored\n";
  for (const auto& c : conds) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s,%s,%s,%d,%d,%d,%d,%d,%d,%s,", ptv::flow::to_string(c.shape).c_str(),
                  ptv::format_exact(c.W_mm).c_str(), c.L_mm ? ptv::format_exact(*c.L_mm).c_str() : "inf", c.n_runs,
                  c.counts[0], c.counts[1], c.counts[2], c.counts[3], c.clogging ? 1 : 0,
                  ptv::flow::to_string(c.summary).c_str());
    csv += buf + probability_cells(c) + "\n";
  }
  ptv::write_text_atomic(out.file("clogmap.csv"), csv);
  ptv::flow::plot_clogmap(conds, opt.diameter_mm, out.file("clogmap.png"));
  ptv::flow::plot_clog_probability(conds, out.file("clog_probability.png"));
  out.commit();
  int clogging = 0;
  for (const auto& c : conds) clogging += c.clogging;
  for (const auto& c : conds) std::printf("%s\n", describe(c).c_str());
  std::printf("%zu runs, %zu conditions, %d clogging; wrote %s/clogmap.png\n", table.runs.size(), conds.size(), clogging,
              opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"clogmap", "Clogging diagram (W against L per obstacle shape) from a runs table", [](CLI::App& sub) {
  sub.add_option("RUNS", opt.runs,
                 "runs table CSV: shape,W_mm,L_mm,repeat,outcome[,q_g_s][,grains_out][,clog_last_exit_s]")
      ->required()
      ->check(ptv::cli::ExistingInputFile);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.add_option("--diameter-mm", opt.diameter_mm, "grain diameter D, mm, for the W = 6D line (default 6.35)");
  sub.add_option("--early-s", opt.early_s, "a clog formed within this many s of opening is early (default 1)");
  sub.callback(run);
}}};
}  // namespace
