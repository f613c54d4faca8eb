// A video file read through OpenCV's videoio, decoded frame by frame.
#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "frame_sources.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"

namespace ptv::io::detail {
namespace {

std::string backend_list() {
  std::string s;
  for (auto b : cv::videoio_registry::getStreamBackends()) s += (s.empty() ? "" : ", ") + cv::videoio_registry::getBackendName(b);
  return s.empty() ? "none" : s;
}

// A frame that does not decode is not always an error the caller sees: FFmpeg
// (through OpenCV) either ends the stream at it (read() false, although more
// frames follow) or drops it and hands out the next one. Both would shift
// every later frame's number, and so its time. Frames are therefore numbered
// by the decoder's timestamp where the video has one (round(t * fps)), a read
// that fails before the container's frame count is retried to see whether the
// video goes on, and every frame so lost is reported (OnBadFrame).
class Video final : public FrameSource {
 public:
  Video(const std::filesystem::path& file, const FrameSourceOptions& o)
      : file_(file), name_(file.filename().string()), channel_(check_channel(o.channel)),
        skip_bad_(o.on_bad_frame == OnBadFrame::skip) {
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
    if (std::isfinite(reported) && reported > 0) reported_count_ = static_cast<std::int64_t>(std::llround(reported));
    const double fps = cap_.get(cv::CAP_PROP_FPS);
    if (std::isfinite(fps) && fps > 0) info_.fps = fps;
    plan_ = plan_selection(o.selection, -1, file.string());
    // Frames before the first selected one are grabbed (decoded, not
    // converted); seeking by CAP_PROP_POS_FRAMES is not frame-exact for every codec.
    position_ = plan_.first;
    if (!read_selected(pending_))
      throw ConfigError(describe(file.string(), "frame selection: first frame " + std::to_string(plan_.first) +
                                                    " is past the end (the video has " + std::to_string(decoded_ + 1) +
                                                    " frames)"));
    have_pending_ = true;
    info_.kind = "video";
    info_.width = pending_.cols;
    info_.height = pending_.rows;
    info_.bit_depth = pending_.depth() == CV_16U ? 16 : 8;
    if (reported_count_) {
      std::int64_t end = *reported_count_ - 1;
      if (plan_.last && *plan_.last < end) end = *plan_.last;
      info_.frame_count = end >= plan_.first ? (end - plan_.first) / plan_.step + 1 : 0;
      if (info_.frame_count > 0) info_.last_origin = name_ + "#" + std::to_string(plan_.first + (info_.frame_count - 1) * plan_.step);
    }
    info_.description = file.string() + ": video (" + cap_.getBackendName() + "), " + std::to_string(info_.width) + "x" +
                        std::to_string(info_.height) + ", " +
                        (reported_count_ ? std::to_string(*reported_count_) : std::string("unknown")) +
                        " frames reported" + (info_.fps ? ", " + format_sig(*info_.fps, 10) + " fps" : std::string());
  }

  const FrameSourceInfo& info() const override { return info_; }

  bool next(Frame& out) override {
    cv::Mat image;
    if (have_pending_) {
      image = pending_;
      pending_.release();
      have_pending_ = false;
    } else {
      if (!read_selected(image)) return false;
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
  bool selected(std::int64_t k) const { return k >= plan_.first && (k - plan_.first) % plan_.step == 0; }

  // Reads on to the next selected frame at or after position_ into `image` and
  // sets position_ to its number; false at the end of the video or selection.
  bool read_selected(cv::Mat& image) {
    for (;;) {
      const std::int64_t expected = decoded_ + 1;
      bool ok = cap_.grab();
      int failures = 0;
      while (!ok && reported_count_ && expected + failures < *reported_count_ && failures < kRetries) {
        ++failures;
        ok = cap_.grab();
      }
      if (!ok) return false;  // the end (or a bad last frame: indistinguishable from an estimated count)
      // Each failed grab consumed one frame's packet: at least that many are lost.
      const std::int64_t index = std::max(frame_number(expected), expected + failures);
      if (index > expected) lost(expected, index);
      decoded_ = index;
      if (plan_.last && index > *plan_.last) return false;
      if (index < position_ || !selected(index)) continue;
      cv::Mat raw;
      if (!cap_.retrieve(raw) || raw.empty())
        throw InputError(describe(file_.string(), "frame " + std::to_string(index) + " cannot be converted"));
      image = to_single_channel(raw, channel_);
      position_ = index;
      return true;
    }
  }

  // The number of the frame just grabbed, from its timestamp; `expected` when
  // the video has no usable timestamps.
  std::int64_t frame_number(std::int64_t expected) {
    const double ms = cap_.get(cv::CAP_PROP_POS_MSEC);
    if (expected == 0) first_ms_ = ms;
    if (!info_.fps || !std::isfinite(ms) || !std::isfinite(first_ms_) || ms <= first_ms_) return expected;
    const double k = std::round((ms - first_ms_) / 1000.0 * *info_.fps);
    return k > static_cast<double>(expected) && k < 1e15 ? static_cast<std::int64_t>(k) : expected;
  }

  // Frames [from, to) that the decoder did not deliver: those of the selection
  // are an InputError naming them, or (skip) are recorded in skipped_.
  void lost(std::int64_t from, std::int64_t to) {
    std::vector<std::int64_t> missing;
    for (std::int64_t k = from; k < to && missing.size() < 1000000; ++k)
      if (selected(k) && (!plan_.last || k <= *plan_.last)) missing.push_back(k);
    if (missing.empty()) return;
    if (!skip_bad_) {
      const std::string which = missing.size() == 1 ? "frame " + std::to_string(missing.front())
                                                    : std::to_string(missing.size()) + " frames from " +
                                                          std::to_string(missing.front());
      throw InputError(describe(file_.string(), which + " cannot be decoded (the decoder went from frame " +
                                                    std::to_string(from - 1) + " to " + std::to_string(to) +
                                                    "); pass " + option("on_bad_frame") + " skip to go on without it"));
    }
    for (std::int64_t k : missing) skipped_.push_back({k, name_ + "#" + std::to_string(k), "cannot be decoded"});
  }

  static constexpr int kRetries = 8;  // grabs tried past a failure before calling it the end

  std::filesystem::path file_;
  std::string name_, channel_;
  bool skip_bad_ = false;
  cv::VideoCapture cap_;
  SelectionPlan plan_;
  std::int64_t position_ = 0;  // number of the next frame to hand out (next()), then of the one found
  std::int64_t decoded_ = -1;  // number of the last frame grabbed from the decoder
  std::optional<std::int64_t> reported_count_;  // the container's frame count
  double first_ms_ = 0;                          // timestamp of frame 0, ms
  cv::Mat pending_;
  bool have_pending_ = false;
  FrameSourceInfo info_;
};

}  // namespace

std::unique_ptr<FrameSource> open_video(const std::filesystem::path& file, const FrameSourceOptions& o) {
  return std::make_unique<Video>(file, o);
}

}  // namespace ptv::io::detail
