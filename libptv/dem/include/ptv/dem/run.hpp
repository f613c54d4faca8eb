#pragma once
// One silo run with the paper's protocol: pour and settle with the exit
// closed, open, discharge without refill; stop at the first clog unless the
// scene asks for unclog kicks; checkpoints for resume.
//
// Everything a run keeps lives in a work folder (e.g. OUTDIR.partial): the
// frame log (frames.bin) and checkpoint.bin. The app turns them into the
// final outputs (trajectories.h5, loadcell.csv, summary.json).
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "ptv/core/geometry.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/dem/integrator.hpp"
#include "ptv/dem/recorder.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/dem/silo.hpp"

namespace ptv::dem {

struct ClogEvent {
  double time_s = 0;            ///< detection time after opening, s
  double last_exit_s = 0;       ///< last grain out before it, s
  std::string type;             ///< "exit_arch", "obstacle_floor", "no_initial_flow"
  std::int64_t grains_left = 0;
  bool kicked = false;          ///< an unclog kick followed
};

struct FlowWindow {
  double t0_s = 0, t1_s = 0;    ///< s after opening
  std::int64_t exits = 0;       ///< grains out inside [t0, t1]
};

struct RunResult {
  std::vector<double> exit_times_s;      ///< per grain out, s after opening
  std::vector<std::int64_t> exit_ids;
  std::vector<std::array<double, 2>> loadcell;  ///< (time_s, mass_g) at 100 samples/s
  std::vector<ClogEvent> clogs;
  std::vector<FlowWindow> windows;
  bool settled = false;                  ///< fill reached settle_ke_per_grain
  double fill_time = 0;                  ///< sqrt(d/g)
  double settle_ke_per_grain = 0;        ///< at opening, m g d
  std::int64_t frame_steps = 0;          ///< steps between frames = round(T_frame / dt)
  double frame_interval_s = 0;           ///< actual, s
  std::int64_t frames = 0;
  std::int64_t steps = 0;
  double grain_steps = 0;                ///< sum over steps of grains simulated
  double wall_s = 0;                     ///< wall time spent stepping (all sessions)
  std::string end_reason;
  /// Whether t (s after opening) lies in one of the flow windows (closed).
  bool in_flow_window(double t_s) const;
};

struct RunControl {
  std::filesystem::path work_dir;        ///< holds frames.bin and checkpoint.bin
  bool progress = true;                  ///< stderr progress lines
  /// Stop (after writing a checkpoint) once this many steps are done; < 0: never.
  /// Simulates an interruption in tests.
  std::int64_t stop_after_steps = -1;
  /// Threads of the force loop (IntegratorOptions::threads): deterministic
  /// for a given count, round-off differences between counts.
  int threads = 1;
};

/// The integrator settings a scene asks for (dt, Verlet skin, instability
/// bounds, collision time for remedy messages), on `threads` threads.
IntegratorOptions integrator_options(const Scene& scene, int threads = 1);

class SiloRun {
 public:
  /// A fresh run: builds the silo and its grains from the scene and seed.
  SiloRun(const Scene& scene, const RunControl& control);
  /// Continues from control.work_dir/checkpoint.bin (the scene must be the same).
  static std::unique_ptr<SiloRun> resume(const Scene& scene, const RunControl& control);
  ~SiloRun();

  /// Runs to the end (true) or until stop_after_steps (false, checkpoint written).
  bool run();
  void save_checkpoint() const;

  const RunResult& result() const { return result_; }
  const World& world() const { return world_; }
  const Scene& scene() const { return scene_; }
  const RunControl& control() const { return control_; }
  const SiloGeometry& geometry() const { return geometry_; }
  const Integrator& integrator() const { return *integ_; }
  std::filesystem::path frame_log_path() const { return control_.work_dir / "frames.bin"; }
  std::filesystem::path checkpoint_path() const { return control_.work_dir / "checkpoint.bin"; }

  /// Clog type of the current state (heuristic, docs/dem.md).
  std::string classify_clog() const;

 private:
  struct ResumeTag {};
  SiloRun(const Scene& scene, const RunControl& control, ResumeTag);
  enum class Phase : std::uint8_t { fill = 0, discharge = 1, done = 2 };
  void make_integrator_();
  void load_checkpoint();
  void kick();
  void fill_phase();
  void open_exit();
  void record_frame();
  void remove_exited();
  void close_window(double t1_s);
  bool maybe_stop();
  double now_s() const;

  Scene scene_;
  RunControl control_;
  SiloGeometry geometry_;
  World world_;
  std::unique_ptr<Integrator> integ_;
  std::mt19937_64 rng_;
  Recorder recorder_;
  std::unique_ptr<FrameLogWriter> log_;
  RunResult result_;
  Phase phase_ = Phase::fill;
  double t_open_ = 0;                  ///< sqrt(d/g)
  double last_exit_s_ = 0;
  double window_start_s_ = 0;
  bool window_open_ = false;
  std::int64_t kicks_ = 0;
  std::int64_t last_checkpoint_step_ = 0;
  std::int64_t session_start_step_ = 0;
};

/// Which recorded frames and grains become trajectories.
struct RecordedSelection {
  bool flow_windows_only = false;  ///< only frames inside the run's flow windows
  std::optional<Rect> crop_mm;     ///< only grains inside (physical frame, mm); absent: all
};

/// The run's frame log as physical trajectories: positions and the DEM's
/// instantaneous velocities (parallel columns), frame_interval_s set, `info`
/// left to the caller. The one frame log -> Trajectories conversion; `ptv
/// simulate` streams the log into trajectories.h5 frame by frame instead
/// (a long run's log need not fit in memory).
Trajectories recorded_trajectories(const SiloRun& run, const RecordedSelection& selection = {});

}  // namespace ptv::dem
