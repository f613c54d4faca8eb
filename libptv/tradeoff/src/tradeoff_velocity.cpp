// Stage `velocity` of `ptv tradeoff`: what the velocity estimator and the
// camera's frame rate cost in accuracy.
//
// Truth: a DEM discharge recorded at 500 fps with the DEM's own instantaneous
// velocities, which do not come from positions, so they are independent of the
// position-difference estimators scored here. The positions are kept every
// 1st, 2nd, 4th, 10th frame (a camera at 500, 250, 125, 50 fps), without and
// with Gaussian position noise (a detection RMSE: 0.05 px, balanced's and
// fast's on clean footage, and 0.5 px, Hough alone's; at 0.26 mm/px),
// and each estimator of ptv::analysis (central differences, Savitzky-Golay
// windows) gives velocity samples; each sample is compared with the
// instantaneous velocity of the same grain at the same instant. Tgx of both
// over the same samples in region A (analysis::region_stats, the statistics'
// own code): a finite difference averages the velocity over collisions, so the
// camera sees a smaller Tgx than the instantaneous one, the more so the longer
// the difference spans.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <random>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/analysis/velocity.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/plot/gnuplot.hpp"
#include "tradeoff_stages.hpp"

namespace ptv::tradeoff::detail {

namespace {

struct Estimator {
  std::string name;  ///< central | sg5 | sg7 | ...
  analysis::VelocityParams params;
};

std::vector<Estimator> estimators(const VelocityStageOptions& o) {
  std::vector<Estimator> e{{"central", {}}};
  for (int w : o.sg_windows) {
    Estimator s{"sg" + std::to_string(w), {}};
    s.params.smoothing = analysis::SavitzkyGolay{w, 2};
    s.params.validate();
    e.push_back(s);
  }
  return e;
}

// Every `step`-th frame of `t` (counted from its first frame), with its
// instantaneous velocities; the sampling interval step times the recording's.
Trajectories every_nth_frame(const Trajectories& t, int step) {
  Trajectories s;
  s.info = t.info;
  s.frame_interval_s = t.frame_interval_s * step;
  if (t.points.empty()) return s;
  const std::int64_t first = t.points.front().frame;
  for (std::size_t k = 0; k < t.points.size(); ++k)
    if ((t.points[k].frame - first) % step == 0) {
      s.points.push_back(t.points[k]);
      s.vx_instantaneous_mm_s.push_back(t.vx_instantaneous_mm_s[k]);
      s.vy_instantaneous_mm_s.push_back(t.vy_instantaneous_mm_s[k]);
    }
  return s;
}

std::int64_t count_frames(const Trajectories& t) {
  std::int64_t n = 0;
  for (std::size_t k = 0; k < t.points.size(); ++k)
    if (k == 0 || t.points[k].frame != t.points[k - 1].frame) ++n;
  return n;
}

TradeoffRow measure_estimator(const Trajectories& t, const Estimator& e, const analysis::StatsParams& base,
                              const std::string& appearance, int step, double noise_mm, double nominal_fps) {
  // The estimator on the whole recording (every grain in view), repeated until
  // 50 ms of CPU time have passed so that the clock's granularity does not show.
  std::vector<analysis::VelocitySample> samples;
  int reps = 0;
  const std::clock_t c0 = std::clock();
  do {
    samples = analysis::compute_velocities(t, e.params);
    ++reps;
  } while (static_cast<double>(std::clock() - c0) < 0.05 * CLOCKS_PER_SEC);
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / reps;
  const std::int64_t frames = count_frames(t);

  // The instantaneous velocity at each sample: both tables are sorted by (frame, id).
  std::vector<analysis::VelocitySample> truth = samples;
  double se = 0;
  std::int64_t n_in_a = 0;
  std::size_t k = 0;
  for (auto& s : truth) {
    while (k < t.points.size() && (t.points[k].frame < s.frame || (t.points[k].frame == s.frame && t.points[k].id < s.id))) ++k;
    if (k == t.points.size() || t.points[k].frame != s.frame || t.points[k].id != s.id)
      throw Error("tradeoff velocity: sample of grain " + std::to_string(s.id) + " at frame " +
                  std::to_string(s.frame) + " has no recorded point");
    const double ex = s.vx_mm_s - t.vx_instantaneous_mm_s[k], ey = s.vy_mm_s - t.vy_instantaneous_mm_s[k];
    s.vx_mm_s = t.vx_instantaneous_mm_s[k];
    s.vy_mm_s = t.vy_instantaneous_mm_s[k];
    if (base.region_mm.contains(s.x_mm, s.y_mm)) {
      se += ex * ex + ey * ey;
      ++n_in_a;
    }
  }
  analysis::StatsParams p = base;
  p.velocity = e.params;
  const auto est = analysis::region_stats(t, samples, p);
  const auto inst = analysis::region_stats(t, truth, p);

  TradeoffRow r;
  r.stage = "velocity";
  r.appearance = appearance;
  // Named by the nominal rate (central@500fps); the exact one (499.6) in `fps`.
  r.setting = e.name + "@" + format_sig(nominal_fps / step, 3) + "fps";
  r.frames = static_cast<int>(frames);
  r.particles_per_frame = frames > 0 ? static_cast<double>(t.points.size()) / static_cast<double>(frames) : TradeoffRow::kNaN;
  r.cpu_ms_per_frame = frames > 0 ? 1000.0 * cpu_s / static_cast<double>(frames) : TradeoffRow::kNaN;
  r.frame_step = step;
  r.fps = 1.0 / t.frame_interval_s;
  r.position_noise_mm = noise_mm;
  r.velocity_samples = n_in_a;
  r.velocity_rmse_mm_s = n_in_a > 0 ? std::sqrt(se / static_cast<double>(n_in_a)) : TradeoffRow::kNaN;
  r.tgx_mm2_s2 = est.tgx_mm2_s2.value_or(TradeoffRow::kNaN);
  r.tgx_stderr_mm2_s2 = est.tgx_stderr_mm2_s2.value_or(TradeoffRow::kNaN);
  r.tgx_instantaneous_mm2_s2 = inst.tgx_mm2_s2.value_or(TradeoffRow::kNaN);
  r.tgx_bias = r.tgx_instantaneous_mm2_s2 > 0 ? r.tgx_mm2_s2 / r.tgx_instantaneous_mm2_s2 - 1 : TradeoffRow::kNaN;
  return r;
}

}  // namespace

std::vector<TradeoffRow> measure_velocity_stage(const VelocityStageOptions& o, bool quiet) {
  if (o.frame_steps.empty()) throw ConfigError("tradeoff velocity: no frame step");
  for (int s : o.frame_steps)
    if (s < 1) throw ConfigError(describe("tradeoff velocity frame step", "must be >= 1, got " + std::to_string(s)));
  require_positive(o.mm_per_px, "tradeoff velocity mm_per_px");
  const auto all = estimators(o);
  std::vector<double> noises_mm{0.0};
  for (double n : o.noise_px) noises_mm.push_back(require_positive(n, "tradeoff velocity noise_px") * o.mm_per_px);
  Progress progress("tradeoff velocity", static_cast<std::int64_t>(1 + noises_mm.size() * o.frame_steps.size() * all.size()),
                    "settings", !quiet, 0.0);
  progress.update(0, "DEM discharge (" + std::to_string(o.silo.grains) + " grains, " + format_sig(o.silo.discharge_s, 3) +
                         " s at " + format_sig(o.fps, 3) + " fps)");
  const SiloRunResult run = run_silo(o.silo, o.kn, kVelocityStepsPerCollision, o.fps, o.silo.discharge_s, o.silo.seed, true);
  const Trajectories& recorded = run.frames_in_window;
  if (recorded.points.empty()) throw NumericalError("tradeoff velocity: the DEM discharge has no flow window (it clogged at once)");
  analysis::StatsParams base = analysis::stats_params(Config(), recorded.info);
  base.disk_diameter_mm = 6.35;

  std::vector<TradeoffRow> rows;
  std::mt19937_64 rng(o.silo.seed);
  for (double noise_mm : noises_mm) {
    // The noise is drawn once per recorded point: every frame rate sees the same detections.
    Trajectories noisy = recorded;
    if (noise_mm > 0) {
      std::normal_distribution<double> gauss(0.0, noise_mm);
      for (auto& p : noisy.points) {
        p.x_mm += gauss(rng);
        p.y_mm += gauss(rng);
      }
    }
    const std::string appearance = "dem discharge, noise " + format_sig(noise_mm / o.mm_per_px, 3) + " px";
    for (int step : o.frame_steps) {
      const Trajectories t = every_nth_frame(noisy, step);
      const std::size_t begin = rows.size();
      for (const auto& e : all) {
        rows.push_back(measure_estimator(t, e, base, appearance, step, noise_mm, o.fps));
        progress.update(static_cast<std::int64_t>(rows.size() + 1), appearance + " " + rows.back().setting);
      }
      mark_pareto_velocity(rows, begin, rows.size());
    }
  }
  progress.finish();
  return rows;
}

// Cheaper: CPU ms/frame of the estimator. More accurate: lower velocity RMSE at
// no larger |Tgx bias|. Only rows of the same frame step compete (the camera's
// rate is given; the estimator is what is chosen). A row with a NaN measure
// is not on the front and dominates nothing.
void mark_pareto_velocity(std::vector<TradeoffRow>& rows, std::size_t begin, std::size_t end) {
  const auto finite = [](const TradeoffRow& r) {
    return std::isfinite(r.cpu_ms_per_frame) && std::isfinite(r.velocity_rmse_mm_s) && std::isfinite(r.tgx_bias);
  };
  const auto dominates = [&](const TradeoffRow& a, const TradeoffRow& b) {
    if (a.frame_step != b.frame_step || a.appearance != b.appearance || !finite(a)) return false;
    const double ba = std::abs(a.tgx_bias), bb = std::abs(b.tgx_bias);
    const bool no_worse = a.cpu_ms_per_frame <= b.cpu_ms_per_frame && a.velocity_rmse_mm_s <= b.velocity_rmse_mm_s && ba <= bb;
    return no_worse && (a.cpu_ms_per_frame < b.cpu_ms_per_frame || a.velocity_rmse_mm_s < b.velocity_rmse_mm_s || ba < bb);
  };
  for (std::size_t k = begin; k < end; ++k) {
    rows[k].pareto = finite(rows[k]);
    for (std::size_t m = begin; m < end && rows[k].pareto; ++m)
      if (m != k && dominates(rows[m], rows[k])) rows[k].pareto = false;
  }
}

// Velocity RMSE against CPU ms/frame, one colour per frame rate, the front of
// each rate dashed; the noise-free rows filled, the noisy ones open.
void plot_velocity_stage(const std::vector<TradeoffRow>& rows, const OutputDir& out) {
  std::vector<std::pair<std::string, int>> groups;  // (appearance, frame step), in row order
  for (const auto& r : rows)
    if (r.stage == "velocity" &&
        std::find(groups.begin(), groups.end(), std::pair{r.appearance, r.frame_step}) == groups.end())
      groups.emplace_back(r.appearance, r.frame_step);
  if (groups.empty()) return;
  std::vector<std::string> appearances;
  std::vector<int> steps;
  for (const auto& [a, s] : groups) {
    if (std::find(appearances.begin(), appearances.end(), a) == appearances.end()) appearances.push_back(a);
    if (std::find(steps.begin(), steps.end(), s) == steps.end()) steps.push_back(s);
  }
  std::ostringstream dat, body;
  std::vector<std::string> plots;
  const char* colours[] = {"#0055cc", "#cc5500", "#008844", "#aa0088", "#666666", "#aaaa00"};
  int block = 0;
  for (const auto& [a, step] : groups) {
    std::vector<const TradeoffRow*> g, front;
    for (const auto& r : rows)
      if (r.stage == "velocity" && r.appearance == a && r.frame_step == step && std::isfinite(r.velocity_rmse_mm_s)) {
        g.push_back(&r);
        if (r.pareto) front.push_back(&r);
      }
    std::sort(front.begin(), front.end(),
              [](const TradeoffRow* x, const TradeoffRow* y) { return x->cpu_ms_per_frame < y->cpu_ms_per_frame; });
    const std::string fps = g.empty() ? "" : g.front()->setting.substr(g.front()->setting.find('@') + 1);
    dat << "# " << a << ", " << fps << ": cpu_ms_per_frame velocity_rmse_mm_s tgx_bias setting\n";
    for (const auto* r : g)
      dat << format_exact(r->cpu_ms_per_frame) << " " << format_exact(r->velocity_rmse_mm_s) << " "
          << format_exact(r->tgx_bias) << " " << r->setting.substr(0, r->setting.find('@')) << "\n";
    dat << "\n\n# Pareto front: cpu_ms_per_frame velocity_rmse_mm_s\n";
    for (const auto* r : front) dat << format_exact(r->cpu_ms_per_frame) << " " << format_exact(r->velocity_rmse_mm_s) << "\n";
    dat << "\n\n";
    const std::size_t ci = static_cast<std::size_t>(std::find(steps.begin(), steps.end(), step) - steps.begin());
    const std::string c = colours[ci % 6];
    const std::size_t ai = static_cast<std::size_t>(std::find(appearances.begin(), appearances.end(), a) - appearances.begin());
    const bool noisy = ai > 0;
    const char* point_types[] = {"7", "6", "8", "12"};  // filled circle (no noise), open circle, triangle, diamond
    const std::string label = fps + (noisy ? ", " + a.substr(a.find("noise")) : "");
    plots.push_back("'tradeoff_velocity.dat' index " + std::to_string(block) + " using 1:2 with points pt " +
                    point_types[ai % 4] + " ps 1.4 lc rgb '" + c + "' title " + plot::quote(plot::literal(label)));
    // Squares on the front's points: a front of one point shows too.
    plots.push_back("'tradeoff_velocity.dat' index " + std::to_string(block + 1) +
                    " using 1:2 with linespoints dt 2 pt 4 ps 2.2 lc rgb '" + c + "' notitle");
    if (!noisy)
      plots.push_back("'tradeoff_velocity.dat' index " + std::to_string(block) +
                      " using 1:2:(sprintf('%s (Tgx %+.0f%%)', stringcolumn(4), 100*$3)) with labels offset 1,0.6 left "
                      "font ',8' tc rgb '" + c + "' notitle");
    block += 2;
  }
  body << "set logscale x\nset grid\n"
       << "set xlabel 'CPU time of the estimator per frame (ms)'\nset ylabel 'velocity RMSE against the DEM''s "
          "instantaneous velocity (mm/s)'\n"
       << "set title " << plot::quote(plot::literal("velocity estimators on a DEM discharge; squares, dashed: Pareto front per frame rate; open: with position noise"))
       << "\nset key outside right\nset offsets graph 0, graph 0.2, 0, 0\nplot ";
  for (std::size_t k = 0; k < plots.size(); ++k) body << (k ? ", \\\n  " : "") << plots[k];
  body << "\n";
  plot::Figure fig;
  fig.png = out.file("tradeoff_velocity.png");
  fig.width_px = 1100;
  fig.data.push_back({"tradeoff_velocity.dat", dat.str()});
  fig.body = body.str();
  plot::render(fig);
}

}  // namespace ptv::tradeoff::detail
