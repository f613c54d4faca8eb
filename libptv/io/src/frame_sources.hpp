#pragma once
// Internal: the concrete frame sources and the helpers they share.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "ptv/core/format.hpp"  // frame rates in descriptions: format_sig(fps, 10)
#include "ptv/io/frames.hpp"

namespace ptv::io::detail {

/// The frames a selection picks from a source of `total` frames (-1 unknown):
/// first, first+step, ... <= last. Throws ConfigError naming `where` when the
/// selection is impossible (first past the end, last < first, step < 1).
struct SelectionPlan {
  std::int64_t first = 0, step = 1;
  std::optional<std::int64_t> last;  ///< inclusive, clamped to the end when total is known
  std::int64_t count = -1;           ///< frames selected; -1 unknown
};
SelectionPlan plan_selection(const FrameSelection& s, std::int64_t total, const std::string& where);

/// "grey", "red", "green", "blue" -> validated name; throws ConfigError otherwise.
std::string check_channel(const std::string& channel);
/// Reduces a 1, 3 or 4 channel image (BGR order) to one channel.
cv::Mat to_single_channel(const cv::Mat& image, const std::string& channel);

/// True for the image file names an image folder reads (png, tif, tiff, bmp, jpg, jpeg).
bool is_image_file(const std::filesystem::path& p);
/// One image file as a one-frame sequence (frame 0).
std::unique_ptr<FrameSource> open_image_file(const std::filesystem::path& file, const FrameSourceOptions& o);
std::unique_ptr<FrameSource> open_image_folder(const std::filesystem::path& folder, const FrameSourceOptions& o);
std::unique_ptr<FrameSource> open_video(const std::filesystem::path& file, const FrameSourceOptions& o);
std::unique_ptr<FrameSource> open_photron(const std::filesystem::path& header, const FrameSourceOptions& o);

}  // namespace ptv::io::detail
