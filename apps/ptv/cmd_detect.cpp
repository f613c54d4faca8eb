// ptv detect: particle detection only (no linking), for checking detection on
// footage before tracking. Writes detections.csv (frame,x,y,r,quality; pixels),
// detect.json (parameters, source, counts) and, with --overlay, PNGs of the
// first frames with the detected circles drawn on them.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/io/frames.hpp"

namespace {

struct Options {
  std::string input, radius_px, channel, method, polarity, frames;
  std::optional<double> min_quality;
  bool overlay = false;
  int overlay_frames = 5;
  ptv::cli::CalibrationFlags cal;
  ptv::cli::OutputFlags out;
} opt;

std::array<double, 2> parse_pair(const std::string& text, const std::string& flag) {
  const auto comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument(text);
    std::size_t u1 = 0, u2 = 0;
    const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
    const double lo = std::stod(a, &u1), hi = std::stod(b, &u2);
    if (u1 != a.size() || u2 != b.size()) throw std::invalid_argument(text);
    if (!(lo > 0 && hi >= lo && std::isfinite(hi))) throw std::invalid_argument(text);
    return {lo, hi};
  } catch (const std::exception&) {
    throw ptv::ConfigError(ptv::describe(flag, "expected MIN,MAX with 0 < MIN <= MAX (px), got '" + text + "'"));
  }
}

ptv::io::FrameSelection parse_frames(const std::string& text) {
  ptv::io::FrameSelection s;
  if (text.empty()) return s;
  std::vector<long long> v;
  std::size_t pos = 0;
  try {
    while (true) {
      const auto next = text.find(':', pos);
      const std::string piece = text.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
      std::size_t used = 0;
      v.push_back(std::stoll(piece, &used));
      if (used != piece.size()) throw std::invalid_argument(piece);
      if (next == std::string::npos) break;
      pos = next + 1;
    }
  } catch (const std::exception&) {
    v.clear();
  }
  if (v.empty() || v.size() > 3 || v[0] < 0 || (v.size() > 1 && v[1] < v[0]) || (v.size() == 3 && v[2] < 1))
    throw ptv::ConfigError(ptv::describe("--frames", "expected FIRST[:LAST[:STEP]] with 0 <= FIRST <= LAST, STEP >= 1, got '" + text + "'"));
  s.first = v[0];
  if (v.size() > 1) s.last = v[1];
  if (v.size() > 2) s.step = v[2];
  return s;
}

// A single image file as a one-frame source (io::open_frames reads folders,
// videos and Photron recordings).
class SingleImage : public ptv::io::FrameSource {
 public:
  SingleImage(const std::string& path, const std::string& channel) {
    image_ = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (image_.empty()) throw ptv::InputError(ptv::describe(path, "cannot read this image"));
    if (image_.channels() == 3 || image_.channels() == 4) {
      if (channel == "grey" || channel == "gray") {
        cv::cvtColor(image_, image_, image_.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
      } else if (channel == "red" || channel == "green" || channel == "blue") {
        cv::extractChannel(image_, image_, channel == "blue" ? 0 : channel == "green" ? 1 : 2);  // BGR order
      } else {
        throw ptv::ConfigError(ptv::describe("--channel", "must be grey, red, green or blue, got '" + channel + "'"));
      }
    }
    info_.width = image_.cols;
    info_.height = image_.rows;
    info_.bit_depth = image_.depth() == CV_16U ? 16 : 8;
    info_.frame_count = 1;
    info_.kind = "image";
    info_.description = path + ": one image, " + std::to_string(image_.cols) + " x " + std::to_string(image_.rows) +
                        " px, channel " + channel;
    origin_ = std::filesystem::path(path).filename().string();
  }
  const ptv::io::FrameSourceInfo& info() const override { return info_; }
  bool next(ptv::io::Frame& out) override {
    if (done_) return false;
    out.index = 0;
    out.image = image_;
    out.origin = origin_;
    done_ = true;
    return true;
  }

 private:
  cv::Mat image_;
  ptv::io::FrameSourceInfo info_;
  std::string origin_;
  bool done_ = false;
};

bool is_image_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::filesystem::is_regular_file(path) &&
         (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" || ext == ".bmp");
}

// 8-bit BGR view of a frame (16-bit scaled by its own maximum) with circles.
cv::Mat overlay(const cv::Mat& image, const std::vector<ptv::Detection>& dets) {
  cv::Mat grey8;
  if (image.depth() == CV_8U) {
    grey8 = image;
  } else {
    double mx = 0;
    cv::minMaxLoc(image, nullptr, &mx);
    image.convertTo(grey8, CV_8U, mx > 0 ? 255.0 / mx : 1.0);
  }
  cv::Mat bgr;
  cv::cvtColor(grey8, bgr, cv::COLOR_GRAY2BGR);
  constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px
  auto fx = [](double v) { return static_cast<int>(std::lround(v * (1 << kShift))); };
  const int thick = std::max(1, static_cast<int>(std::lround(image.cols / 800.0)));
  for (const auto& d : dets) {
    // Green: quality >= 0.6; yellow below (still kept, above min_quality).
    const cv::Scalar colour = d.quality >= 0.6 ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 220, 255);
    cv::circle(bgr, {fx(d.x), fx(d.y)}, fx(d.r), colour, thick, cv::LINE_AA, kShift);
    cv::drawMarker(bgr, {static_cast<int>(std::lround(d.x)), static_cast<int>(std::lround(d.y))}, cv::Scalar(0, 0, 255),
                   cv::MARKER_CROSS, 5, 1);
  }
  return bgr;
}

void run() {
  ptv::Config config;
  const ptv::calib::Calibration calibration = opt.cal.calibration(config);
  ptv::imaging::DetectParams params = ptv::imaging::detect_params(config, calibration);
  if (!opt.radius_px.empty()) {
    const auto r = parse_pair(opt.radius_px, "--radius-px");
    params.r_min_px = r[0];
    params.r_max_px = r[1];
  }
  if (!opt.method.empty()) params.refinement = ptv::imaging::parse_refinement(opt.method, "--method");
  if (!opt.polarity.empty()) params.polarity = ptv::imaging::parse_polarity(opt.polarity, "--polarity");
  if (opt.min_quality) params.min_quality = *opt.min_quality;
  ptv::imaging::validate(params);

  ptv::io::FrameSourceOptions fo;
  fo.channel = opt.channel.empty() ? config.get_string("frames.channel", "grey") : opt.channel;
  fo.selection = parse_frames(opt.frames);
  std::unique_ptr<ptv::io::FrameSource> source;
  if (is_image_file(opt.input))
    source = std::make_unique<SingleImage>(opt.input, fo.channel);
  else
    source = ptv::io::open_frames(opt.input, fo);
  const auto& info = source->info();

  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite);
  std::ofstream csv(out.file("detections.csv"));
  if (!csv) throw ptv::InputError("ptv detect: cannot write " + out.file("detections.csv").string());
  csv.precision(17);
  csv << "frame,x,y,r,quality\n";
  std::fprintf(stderr, "ptv detect: %s\n  radius %.2f..%.2f px, method %s, polarity %s, min_quality %.2f\n",
               info.description.c_str(), params.r_min_px, params.r_max_px,
               ptv::imaging::to_string(params.refinement).c_str(), ptv::imaging::to_string(params.polarity).c_str(),
               params.min_quality);

  ptv::Progress progress("detect", info.frame_count, "frames", !opt.out.quiet);
  ptv::io::Frame frame;
  std::int64_t n_frames = 0, n_dets = 0;
  nlohmann::json per_frame = nlohmann::json::array();
  std::vector<ptv::Detection> previous;  // seeds for the next frame when [detect] seed_from_previous
  while (source->next(frame)) {
    const auto fd = ptv::imaging::detect(frame.image, frame.index, params, &calibration.masks, previous);
    if (params.seed_from_previous) previous = fd.detections;
    for (const auto& d : fd.detections) csv << fd.frame << ',' << d.x << ',' << d.y << ',' << d.r << ',' << d.quality << '\n';
    if (opt.overlay && n_frames < opt.overlay_frames) {
      char name[64];
      std::snprintf(name, sizeof name, "overlay_%06lld.png", static_cast<long long>(frame.index));
      if (!cv::imwrite(out.file(name).string(), overlay(frame.image, fd.detections)))
        throw ptv::InputError("ptv detect: cannot write " + out.file(name).string());
    }
    per_frame.push_back({{"frame", fd.frame}, {"origin", frame.origin}, {"detections", fd.detections.size()}});
    n_dets += static_cast<std::int64_t>(fd.detections.size());
    progress.update(++n_frames);
  }
  progress.finish();
  csv.close();
  if (!csv) throw ptv::InputError("ptv detect: error writing detections.csv");
  if (n_frames == 0) throw ptv::InputError("ptv detect: " + opt.input + ": no frames read (check --frames)");

  nlohmann::json meta = {
      {"source", opt.input},
      {"source_description", info.description},
      {"channel", fo.channel},
      {"frames", n_frames},
      {"detections", n_dets},
      {"params",
       {{"r_min_px", params.r_min_px},
        {"r_max_px", params.r_max_px},
        {"method", ptv::imaging::to_string(params.refinement)},
        {"polarity", ptv::imaging::to_string(params.polarity)},
        {"min_quality", params.min_quality},
        {"min_dist_frac", params.min_dist_frac},
        {"hough_param1", params.hough_param1},
        {"hough_param2", params.hough_param2},
        {"second_pass", params.second_pass}}},
      {"per_frame", per_frame},
      {"config", config.to_json()}};
  ptv::write_text_atomic(out.file("detect.json"), meta.dump(2) + "\n");
  out.commit();
  std::printf("%lld frames, %lld detections (%.1f per frame) -> %s\n", static_cast<long long>(n_frames),
              static_cast<long long>(n_dets), static_cast<double>(n_dets) / n_frames, opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"detect", "Detect particles in frames (no linking): detections.csv, optional overlays",
                         [](CLI::App& sub) {
                           sub.add_option("input", opt.input, "image folder, video, single image, or Photron .cih/.cihx")
                               ->required();
                           ptv::cli::add_output_flags(sub, opt.out);
                           ptv::cli::add_calibration_flags(sub, opt.cal);
                           sub.add_option("--radius-px", opt.radius_px,
                                          "radius search range MIN,MAX in px (default: from the calibration +-15%)");
                           sub.add_option("--channel", opt.channel, "colour input: grey|red|green|blue (default grey)");
                           sub.add_option("--method", opt.method, "refinement: outline|centroid|none (default outline)");
                           sub.add_option("--polarity", opt.polarity, "auto|dark-on-bright|bright-on-dark (default auto)");
                           sub.add_option("--min-quality", opt.min_quality, "drop detections below this quality, [0,1] (default 0.3)");
                           sub.add_option("--frames", opt.frames, "FIRST[:LAST[:STEP]] frame selection (default all)");
                           sub.add_flag("--overlay", opt.overlay, "write overlay_NNNNNN.png with the circles drawn");
                           sub.add_option("--overlay-frames", opt.overlay_frames, "overlays for at most this many frames (default 5)");
                           sub.callback(run);
                         }}};

}  // namespace
