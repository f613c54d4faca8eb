// ptv compare: statistics of several runs side by side (e.g. footage vs DEM).
//
//   ptv compare footage/stats sim/stats --label footage --label "DEM kn=2e5" -o cmp
#include <cstdio>

#include "cli.hpp"
#include "ptv/compare/compare.hpp"
#include "ptv/compare/figures.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace {
struct Options {
  std::vector<std::string> runs, labels;
  ptv::cli::OutputFlags out;
} opt;

ptv::cli::Registrar reg{{"compare", "Compare the statistics of runs (stats.json or their folders); the first is the reference",
                         [](CLI::App& sub) {
  sub.add_option("RUNS", opt.runs, "stats.json files or folders holding one (first = reference)")->required()->expected(2, -1);
  sub.add_option("--label", opt.labels, "a label per run, in order (default: the paths)");
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback([] {
    if (!opt.labels.empty() && opt.labels.size() != opt.runs.size())
      throw ptv::ConfigError("--label: " + std::to_string(opt.labels.size()) + " labels for " +
                             std::to_string(opt.runs.size()) + " runs");
    std::vector<ptv::compare::Run> runs;
    for (std::size_t i = 0; i < opt.runs.size(); ++i)
      runs.push_back(ptv::compare::load_run(opt.runs[i], opt.labels.empty() ? "" : opt.labels[i]));
    const auto c = ptv::compare::compare_runs(runs);
    ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.runs.begin(), opt.runs.end()});
    auto j = ptv::compare::to_json(c);
    for (const auto& r : runs) j["sources"].push_back(r.where);
    ptv::write_text_atomic(out.file("compare.json"), ptv::json_text(j, 2) + "\n");
    const std::string t = ptv::compare::table(c);
    ptv::write_text_atomic(out.file("compare.txt"), t);
    ptv::compare::write_figures(out.staging(), runs);
    out.commit();
    std::printf("%swrote %s/{compare.json,compare.txt,pdf_vx_compare.png,pdf_vy_compare.png}\n", t.c_str(),
                opt.out.outdir.c_str());
  });
}}};
}  // namespace
