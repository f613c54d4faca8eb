// An image file's format by its content (its first bytes), and its size where
// the header states it before any decoding.
#include <algorithm>
#include <array>
#include <fstream>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/frames.hpp"

namespace ptv::io {

namespace {

namespace fs = std::filesystem;

std::uint32_t big_endian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

std::int32_t little_endian32(const unsigned char* p) {
  return static_cast<std::int32_t>(std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
                                   (std::uint32_t{p[3]} << 24));
}

void check_size(const ImageHeader& h, const fs::path& file) {
  const std::string size = std::to_string(h.width) + "x" + std::to_string(h.height);
  if (h.width <= 0 || h.height <= 0)
    throw InputError(describe(file.string(), h.format + " header states an image of " + size + " px"));
  if (static_cast<std::int64_t>(h.width) * h.height > kMaxFramePixels)
    throw InputError(describe(file.string(), h.format + " image of " + size + " px is more than the " +
                                                 std::to_string(kMaxFramePixels) + " px a frame may have (not decoded)"));
}

}  // namespace

ImageHeader read_image_header(const fs::path& file) {
  if (const auto why = unreadable_reason(file); !why.empty()) throw InputError(describe(file.string(), why));
  if (const auto why = not_regular_reason(file); !why.empty()) throw InputError(describe(file.string(), why));
  std::array<unsigned char, 32> b{};
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(describe(file.string(), "cannot open file"));
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  const auto got = static_cast<std::size_t>(in.gcount());
  if (got == 0) throw InputError(describe(file.string(), "empty file (0 bytes), not an image"));
  ImageHeader h;
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (got >= 8 && std::equal(kPng, kPng + 8, b.begin())) {
    h.format = "png";
    if (got < 24 || !std::equal(b.begin() + 12, b.begin() + 16, "IHDR"))
      throw InputError(describe(file.string(), "PNG without its IHDR header (truncated or damaged)"));
    const std::uint32_t w = big_endian32(&b[16]), ht = big_endian32(&b[20]);
    h.width = w > 0x7FFFFFFF ? -1 : static_cast<int>(w);
    h.height = ht > 0x7FFFFFFF ? -1 : static_cast<int>(ht);
    check_size(h, file);
  } else if (got >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) {
    h.format = "jpeg";  // its size is checked by the strict decoder after the header, before decoding
  } else if (got >= 26 && b[0] == 'B' && b[1] == 'M') {
    h.format = "bmp";
    const std::int64_t w = little_endian32(&b[18]), ht = little_endian32(&b[22]);  // height < 0: stored top-down
    h.width = static_cast<int>(w);
    h.height = static_cast<int>(ht < 0 ? -ht : ht);
    check_size(h, file);
  } else if (got >= 4 && ((b[0] == 'I' && b[1] == 'I' && b[2] == 42 && b[3] == 0) ||
                          (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 42))) {
    h.format = "tiff";  // size in an IFD anywhere in the file: OpenCV's own limit (2^30 px) applies
  } else {
    throw InputError(describe(file.string(), "not a PNG, JPEG, TIFF or BMP image (by its first bytes)"));
  }
  return h;
}

}  // namespace ptv::io
