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
/// Refuses a header libptv cannot read or whose sizes overflow: width and
/// height in 1..65535 with at most kMaxFramePixels per frame, Color Bit 8, 12
/// (even pixel count) or 16, Total Frame > 0, and a recording size (frames x
/// frame bytes) that fits in a file offset. InputError names `where` and the field.
void check_photron_header(const PhotronHeader& h, const std::string& where);
/// Reads and checks a header file (by extension).
PhotronHeader read_photron_header(const std::filesystem::path& header);
/// Bytes of one stored frame and of the whole .mraw, of a checked header.
std::int64_t frame_bytes(const PhotronHeader& h);
std::int64_t mraw_bytes(const PhotronHeader& h, const std::string& where);
/// Decodes one stored frame (frame_bytes(h) bytes) of a checked header into
/// CV_8U (8-bit) or CV_16U (12, 16-bit).
void unpack_frame(const std::uint8_t* data, const PhotronHeader& h, cv::Mat& out);

}  // namespace ptv::io::detail
