#include "ptv/dem/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/progress.hpp"
#include "serialize.hpp"

namespace ptv::dem {
namespace {
constexpr char kMagic[] = "PTVDEMCHECKPOINT2";  // 2: the effective scene is stored
constexpr double kLoadcellInterval_s = 0.01;  // 100 samples/s

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Load cell: the cumulative discharged mass (g) at 100 samples/s, sampled up to time t (s).
void sample_loadcell(RunResult& r, double t, double grain_mass_g) {
  while (static_cast<double>(r.loadcell.size()) * kLoadcellInterval_s <= t) {
    const double ts = static_cast<double>(r.loadcell.size()) * kLoadcellInterval_s;
    const auto out = std::upper_bound(r.exit_times_s.begin(), r.exit_times_s.end(), ts) - r.exit_times_s.begin();
    r.loadcell.push_back({ts, static_cast<double>(out) * grain_mass_g});
  }
}

// The discharge's progress line at time t (s).
std::string discharge_line(double t, const RunResult& r, std::int64_t n_left) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "t = %.2f s, %.3g grain-steps/s, %lld left, %zu clogs", t,
                r.wall_s > 0 ? r.grain_steps / r.wall_s : 0.0, static_cast<long long>(n_left), r.clogs.size());
  return buf;
}

// Whether any grain lies above the opening (|x - axis| < half the exit's width, d).
bool any_grain_above_exit(const World& world, const SiloGeometry& geometry) {
  for (std::size_t i = 0; i < world.grains.size(); ++i)
    if (std::fabs(world.grains.x[i] - geometry.x_axis) < geometry.exit_half_width) return true;
  return false;
}
}  // namespace

SiloRun::SiloRun(const Scene& scene, const RunControl& control)
    : scene_(scene), control_(control), geometry_(silo_geometry(scene)), rng_(scene.seed),
      recorder_(scene, geometry_) {
  world_ = build_silo(scene_, rng_);
  make_integrator_();  // before the work folder: a bad dt or a thread that cannot start leaves nothing behind
  std::filesystem::create_directories(control_.work_dir);
  log_ = std::make_unique<FrameLogWriter>(frame_log_path(), 0);
}

SiloRun::SiloRun(const Scene& scene, const RunControl& control, ResumeTag)
    : scene_(scene), control_(control), geometry_(silo_geometry(scene)), rng_(scene.seed),
      recorder_(scene, geometry_) {}

SiloRun::~SiloRun() = default;

std::unique_ptr<SiloRun> SiloRun::resume(const Scene& scene, const RunControl& control) {
  std::unique_ptr<SiloRun> r(new SiloRun(scene, control, ResumeTag{}));
  r->load_checkpoint();
  return r;
}

IntegratorOptions integrator_options(const Scene& scene, int threads) {
  IntegratorOptions o;
  o.dt = scene.dt_sqrt_d_g;
  o.skin = scene.skin_d;
  o.max_overlap = scene.max_overlap_d;
  o.max_speed = scene.max_speed_sqrt_g_d;
  o.t_c = scene.t_c_sqrt_d_g;
  o.threads = threads;
  return o;
}

void SiloRun::make_integrator_() {
  integ_ = make_integrator(world_, scene_.contact, integrator_options(scene_, control_.threads));
}

double SiloRun::now_s() const { return recorder_.time_s(world_.time, t_open_); }

bool SiloRun::run() {
  session_start_step_ = world_.step;
  if (phase_ == Phase::fill) fill_phase();
  if (phase_ == Phase::fill) return false;  // stopped during the fill
  const std::int64_t n0 = scene_.n_grains;
  Progress progress("dem discharge", n0, "grains", control_.progress, 2.0);
  while (phase_ == Phase::discharge) {
    const double w0 = wall_now();
    integ_->run(result_.frame_steps);
    result_.wall_s += wall_now() - w0;
    result_.steps += result_.frame_steps;
    result_.grain_steps += static_cast<double>(result_.frame_steps) * static_cast<double>(world_.grains.size());
    remove_exited();
    record_frame();
    const double t = now_s();
    sample_loadcell(result_, t, scene_.grain_mass_g());
    const auto n_left = static_cast<std::int64_t>(world_.grains.size());
    const double min_left = scene_.min_grains_fraction * static_cast<double>(n0);
    if (!window_open_ && t >= window_start_s_ && static_cast<double>(n_left) >= min_left) window_open_ = true;
    if (window_open_ && static_cast<double>(n_left) < min_left) close_window(t);
    progress.update(n0 - n_left, discharge_line(t, result_, n_left));
    if (n_left == 0) {
      result_.end_reason = "all grains discharged";
      phase_ = Phase::done;
    } else if (t >= scene_.max_time_s) {
      result_.end_reason = "discharge.max_time_s reached";
      phase_ = Phase::done;
    } else if (t - last_exit_s_ >= scene_.clog_no_outflow_s) {
      const double ke = integ_->kinetic_energy() / static_cast<double>(n_left);
      // No grain above the opening: the rest lies beside the exit, the silo is empty (not a clog).
      if (!any_grain_above_exit(world_, geometry_)) {
        result_.end_reason = "discharged (the remaining grains rest beside the exit)";
        phase_ = Phase::done;
      } else if (static_cast<double>(n_left) < min_left) {
        // The flow window has closed: grains left on the heaps and on the obstacle are not a clog.
        result_.end_reason = "discharged down to fewer than discharge.min_grains_fraction of the grains; flow stopped";
        phase_ = Phase::done;
      } else if (ke < scene_.clog_ke_per_grain_mgd || t - last_exit_s_ >= 4 * scene_.clog_no_outflow_s) {
        ClogEvent c;
        c.time_s = t;
        c.last_exit_s = last_exit_s_;
        c.type = result_.exit_times_s.empty() ? "no_initial_flow" : classify_clog();
        c.grains_left = n_left;
        close_window(last_exit_s_);
        if (scene_.unclog && kicks_ < scene_.max_kicks) {
          c.kicked = true;
          kick();
          last_exit_s_ = t;
          window_start_s_ = t + scene_.skip_initial_s;
        } else {
          result_.end_reason = scene_.unclog ? "clog after unclog.max_kicks kicks" : "clog (paper's protocol: run ends)";
          phase_ = Phase::done;
        }
        result_.clogs.push_back(c);
      }
    }
    if (phase_ == Phase::done) close_window(t);
    if (phase_ != Phase::done && maybe_stop()) return false;
  }
  log_->flush();
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s; %zu clogs; %.3g grain-steps/s", result_.end_reason.c_str(), result_.clogs.size(),
                result_.wall_s > 0 ? result_.grain_steps / result_.wall_s : 0.0);
  progress.finish(buf);
  return true;
}

void SiloRun::fill_phase() {
  const auto chunk = std::max<std::int64_t>(1, std::llround(0.5 / scene_.dt_sqrt_d_g));
  const auto n = static_cast<double>(world_.grains.size());
  Progress progress("dem fill", std::llround(scene_.fill_max_time_sqrt_d_g / 0.5), "chunks", control_.progress, 2.0);
  while (phase_ == Phase::fill) {
    const double w0 = wall_now();
    integ_->run(chunk);
    result_.wall_s += wall_now() - w0;
    result_.steps += chunk;
    result_.grain_steps += static_cast<double>(chunk) * n;
    const double ke = integ_->kinetic_energy() / n;
    char buf[160];
    std::snprintf(buf, sizeof buf, "t = %.1f sqrt(d/g), KE/grain = %.3g (settled below %.3g), %.3g grain-steps/s",
                  world_.time, ke, scene_.settle_ke_per_grain_mgd,
                  result_.wall_s > 0 ? result_.grain_steps / result_.wall_s : 0.0);
    progress.update(std::llround(world_.time / 0.5), buf);
    const bool settled = world_.time >= scene_.fill_min_time_sqrt_d_g && ke < scene_.settle_ke_per_grain_mgd;
    if (settled || world_.time >= scene_.fill_max_time_sqrt_d_g) {
      result_.settled = settled;
      result_.fill_time = world_.time;
      result_.settle_ke_per_grain = ke;
      open_exit();
      return;
    }
    if (maybe_stop()) return;
  }
}

void SiloRun::open_exit() {
  for (std::size_t k = 0; k < world_.fixed.size(); ++k)
    if (world_.fixed.kind[k] == FixedSpheres::plug) world_.fixed.active[k] = 0;
  integ_->invalidate();
  t_open_ = world_.time;
  last_exit_s_ = 0;
  window_start_s_ = scene_.skip_initial_s;
  const double frame_time = 1.0 / scene_.fps / scene_.t_unit_s();  // sqrt(d/g)
  result_.frame_steps = std::max<std::int64_t>(1, std::llround(frame_time / scene_.dt_sqrt_d_g));
  result_.frame_interval_s = static_cast<double>(result_.frame_steps) * scene_.dt_sqrt_d_g * scene_.t_unit_s();
  phase_ = Phase::discharge;
  record_frame();
}

void SiloRun::record_frame() {
  log_->append(recorder_.frame(world_, result_.frames, t_open_));
  ++result_.frames;
}

void SiloRun::remove_exited() {
  auto& g = world_.grains;
  std::vector<std::uint8_t> out(g.size(), 0);
  bool any = false;
  const double t = now_s();
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.y[i] < -scene_.removal_depth_d) {
      out[i] = 1;
      any = true;
      result_.exit_times_s.push_back(t);
      result_.exit_ids.push_back(g.id[i]);
      last_exit_s_ = t;
    }
  if (any) integ_->remove_grains(out);
}

void SiloRun::close_window(double t1_s) {
  if (!window_open_) return;
  window_open_ = false;
  if (!(t1_s > window_start_s_)) return;
  FlowWindow w;
  w.t0_s = window_start_s_;
  w.t1_s = t1_s;
  const auto& e = result_.exit_times_s;
  w.exits = std::upper_bound(e.begin(), e.end(), t1_s) - std::lower_bound(e.begin(), e.end(), w.t0_s);
  result_.windows.push_back(w);
}

void SiloRun::kick() {
  auto& g = world_.grains;
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double dx = g.x[i] - geometry_.x_axis, dy = g.y[i] - geometry_.y_floor_surface;
    if (dx * dx + dy * dy < scene_.kick_radius_d * scene_.kick_radius_d) {
      g.vy[i] = scene_.kick_speed_sqrt_g_d;
      g.vx[i] += u(rng_) * scene_.kick_speed_sqrt_g_d;
    }
  }
  ++kicks_;
}

std::string SiloRun::classify_clog() const {
  // Exit arch: a chain of touching grains from a grain resting on the floor
  // left of the exit to one resting on the floor right of it. With an
  // obstacle the chain must stay below the obstacle's lowest point (+ d/2), so
  // that it spans the exit itself and not the bed above the obstacle; if no
  // such chain exists the grains are held between obstacle and floor. Without
  // an obstacle and without a chain the type is "other".
  const auto& g = world_.grains;
  const auto& f = world_.fixed;
  const bool obstacle = scene_.obstacle != ObstacleShape::none;
  const double ytop = obstacle ? geometry_.obstacle_bottom + 0.5 : 1e300;
  const std::size_t n = g.size();
  std::vector<std::uint8_t> low(n, 0), left(n, 0), right(n, 0);
  for (std::size_t i = 0; i < n; ++i) low[i] = g.y[i] < ytop;
  for (const Pair& p : integ_->touching_fixed_pairs()) {
    if (f.kind[p.j] != FixedSpheres::floor || !low[p.i]) continue;
    if (f.x[p.j] < geometry_.x_axis) left[p.i] = 1;
    else right[p.i] = 1;
  }
  std::vector<std::vector<std::int32_t>> adj(n);
  for (const Pair& p : integ_->touching_grain_pairs())
    if (low[p.i] && low[p.j]) {
      adj[p.i].push_back(p.j);
      adj[p.j].push_back(p.i);
    }
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::int32_t> stack;
  for (std::size_t i = 0; i < n; ++i)
    if (left[i]) { seen[i] = 1; stack.push_back(static_cast<std::int32_t>(i)); }
  while (!stack.empty()) {
    const std::int32_t i = stack.back();
    stack.pop_back();
    if (right[i]) return "exit_arch";
    for (std::int32_t j : adj[i])
      if (!seen[j]) { seen[j] = 1; stack.push_back(j); }
  }
  return scene_.obstacle != ObstacleShape::none ? "obstacle_floor" : "other";
}

bool SiloRun::maybe_stop() {
  const bool stop = control_.stop_after_steps >= 0 && world_.step >= control_.stop_after_steps;
  const bool due = scene_.checkpoint_every_steps > 0 &&
                   world_.step - last_checkpoint_step_ >= scene_.checkpoint_every_steps;
  if (stop || due) {
    last_checkpoint_step_ = world_.step;
    log_->flush();
    save_checkpoint();
  }
  return stop;
}

void SiloRun::save_checkpoint() const {
  std::ostringstream o(std::ios::binary);
  o.write(kMagic, sizeof kMagic);
  write_pod(o, scene_.seed);
  write_pod(o, static_cast<std::int64_t>(scene_.n_grains));
  write_pod(o, scene_.dt_sqrt_d_g);
  write_pod(o, scene_.contact.kn);
  write_str(o, scene_.as_json.dump());
  write_pod(o, static_cast<std::uint8_t>(phase_));
  write_pod(o, t_open_);
  write_pod(o, last_exit_s_);
  write_pod(o, window_start_s_);
  write_pod(o, static_cast<std::uint8_t>(window_open_));
  write_pod(o, kicks_);
  write_pod(o, last_checkpoint_step_);
  std::ostringstream rs;
  rs << rng_;
  write_str(o, rs.str());
  write_vec(o, result_.exit_times_s);
  write_vec(o, result_.exit_ids);
  write_vec(o, result_.loadcell);
  write_pod(o, static_cast<std::uint64_t>(result_.clogs.size()));
  for (const auto& c : result_.clogs) {
    write_pod(o, c.time_s); write_pod(o, c.last_exit_s); write_str(o, c.type);
    write_pod(o, c.grains_left); write_pod(o, static_cast<std::uint8_t>(c.kicked));
  }
  write_vec(o, result_.windows);
  write_pod(o, static_cast<std::uint8_t>(result_.settled));
  write_pod(o, result_.fill_time); write_pod(o, result_.settle_ke_per_grain);
  write_pod(o, result_.frame_steps); write_pod(o, result_.frame_interval_s); write_pod(o, result_.frames);
  write_pod(o, result_.steps); write_pod(o, result_.grain_steps); write_pod(o, result_.wall_s);
  write_pod(o, log_->offset());
  save_world(o, world_);
  integ_->save(o);
  const auto tmp = checkpoint_path().string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    const std::string bytes = o.str();
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw InputError(describe(tmp, "cannot write the checkpoint"));
  }
  std::filesystem::rename(tmp, checkpoint_path());
}

void SiloRun::load_checkpoint() {
  std::ifstream in(checkpoint_path(), std::ios::binary);
  if (!in) throw InputError(describe(checkpoint_path().string(), "no checkpoint to resume from"));
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || std::string(magic, sizeof magic) != std::string(kMagic, sizeof kMagic))
    throw InputError(describe(checkpoint_path().string(), "not a libptv DEM checkpoint"));
  const auto seed = read_pod<std::uint64_t>(in);
  const auto n = read_pod<std::int64_t>(in);
  const auto dt = read_pod<double>(in);
  const auto kn = read_pod<double>(in);
  if (seed != scene_.seed || n != scene_.n_grains || dt != scene_.dt_sqrt_d_g || kn != scene_.contact.kn)
    throw InputError(describe(checkpoint_path().string(),
                              "checkpoint was written for a different scene (seed, grains.count, dt or kn differ)"));
  const auto saved_scene = nlohmann::json::parse(read_str(in), nullptr, false);
  if (saved_scene != scene_.as_json) {
    std::string keys;
    for (const auto& d : nlohmann::json::diff(saved_scene, scene_.as_json))
      keys += (keys.empty() ? "" : ", ") + d.value("path", std::string("?"));
    throw InputError(describe(checkpoint_path().string(), "checkpoint was written for another scene (differs at " +
                                                              keys + "; same file and " + option("set") + " as the interrupted run?)"));
  }
  phase_ = static_cast<Phase>(read_pod<std::uint8_t>(in));
  t_open_ = read_pod<double>(in);
  last_exit_s_ = read_pod<double>(in);
  window_start_s_ = read_pod<double>(in);
  window_open_ = read_pod<std::uint8_t>(in) != 0;
  kicks_ = read_pod<std::int64_t>(in);
  last_checkpoint_step_ = read_pod<std::int64_t>(in);
  std::istringstream rs(read_str(in));
  rs >> rng_;
  read_vec(in, result_.exit_times_s);
  read_vec(in, result_.exit_ids);
  read_vec(in, result_.loadcell);
  const auto nc = read_pod<std::uint64_t>(in);
  result_.clogs.resize(nc);
  for (auto& c : result_.clogs) {
    c.time_s = read_pod<double>(in); c.last_exit_s = read_pod<double>(in); c.type = read_str(in);
    c.grains_left = read_pod<std::int64_t>(in); c.kicked = read_pod<std::uint8_t>(in) != 0;
  }
  read_vec(in, result_.windows);
  result_.settled = read_pod<std::uint8_t>(in) != 0;
  result_.fill_time = read_pod<double>(in); result_.settle_ke_per_grain = read_pod<double>(in);
  result_.frame_steps = read_pod<std::int64_t>(in); result_.frame_interval_s = read_pod<double>(in);
  result_.frames = read_pod<std::int64_t>(in);
  result_.steps = read_pod<std::int64_t>(in); result_.grain_steps = read_pod<double>(in);
  result_.wall_s = read_pod<double>(in);
  const auto offset = read_pod<std::uint64_t>(in);
  World saved;
  load_world(in, saved);
  world_ = saved;
  make_integrator_();  // resets forces, omega and torque ...
  world_ = saved;      // ... so the saved values are put back (the integrator refers to world_)
  integ_->load(in);
  log_ = std::make_unique<FrameLogWriter>(frame_log_path(), offset);
}

bool RunResult::in_flow_window(double t_s) const {
  for (const auto& w : windows)
    if (t_s >= w.t0_s && t_s <= w.t1_s) return true;
  return false;
}

Trajectories recorded_trajectories(const SiloRun& run, const RecordedSelection& selection) {
  const RunResult& r = run.result();
  Trajectories t;
  t.frame_interval_s = r.frame_interval_s;
  FrameLogReader log(run.frame_log_path());
  PhysicalFrame f;
  while (log.next(f)) {
    if (selection.flow_windows_only && !r.in_flow_window(f.time_s)) continue;
    for (std::size_t k = 0; k < f.points.size(); ++k) {
      const auto& p = f.points[k];
      if (selection.crop_mm && !selection.crop_mm->contains(p.x_mm, p.y_mm)) continue;
      t.points.push_back(p);
      t.vx_instantaneous_mm_s.push_back(f.vx_mm_s[k]);
      t.vy_instantaneous_mm_s.push_back(f.vy_mm_s[k]);
    }
  }
  return t;
}

}  // namespace ptv::dem
