// ptv simulate: run the embedded DEM of a scene and write its outputs through
// the same code path as footage (H5MD trajectories, region-A statistics).
//
//   ptv simulate sample_data/scenes/silo_W25_none.toml -o runs/none
//   ptv simulate scene.toml -o runs/x --seed 7 --max-time-s 20
//   ptv simulate scene.toml -o runs/x --resume      # continue an interrupted run
//   ptv simulate scene.toml -o runs/x --threads 2   # force loop on 2 threads
//
// A run keeps its state in OUTDIR.partial/ (frames.bin, checkpoint.bin) until
// it ends; then OUTDIR appears whole (trajectories.h5, loadcell.csv,
// exit_counts.csv, summary.json, run.json) and OUTDIR.partial is removed.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "cli.hpp"
#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/dem/collision.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/io/h5md.hpp"

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string scene;
  ptv::cli::OutputFlags out;
  std::optional<std::uint64_t> seed;
  int threads = 1;
  std::optional<double> max_time_s;
  bool resume = false;
} opt;

ptv::RunInfo run_info(const ptv::dem::Scene& s, int threads) {
  ptv::RunInfo info;
  info.source_kind = "dem";
  info.source = s.source;
  info.obstacle_shape = ptv::dem::to_string(s.obstacle);
  info.exit_width_mm = s.exit_spheres * s.diameter_mm;
  if (s.obstacle != ptv::dem::ObstacleShape::none) info.obstacle_height_mm = s.obstacle_height_mm;
  info.seed = s.seed;
  info.extra = {{"law", s.contact.law == ptv::dem::Law::hertz ? "hertz" : "hooke"},
                {"kn", s.contact.kn},
                {"kt", s.contact.kt},
                {"gn", s.contact.gn},
                {"gt", s.contact.gt},
                {"friction", s.contact.friction},
                {"mu", s.contact.mu_grain},
                {"mu_wall", s.contact.mu_wall},
                {"mu_fixed", s.contact.mu_fixed},
                {"kn_reference", s.kn_reference},
                {"gn_reference", s.gn_reference},
                {"dt", s.dt},
                {"t_c", s.t_c},
                {"reference_speed", s.reference_speed},
                {"n_grains", s.n_grains},
                {"diameter_mm", s.diameter_mm},
                {"threads", threads},
                {"unclog", s.unclog}};
  return info;
}

std::string csv_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void simulate() {
  using namespace ptv;
  dem::Scene scene = dem::load_scene(opt.scene);
  if (opt.seed) scene.seed = *opt.seed;
  if (opt.max_time_s) scene.max_time_s = require_positive(*opt.max_time_s, "--max-time-s");
  if (opt.threads < 1) throw ConfigError(describe("--threads", "must be >= 1 (" + std::to_string(opt.threads) + ")"));
  const fs::path outdir = output_folder_path(opt.out.outdir);  // "-o run/" names run, not run/.partial
  const fs::path work = outdir.string() + ".partial";

  std::printf("ptv simulate %s (seed %llu)\n%s", opt.scene.c_str(), static_cast<unsigned long long>(scene.seed),
              dem::describe_effects(scene).c_str());
  if (opt.threads > 1)
    std::printf("threads: %d for the force loop (deterministic for this count; another count differs by "
                "round-off)\n",
                opt.threads);
  std::printf("state of the run: %s (removed when the run ends)\n", work.string().c_str());
  std::fflush(stdout);

  OutputDir out(outdir, opt.out.overwrite, {opt.scene});  // refuses an existing OUTDIR before any work
  dem::RunControl control;
  control.work_dir = work;
  control.progress = !opt.out.quiet;
  control.threads = opt.threads;
  std::unique_ptr<dem::SiloRun> run;
  if (opt.resume) {
    if (!fs::exists(work / "checkpoint.bin"))
      throw InputError(describe((work / "checkpoint.bin").string(), "no checkpoint to resume (--resume)"));
    run = dem::SiloRun::resume(scene, control);
    std::printf("resuming at step %lld (t = %.4g sqrt(d/g))\n", static_cast<long long>(run->world().step),
                run->world().time);
  } else {
    if (fs::exists(work)) {
      if (!opt.out.overwrite)
        throw ConfigError(describe(work.string(), "an interrupted run is there: --resume to continue it, "
                                                  "--overwrite to start again"));
      fs::remove_all(work);
    }
    run = std::make_unique<dem::SiloRun>(scene, control);
  }
  run->run();
  const dem::RunResult& r = run->result();
  const RunInfo info = run_info(scene, opt.threads);

  // Flow windows -> flow rate from the exit counts.
  double window_time = 0;
  std::int64_t window_exits = 0;
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : r.windows) {
    window_time += w.t1_s - w.t0_s;
    window_exits += w.exits;
    windows.push_back({{"t0_s", w.t0_s}, {"t1_s", w.t1_s}, {"exits", w.exits}});
  }
  auto in_window = [&](double t) {
    for (const auto& w : r.windows)
      if (t >= w.t0_s && t <= w.t1_s) return true;
    return false;
  };

  // trajectories.h5 from the frame log; a crop around region A for the statistics.
  analysis::StatsParams sp = analysis::stats_params(Config(), info);
  sp.disk_diameter_mm = scene.diameter_mm;
  const Rect crop{sp.region_mm.x0 - 3 * scene.diameter_mm, sp.region_mm.x1 + 3 * scene.diameter_mm,
                  sp.region_mm.y0 - 3 * scene.diameter_mm, sp.region_mm.y1 + 3 * scene.diameter_mm};
  Trajectories stats_t;
  stats_t.frame_interval_s = r.frame_interval_s;
  stats_t.info = info;
  double inst_mean = 0, inst_m2 = 0;  // Welford over instantaneous Vx in region A (labelled)
  std::int64_t inst_n = 0;
  {
    io::H5mdOptions ho;
    ho.creator = "libptv dem (ptv simulate)";
    ho.frame_interval_s = r.frame_interval_s;
    ho.with_instantaneous_velocity = scene.instantaneous_velocity;
    ho.box_mm = {scene.box_width * scene.diameter_mm, scene.box_height * scene.diameter_mm};
    io::H5mdWriter h5(out.file("trajectories.h5"), ho);
    nlohmann::json params;
    params["run"] = to_json(info);
    params["scene"] = scene.as_json;
    params["dem"] = {{"frame_steps", r.frame_steps}, {"frame_interval_s", r.frame_interval_s},
                     {"effective_fps", 1.0 / r.frame_interval_s}, {"t_unit_s", scene.t_unit_s()},
                     {"v_unit_mm_s", scene.v_unit_mm_s()},
                     {"velocity_instantaneous", "DEM velocities at the sample instant, NOT camera-comparable"}};
    // A nominal camera (paper's 0.26 mm/px, 832 x 880 px) at the DEM's exact sampling rate,
    // so `ptv render` and `ptv stats` use the right frame rate and bead size.
    calib::Calibration cam;
    cam.fps = 1.0 / r.frame_interval_s;
    cam.diameter_mm = scene.diameter_mm;
    params["calibration"] = calib::to_json(cam, 832, 880);
    h5.set_parameters(params);
    dem::FrameLogReader log(run->frame_log_path());
    dem::PhysicalFrame f;
    while (log.next(f)) {
      h5.append_frame(f.frame, f.time_s, f.points, nullptr, scene.instantaneous_velocity ? &f.vx_mm_s : nullptr,
                      scene.instantaneous_velocity ? &f.vy_mm_s : nullptr);
      if (!in_window(f.time_s)) continue;
      for (std::size_t k = 0; k < f.points.size(); ++k) {
        const auto& p = f.points[k];
        if (crop.contains(p.x_mm, p.y_mm)) stats_t.points.push_back(p);
        if (sp.region_mm.contains(p.x_mm, p.y_mm)) {
          ++inst_n;
          const double d = f.vx_mm_s[k] - inst_mean;
          inst_mean += d / static_cast<double>(inst_n);
          inst_m2 += d * (f.vx_mm_s[k] - inst_mean);
        }
      }
    }
    h5.write_observable("exit_counts/time", r.exit_times_s, {r.exit_times_s.size()}, "s");
    std::vector<double> lc_t, lc_m;
    for (const auto& s : r.loadcell) { lc_t.push_back(s[0]); lc_m.push_back(s[1]); }
    h5.write_observable("loadcell/time", lc_t, {lc_t.size()}, "s");
    h5.write_observable("loadcell/mass", lc_m, {lc_m.size()}, "g");
    h5.close();
  }

  std::ostringstream lc;
  lc << "time_s,mass_g\n";
  for (const auto& s : r.loadcell) lc << csv_number(s[0]) << ',' << csv_number(s[1]) << '\n';
  write_text_atomic(out.file("loadcell.csv"), lc.str());
  std::ostringstream ec;
  ec << "time_s,grain_id,exited\n";
  for (std::size_t k = 0; k < r.exit_times_s.size(); ++k)
    ec << csv_number(r.exit_times_s[k]) << ',' << r.exit_ids[k] << ',' << (k + 1) << '\n';
  write_text_atomic(out.file("exit_counts.csv"), ec.str());

  nlohmann::json summary;
  std::optional<analysis::RegionStats> stats;
  if (!stats_t.points.empty()) stats = analysis::region_stats(stats_t, sp);
  const double q = window_time > 0 ? static_cast<double>(window_exits) / window_time : 0;
  summary["q_grains_s"] = window_time > 0 ? nlohmann::json(q) : nlohmann::json(nullptr);
  summary["q_g_s"] = window_time > 0 ? nlohmann::json(q * scene.grain_mass_g()) : nlohmann::json(nullptr);
  summary["phi"] = stats ? json_or_null(stats->phi) : nullptr;
  summary["phi_stderr"] = stats ? json_or_null(stats->phi_stderr) : nullptr;
  summary["tgx_mm2_s2"] = stats ? json_or_null(stats->tgx_mm2_s2) : nullptr;
  summary["tgx_stderr_mm2_s2"] = stats ? json_or_null(stats->tgx_stderr_mm2_s2) : nullptr;
  summary["tgx_method"] = "region A, velocities by the analysis module from positions sampled at " +
                          csv_number(1.0 / r.frame_interval_s) + " fps, flow windows only";
  summary["tgx_instantaneous_mm2_s2"] =
      inst_n > 1 ? nlohmann::json(inst_m2 / static_cast<double>(inst_n - 1)) : nlohmann::json(nullptr);
  summary["tgx_instantaneous_note"] = "from the DEM's instantaneous velocities: NOT comparable with footage";
  summary["region_mm"] = {sp.region_mm.x0, sp.region_mm.x1, sp.region_mm.y0, sp.region_mm.y1};
  summary["stats_samples"] = stats ? stats->n_samples : 0;
  summary["stats_frames"] = stats ? stats->n_frames : 0;
  summary["stats_warnings"] = stats ? nlohmann::json(stats->warnings) : nlohmann::json::array();
  summary["flow_windows"] = windows;
  summary["flow_window_total_s"] = window_time;
  nlohmann::json clogs = nlohmann::json::array();
  std::map<std::string, int> types;
  for (const auto& c : r.clogs) {
    clogs.push_back({{"time_s", c.time_s}, {"last_exit_s", c.last_exit_s}, {"type", c.type},
                     {"grains_left", c.grains_left}, {"kicked", c.kicked}});
    ++types[c.type];
  }
  summary["n_clogs"] = r.clogs.size();
  summary["clogs"] = clogs;
  summary["clog_types"] = types;
  summary["n_exited"] = r.exit_times_s.size();
  summary["n_grains"] = scene.n_grains;
  summary["end_reason"] = r.end_reason;
  summary["law"] = info.extra["law"];
  summary["friction"] = scene.contact.friction;
  summary["kn"] = scene.contact.kn;
  summary["gn"] = scene.contact.gn;
  summary["kn_reference"] = scene.kn_reference;
  summary["gn_reference"] = scene.gn_reference;
  summary["dt"] = scene.dt;
  summary["dt_s"] = scene.dt * scene.t_unit_s();
  summary["t_c"] = scene.t_c;
  summary["t_c_over_dt"] = scene.t_c / scene.dt;
  summary["restitution"] = dem::two_body_collision(scene.contact.law, scene.contact.kn, scene.contact.gn, 0.5, 0.25,
                                                   scene.reference_speed).e;
  summary["softening_note"] = "statistics of a run at kn = " + csv_number(scene.contact.kn) +
                              " (paper: " + csv_number(scene.kn_reference) + "); Tgx falls with stiffer kn";
  summary["frame_interval_s"] = r.frame_interval_s;
  summary["effective_fps"] = 1.0 / r.frame_interval_s;
  summary["frames"] = r.frames;
  summary["settled"] = r.settled;
  summary["fill_time_s"] = r.fill_time * scene.t_unit_s();
  summary["steps"] = r.steps;
  summary["grain_steps"] = r.grain_steps;
  summary["wall_s"] = r.wall_s;
  summary["grain_steps_per_s"] = r.wall_s > 0 ? r.grain_steps / r.wall_s : 0.0;
  summary["threads"] = opt.threads;
  summary["seed"] = scene.seed;
  summary["run"] = to_json(info);
  write_text_atomic(out.file("summary.json"), summary.dump(2) + "\n");
  nlohmann::json runj{{"run", to_json(info)}, {"scene", scene.as_json}};
  write_text_atomic(out.file("run.json"), runj.dump(2) + "\n");
  out.commit();
  fs::remove_all(work);

  auto num = [](const nlohmann::json& v) { return v.is_null() ? std::string("undefined") : csv_number(v.get<double>()).substr(0, 8); };
  std::printf("%s after %.3g s of discharge: %zu of %d grains out, %zu clogs\n", r.end_reason.c_str(),
              r.exit_times_s.empty() ? 0.0 : r.exit_times_s.back(), r.exit_times_s.size(), scene.n_grains,
              r.clogs.size());
  std::printf("q = %s grains/s over %.3g s of flow windows; phi = %s, Tgx = %s mm^2/s^2 (region A, %.4g fps "
              "positions); %.3g grain-steps/s, %.1f s wall\nwrote %s\n",
              num(summary["q_grains_s"]).c_str(), window_time, num(summary["phi"]).c_str(),
              num(summary["tgx_mm2_s2"]).c_str(), 1.0 / r.frame_interval_s, summary["grain_steps_per_s"].get<double>(),
              r.wall_s, outdir.string().c_str());
}

ptv::cli::Registrar reg{{"simulate", "Run the embedded DEM of a scene (pour, settle, discharge, clogs)",
                         [](CLI::App& sub) {
  sub.add_option("SCENE", opt.scene, "scene file (TOML, lengths in d; see docs/dem.md)")->required()->check(CLI::ExistingFile);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.add_option("--seed", opt.seed, "random seed (overrides the scene's)");
  sub.add_option("--threads", opt.threads, "threads of the force loop (results deterministic for a given count)")->default_val(1);
  sub.add_option("--max-time-s", opt.max_time_s, "longest discharge, s of physical time (overrides the scene's)");
  sub.add_flag("--resume", opt.resume, "continue the interrupted run kept in OUTDIR.partial");
  sub.callback(simulate);
}}};

}  // namespace
