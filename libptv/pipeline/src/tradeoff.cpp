#include "ptv/pipeline/tradeoff.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/plot/gnuplot.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"
#include "ptv/tracking/link.hpp"

namespace ptv::pipeline {

TradeoffOptions TradeoffOptions::quick() {
  TradeoffOptions o;
  o.width_px = 320;
  o.height_px = 320;
  o.n_frames = 4;
  return o;
}

namespace {

struct Footage {
  std::string name;
  std::vector<cv::Mat> frames;
  std::vector<std::int64_t> numbers;  ///< frame numbers (the truth's)
};

synth::Appearance appearance_for(synth::Lighting lighting, double noise_sigma) {
  auto a = synth::default_appearance(lighting);
  a.noise_sigma = noise_sigma;
  return a;
}

// The settings measured: the three modes, and Hough alone as the baseline.
struct Setting {
  std::string name;
  DetectOverrides overrides;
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
  const auto params = detection_params(config, calibration, setting.overrides);
  imaging::Detector detector(params);
  tracking::Linker linker(tracking::link_params(config, calibration));
  std::vector<FrameDetections> found;
  using Clock = std::chrono::steady_clock;
  Clock::duration wall{}, first{};
  std::clock_t cpu = 0;
  for (std::size_t k = 0; k < footage.frames.size(); ++k) {
    const std::clock_t c0 = std::clock();
    const auto t0 = Clock::now();
    found.push_back(detect_and_link(detector, linker, footage.frames[k], frame_numbers[k]));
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
        r.wall_ms_per_frame = r.first_frame_wall_ms = r.frames_per_s = nan;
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
                          a.identity_switches < b.identity_switches);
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

const char* kColumns =
    "stage,appearance,setting,frames,particles_per_frame,cpu_ms_per_frame,wall_ms_per_frame,first_frame_wall_ms,"
    "frames_per_s,recall,precision,rmse_px,bias_x_px,bias_y_px,cpu_time_vs_balanced,frame_step,link_recall,"
    "identity_switches,pareto";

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

std::vector<TradeoffRow> run_tradeoff(const TradeoffOptions& o) {
  if (o.footage.empty() != o.truth.empty())
    throw ConfigError(describe(o.footage.empty() ? "--truth" : "--footage",
                               "needs " + std::string(o.footage.empty() ? "--footage" : "--truth") + " too"));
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
  const auto all = settings();
  std::vector<TradeoffRow> rows;
  Progress progress("tradeoff", static_cast<std::int64_t>(footage.size() * all.size()), "settings", !o.quiet, 0.0);
  for (const auto& f : footage) {
    const std::size_t begin = rows.size();
    std::vector<FrameDetections> balanced_found;
    for (const auto& s : all) {
      rows.push_back(measure(f, truth, s, width, height, s.name == "balanced" ? &balanced_found : nullptr));
      progress.update(static_cast<std::int64_t>(rows.size()), f.name + " " + s.name);
    }
    double balanced = 0;
    for (std::size_t k = begin; k < rows.size(); ++k)
      if (rows[k].setting == "balanced") balanced = rows[k].cpu_ms_per_frame;
    for (std::size_t k = begin; k < rows.size(); ++k)
      rows[k].cpu_time_vs_balanced = balanced > 0 ? rows[k].cpu_ms_per_frame / balanced : 0;
    mark_pareto(rows, begin, rows.size());
    const std::size_t link_begin = rows.size();
    for (auto& r : measure_linking(f.name, balanced_found, truth, width, height)) rows.push_back(std::move(r));
    mark_pareto(rows, link_begin, rows.size());
  }
  progress.finish();
  return rows;
}

nlohmann::json to_json(const TradeoffRow& r) {
  const auto num = [](double v) { return json_or_null(v); };
  return {{"stage", r.stage},
          {"appearance", r.appearance},
          {"setting", r.setting},
          {"frames", r.frames},
          {"particles_per_frame", r.particles_per_frame},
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
          {"frame_step", r.frame_step},
          {"link_recall", r.link_recall},
          {"identity_switches", r.identity_switches},
          {"pareto", r.pareto}};
}

void write_tradeoff(const std::vector<TradeoffRow>& rows, const TradeoffOptions& o, const OutputDir& out) {
  std::ostringstream csv;
  csv << kColumns << "\n";
  for (const auto& r : rows)
  {
    const auto num = [](double v) { return std::isfinite(v) ? format_exact(v) : std::string(); };  // empty: not applicable
    csv << r.stage << "," << r.appearance << "," << r.setting << "," << r.frames << "," << num(r.particles_per_frame)
        << "," << num(r.cpu_ms_per_frame) << "," << num(r.wall_ms_per_frame) << "," << num(r.first_frame_wall_ms) << ","
        << num(r.frames_per_s) << "," << num(r.recall) << "," << num(r.precision) << "," << num(r.rmse_px) << ","
        << num(r.bias_x_px) << "," << num(r.bias_y_px) << "," << num(r.cpu_time_vs_balanced) << "," << r.frame_step
        << "," << num(r.link_recall) << "," << r.identity_switches << "," << (r.pareto ? "true" : "false") << "\n";
  }
  write_text_atomic(out.file("tradeoff.csv"), csv.str());

  nlohmann::json j;
  if (!o.footage.empty())
    j["footage"] = {{"given", o.footage.string()}, {"truth", o.truth.string()},
                    {"frames", rows.empty() ? 0 : rows.front().frames}};
  else
    j["footage"] = {{"scene", "synth::flow_tracks (flowing dense packing), rendered back-lit and front-lit"},
                    {"width_px", o.width_px}, {"height_px", o.height_px}, {"frames", o.n_frames},
                    {"r_px", o.r_px}, {"phi", o.phi}, {"max_speed_px_per_frame", o.max_speed_px_per_frame},
                    {"noise_sigma", o.noise_sigma}, {"seed", o.seed}};
  j["timing"] = "detect+link per frame in this process on this machine; CPU = std::clock (all threads); "
                "compare settings through cpu_time_vs_balanced, not across machines";
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows) j["rows"].push_back(to_json(r));
  write_text_atomic(out.file("tradeoff.json"), j.dump(2) + "\n");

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

}  // namespace ptv::pipeline
