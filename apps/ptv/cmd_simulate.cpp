// ptv simulate: run the embedded DEM of a scene and write its outputs through
// the same code path as footage (H5MD trajectories, region-A statistics).
//
//   ptv simulate sample_data/scenes/silo_W25_none.toml -o runs/none
//   ptv simulate scene.toml -o runs/x --seed 7 --max-time-s 20
//   ptv simulate scene.toml -o runs/x --set obstacle.shape=circle --set obstacle.height_mm=30
//   ptv simulate scene.toml -o runs/x --resume      # continue an interrupted run
//   ptv simulate scene.toml -o runs/x --threads 2   # force loop on 2 threads
//
// A run keeps its state in OUTDIR.partial/ (frames.bin, checkpoint.bin) until
// it ends; then OUTDIR appears whole (trajectories.h5, loadcell.csv,
// exit_counts.csv, summary.json, run.json) and OUTDIR.partial is removed.
// The work is in libptv (ptv::dem::SiloRun, ptv::dem::summarise); this file
// wires flags to it and writes files.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/thread_pool.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/dem_summary/summary.hpp"
#include "ptv/io/h5md.hpp"

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string scene;
  std::vector<std::string> sets;
  ptv::cli::OutputFlags out;
  std::optional<std::uint64_t> seed;
  int threads = 1;
  std::optional<double> max_time_s;
  bool resume = false;
} opt;

void write_trajectories(const ptv::dem::SiloRun& run, const ptv::RunInfo& info, const fs::path& file) {
  using namespace ptv;
  const dem::Scene& scene = run.scene();
  const dem::RunResult& r = run.result();
  io::H5mdOptions ho;
  ho.creator = "libptv dem (ptv simulate)";
  ho.frame_interval_s = r.frame_interval_s;
  ho.with_instantaneous_velocity = scene.instantaneous_velocity;
  ho.box_mm = {scene.box_width_d * scene.diameter_mm, scene.box_height_d * scene.diameter_mm};
  io::H5mdWriter h5(file, ho);
  h5.set_parameters(dem::trajectories_parameters(run, info));
  // Streamed frame by frame: a long run's log need not fit in memory.
  dem::FrameLogReader log(run.frame_log_path());
  dem::PhysicalFrame f;
  while (log.next(f))
    h5.append_frame(f.frame, f.time_s, f.points, nullptr, scene.instantaneous_velocity ? &f.vx_mm_s : nullptr,
                    scene.instantaneous_velocity ? &f.vy_mm_s : nullptr);
  // H5MD time-dependent observables (docs/io.md): grains out so far at each
  // exit time, the id of each grain out, the load-cell mass.
  std::vector<std::int64_t> exited(r.exit_times_s.size());
  for (std::size_t k = 0; k < exited.size(); ++k) exited[k] = static_cast<std::int64_t>(k + 1);
  h5.write_observable_series("exited", r.exit_times_s, exited, "");
  h5.write_observable_series("exit_grain_id", r.exit_times_s, r.exit_ids, "");
  std::vector<double> lc_t, lc_m;
  for (const auto& s : r.loadcell) { lc_t.push_back(s[0]); lc_m.push_back(s[1]); }
  h5.write_observable_series("loadcell_mass", lc_t, lc_m, "g");
  h5.close();
}

// The scene file with --set, --seed and --max-time-s applied.
ptv::dem::Scene scene_from_flags() {
  using namespace ptv;
  dem::Scene scene = dem::load_scene(opt.scene, opt.sets);
  if (opt.seed) scene.seed = *opt.seed;
  if (opt.max_time_s) {  // checked as the scene key is (the step count), and named as the flag
    auto sets = opt.sets;
    sets.push_back("discharge.max_time_s=" + format_exact(require_positive(*opt.max_time_s, "--max-time-s")));
    try {
      scene = dem::load_scene(opt.scene, sets);
    } catch (const ConfigError& e) {
      throw ConfigError(describe("--max-time-s " + format_exact(*opt.max_time_s), e.what()));
    }
    if (opt.seed) scene.seed = *opt.seed;
  }
  return scene;
}

void print_start(const ptv::dem::Scene& scene, const fs::path& work) {
  std::printf("ptv simulate %s (seed %llu)\n", opt.scene.c_str(), static_cast<unsigned long long>(scene.seed));
  for (const auto& s : opt.sets) std::printf("--set %s\n", s.c_str());
  std::printf("%s", ptv::dem::describe_effects(scene).c_str());
  if (opt.threads > 1)
    std::printf("threads: %d for the force loop (deterministic for this count; another count differs by "
                "round-off)\n",
                opt.threads);
  std::printf("state of the run: %s (removed when the run ends)\n", work.string().c_str());
  std::fflush(stdout);
}

// The run resumed from its checkpoint (--resume), or started afresh (an
// interrupted run's state replaced only with --overwrite).
std::unique_ptr<ptv::dem::SiloRun> start_or_resume(const ptv::dem::Scene& scene, const ptv::dem::RunControl& control) {
  using namespace ptv;
  const fs::path& work = control.work_dir;
  const fs::path checkpoint = work / "checkpoint.bin";
  if (opt.resume) {
    if (!fs::exists(checkpoint))
      throw InputError(describe(checkpoint.string(),
                                fs::exists(work) ? "no checkpoint to resume (the run was stopped before its first "
                                                   "checkpoint): start again with --overwrite"
                                                 : "no interrupted run to resume (--resume)"));
    auto run = dem::SiloRun::resume(scene, control);
    std::printf("resuming at step %lld (t = %.4g sqrt(d/g))\n", static_cast<long long>(run->world().step),
                run->world().time);
    return run;
  }
  if (fs::exists(work)) {
    if (!opt.out.overwrite)
      throw ConfigError(describe(
          work.string(), fs::exists(checkpoint)
                             ? "an interrupted run is there: --resume to continue it, --overwrite to start again"
                             : "an interrupted run is there, stopped before its first checkpoint "
                               "(output.checkpoint_every_steps): --overwrite to start again"));
    fs::remove_all(work);
  }
  return std::make_unique<dem::SiloRun>(scene, control);
}

void print_end(const ptv::dem::RunResult& r, const nlohmann::json& summary, const ptv::dem::Scene& scene,
               const fs::path& outdir) {
  auto num = [](const nlohmann::json& v) {
    if (v.is_null()) return std::string("undefined");
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v.get<double>());
    return std::string(buf).substr(0, 8);
  };
  std::printf("%s after %.3g s of discharge: %zu of %d grains out, %zu clogs\n", r.end_reason.c_str(),
              r.exit_times_s.empty() ? 0.0 : r.exit_times_s.back(), r.exit_times_s.size(), scene.n_grains,
              r.clogs.size());
  std::printf("q = %s grains/s over %.3g s of flow windows; phi = %s, Tgx = %s mm^2/s^2 (region A, %.4g fps "
              "positions); %.3g grain-steps/s, %.1f s wall\n",
              num(summary["q_grains_s"]).c_str(), summary["flow_window_total_s"].get<double>(),
              num(summary["phi"]).c_str(), num(summary["tgx_mm2_s2"]).c_str(), 1.0 / r.frame_interval_s,
              summary["grain_steps_per_s"].get<double>(), r.wall_s);
  std::printf("exit centre at pixel (%.1f, %.1f) of the nominal %d x %d px camera at %.3g mm/px\nwrote %s\n",
              summary["exit_px"][0].get<double>(), summary["exit_px"][1].get<double>(),
              summary["camera"]["width_px"].get<int>(), summary["camera"]["height_px"].get<int>(),
              summary["camera"]["mm_per_px"].get<double>(), outdir.string().c_str());
}

void simulate() {
  using namespace ptv;
  const dem::Scene scene = scene_from_flags();
  ptv::check_thread_count(opt.threads, "--threads");
  const fs::path outdir = output_folder_path(opt.out.outdir);  // "-o run/" names run, not run/.partial
  const fs::path work = outdir.string() + ".partial";
  print_start(scene, work);

  OutputDir out(outdir, opt.out.overwrite, {opt.scene});  // refuses an existing OUTDIR before any work
  dem::RunControl control;
  control.work_dir = work;
  control.progress = !opt.out.quiet;
  control.threads = opt.threads;
  const std::unique_ptr<dem::SiloRun> run = start_or_resume(scene, control);
  run->run();
  const dem::RunResult& r = run->result();
  const RunInfo info = dem::run_info(scene, opt.threads);
  const nlohmann::json summary = dem::summarise(*run);

  write_trajectories(*run, info, out.file("trajectories.h5"));
  write_text_atomic(out.file("loadcell.csv"), dem::loadcell_csv(r));
  write_text_atomic(out.file("exit_counts.csv"), dem::exit_counts_csv(r));
  write_text_atomic(out.file("summary.json"), ptv::json_text(summary, 2) + "\n");
  nlohmann::json runj{{"run", to_json(info)}, {"scene", scene.as_json}, {"set", scene.overrides}};
  write_text_atomic(out.file("run.json"), ptv::json_text(runj, 2) + "\n");
  out.commit();
  fs::remove_all(work);
  print_end(r, summary, scene, outdir);
}

ptv::cli::Registrar reg{{"simulate", "Run the embedded DEM of a scene (pour, settle, discharge, clogs)",
                         [](CLI::App& sub) {
  sub.add_option("SCENE", opt.scene, "scene file (TOML, lengths in d; see docs/dem.md)")->required()->check(ptv::cli::ExistingInputFile);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.add_option("--set", opt.sets,
                 "KEY=VALUE: override a scene key, checked as in the file (repeatable), e.g. "
                 "--set obstacle.shape=circle --set obstacle.height_mm=30 --set exit.width_mm=30")
      ->expected(1)
      ->take_all();
  sub.add_option("--seed", opt.seed, "random seed (overrides the scene's)");
  sub.add_option("--threads", opt.threads, "threads of the force loop, at most the cores (results deterministic for a given count)")->default_val(1);
  sub.add_option("--max-time-s", opt.max_time_s, "longest discharge, s of physical time (overrides the scene's)");
  sub.add_flag("--resume", opt.resume, "continue the interrupted run kept in OUTDIR.partial from its last checkpoint");
  sub.callback(simulate);
}}};

}  // namespace
