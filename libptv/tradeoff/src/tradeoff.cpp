#include "ptv/tradeoff/tradeoff.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/plot/gnuplot.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "ptv/tracking/link.hpp"
#include "tradeoff_stages.hpp"

namespace ptv::tradeoff {

TradeoffOptions TradeoffOptions::quick() {
  TradeoffOptions o;
  o.width_px = 320;
  o.height_px = 320;
  o.n_frames = 4;
  // A 300-grain silo, 12 d wide (demo_small.toml's box, taller), with the
  // paper's exit of 4 d (3 d clogs at once): a ~1 s flow window, ~1.2 CPU s
  // per run at kn 2e5, t_c/dt 50.
  TradeoffSilo small;
  small.grains = 300;
  small.box_width_d = 12;
  small.box_height_d = 45;
  small.exit_spheres = 4;
  small.discharge_s = 1.6;
  small.skip_initial_s = 0.1;
  o.velocity.silo = small;
  o.velocity.sg_windows = {5, 9};
  o.dem.silo = small;
  o.dem.kn = {2e5, 2e6, 2e7};
  o.dem.steps_per_collision = {20, 100};
  o.dem.short_window_kn.reset();
  return o;
}

const std::vector<std::string>& tradeoff_stages() {
  static const std::vector<std::string> s{"detection", "linking", "velocity", "dem"};
  return s;
}

std::vector<std::string> parse_stages(const std::string& list) {
  std::vector<bool> chosen(tradeoff_stages().size(), false);
  std::string expected;
  for (const auto& n : tradeoff_stages()) expected += (expected.empty() ? "" : ", ") + n;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto it = std::find(tradeoff_stages().begin(), tradeoff_stages().end(), name);
    if (it == tradeoff_stages().end())
      throw ConfigError(describe(option("stages"), (name.empty() ? std::string("empty stage name") : "unknown stage '" + name + "'") +
                                                 " in '" + list + "' (expected a comma-separated list of " + expected + ")"));
    chosen[static_cast<std::size_t>(it - tradeoff_stages().begin())] = true;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::vector<std::string> out;
  for (std::size_t k = 0; k < chosen.size(); ++k)
    if (chosen[k]) out.push_back(tradeoff_stages()[k]);
  return out;
}

namespace {

struct Footage {
  std::string name;
  std::vector<cv::Mat> frames;
  std::vector<std::int64_t> numbers;  ///< frame numbers (the truth's)
};

synth::RenderedAppearance appearance_for(synth::Lighting lighting, double noise_sigma) {
  auto a = synth::default_appearance(lighting);
  a.noise_sigma = noise_sigma;
  return a;
}

// The settings measured: the three modes, and Hough alone as the baseline.
struct Setting {
  std::string name;
  pipeline::DetectOverrides overrides;
};

std::vector<Setting> settings() {
  std::vector<Setting> s;
  for (const char* m : {"fast", "balanced", "accurate"}) {
    Setting x{m, {}};
    x.overrides.mode = m;
    s.push_back(x);
  }
  Setting hough{"hough-only", {}};
  hough.overrides.mode = "fast";
  hough.overrides.method = "none";
  s.push_back(hough);
  return s;
}

TradeoffRow measure(const Footage& footage, const PixelTracks& truth, const Setting& setting, int width, int height,
                    std::vector<FrameDetections>* detections = nullptr) {
  const auto& frame_numbers = footage.numbers;
  // The default calibration: 6.35 mm beads at 0.26 mm/px (r = 12.2 px), so the
  // radius range and the link search radius are what `ptv track` would use.
  const Config config;
  const calib::Calibration calibration;
  const auto params = pipeline::detection_params(config, calibration, setting.overrides);
  imaging::Detector detector(params);
  tracking::Linker linker(tracking::link_params(config, calibration));
  std::vector<FrameDetections> found;
  using Clock = std::chrono::steady_clock;
  Clock::duration wall{}, first{};
  std::clock_t cpu = 0;
  for (std::size_t k = 0; k < footage.frames.size(); ++k) {
    const std::clock_t c0 = std::clock();
    const auto t0 = Clock::now();
    found.push_back(pipeline::detect_and_link(detector, linker, footage.frames[k], frame_numbers[k]));
    const auto dt = Clock::now() - t0;
    cpu += std::clock() - c0;
    wall += dt;
    if (k == 0) first = dt;
  }
  const auto score = synth::score_detections(found, truth, width, height);
  if (detections) *detections = found;
  TradeoffRow r;
  r.appearance = footage.name;
  r.setting = setting.name;
  r.frames = static_cast<int>(footage.frames.size());
  r.particles_per_frame = static_cast<double>(truth.size()) / static_cast<double>(r.frames);
  const double n = static_cast<double>(r.frames);
  r.cpu_ms_per_frame = 1000.0 * static_cast<double>(cpu) / CLOCKS_PER_SEC / n;
  r.wall_ms_per_frame = std::chrono::duration<double, std::milli>(wall).count() / n;
  r.first_frame_wall_ms = std::chrono::duration<double, std::milli>(first).count();
  r.frames_per_s = r.wall_ms_per_frame > 0 ? 1000.0 / r.wall_ms_per_frame : 0;
  r.recall = score.recall;
  r.precision = score.precision;
  r.rmse_px = score.rmse_px;
  r.bias_x_px = score.bias_x_px;
  r.bias_y_px = score.bias_y_px;
  const auto links = synth::score_links(linker.finish(), truth, width, height);
  r.link_recall = links.fraction_reproduced;
  r.identity_switches = links.identity_switches;
  return r;
}

// The linker alone on one detection sequence: prediction and memory on and
// off, every frame and every 2nd / 3rd (the truth thinned alike).
std::vector<TradeoffRow> measure_linking(const std::string& appearance, const std::vector<FrameDetections>& found,
                                         const PixelTracks& truth, int width, int height) {
  std::vector<TradeoffRow> rows;
  const auto base = tracking::link_params(Config(), calib::Calibration());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int step : {1, 2, 3}) {
    // Renumbered 0, 1, 2, ...: as a camera at 1/step the frame rate numbers
    // them (the scorer's true links join consecutive frame numbers).
    const std::int64_t first = found.front().frame;
    std::vector<FrameDetections> frames;
    for (std::size_t k = 0; k < found.size(); k += static_cast<std::size_t>(step)) {
      frames.push_back(found[k]);
      frames.back().frame = (found[k].frame - first) / step;
    }
    PixelTracks thinned;
    for (auto p : truth)
      if ((p.frame - first) % step == 0) {
        p.frame = (p.frame - first) / step;
        thinned.push_back(p);
      }
    for (const bool predict : {true, false})
      for (const int memory : {2, 0}) {
        auto lp = base;
        lp.predict = predict;
        lp.memory = memory;
        lp.search_radius_px = base.search_radius_px * step;  // the same speeds at a lower frame rate
        const std::clock_t c0 = std::clock();
        const PixelTracks tracks = tracking::link(frames, lp);
        const double cpu = static_cast<double>(std::clock() - c0);
        const auto links = synth::score_links(tracks, thinned, width, height);
        TradeoffRow r;
        r.stage = "linking";
        r.appearance = appearance;
        r.setting = std::string(predict ? "predict" : "no-predict") + ", memory " + std::to_string(memory) + ", every " +
                    std::to_string(step);
        r.frames = static_cast<int>(frames.size());
        r.particles_per_frame = static_cast<double>(thinned.size()) / static_cast<double>(frames.size());
        r.cpu_ms_per_frame = 1000.0 * cpu / CLOCKS_PER_SEC / static_cast<double>(frames.size());
        r.wall_ms_per_frame = r.first_frame_wall_ms = r.frames_per_s = nan;  // (the row's defaults; said here)
        r.recall = r.precision = r.rmse_px = r.bias_x_px = r.bias_y_px = r.cpu_time_vs_balanced = nan;
        r.frame_step = step;
        r.link_recall = links.fraction_reproduced;
        r.identity_switches = links.identity_switches;
        rows.push_back(r);
      }
  }
  return rows;
}

// Marks the rows of [begin, end) that no other row of the range dominates.
void mark_pareto(std::vector<TradeoffRow>& rows, std::size_t begin, std::size_t end) {
  const auto dominates = [](const TradeoffRow& a, const TradeoffRow& b) {  // a at least as good everywhere, better somewhere
    if (a.stage == "linking") {
      if (a.frame_step != b.frame_step) return false;
      const bool no_worse = a.cpu_ms_per_frame <= b.cpu_ms_per_frame && a.link_recall >= b.link_recall &&
                            a.identity_switches <= b.identity_switches;
      return no_worse && (a.cpu_ms_per_frame < b.cpu_ms_per_frame || a.link_recall > b.link_recall ||
                          a.identity_switches < b.identity_switches);  // (both set on linking rows)
    }
    const bool no_worse = a.cpu_ms_per_frame <= b.cpu_ms_per_frame && a.rmse_px <= b.rmse_px && a.recall >= b.recall;
    return no_worse && (a.cpu_ms_per_frame < b.cpu_ms_per_frame || a.rmse_px < b.rmse_px || a.recall > b.recall);
  };
  for (std::size_t k = begin; k < end; ++k) {
    rows[k].pareto = true;
    for (std::size_t m = begin; m < end; ++m)
      if (m != k && dominates(rows[m], rows[k])) rows[k].pareto = false;
  }
}

}  // namespace

namespace {

// The given footage (at most o.n_frames frames) and its truth, in view of the frames read.
std::vector<Footage> given_footage(const TradeoffOptions& o, PixelTracks& truth, int& width, int& height) {
  Footage f{o.footage.filename().string(), {}, {}};
  auto source = io::open_frames(o.footage, {});
  width = source->info().width;
  height = source->info().height;
  io::Frame frame;
  while (static_cast<int>(f.frames.size()) < o.n_frames && source->next(frame)) {
    f.frames.push_back(frame.image.clone());
    f.numbers.push_back(frame.index);
  }
  if (f.frames.empty()) throw InputError(describe(o.footage.string(), "no frames"));
  const auto csv = io::read_tracks_csv(o.truth);
  for (const auto& p : csv.pixels)
    if (p.frame >= f.numbers.front() && p.frame <= f.numbers.back()) truth.push_back(p);
  if (truth.empty())
    throw InputError(describe(o.truth.string(), "no true position in the frames measured (" +
                                                    std::to_string(f.numbers.front()) + ".." +
                                                    std::to_string(f.numbers.back()) + " of " + o.footage.string() + ")"));
  return {std::move(f)};
}

}  // namespace

namespace {

bool selected(const TradeoffOptions& o, const std::string& stage) {
  return std::find(o.stages.begin(), o.stages.end(), stage) != o.stages.end();
}

// Stages detection and linking on rendered or given footage.
void measure_footage_stages(const TradeoffOptions& o, std::vector<TradeoffRow>& rows) {
  const bool detection = selected(o, "detection"), linking = selected(o, "linking");
  PixelTracks truth;
  std::vector<Footage> footage;
  int width = o.width_px, height = o.height_px;
  if (!o.footage.empty()) {
    footage = given_footage(o, truth, width, height);
  } else {
    truth = synth::flow_tracks(o.width_px, o.height_px, o.r_px, o.phi, o.n_frames, o.max_speed_px_per_frame, o.seed);
    std::vector<std::int64_t> frame_numbers;
    const auto disks = synth::disks_by_frame(truth, &frame_numbers);
    for (const auto& [name, lighting] : {std::pair{"back-lit", synth::Lighting::BackLit},
                                         std::pair{"front-lit", synth::Lighting::FrontLitSpecular}}) {
      synth::RenderOptions ro;
      ro.width = o.width_px;
      ro.height = o.height_px;
      ro.appearance = appearance_for(lighting, o.noise_sigma);
      ro.seed = o.seed;
      Footage f{name, {}, frame_numbers};
      for (std::size_t k = 0; k < disks.size(); ++k) f.frames.push_back(synth::render_frame(disks[k], ro, frame_numbers[k]));
      footage.push_back(std::move(f));
    }
  }
  // Linking alone still needs balanced's detections (its input): measured, not reported.
  std::vector<Setting> all;
  for (auto& s : settings())
    if (detection || s.name == "balanced") all.push_back(s);
  Progress progress("tradeoff", static_cast<std::int64_t>(footage.size() * all.size()), "settings", !o.quiet, 0.0);
  std::int64_t done = 0;
  for (const auto& f : footage) {
    const std::size_t begin = rows.size();
    std::vector<FrameDetections> balanced_found;
    for (const auto& s : all) {
      auto r = measure(f, truth, s, width, height, s.name == "balanced" ? &balanced_found : nullptr);
      if (detection) rows.push_back(std::move(r));
      progress.update(++done, f.name + " " + s.name);
    }
    if (detection) {
      double balanced = 0;
      for (std::size_t k = begin; k < rows.size(); ++k)
        if (rows[k].setting == "balanced") balanced = rows[k].cpu_ms_per_frame;
      for (std::size_t k = begin; k < rows.size(); ++k)
        rows[k].cpu_time_vs_balanced = balanced > 0 ? rows[k].cpu_ms_per_frame / balanced : TradeoffRow::kNaN;
      mark_pareto(rows, begin, rows.size());
    }
    if (linking) {
      const std::size_t link_begin = rows.size();
      for (auto& r : measure_linking(f.name, balanced_found, truth, width, height)) rows.push_back(std::move(r));
      mark_pareto(rows, link_begin, rows.size());
    }
  }
  progress.finish();
}

}  // namespace

std::vector<TradeoffRow> run_tradeoff(const TradeoffOptions& o) {
  if (o.footage.empty() != o.truth.empty())
    throw ConfigError(describe(option(o.footage.empty() ? "truth" : "footage"),
                               "needs " + option(o.footage.empty() ? "footage" : "truth") + " too"));
  if (o.stages.empty()) throw ConfigError(describe(option("stages"), "no stage to measure"));
  for (const auto& s : o.stages)
    if (std::find(tradeoff_stages().begin(), tradeoff_stages().end(), s) == tradeoff_stages().end())
      throw ConfigError(describe(option("stages"), "unknown stage '" + s + "'"));
  const bool footage_stages = selected(o, "detection") || selected(o, "linking");
  if (!o.footage.empty() && !footage_stages)
    throw ConfigError(describe(option("footage"), "is measured by the detection and linking stages, and " + option("stages") + " has neither"));
  std::vector<TradeoffRow> rows;
  if (footage_stages) measure_footage_stages(o, rows);
  if (selected(o, "velocity"))
    for (auto& r : detail::measure_velocity_stage(o.velocity, o.quiet)) rows.push_back(std::move(r));
  if (selected(o, "dem"))
    for (auto& r : detail::measure_dem_stage(o.dem, o.quiet)) rows.push_back(std::move(r));
  return rows;
}

namespace {

// Every column of a row (the CSV's header and order; the JSON's keys): (name,
// value), null where the row's stage does not measure it.
struct Field {
  const char* name;
  nlohmann::json value;  ///< null: not applicable
};

std::vector<Field> fields(const TradeoffRow& r) {
  const auto num = [](double v) { return json_or_null(v); };
  return {{"stage", r.stage},
          {"appearance", r.appearance},
          {"setting", r.setting},
          {"frames", r.frames},
          {"particles_per_frame", num(r.particles_per_frame)},
          {"cpu_ms_per_frame", num(r.cpu_ms_per_frame)},
          {"wall_ms_per_frame", num(r.wall_ms_per_frame)},
          {"first_frame_wall_ms", num(r.first_frame_wall_ms)},
          {"frames_per_s", num(r.frames_per_s)},
          {"recall", num(r.recall)},
          {"precision", num(r.precision)},
          {"rmse_px", num(r.rmse_px)},
          {"bias_x_px", num(r.bias_x_px)},
          {"bias_y_px", num(r.bias_y_px)},
          {"cpu_time_vs_balanced", num(r.cpu_time_vs_balanced)},
          {"frame_step", r.stage == "dem" ? nlohmann::json(nullptr) : nlohmann::json(r.frame_step)},
          {"link_recall", num(r.link_recall)},
          {"identity_switches", r.identity_switches ? nlohmann::json(*r.identity_switches) : nlohmann::json(nullptr)},
          {"fps", num(r.fps)},
          {"position_noise_mm", num(r.position_noise_mm)},
          {"velocity_samples", r.stage == "velocity" ? nlohmann::json(r.velocity_samples) : nlohmann::json(nullptr)},
          {"velocity_rmse_mm_s", num(r.velocity_rmse_mm_s)},
          {"tgx_mm2_s2", num(r.tgx_mm2_s2)},
          {"tgx_stderr_mm2_s2", num(r.tgx_stderr_mm2_s2)},
          {"tgx_instantaneous_mm2_s2", num(r.tgx_instantaneous_mm2_s2)},
          {"tgx_bias", num(r.tgx_bias)},
          {"kn_mg_per_d2", num(r.kn_mg_per_d2)},
          {"dt_over_tc", num(r.dt_over_tc)},
          {"dt_s", num(r.dt_s)},
          {"simulated_s", num(r.simulated_s)},
          {"cpu_s_per_sim_s", num(r.cpu_s_per_sim_s)},
          {"wall_s_per_sim_s", num(r.wall_s_per_sim_s)},
          {"grain_steps_per_sim_s", num(r.grain_steps_per_sim_s)},
          {"q_grains_s", num(r.q_grains_s)},
          {"q_stderr_grains_s", num(r.q_stderr_grains_s)},
          {"phi", num(r.phi)},
          {"phi_stderr", num(r.phi_stderr)},
          {"q_rel_diff", num(r.q_rel_diff)},
          {"phi_diff", num(r.phi_diff)},
          {"tgx_rel_diff", num(r.tgx_rel_diff)},
          {"deviation", num(r.deviation)},
          {"clogs", r.clogs ? nlohmann::json(*r.clogs) : nlohmann::json(nullptr)},
          {"pareto", r.pareto}};
}

}  // namespace

nlohmann::json to_json(const TradeoffRow& r) {
  nlohmann::json j = nlohmann::json::object();
  for (auto& f : fields(r)) j[f.name] = std::move(f.value);
  return j;
}

namespace {

// OUT/tradeoff.csv: one column per field of TradeoffRow, empty where a stage does not measure it.
void write_tradeoff_csv(const std::vector<TradeoffRow>& rows, const OutputDir& out) {
  std::ostringstream csv;
  {
    bool first = true;
    for (const auto& f : fields(TradeoffRow{})) {
      csv << (first ? "" : ",") << f.name;
      first = false;
    }
    csv << "\n";
  }
  for (const auto& r : rows) {
    bool first = true;
    for (const auto& f : fields(r)) {
      csv << (first ? "" : ",");
      first = false;
      if (f.value.is_null()) continue;  // empty: not applicable
      if (f.value.is_string()) {
        const std::string v = f.value.get<std::string>();
        // "kn 2e5, tc/dt 50": quoted (RFC 4180) when it holds a comma
        if (v.find_first_of(",\"") == std::string::npos) {
          csv << v;
        } else {
          csv << '"';
          for (char c : v) csv << (c == '"' ? "\"\"" : std::string(1, c));
          csv << '"';
        }
      } else if (f.value.is_number_float()) {
        csv << format_exact(f.value.get<double>());
      } else {
        csv << f.value.dump();
      }
    }
    csv << "\n";
  }
  write_text_atomic(out.file("tradeoff.csv"), csv.str());
}

// OUT/tradeoff.json: the run's settings beside the rows.
void write_tradeoff_json(const std::vector<TradeoffRow>& rows, const TradeoffOptions& o, const OutputDir& out) {
  nlohmann::json j;
  if (!o.footage.empty())
    j["footage"] = {{"given", o.footage.string()}, {"truth", o.truth.string()},
                    {"frames", rows.empty() ? 0 : rows.front().frames}};
  else
    j["footage"] = {{"scene", "synth::flow_tracks (flowing dense packing), rendered back-lit and front-lit"},
                    {"width_px", o.width_px}, {"height_px", o.height_px}, {"frames", o.n_frames},
                    {"r_px", o.r_px}, {"phi", o.phi}, {"max_speed_px_per_frame", o.max_speed_px_per_frame},
                    {"noise_sigma", o.noise_sigma}, {"seed", o.seed}};
  j["stages"] = o.stages;
  j["timing"] = "detect+link per frame in this process on this machine; CPU = std::clock (all threads); "
                "compare settings through cpu_time_vs_balanced, not across machines";
  // The silo's scene leaves these at the DEM's defaults (tradeoff_silo.cpp): named from them.
  const dem::Scene scene_defaults;
  const dem::ContactParams& contact = scene_defaults.contact;
  const auto silo_json = [&](const TradeoffSilo& s) {
    return nlohmann::json{
        {"grains", s.grains}, {"box_width_d", s.box_width_d}, {"box_height_d", s.box_height_d},
        {"exit_spheres", s.exit_spheres}, {"d_mm", scene_defaults.diameter_mm}, {"discharge_s", s.discharge_s},
        {"skip_initial_s", s.skip_initial_s}, {"seed", s.seed},
        {"contact", std::string("hertz ") + (contact.friction ? "with" : "without") + " friction (mu " +
                        format_sig(contact.mu_grain, 3) + ", walls " + format_sig(contact.mu_wall, 3) +
                        "), gn softened from the paper's kn " + format_sig(scene_defaults.kn_reference, 3) +
                        ", gn " + format_sig(scene_defaults.gn_reference, 4) + " (restitution kept)"}};
  };
  const Rect region_a = analysis::stats_params(Config(), RunInfo()).region_mm;  // no obstacle, as the silo
  if (std::find(o.stages.begin(), o.stages.end(), "velocity") != o.stages.end())
    j["velocity"] = {{"silo", silo_json(o.velocity.silo)}, {"kn_mg_per_d2", o.velocity.kn},
                     {"t_c_over_dt", detail::kVelocityStepsPerCollision}, {"recorded_fps", o.velocity.fps}, {"frame_steps", o.velocity.frame_steps},
                     {"sg_windows_order_2", o.velocity.sg_windows}, {"noise_px", o.velocity.noise_px},
                     {"mm_per_px", o.velocity.mm_per_px},
                     {"truth", "the DEM's instantaneous velocities at each sample (not from positions)"},
                     {"region_mm", "region A of analysis::stats_params: x in [" + format_sig(region_a.x0, 4) + ", " +
                                       format_sig(region_a.x1, 4) + "], y in [" + format_sig(region_a.y0, 4) + ", " +
                                       format_sig(region_a.y1, 4) + "]"},
                     {"timing", "CPU of analysis::compute_velocities over every grain recorded, per frame"}};
  if (std::find(o.stages.begin(), o.stages.end(), "dem") != o.stages.end()) {
    j["dem"] = {{"silo", silo_json(o.dem.silo)}, {"kn_mg_per_d2", o.dem.kn},
                {"steps_per_collision", o.dem.steps_per_collision},
                {"reference_steps_per_collision", o.dem.reference_steps_per_collision},
                {"reference", "the stiffest kn at reference_steps_per_collision, same seed; once more at seed + 1"},
                {"measures", "Q over the flow window, phi and Tgx in region A from positions at " +
                                 format_sig(detail::kDemStageFps, 4) +
                                 " fps (summary.json of ptv simulate); deviation = max(|dQ/Q|, |dphi/phi|, |dTgx/Tgx|)"},
                {"timing", "CPU s of the whole run (fill + discharge, one thread) per simulated s"}};
    if (o.dem.short_window_kn)
      j["dem"]["short_window"] = {{"kn_mg_per_d2", *o.dem.short_window_kn}, {"discharge_s", o.dem.short_window_s}};
  }
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows) j["rows"].push_back(to_json(r));
  write_text_atomic(out.file("tradeoff.json"), ptv::json_text(j, 2) + "\n");
}

// OUT/tradeoff.png: the detection rows, RMSE against CPU time with each appearance's Pareto front.
void plot_detection_stage(const std::vector<TradeoffRow>& rows, const TradeoffOptions& o, const OutputDir& out) {
  if (std::none_of(rows.begin(), rows.end(), [](const TradeoffRow& r) { return r.stage == "detection"; })) return;
  // One block per appearance: cpu ms, rmse px, recall, label.
  plot::Figure fig;
  fig.png = out.file("tradeoff.png");
  std::ostringstream dat, body;
  std::vector<std::string> appearances;
  for (const auto& r : rows)
    if (r.stage == "detection" && (appearances.empty() || appearances.back() != r.appearance))
      appearances.push_back(r.appearance);
  for (const auto& a : appearances) {
    dat << "# " << a << ": cpu_ms_per_frame rmse_px recall setting\n";
    for (const auto& r : rows)
      if (r.appearance == a && r.stage == "detection")
        dat << format_exact(r.cpu_ms_per_frame) << " " << format_exact(r.rmse_px) << " " << format_exact(r.recall)
            << " " << r.setting << "\n";
    dat << "\n\n# " << a << ", Pareto front (by CPU time): cpu_ms_per_frame rmse_px\n";
    std::vector<const TradeoffRow*> front;
    for (const auto& r : rows)
      if (r.appearance == a && r.stage == "detection" && r.pareto) front.push_back(&r);
    std::sort(front.begin(), front.end(),
              [](const TradeoffRow* x, const TradeoffRow* y) { return x->cpu_ms_per_frame < y->cpu_ms_per_frame; });
    for (const auto* r : front) dat << format_exact(r->cpu_ms_per_frame) << " " << format_exact(r->rmse_px) << "\n";
    dat << "\n\n";
  }
  fig.data.push_back({"tradeoff.dat", dat.str()});
  body << "set logscale x\nset logscale y\nset grid\n"
       << "set xlabel 'CPU time per frame, detect+link (ms)'\nset ylabel 'centre RMSE (px)'\n"
       << "set title " << plot::quote(plot::literal("accuracy vs time: " + std::to_string(o.width_px) + "x" +
                                                    std::to_string(o.height_px) + " px, " +
                                                    std::to_string(o.n_frames) + " frames"))
       << "\nset key top right\nplot ";
  const char* colours[] = {"#0055cc", "#cc5500"};
  for (std::size_t k = 0; k < appearances.size(); ++k) {
    const std::string c = colours[k % 2];
    body << (k ? ", \\\n  " : "") << "'tradeoff.dat' index " << 2 * k << " using 1:2 with points pt 7 ps 1.5 lc rgb '"
         << c << "' title " << plot::quote(plot::literal(appearances[k])) << ", \\\n  'tradeoff.dat' index " << 2 * k + 1
         << " using 1:2 with lines dt 2 lc rgb '" << c << "' title "
         << plot::quote(plot::literal(appearances[k] + ": Pareto front")) << ", \\\n  'tradeoff.dat' index " << 2 * k
         << " using 1:2:(sprintf('%s (recall %.4f)', stringcolumn(4), $3)) with labels offset 1,0.8 left font ',9' tc rgb '"
         << c << "' notitle";
  }
  body << "\n";
  fig.body = body.str();
  plot::render(fig);
}

}  // namespace

void write_tradeoff(const std::vector<TradeoffRow>& rows, const TradeoffOptions& o, const OutputDir& out) {
  write_tradeoff_csv(rows, out);
  write_tradeoff_json(rows, o, out);
  detail::plot_velocity_stage(rows, out);
  detail::plot_dem_stage(rows, out);
  plot_detection_stage(rows, o, out);
}

}  // namespace ptv::tradeoff
