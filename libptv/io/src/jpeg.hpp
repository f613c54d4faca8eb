#pragma once
// Internal: strict JPEG decoding through libjpeg.
#include <filesystem>

#include <opencv2/core.hpp>

namespace ptv::io::detail {

/// Decodes a JPEG file, refusing data that libjpeg had to patch up. On damaged
/// entropy data libjpeg only warns ("Corrupt JPEG data: premature end of data
/// segment") and fills the rest of the image with grey; OpenCV's imread passes
/// that image on with the warning printed to stderr and no way for the caller
/// to tell. Here any warning is an InputError naming the file and libjpeg's
/// message. Returns CV_8UC1 (grey JPEG) or CV_8UC3 in BGR order (as imread).
cv::Mat read_jpeg_strict(const std::filesystem::path& file);

}  // namespace ptv::io::detail
