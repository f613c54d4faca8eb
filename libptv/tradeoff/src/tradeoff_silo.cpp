// The silo run the velocity and dem stages of `ptv tradeoff` share: a scene
// built from TradeoffSilo, run on one thread in a temporary work folder, and
// summarised by the same code as `ptv simulate` (dem::summarise).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "ptv/core/config.hpp"
#include "ptv/core/format.hpp"
#include "ptv/dem/recorder.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/dem_summary/summary.hpp"
#include "tradeoff_stages.hpp"

namespace ptv::tradeoff::detail {

namespace {

// The scene file of the silo (keys as in sample_data/scenes; docs/dem.md).
// No contact.gn: the softening rule keeps the restitution of the paper's
// kn = 2e8, gn = 1850 at every kn; no time.dt: dt = t_c / steps_per_collision.
// Unclog kicks on (as demo_small.toml): a rare clog then costs a kick and
// 0.1 s of the flow window instead of the whole row; the row counts them.
std::string scene_text(const TradeoffSilo& s, double kn, double steps_per_collision, double fps, double discharge_s,
                       std::uint64_t seed) {
  std::ostringstream o;
  o << "seed = " << seed << "\n[box]\nwidth = " << format_exact(s.box_width_d)
    << "\nheight = " << format_exact(s.box_height_d) << "\n[grains]\ncount = " << s.grains
    << "\n[exit]\nspheres_removed = " << s.exit_spheres << "\n[contact]\nlaw = \"hertz\"\nkn = " << format_exact(kn)
    << "\n[time]\nsteps_per_collision = " << format_exact(steps_per_collision)
    << "\n[fill]\nmin_time = 5.0\nmax_time = 40.0\nsettle_ke_per_grain = 1e-3"
    << "\n[discharge]\nmax_time_s = " << format_exact(discharge_s)
    << "\nskip_initial_s = " << format_exact(s.skip_initial_s) << "\n[unclog]\nenabled = true\nmax_kicks = 20"
    << "\n[output]\nfps = " << format_exact(fps)
    << "\ncheckpoint_every_steps = 0\n";
  return o.str();
}

std::filesystem::path work_folder() {
  static std::atomic<int> counter{0};
  return std::filesystem::temp_directory_path() /
         ("ptv_tradeoff_dem_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
}

double number_or_nan(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : TradeoffRow::kNaN;
}

}  // namespace

SiloRunResult run_silo(const TradeoffSilo& silo, double kn, double steps_per_collision, double fps,
                       double discharge_s, std::uint64_t seed, bool keep_frames) {
  const std::string name = "tradeoff silo (kn " + format_sig(kn, 3) + ", tc/dt " + format_sig(steps_per_collision, 3) + ")";
  dem::Scene scene = dem::scene_from_config(
      Config::parse(scene_text(silo, kn, steps_per_collision, fps, discharge_s, seed), name));
  dem::RunControl control;
  control.work_dir = work_folder();
  control.progress = false;
  control.threads = 1;  // CPU seconds of one thread: the cost, not the machine's free cores
  std::filesystem::remove_all(control.work_dir);
  struct Cleanup {
    std::filesystem::path p;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
    }
  } cleanup{control.work_dir};

  SiloRunResult r;
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  dem::SiloRun run(scene, control);
  run.run();
  r.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const dem::RunResult& res = run.result();
  r.kn = scene.contact.kn;
  r.dt_s = scene.dt_sqrt_d_g * scene.t_unit_s();
  r.t_c_over_dt = scene.t_c_sqrt_d_g / scene.dt_sqrt_d_g;
  r.simulated_s = run.world().time * scene.t_unit_s();  // the world's clock starts with the fill
  r.grain_steps = res.grain_steps;
  r.frames = res.frames;
  r.frame_interval_s = res.frame_interval_s;

  const nlohmann::json s = dem::summarise(run);
  r.q_grains_s = number_or_nan(s, "q_grains_s");
  const auto q = dem::flow_rate(res, scene.grain_mass_g());
  if (q.window_total_s > 0 && q.window_exits > 0)
    r.q_stderr_grains_s = std::sqrt(static_cast<double>(q.window_exits)) / q.window_total_s;
  r.phi = number_or_nan(s, "phi");
  r.phi_stderr = number_or_nan(s, "phi_stderr");
  r.tgx_mm2_s2 = number_or_nan(s, "tgx_mm2_s2");
  r.tgx_stderr_mm2_s2 = number_or_nan(s, "tgx_stderr_mm2_s2");
  r.clogs = static_cast<int>(res.clogs.size());

  if (keep_frames) {
    // The frames inside the flow windows (start-up left out), every grain recorded.
    dem::RecordedSelection in_windows;
    in_windows.flow_windows_only = true;
    r.frames_in_window = dem::recorded_trajectories(run, in_windows);
    r.frames_in_window.info = dem::run_info(scene, control.threads);
  }
  return r;
}

}  // namespace ptv::tradeoff::detail
