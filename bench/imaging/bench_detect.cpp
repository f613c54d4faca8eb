// bench_imaging: detection time per frame, by refinement method.
//
// One synthetic 832 x 880 back-lit frame (the paper's camera) with a dense
// packing (phi = 0.80, r = 12.2 px, ~950 disks), rendered once. Each benchmark
// runs detect() on it; compare times within one run (the machine's speed
// cancels): outline / none is the price of sub-pixel accuracy; model / none
// the price of the learned-appearance fit (steady state, and a first frame,
// where the appearance is learned). Counters:
// disks = detections per frame, rmse_px = centre error against the truth.
// The *Crystal benchmarks time a frame of another renderer's crystalline
// packing of touching disks (tests/data/independent/backlit_dense, frame 1,
// 1213 disks), where the outline misses disks and the learned appearance is
// needed: HoughCircles alone, and a guided frame of the model (mode fast).
//
//   bench_imaging --benchmark_min_time=2
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>

#include "ptv/imaging/detect.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"

namespace {
using namespace ptv;

struct Scene {
  std::vector<synth::Disk> disks;
  cv::Mat back_lit, front_lit;
  PixelTracks truth;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    out.disks = synth::dense_packing(832, 880, 12.2, 0.80, 1);
    synth::RenderOptions o;
    o.appearance.noise_sigma = 0.01;
    out.back_lit = synth::render_frame(out.disks, o, 0);
    o.appearance.lighting = synth::Lighting::FrontLitSpecular;
    o.appearance.background = 0.3;
    o.appearance.disk = 0.55;
    o.appearance.rim = 0.08;
    out.front_lit = synth::render_frame(out.disks, o, 0);
    for (std::size_t i = 0; i < out.disks.size(); ++i)
      out.truth.push_back({0, static_cast<std::int64_t>(i), out.disks[i].x, out.disks[i].y, out.disks[i].r, 1.0});
    return out;
  }();
  return s;
}

void run(benchmark::State& state, imaging::Refinement method, bool front_lit, bool second_pass) {
  const Scene& s = scene();
  imaging::DetectParams p;
  p.r_min_px = 0.85 * 12.2;
  p.r_max_px = 1.15 * 12.2;
  p.refinement = method;
  p.second_pass = second_pass;
  const cv::Mat& img = front_lit ? s.front_lit : s.back_lit;
  FrameDetections fd;
  for (auto _ : state) {
    fd = imaging::detect(img, 0, p);
    benchmark::DoNotOptimize(fd.detections.data());
  }
  const auto score = synth::score_detections({fd}, s.truth, img.cols, img.rows);
  state.counters["disks"] = static_cast<double>(fd.detections.size());
  state.counters["recall"] = score.recall;
  state.counters["rmse_px"] = score.rmse_px;
}

// method = "model": a Detector learns the appearance on its first frame and
// keeps it. `learned`: the steady state (learning done before timing);
// otherwise every iteration is a first frame (learning included).
void run_model(benchmark::State& state, bool front_lit, bool learned) {
  const Scene& s = scene();
  imaging::DetectParams p;
  p.r_min_px = 0.85 * 12.2;
  p.r_max_px = 1.15 * 12.2;
  p.refinement = imaging::Refinement::Model;
  const cv::Mat& img = front_lit ? s.front_lit : s.back_lit;
  FrameDetections fd;
  imaging::Detector warm(p);
  if (learned) fd = warm.detect(img, 0);
  for (auto _ : state) {
    if (learned) {
      fd = warm.detect(img, 0);
    } else {
      imaging::Detector fresh(p);
      fd = fresh.detect(img, 0);
    }
    benchmark::DoNotOptimize(fd.detections.data());
  }
  const auto score = synth::score_detections({fd}, s.truth, img.cols, img.rows);
  state.counters["disks"] = static_cast<double>(fd.detections.size());
  state.counters["recall"] = score.recall;
  state.counters["rmse_px"] = score.rmse_px;
}

// Track-guided frames (mode fast between full detections): every disk refined
// near an expected position (the truth moved by 0.3 px, as a constant-velocity
// prediction at 500 fps is off), the unexplained pixels searched; 24 rays.
// The first, full, detection is done before timing.
void run_guided(benchmark::State& state, int threads) {
  const Scene& s = scene();
  imaging::DetectParams p;
  p.r_min_px = 0.85 * 12.2;
  p.r_max_px = 1.15 * 12.2;
  imaging::apply_mode(p, imaging::DetectMode::Fast);
  p.full_detect_every = 1 << 30;
  std::vector<Detection> expected;
  for (const auto& d : s.disks) expected.push_back({d.x + 0.3, d.y - 0.2, d.r, 1.0});
  imaging::Detector det(p, nullptr, threads);
  std::int64_t frame = 0;
  FrameDetections fd = det.detect_guided(s.back_lit, frame++, expected);
  for (auto _ : state) {
    fd = det.detect_guided(s.back_lit, frame++, expected);
    benchmark::DoNotOptimize(fd.detections.data());
  }
  fd.frame = 0;  // the truth's frame
  const auto score = synth::score_detections({fd}, s.truth, s.back_lit.cols, s.back_lit.rows);
  // Where a guided frame's time goes (wall ms per frame, Detector's report).
  const auto g = det.guided();
  const double per_frame_ms = 1e3 / static_cast<double>(std::max<std::int64_t>(1, g.guided_frames));
  state.counters["refine_ms"] = g.refine_s * per_frame_ms;
  state.counters["search_ms"] = g.search_s * per_frame_ms;
  state.counters["crops_ms"] = g.crops_s * per_frame_ms;
  state.counters["merge_ms"] = g.merge_s * per_frame_ms;
  state.counters["disks"] = static_cast<double>(fd.detections.size());
  state.counters["recall"] = score.recall;
  state.counters["rmse_px"] = score.rmse_px;
}

// The independent crystal's frame 1 and its true centres (gt.csv: frame, id, x_px, y_px, r_px).
struct Crystal {
  cv::Mat first, frame;
  PixelTracks truth;
};

const Crystal& crystal() {
  static const Crystal c = [] {
    Crystal out;
    const auto dir = std::filesystem::path(PTV_SOURCE_DIR) / "tests/data/independent/backlit_dense";
    out.first = cv::imread((dir / "frame_00000.png").string(), cv::IMREAD_GRAYSCALE);
    out.frame = cv::imread((dir / "frame_00001.png").string(), cv::IMREAD_GRAYSCALE);
    std::ifstream in(dir / "gt.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream row(line);
      std::int64_t frame = 0, id = 0;
      double x = 0, y = 0, r = 0;
      if (row >> frame >> id >> x >> y >> r && frame == 1) out.truth.push_back({0, id, x, y, r, 1.0});
    }
    if (out.first.empty() || out.frame.empty() || out.truth.empty())
      throw std::runtime_error("bench_imaging: cannot read the independent crystal in " + dir.string());
    return out;
  }();
  return c;
}

void hough_crystal(benchmark::State& state) {
  const Crystal& c = crystal();
  imaging::DetectParams p;
  p.r_min_px = 0.85 * 12.21;
  p.r_max_px = 1.15 * 12.21;
  p.refinement = imaging::Refinement::None;
  p.second_pass = false;
  FrameDetections fd;
  for (auto _ : state) {
    fd = imaging::detect(c.frame, 0, p);
    benchmark::DoNotOptimize(fd.detections.data());
  }
  state.counters["disks"] = static_cast<double>(fd.detections.size());
}

// A guided frame of the model (mode fast, the model decided on frame 0): every
// particle fitted on rays near where it is expected (its true place moved by
// 0.3 px), new ones searched for in what the fit leaves unexplained.
void guided_model_crystal(benchmark::State& state, int threads) {
  const Crystal& c = crystal();
  imaging::DetectParams p;
  p.r_min_px = 0.85 * 12.21;
  p.r_max_px = 1.15 * 12.21;
  imaging::apply_mode(p, imaging::DetectMode::Fast);
  p.full_detect_every = 1 << 30;
  imaging::Detector det(p, nullptr, threads);
  std::int64_t frame = 0;
  FrameDetections fd = det.detect_guided(c.first, frame++, {});
  if (det.params().refinement != imaging::Refinement::Model) state.SkipWithError("the model was not decided");
  std::vector<Detection> expected;
  for (const auto& t : c.truth) expected.push_back({t.x + 0.3, t.y - 0.2, t.r, 1.0});
  for (auto _ : state) {
    fd = det.detect_guided(c.frame, frame++, expected);
    benchmark::DoNotOptimize(fd.detections.data());
  }
  fd.frame = 0;
  const auto score = synth::score_detections({fd}, c.truth, c.frame.cols, c.frame.rows);
  const auto g = det.guided();
  const double per_frame_ms = 1e3 / static_cast<double>(std::max<std::int64_t>(1, g.guided_frames));
  state.counters["refine_ms"] = g.refine_s * per_frame_ms;
  state.counters["search_ms"] = g.search_s * per_frame_ms;
  state.counters["crops_ms"] = g.crops_s * per_frame_ms;
  state.counters["disks"] = static_cast<double>(fd.detections.size());
  state.counters["recall"] = score.recall;
  state.counters["rmse_px"] = score.rmse_px;
}

void BM_HoughOnly(benchmark::State& st) { run(st, imaging::Refinement::None, false, false); }
void BM_HoughTwoPasses(benchmark::State& st) { run(st, imaging::Refinement::None, false, true); }
void BM_Centroid(benchmark::State& st) { run(st, imaging::Refinement::Centroid, false, true); }
void BM_Outline(benchmark::State& st) { run(st, imaging::Refinement::Outline, false, true); }
void BM_OutlineOnePass(benchmark::State& st) { run(st, imaging::Refinement::Outline, false, false); }
void BM_OutlineFrontLit(benchmark::State& st) { run(st, imaging::Refinement::Outline, true, true); }

void BM_Guided(benchmark::State& st) { run_guided(st, 1); }
void BM_Guided2Threads(benchmark::State& st) { run_guided(st, 2); }

BENCHMARK(BM_HoughOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Guided)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Guided2Threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_HoughTwoPasses)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Centroid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Outline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OutlineOnePass)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OutlineFrontLit)->Unit(benchmark::kMillisecond);
void BM_Model(benchmark::State& st) { run_model(st, false, true); }
void BM_ModelFirstFrame(benchmark::State& st) { run_model(st, false, false); }
void BM_ModelFrontLit(benchmark::State& st) { run_model(st, true, true); }
void BM_ModelFrontLitFirstFrame(benchmark::State& st) { run_model(st, true, false); }
BENCHMARK(BM_Model)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModelFirstFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModelFrontLit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModelFrontLitFirstFrame)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_HoughOnlyCrystal(benchmark::State& st) { hough_crystal(st); }
void BM_GuidedModelCrystal(benchmark::State& st) { guided_model_crystal(st, 1); }
void BM_GuidedModelCrystal2Threads(benchmark::State& st) { guided_model_crystal(st, 2); }
BENCHMARK(BM_HoughOnlyCrystal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GuidedModelCrystal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GuidedModelCrystal2Threads)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
