// ptv tradeoff: what accuracy costs in time. Renders footage with known truth
// (back-lit and front-lit), runs each detection mode's detect+link on it, the
// linker alone, the velocity estimators against a DEM discharge's own
// velocities, and the DEM at several stiffnesses and time steps; writes
// accuracy against time per stage.
//   ptv tradeoff -o OUT [--quick] [--stages detection,linking,velocity,dem] [--frames N] [--seed N]
//                [--footage DIR --truth CSV]
#include <algorithm>
#include <cstdio>
#include <optional>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/tradeoff/tradeoff.hpp"

namespace {
struct Options {
  ptv::cli::OutputFlags out;
  bool quick = false;
  std::optional<int> frames;
  std::uint64_t seed = 1;
  std::string footage, truth;
  std::optional<std::string> stages;
} opt;

void run() {
  if (opt.out.outdir.empty()) throw ptv::ConfigError("ptv tradeoff: -o OUT is required");
  auto o = opt.quick ? ptv::tradeoff::TradeoffOptions::quick() : ptv::tradeoff::TradeoffOptions{};
  if (opt.frames) {
    if (*opt.frames < 2) throw ptv::ConfigError(ptv::describe("--frames", "must be >= 2, got " + std::to_string(*opt.frames)));
    o.n_frames = *opt.frames;
  }
  o.seed = opt.seed;
  o.footage = opt.footage;
  o.truth = opt.truth;
  o.quiet = opt.out.quiet;
  if (opt.stages)
    o.stages = ptv::tradeoff::parse_stages(*opt.stages);
  else if (!opt.footage.empty())
    o.stages = {"detection", "linking"};  // the stages that measure the given footage
  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite);
  const auto rows = ptv::tradeoff::run_tradeoff(o);
  ptv::tradeoff::write_tradeoff(rows, o, out);
  out.commit();
  const auto has = [&](const char* stage) {
    return std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return r.stage == stage; });
  };
  if (has("detection")) {
    std::printf("%-10s %-10s %9s %9s %8s %8s %9s %8s %7s\n", "appearance", "setting", "cpu_ms", "wall_ms", "frames/s",
                "recall", "precision", "rmse_px", "x_bal");
    for (const auto& r : rows)
      if (r.stage == "detection")
        std::printf("%-10s %-10s %9.2f %9.2f %8.2f %8.4f %9.4f %8.4f %7.2f\n", r.appearance.c_str(), r.setting.c_str(),
                    r.cpu_ms_per_frame, r.wall_ms_per_frame, r.frames_per_s, r.recall, r.precision, r.rmse_px,
                    r.cpu_time_vs_balanced);
  }
  if (has("linking")) {
    std::printf("\nlinking (balanced's detections)          cpu_ms link_recall switches pareto\n");
    for (const auto& r : rows)
      if (r.stage == "linking")
        std::printf("%-10s %-30s %9.3f %11.4f %8zu %6s\n", r.appearance.c_str(), r.setting.c_str(), r.cpu_ms_per_frame,
                    r.link_recall, r.identity_switches.value_or(0), r.pareto ? "yes" : "no");
  }
  if (has("velocity")) {
    std::printf("\nvelocity (DEM discharge; truth: its instantaneous velocities)\n%-26s %-16s %9s %13s %10s %10s %9s "
                "%6s\n",
                "appearance", "setting", "cpu_ms", "rmse_mm_s", "tgx", "tgx_inst", "tgx_bias", "pareto");
    for (const auto& r : rows)
      if (r.stage == "velocity")
        std::printf("%-26s %-16s %9.4f %13.2f %10.1f %10.1f %+9.4f %6s\n", r.appearance.c_str(), r.setting.c_str(),
                    r.cpu_ms_per_frame, r.velocity_rmse_mm_s, r.tgx_mm2_s2, r.tgx_instantaneous_mm2_s2, r.tgx_bias,
                    r.pareto ? "yes" : "no");
  }
  if (has("dem")) {
    std::printf("\ndem (deviation = max |relative difference| of Q, phi, Tgx to the reference)\n%-12s %-50s %8s %8s %8s "
                "%8s %9s %9s %6s\n",
                "group", "setting", "cpu/sim", "q_g/s", "phi", "tgx", "q_diff", "deviation", "pareto");
    for (const auto& r : rows)
      if (r.stage == "dem")
        std::printf("%-12s %-50s %8.2f %8.2f %8.4f %8.0f %+9.4f %9.4f %6s\n", r.appearance.c_str(), r.setting.c_str(),
                    r.cpu_s_per_sim_s, r.q_grains_s, r.phi, r.tgx_mm2_s2, r.q_rel_diff, r.deviation,
                    r.pareto ? "yes" : "no");
  }
  std::printf("wrote %s/tradeoff.csv, tradeoff.json%s%s%s\n", opt.out.outdir.c_str(), has("detection") ? ", tradeoff.png" : "",
              has("velocity") ? ", tradeoff_velocity.png" : "", has("dem") ? ", tradeoff_dem.png" : "");
}

ptv::cli::Registrar reg{{"tradeoff", "What accuracy costs in time: detection modes and linking on rendered footage with "
                         "known truth, velocity estimators and DEM stiffness / time step against a DEM reference",
                         [](CLI::App& sub) {
  ptv::cli::add_output_flags(sub, opt.out);
  sub.add_flag("--quick", opt.quick,
               "320x320 px, 4 frames, a 150-grain silo (about a minute); default 832x880 px, 10 frames, a 1000-grain "
               "silo and kn up to 2e8 (tens of minutes)");
  sub.add_option("--stages", opt.stages,
                 "comma-separated stages to measure: detection, linking, velocity, dem (default all; with --footage "
                 "detection,linking)");
  sub.add_option("--frames", opt.frames, "frames rendered per appearance (default 10, --quick 4)");
  sub.add_option("--seed", opt.seed, "seed of the rendered scene and noise (default 1)");
  sub.add_option("--footage", opt.footage, "measure on this footage instead (any input of ptv track); needs --truth");
  sub.add_option("--truth", opt.truth, "true positions of --footage: a tracks CSV (frame, particle, x, y px)");
  sub.callback(run);
}}};
}  // namespace
