// ptv detect: particle detection only (no linking), for checking detection on
// footage before tracking. Writes detections.csv (frame,x,y,r,quality; pixels),
// detect.json (parameters, source, counts) and, with --overlay, PNGs of the
// first frames with the detected circles drawn on them.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/imaging/detector.hpp"
#include "ptv/io/frames.hpp"
#include "track_flags.hpp"

namespace {

struct Options {
  ptv::cli::TrackFlags track;
  ptv::cli::OutputFlags out;
} opt;

void run() {
  const ptv::pipeline::TrackOptions options = opt.track.options(opt.out.quiet);
  const ptv::Config& config = options.config;
  config.reject_unknown_keys(ptv::pipeline::config_keys());
  const ptv::calib::Calibration calibration = ptv::calib::apply(ptv::calib::load_calibration(config), options.calibration);
  const ptv::imaging::DetectParams params = ptv::pipeline::detection_params(config, calibration, options.detect);
  const ptv::io::FrameSourceOptions fo = ptv::pipeline::frame_options(options);
  auto source = ptv::io::open_frames(options.input, fo);
  const auto& info = source->info();

  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {options.input, opt.track.calibration.config_path});
  const auto overlays = ptv::cli::overlay_writer(opt.track.detect, out);
  std::ofstream csv(out.file("detections.csv"));
  if (!csv) throw ptv::InputError("ptv detect: cannot write " + out.file("detections.csv").string());
  csv.precision(17);
  csv << "frame,x,y,r,quality\n";
  if (!opt.out.quiet)
    std::fprintf(stderr, "ptv detect: %s\n  radius %.2f..%.2f px, method %s, polarity %s, min_quality %.2f\n",
                 info.description.c_str(), params.r_min_px, params.r_max_px,
                 ptv::imaging::to_string(params.refinement).c_str(), ptv::imaging::to_string(params.polarity).c_str(),
                 params.min_quality);

  ptv::Progress progress("detect", info.frame_count, "frames", !opt.out.quiet);
  ptv::io::Frame frame;
  std::int64_t n_frames = 0, n_dets = 0;
  nlohmann::json per_frame = nlohmann::json::array();
  std::vector<ptv::Detection> previous;  // seeds for the next frame when [detect] seed_from_previous
  ptv::imaging::Detector detector(params, &calibration.masks);
  while (source->next(frame)) {
    const auto fd = detector.detect(frame.image, frame.index, previous);
    if (n_frames == 0 && !opt.out.quiet)
      for (const auto& line : ptv::pipeline::decision_lines(detector))
        std::fprintf(stderr, "detect: %s\n", line.c_str());
    if (params.seed_from_previous) previous = fd.detections;
    for (const auto& d : fd.detections) csv << fd.frame << ',' << d.x << ',' << d.y << ',' << d.r << ',' << d.quality << '\n';
    if (overlays) overlays(frame, fd);
    per_frame.push_back({{"frame", fd.frame}, {"origin", frame.origin}, {"detections", fd.detections.size()}});
    n_dets += static_cast<std::int64_t>(fd.detections.size());
    progress.update(++n_frames);
  }
  progress.finish();
  csv.close();
  if (!csv) throw ptv::InputError("ptv detect: error writing detections.csv");
  if (n_frames == 0) throw ptv::InputError("ptv detect: " + opt.track.input + ": no frames read (check --frames)");

  nlohmann::json meta = {
      {"source", opt.track.input},
      {"source_description", info.description},
      {"channel", fo.channel},
      {"frames", n_frames},
      {"detections", n_dets},
      {"params",
       {{"r_min_px", detector.params().r_min_px},
        {"r_max_px", detector.params().r_max_px},
        {"method", ptv::imaging::to_string(detector.params().refinement)},
        {"polarity", ptv::imaging::to_string(params.polarity)},
        {"min_quality", params.min_quality},
        {"min_dist_frac", params.min_dist_frac},
        {"hough_param1", params.hough_param1},
        {"hough_param2", params.hough_param2},
        {"second_pass", params.second_pass}}},
      {"per_frame", per_frame},
      {"appearance", ptv::imaging::to_json(detector.appearance())},
      {"decided", detector.decisions()},
      {"config", config.to_json()}};
  ptv::write_text_atomic(out.file("detect.json"), ptv::json_text(meta, 2) + "\n");
  out.commit();
  std::printf("%lld frames, %lld detections (%.1f per frame) -> %s\n", static_cast<long long>(n_frames),
              static_cast<long long>(n_dets), static_cast<double>(n_dets) / n_frames, opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"detect", "Detect particles in frames (no linking): detections.csv, optional overlays",
                         [](CLI::App& sub) {
                           ptv::cli::add_track_flags(sub, opt.track, /*with_auto_scale=*/false);
                           ptv::cli::add_output_flags(sub, opt.out);
                           sub.callback(run);
                         }}};

}  // namespace
