// ptv series: Tgx(L), phi(L) and phi against Tgx over several runs, each run
// folder holding the stats.json written by `ptv stats` (with its run info:
// shape, W, L).
//
//   ptv series runs/*/stats -o series
#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "ptv/analysis/figures.hpp"
#include "ptv/analysis/run_series.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;

namespace {
struct Options {
  std::vector<std::string> rundirs;
  ptv::cli::OutputFlags out;
} opt;

void run_series() {
  std::vector<ptv::analysis::SeriesRun> runs;
  for (const auto& d : opt.rundirs) {
    // Accept the stats folder itself or a run folder with stats/ inside.
    fs::path file = fs::path(d) / "stats.json";
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(file, ec)) && fs::exists(fs::path(d) / "stats" / "stats.json", ec))
      file = fs::path(d) / "stats" / "stats.json";
    if (!fs::exists(fs::symlink_status(file, ec)))
      throw ptv::InputError(ptv::describe(d, "no stats.json (run `ptv stats` first)"));
    const auto j = nlohmann::json::parse(ptv::read_text(file), nullptr, false);
    if (j.is_discarded()) throw ptv::InputError(ptv::describe(file.string(), "not valid JSON"));
    std::string name = fs::path(d).lexically_normal().filename().string();
    if (name.empty() || name == "stats") name = fs::path(d).lexically_normal().parent_path().filename().string();
    runs.push_back(ptv::analysis::series_run_from_json(j, name.empty() ? d : name, file.string()));
  }
  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.rundirs.begin(), opt.rundirs.end()});
  ptv::write_text_atomic(out.file("series.csv"), ptv::analysis::series_csv(runs));
  const auto figs = ptv::analysis::write_series_figures(out.staging(), runs);
  out.commit();
  std::size_t none = 0;
  for (const auto& r : runs) none += r.no_obstacle() ? 1 : 0;
  std::printf("%zu runs (%zu without obstacle), %zu figures; wrote %s\n", runs.size(), none, figs.size(),
              out.final_path().string().c_str());
}

ptv::cli::Registrar reg{{"series", "Tables and figures of Tgx(L), phi(L), phi vs Tgx over runs (their stats.json)",
                         [](CLI::App& sub) {
  sub.add_option("RUNDIR", opt.rundirs, "folders holding stats.json (from `ptv stats`)")->required();
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback(run_series);
}}};
}  // namespace
