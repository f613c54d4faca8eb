// A video file read through OpenCV's videoio, decoded frame by frame.
#include <cmath>

#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "frame_sources.hpp"
#include "ptv/core/error.hpp"

namespace ptv::io::detail {
namespace {

std::string backend_list() {
  std::string s;
  for (auto b : cv::videoio_registry::getStreamBackends()) s += (s.empty() ? "" : ", ") + cv::videoio_registry::getBackendName(b);
  return s.empty() ? "none" : s;
}

class Video final : public FrameSource {
 public:
  Video(const std::filesystem::path& file, const FrameSourceOptions& o)
      : file_(file), name_(file.filename().string()), channel_(check_channel(o.channel)) {
    // FFmpeg first (Debian's videoio has it; it reads mp4/avi frame-exactly and
    // quietly), then whatever other backend is built in.
    bool opened = false;
    if (cv::videoio_registry::hasBackend(cv::CAP_FFMPEG)) opened = cap_.open(file.string(), cv::CAP_FFMPEG) && cap_.isOpened();
    if (!opened) opened = cap_.open(file.string(), cv::CAP_ANY) && cap_.isOpened();
    if (!opened)
      throw InputError(describe(file.string(), "cannot open as a video (not an image folder, .cih/.cihx or a format "
                                               "the OpenCV video backends read; backends: " + backend_list() + ")"));
    // The container's frame count is an estimate for some formats, so the
    // selection is checked against it only by actually reaching the frames.
    const double reported = cap_.get(cv::CAP_PROP_FRAME_COUNT);
    plan_ = plan_selection(o.selection, -1, file.string());
    // Skip to the first selected frame with grab() (no decode); seeking by
    // CAP_PROP_POS_FRAMES is not frame-exact for every codec.
    for (std::int64_t i = 0; i < plan_.first; ++i)
      if (!cap_.grab())
        throw ConfigError(describe(file.string(), "frame selection: first frame " + std::to_string(plan_.first) +
                                                      " is past the end (the video has " + std::to_string(i) + " frames)"));
    position_ = plan_.first;
    if (!read_decoded(pending_))
      throw ConfigError(describe(file.string(), "frame selection: first frame " + std::to_string(plan_.first) +
                                                    " is past the end of the video"));
    have_pending_ = true;
    info_.kind = "video";
    info_.width = pending_.cols;
    info_.height = pending_.rows;
    info_.bit_depth = pending_.depth() == CV_16U ? 16 : 8;
    const double fps = cap_.get(cv::CAP_PROP_FPS);
    if (std::isfinite(fps) && fps > 0) info_.fps = fps;
    if (std::isfinite(reported) && reported > 0) {
      std::int64_t end = static_cast<std::int64_t>(std::llround(reported)) - 1;
      if (plan_.last && *plan_.last < end) end = *plan_.last;
      info_.frame_count = end >= plan_.first ? (end - plan_.first) / plan_.step + 1 : 0;
      if (info_.frame_count > 0) info_.last_origin = name_ + "#" + std::to_string(plan_.first + (info_.frame_count - 1) * plan_.step);
    }
    info_.description = file.string() + ": video (" + cap_.getBackendName() + "), " + std::to_string(info_.width) + "x" +
                        std::to_string(info_.height) + ", " +
                        (std::isfinite(reported) && reported > 0 ? std::to_string(std::llround(reported)) : std::string("unknown")) +
                        " frames reported" + (info_.fps ? ", " + format_sig(*info_.fps, 10) + " fps" : std::string());
  }

  const FrameSourceInfo& info() const override { return info_; }

  bool next(Frame& out) override {
    if (plan_.last && position_ > *plan_.last) return false;
    cv::Mat image;
    if (have_pending_) {
      image = pending_;
      pending_.release();
      have_pending_ = false;
    } else {
      for (std::int64_t i = 1; i < plan_.step; ++i)
        if (!cap_.grab()) return false;
      if (!read_decoded(image)) return false;
      if (image.cols != info_.width || image.rows != info_.height)
        throw InputError(describe(file_.string(), "frame " + std::to_string(position_) + " changes size"));
    }
    out.index = position_;
    out.image = image;
    out.origin = name_ + "#" + std::to_string(position_);
    position_ += plan_.step;
    return true;
  }

 private:
  bool read_decoded(cv::Mat& out) {
    cv::Mat raw;
    if (!cap_.read(raw) || raw.empty()) return false;
    out = to_single_channel(raw, channel_);
    return true;
  }

  std::filesystem::path file_;
  std::string name_, channel_;
  cv::VideoCapture cap_;
  SelectionPlan plan_;
  std::int64_t position_ = 0;
  cv::Mat pending_;
  bool have_pending_ = false;
  FrameSourceInfo info_;
};

}  // namespace

std::unique_ptr<FrameSource> open_video(const std::filesystem::path& file, const FrameSourceOptions& o) {
  return std::make_unique<Video>(file, o);
}

}  // namespace ptv::io::detail
