#pragma once
// Internal: the few Photron header fields libptv needs.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace ptv::io::detail {

struct PhotronHeader {
  std::int64_t width = 0, height = 0;  ///< px
  int color_bit = 0;                   ///< bits per stored pixel: 8, 12 (packed), 16
  std::int64_t total_frames = 0;
  std::optional<double> fps;           ///< Record Rate(fps) / recordRate
  std::optional<int> effective_bits;   ///< EffectiveBit Depth
  std::string effective_side;          ///< "lower" or "higher", lower-cased
  std::optional<std::int64_t> start_frame;
  std::string file_format;             ///< "MRaw" expected
  std::string color_type;              ///< "Mono" expected
};

/// Parse a .cih (Key : Value lines) or .cihx (XML) text; `where` names the file in errors.
PhotronHeader parse_cih(const std::string& text, const std::string& where);
PhotronHeader parse_cihx(const std::string& text, const std::string& where);
/// Reads and checks a header file (by extension).
PhotronHeader read_photron_header(const std::filesystem::path& header);
std::int64_t frame_bytes(const PhotronHeader& h);
/// Decodes one stored frame into CV_8U (8-bit) or CV_16U (12, 16-bit).
void unpack_frame(const std::uint8_t* data, const PhotronHeader& h, cv::Mat& out);

}  // namespace ptv::io::detail
