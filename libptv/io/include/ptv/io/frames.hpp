#pragma once
// Frame sources: a folder of images, a video file, or a Photron .cih/.cihx +
// .mraw recording, all read one frame at a time (memory stays flat).
//
// Frames are single channel, at the depth they were stored with (CV_8U or
// CV_16U). Colour input is reduced to one channel chosen by the caller
// (OpenCV stores colour as BGR: "red" is channel 2).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ptv::io {

/// One frame of a sequence.
struct Frame {
  std::int64_t index = 0;  ///< frame number in the source sequence (0-based, before selection)
  cv::Mat image;           ///< single channel CV_8U or CV_16U, as stored
  std::string origin;      ///< file name, or "video.mp4#12" / "run.mraw#12"
};

/// What a source holds, known when it is opened.
struct FrameSourceInfo {
  int width = 0, height = 0;    ///< px
  int bit_depth = 8;            ///< significant bits per pixel (8, 12, 16...); CV_16U holds 9..16
  std::optional<double> fps;    ///< frames per second from the file (video, Photron), if known
  std::int64_t frame_count = -1;  ///< frames after selection; -1 unknown
  std::string kind;             ///< "image-folder", "video", "photron"
  std::string description;      ///< one human-readable line (path, counts, header facts)
  std::string last_origin;      ///< origin of the last selected frame ("" if unknown); for video from the container's count
};

/// Which frames to read: first, first+step, ... up to last (inclusive).
struct FrameSelection {
  std::int64_t first = 0;             ///< index of the first frame read, >= 0
  std::optional<std::int64_t> last;   ///< inclusive; none = to the end
  std::int64_t step = 1;              ///< >= 1
};

/// What to do with a frame that cannot be decoded (a corrupt or truncated
/// image file, a JPEG whose data libjpeg had to patch up, a video frame the
/// decoder dropped): stop with an InputError naming the frame (the default),
/// or skip it and record it in FrameSource::skipped().
enum class OnBadFrame { error, skip };
/// "error" or "skip"; ConfigError naming `where` otherwise.
OnBadFrame parse_on_bad_frame(const std::string& text, const std::string& where);
const char* to_string(OnBadFrame policy);

struct FrameSourceOptions {
  std::string channel = "grey";  ///< grey|red|green|blue, used for colour input only
  FrameSelection selection;
  OnBadFrame on_bad_frame = OnBadFrame::error;
};

/// A frame passed over under OnBadFrame::skip.
struct SkippedFrame {
  std::int64_t index = 0;  ///< frame number in the source (as Frame::index)
  std::string origin;      ///< file name, or "video.mp4#12"
  std::string reason;      ///< the decoder's complaint
};

/// The most pixels one frame may have (16384 x 16384): far beyond any camera,
/// small enough that a frame and its float copies fit in memory. Headers that
/// claim more are refused before anything is allocated.
inline constexpr std::int64_t kMaxFramePixels = std::int64_t{1} << 28;

/// An image file as its first bytes describe it: the format by content ("png",
/// "jpeg", "bmp", "tiff"; never by the name's extension) and, for PNG and BMP,
/// the size in px (0 for JPEG and TIFF, whose decoders check it).
struct ImageHeader {
  std::string format;
  int width = 0, height = 0;
};
/// InputError naming the file for one that is not a regular file, is empty, is
/// none of the four formats, or states more than kMaxFramePixels px (a 431 KB
/// PNG of 20000 x 20000 px took 147 s and 11 GB to decode).
ImageHeader read_image_header(const std::filesystem::path& file);

/// A stream of frames. next() fills `out` and returns true, or returns false at the end.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const FrameSourceInfo& info() const = 0;
  /// false at end
  virtual bool next(Frame& out) = 0;
  /// Frames skipped so far (OnBadFrame::skip), in stream order.
  const std::vector<SkippedFrame>& skipped() const { return skipped_; }

 protected:
  std::vector<SkippedFrame> skipped_;
};

/// Parses "FIRST[:LAST[:STEP]]" (LAST inclusive; any part may be empty: "10:",
/// ":99", "::2"); "" selects everything. Throws ConfigError naming `where`.
FrameSelection parse_frame_selection(const std::string& text, const std::string& where);

/// Opens a folder of images (png,tif,tiff,bmp,jpg,jpeg; natural numeric order:
/// f2 < f10; other files ignored), one image file (a one-frame sequence), a
/// video file (OpenCV videoio), or a Photron
/// .cih/.cihx (the .mraw beside it, same stem). Streaming: one frame in memory at
/// a time. Throws InputError (bad or inconsistent data, naming the file) or
/// ConfigError (bad options: channel, selection).
std::unique_ptr<FrameSource> open_frames(const std::filesystem::path& input, const FrameSourceOptions& options = {});

/// Natural order of names: digit runs compare as numbers ("f2" < "f10"), other
/// characters as themselves. Exposed for tests and for other listings.
bool natural_less(const std::string& a, const std::string& b);

}  // namespace ptv::io
