// ptv report: one self-contained HTML page for a run or a campaign of runs
// (the work is ptv::pipeline::report_html, libptv/pipeline/include/ptv/pipeline/report.hpp).
//
//   ptv report out/run1 -o out/run1-report                 (open out/run1-report/report.html)
//   ptv report runs/*/stats --figures series clogmap -o campaign-report   (campaign figures, runs table, each run)
#include <cstdio>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/pipeline/report.hpp"

namespace {

struct Options {
  std::vector<std::string> runs, figure_dirs;
  int overlay_frames = 4;
  ptv::cli::OutputFlags out;
} opt;

void run() {
  ptv::pipeline::ReportOptions o;
  for (const auto& r : opt.runs) o.runs.emplace_back(r);
  for (const auto& d : opt.figure_dirs) o.figure_dirs.emplace_back(d);
  o.version = PTV_VERSION;
  if (opt.overlay_frames < 0)
    throw ptv::ConfigError(ptv::describe("--overlay-frames", "must be >= 0 (" + std::to_string(opt.overlay_frames) + ")"));
  o.overlay_frames = opt.overlay_frames;
  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.runs.begin(), opt.runs.end()});
  ptv::write_text_atomic(out.file("report.html"), ptv::pipeline::report_html(o));
  out.commit();
  if (!opt.out.quiet) std::printf("wrote %s/report.html (%zu runs)\n", opt.out.outdir.c_str(), opt.runs.size());
}

ptv::cli::Registrar reg{{"report", "One self-contained HTML page (no script, figures inline) for runs or a campaign",
                         [](CLI::App& sub) {
  sub.add_option("RUN", opt.runs, "output folders of ptv analyze or ptv stats")->required();
  sub.add_option("--figures", opt.figure_dirs,
                 "folders of campaign-wide results (ptv series, ptv clogmap) whose figures lead the page");
  sub.add_option("--overlay-frames", opt.overlay_frames, "frames in each run's strip of detections and tracks (0: none)");
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback(run);
}}};

}  // namespace
