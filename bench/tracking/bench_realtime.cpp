// bench_realtime: can `ptv track --mode fast` keep up with the camera?
//
// The paper's camera: 832 x 880 px, 8 bits, 500 fps, 6.35 mm beads at
// 0.26 mm/px (r = 12.2 px), a dense flowing packing (synth::flow_tracks, phi
// 0.8, ~1200 disks in view, grains entering from the top), rendered back-lit
// with noise and written as a Photron .cih/.mraw pair. In one process:
//   - the baseline: plain cv::HoughCircles on every frame (read from the
//     .mraw, same radius range), no refinement, no linking;
//   - pipeline::track_footage (reading + detection + linking, what `ptv
//     track` runs) in each mode.
// Reported: frames/s of each (wall, this process), the ratio to the baseline,
// detection recall / RMSE against the truth and link recall. Compare within
// one run: the machine's speed cancels in the ratios.
//
// Peak memory: --repeat-to M plays the rendered frames forward and backward
// (0..N-1, N-2..1, ...) into an M-frame file and reports the peak resident set
// size while tracking it (VmHWM, reset before each run; scores are then not
// computed: the truth is of one pass).
// With --out DIR the tracks are streamed to DIR/MODE/{tracks.csv,tracks.h5,run.json}
// (pipeline::track_footage_to, what `ptv track` runs) instead of kept in memory.
//
// With --footage DIR --truth CSV the same table is made, in the same run, on
// footage that was not rendered here (an image folder of 8-bit frames with its
// true positions: frame,id,x_px,y_px,r_px, e.g. tests/data/independent/*): its
// frames are played forward and backward into an N-frame .cih/.mraw, the truth
// mapped likewise, and each mode's frames/s is given as a ratio to the same
// mode on the rendered footage.
//
//   bench_realtime [--frames N] [--modes auto,fast,balanced] [--threads T] [--repeat-to M [--out DIR]] [--keep DIR]
//                  [--footage DIR --truth CSV]
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "ptv/core/csv.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/io/photron_writer.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/synth/score.hpp"

namespace fs = std::filesystem;
using namespace ptv;
using Clock = std::chrono::steady_clock;

namespace {

struct Args {
  int frames = 300;
  std::vector<std::string> modes = {"auto", "fast", "balanced"};
  std::string keep;
  int threads = 1;
  std::int64_t repeat_to = 0;
  std::string out;  // --out: stream the --repeat-to run's tracks here
  std::string footage, truth;  // --footage DIR --truth CSV: footage not rendered here
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw ConfigError("bench_realtime: " + s + " needs a value");
      return argv[++i];
    };
    if (s == "--frames") {
      a.frames = std::stoi(value());
    } else if (s == "--modes") {
      a.modes.clear();
      std::string list = value(), item;
      for (char c : list + ",")
        if (c == ',') {
          if (!item.empty()) a.modes.push_back(item);
          item.clear();
        } else {
          item += c;
        }
    } else if (s == "--threads") {
      a.threads = std::stoi(value());
    } else if (s == "--repeat-to") {
      a.repeat_to = std::stoll(value());
    } else if (s == "--keep") {
      a.keep = value();
    } else if (s == "--out") {
      a.out = value();
    } else if (s == "--footage") {
      a.footage = value();
    } else if (s == "--truth") {
      a.truth = value();
    } else {
      throw ConfigError("bench_realtime: unknown argument " + s + " (--frames N, --modes a,b, --threads T, --repeat-to M, --out DIR, --keep DIR, --footage DIR --truth CSV)");
    }
  }
  if (a.frames < 10) throw ConfigError("bench_realtime: --frames must be >= 10");
  if (!a.out.empty() && a.repeat_to <= 0) throw ConfigError("bench_realtime: --out needs --repeat-to");
  if (a.footage.empty() != a.truth.empty()) throw ConfigError("bench_realtime: --footage and --truth go together");
  return a;
}

// The frames of `cih` played forward and backward into an `total`-frame file.
fs::path ping_pong(const fs::path& cih, std::int64_t total, int w, int h) {
  std::vector<cv::Mat> frames;
  {
    auto source = io::open_frames(cih, {});
    io::Frame f;
    while (source->next(f)) frames.push_back(f.image.clone());
  }
  const fs::path out = fs::path(cih).replace_filename("long.cih");
  io::PhotronWriter writer(out, w, h, 8, 500.0);
  const auto n = static_cast<std::int64_t>(frames.size()), period = 2 * (n - 1);
  for (std::int64_t k = 0; k < total; ++k) {
    const std::int64_t q = k % period;
    writer.add(frames[static_cast<std::size_t>(q < n ? q : period - q)]);
  }
  writer.finish();
  return out;
}

// Source frame of output frame k when n frames are played forward and backward.
std::int64_t ping_pong_index(std::int64_t k, std::int64_t n) {
  if (n < 2) return 0;
  const std::int64_t period = 2 * (n - 1), q = k % period;
  return q < n ? q : period - q;
}

// An image folder played forward and backward into a `total`-frame .cih/.mraw
// in `dir`, and its truth (frame,id,x_px,y_px,r_px) mapped to the new frames.
fs::path given_footage(const std::string& folder, const std::string& truth_csv, std::int64_t total, const fs::path& dir,
                       PixelTracks& truth, int& w, int& h) {
  std::vector<cv::Mat> frames;
  std::vector<std::int64_t> index;
  {
    auto source = io::open_frames(folder, {});
    io::Frame f;
    while (source->next(f)) {
      frames.push_back(f.image.clone());
      index.push_back(f.index);
    }
  }
  if (frames.empty()) throw InputError("bench_realtime: " + folder + ": no frames");
  if (frames.front().depth() != CV_8U) throw InputError("bench_realtime: " + folder + ": 8-bit frames expected");
  w = frames.front().cols;
  h = frames.front().rows;
  std::map<std::int64_t, std::vector<PixelTrackPoint>> by_frame;
  {
    csv::Reader in(truth_csv);
    const std::size_t fr = in.require("frame"), id = in.require("id"), x = in.require("x_px"), y = in.require("y_px"),
                      r = in.require("r_px");
    while (in.next())
      by_frame[static_cast<std::int64_t>(in.number(fr))].push_back(
          {static_cast<std::int64_t>(in.number(fr)), static_cast<std::int64_t>(in.number(id)), in.number(x),
           in.number(y), in.number(r), 1.0});
  }
  const fs::path out = dir / "given.cih";
  io::PhotronWriter writer(out, w, h, 8, 500.0);
  const auto n = static_cast<std::int64_t>(frames.size());
  for (std::int64_t k = 0; k < total; ++k) {
    const auto q = static_cast<std::size_t>(ping_pong_index(k, n));
    writer.add(frames[q]);
    for (PixelTrackPoint p : by_frame[index[q]]) {
      p.frame = k;
      truth.push_back(p);
    }
  }
  writer.finish();
  return out;
}

pipeline::TrackOptions track_options(const fs::path& input, const std::string& mode, int threads) {
  pipeline::TrackOptions o;
  o.input = input;
  o.quiet = true;
  o.detect.mode = mode;
  o.threads = threads;
  return o;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
}

// The peak resident set since reset_peak_rss() (VmHWM; Linux >= 4.0 resets it,
// and ru_maxrss with it, through /proc/self/clear_refs), MB. The process's peak
// before the reset includes the benchmark's own frames; this one, taken
// around a run, is the run's.
bool reset_peak_rss() {
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (!f) return false;
  const bool ok = std::fputs("5", f) >= 0;
  return std::fclose(f) == 0 && ok;
}
double peak_rss_since_reset_mb() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return std::nan("");
  char line[256];
  double kb = std::nan("");
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "VmHWM: %lf kB", &kb) == 1) break;
  std::fclose(f);
  return kb / 1024.0;
}

double hough_frames_per_s(const fs::path& cih, double r_min, double r_max, double* per_frame_seeds) {
  auto source = io::open_frames(cih, {});
  io::Frame frame;
  std::size_t seeds = 0;
  std::int64_t n = 0;
  const auto t0 = Clock::now();
  while (source->next(frame)) {
    std::vector<cv::Vec3f> circles;
    cv::HoughCircles(frame.image, circles, cv::HOUGH_GRADIENT, 1.0, 1.4 * r_min, 100, 15, static_cast<int>(r_min),
                     static_cast<int>(std::ceil(r_max)));
    seeds += circles.size();
    ++n;
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  *per_frame_seeds = static_cast<double>(seeds) / static_cast<double>(n);
  return static_cast<double>(n) / s;
}

}  // namespace

// The table of one footage: HoughCircles alone, then each mode; frames/s per mode.
std::vector<double> table(const std::string& label, const fs::path& cih, const PixelTracks& truth, int W, int H, double r,
                          const Args& args) {
  std::vector<double> rates;
  double seeds = 0;
  const double hough_fps = hough_frames_per_s(cih, 0.85 * r, 1.15 * r, &seeds);
  std::printf("footage (%s): %d frames, %dx%d px 8-bit .mraw, %.0f particles per frame in view\n", label.c_str(), args.frames, W, H, static_cast<double>(truth.size()) / args.frames);
  std::printf("%-22s %10s %10s %12s %10s %10s %8s %12s\n", "setting", "frames/s", "x_hough", "read_fps", "recall",
              "rmse_px", "links", "switches");
  std::printf("%-22s %10.1f %10.2f %12s %10s %10s %8s %12s\n", "hough-only (baseline)", hough_fps, 1.0, "-", "-", "-",
              "-", "-");
  for (const auto& mode : args.modes) {
    std::vector<FrameDetections> found;
    const auto t0 = Clock::now();
    const auto result = pipeline::track_footage(track_options(cih, mode, args.threads), [&](const io::Frame&, const FrameDetections& d) { found.push_back(d); });
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    const double fps = static_cast<double>(found.size()) / s;
    rates.push_back(fps);
    const auto score = synth::score_detections(found, truth, W, H);
    const auto links = synth::score_links(result.pixels, truth, W, H);
    const auto& timing = result.summary["timing"];
    std::printf("%-22s %10.1f %10.2f %12.1f %10.4f %10.4f %8.4f %12zu\n", ("track --mode " + mode).c_str(), fps,
                fps / hough_fps, timing["read_decode"]["frames_per_s"].get<double>(), score.recall, score.rmse_px,
                links.fraction_reproduced, links.identity_switches);
    if (result.summary.contains("guided")) {
      // Where a frame's time goes: wall ms per frame of each part (all frames).
      const auto& g = result.summary["guided"];
      const double n = static_cast<double>(found.size());
      std::printf("  ms/frame: read %.2f, guided refine %.2f, search %.2f, crops %.2f, merge %.2f, full passes %.2f, "
                  "rest (linking, tables) %.2f\n",
                  1e3 * timing["read_decode"]["seconds"].get<double>() / n, 1e3 * g["seconds"]["refine"].get<double>() / n,
                  1e3 * g["seconds"]["search"].get<double>() / n, 1e3 * g["seconds"]["crops"].get<double>() / n,
                  1e3 * g["seconds"]["merge"].get<double>() / n, 1e3 * g["seconds"]["full"].get<double>() / n,
                  1e3 * (timing["detect_link"]["seconds"].get<double>() -
                         (g["seconds"]["refine"].get<double>() + g["seconds"]["search"].get<double>() +
                          g["seconds"]["crops"].get<double>() + g["seconds"]["merge"].get<double>() +
                          g["seconds"]["full"].get<double>())) / n);
      std::printf("  guided: %s\n", g.dump().c_str());
    }
    if (result.summary.contains("decided"))
      for (const auto& line : result.summary["decided"]["lines"]) std::printf("  decided: %s\n", line.get<std::string>().c_str());
  }
  return rates;
}

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  const int W = 832, H = 880;
  const double r = 6.35 / 2 / 0.26;
  std::fprintf(stderr, "bench_realtime: making %d frames of flowing dense packing (%dx%d px, r %.1f px)...\n",
               args.frames, W, H, r);
  const PixelTracks truth = synth::flow_tracks(W, H, r, 0.8, args.frames, 4.0, 7);
  std::vector<std::int64_t> frame_numbers;
  const auto disks = synth::disks_by_frame(truth, &frame_numbers);
  const fs::path dir = args.keep.empty() ? fs::temp_directory_path() / ("bench_realtime_" + std::to_string(::getpid()))
                                         : fs::path(args.keep);
  fs::create_directories(dir);
  const fs::path cih = dir / "flow.cih";
  {
    synth::RenderOptions ro;
    ro.width = W;
    ro.height = H;
    ro.appearance.noise_sigma = 0.01;
    ro.seed = 7;
    io::PhotronWriter writer(cih, W, H, 8, 500.0);
    for (std::size_t k = 0; k < disks.size(); ++k) writer.add(synth::render_frame(disks[k], ro, frame_numbers[k]));
    writer.finish();
  }
  if (!args.keep.empty()) synth::write_truth_csv(truth, dir / "truth.csv");

  if (args.repeat_to > 0) {
    const fs::path long_cih = ping_pong(cih, args.repeat_to, W, H);
    std::printf("peak RSS before tracking: %.0f MB\n", peak_rss_mb());
    for (const auto& mode : args.modes) {
      const bool reset = reset_peak_rss();
      const auto t0 = Clock::now();
      std::size_t points = 0;
      if (args.out.empty()) {
        points = pipeline::track_footage(track_options(long_cih, mode, args.threads)).pixels.size();
      } else {
        OutputDir out(fs::path(args.out) / mode, /*overwrite=*/true);
        points = pipeline::track_footage_to(track_options(long_cih, mode, args.threads), out)
                     .summary.at("track_points")
                     .get<std::size_t>();
        out.commit();
      }
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      std::printf("track --mode %s, %lld frames (ping-pong of %d), %s: %.1f frames/s, %zu track points, peak RSS %.0f MB "
                  "(%s)\n",
                  mode.c_str(), static_cast<long long>(args.repeat_to), args.frames,
                  args.out.empty() ? "tracks in memory" : ("streamed to " + args.out).c_str(),
                  static_cast<double>(args.repeat_to) / s, points, reset ? peak_rss_since_reset_mb() : peak_rss_mb(),
                  reset ? "while tracking" : "process, with the frames made before");
    }
    if (args.keep.empty()) fs::remove_all(dir);
    return 0;
  }

  const auto own = table("rendered here", cih, truth, W, H, r, args);
  if (!args.footage.empty()) {
    PixelTracks given_truth;
    int gw = 0, gh = 0;
    const fs::path given = given_footage(args.footage, args.truth, args.frames, dir, given_truth, gw, gh);
    std::printf("\n");
    const auto other = table(args.footage + " (played forward and backward)", given, given_truth, gw, gh, r, args);
    std::printf("frames/s on the given footage / on the rendered footage, same mode, same run:");
    for (std::size_t k = 0; k < args.modes.size(); ++k)
      std::printf(" %s %.2f", args.modes[k].c_str(), other[k] / own[k]);
    std::printf("\n");
  }
  std::printf("threads: %d; ", args.threads);
  std::printf("frames/s: wall time of track_footage over the whole sequence (reading + detection + linking) in this "
              "process; x_hough: ratio to plain HoughCircles per frame in the same process\n");
  if (args.keep.empty()) fs::remove_all(dir);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_realtime: %s\n", e.what());
  return 1;
}
