// ptv clogmap: the clogging diagram (per obstacle shape, W against L) from a runs table.
//   ptv clogmap RUNS.csv -o OUTDIR [--diameter-mm 6.35]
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
} opt;

void run() {
  ptv::require_positive(opt.diameter_mm, "--diameter-mm");
  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.runs});
  const auto table = ptv::flow::read_runs_table(opt.runs);
  const auto conds = ptv::flow::clogging_diagram(table);
  nlohmann::json j;
  j["source"] = table.source;
  j["rule"] = "a condition is clogging if any repeat clogged (clog_exit, clog_obstacle) or did not flow (no_flow)";
  j["W_6D_mm"] = 6 * opt.diameter_mm;
  j["conditions"] = ptv::flow::to_json(conds);
  ptv::write_text_atomic(out.file("clogmap.json"), ptv::json_text(j, 2) + "\n");
  std::string csv = "shape,W_mm,L_mm,n_runs,no_clog,clog_exit,clog_obstacle,no_flow,clogging,summary\n";
  for (const auto& c : conds) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s,%s,%s,%d,%d,%d,%d,%d,%d,%s\n", ptv::flow::to_string(c.shape).c_str(),
                  ptv::format_exact(c.W_mm).c_str(), c.L_mm ? ptv::format_exact(*c.L_mm).c_str() : "inf", c.n_runs,
                  c.counts[0], c.counts[1], c.counts[2], c.counts[3], c.clogging ? 1 : 0,
                  ptv::flow::to_string(c.summary).c_str());
    csv += buf;
  }
  ptv::write_text_atomic(out.file("clogmap.csv"), csv);
  ptv::flow::plot_clogmap(conds, opt.diameter_mm, out.file("clogmap.png"));
  out.commit();
  int clogging = 0;
  for (const auto& c : conds) clogging += c.clogging;
  std::printf("%zu runs, %zu conditions, %d clogging; wrote %s/clogmap.png\n", table.runs.size(), conds.size(), clogging,
              opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"clogmap", "Clogging diagram (W against L per obstacle shape) from a runs table", [](CLI::App& sub) {
  sub.add_option("RUNS", opt.runs, "runs table CSV: shape,W_mm,L_mm,repeat,outcome[,q_g_s]")->required()->check(ptv::cli::ExistingInputFile);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.add_option("--diameter-mm", opt.diameter_mm, "grain diameter D, mm, for the W = 6D line (default 6.35)");
  sub.callback(run);
}}};
}  // namespace
