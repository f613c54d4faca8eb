// ptv tradeoff: what accuracy costs in time. Renders footage with known truth
// (back-lit and front-lit), runs each detection mode's detect+link on it, and
// writes accuracy against time per frame.
//   ptv tradeoff -o OUT [--quick] [--frames N] [--seed N] [--footage DIR --truth CSV]
#include <cstdio>
#include <optional>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/pipeline/tradeoff.hpp"

namespace {
struct Options {
  ptv::cli::OutputFlags out;
  bool quick = false;
  std::optional<int> frames;
  std::uint64_t seed = 1;
  std::string footage, truth;
} opt;

void run() {
  if (opt.out.outdir.empty()) throw ptv::ConfigError("ptv tradeoff: -o OUT is required");
  auto o = opt.quick ? ptv::pipeline::TradeoffOptions::quick() : ptv::pipeline::TradeoffOptions{};
  if (opt.frames) {
    if (*opt.frames < 2) throw ptv::ConfigError(ptv::describe("--frames", "must be >= 2, got " + std::to_string(*opt.frames)));
    o.n_frames = *opt.frames;
  }
  o.seed = opt.seed;
  o.footage = opt.footage;
  o.truth = opt.truth;
  o.quiet = opt.out.quiet;
  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite);
  const auto rows = ptv::pipeline::run_tradeoff(o);
  ptv::pipeline::write_tradeoff(rows, o, out);
  out.commit();
  std::printf("%-10s %-10s %9s %9s %8s %8s %9s %8s %7s\n", "appearance", "setting", "cpu_ms", "wall_ms", "frames/s",
              "recall", "precision", "rmse_px", "x_bal");
  for (const auto& r : rows)
    if (r.stage == "detection")
      std::printf("%-10s %-10s %9.2f %9.2f %8.2f %8.4f %9.4f %8.4f %7.2f\n", r.appearance.c_str(), r.setting.c_str(),
                  r.cpu_ms_per_frame, r.wall_ms_per_frame, r.frames_per_s, r.recall, r.precision, r.rmse_px,
                  r.cpu_time_vs_balanced);
  std::printf("\nlinking (balanced's detections)          cpu_ms link_recall switches pareto\n");
  for (const auto& r : rows)
    if (r.stage == "linking")
      std::printf("%-10s %-30s %9.3f %11.4f %8zu %6s\n", r.appearance.c_str(), r.setting.c_str(), r.cpu_ms_per_frame,
                  r.link_recall, r.identity_switches, r.pareto ? "yes" : "no");
  std::printf("wrote %s/tradeoff.csv, tradeoff.json, tradeoff.png\n", opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"tradeoff", "What accuracy costs in time: each detection mode on rendered footage with known truth",
                         [](CLI::App& sub) {
  ptv::cli::add_output_flags(sub, opt.out);
  sub.add_flag("--quick", opt.quick, "320x320 px, 4 frames (seconds); default 832x880 px, 10 frames");
  sub.add_option("--frames", opt.frames, "frames rendered per appearance (default 10, --quick 4)");
  sub.add_option("--seed", opt.seed, "seed of the rendered scene and noise (default 1)");
  sub.add_option("--footage", opt.footage, "measure on this footage instead (any input of ptv track); needs --truth");
  sub.add_option("--truth", opt.truth, "true positions of --footage: a tracks CSV (frame, particle, x, y px)");
  sub.callback(run);
}}};
}  // namespace
