// Strict JPEG decoding: libjpeg with an error manager that turns its warnings
// (corrupt data it papered over) into errors instead of a line on stderr.
#include "jpeg.hpp"

#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <jpeglib.h>
#include <jerror.h>  // JWRN_* codes

#include "frame_sources.hpp"
#include "ptv/core/error.hpp"

namespace ptv::io::detail {
namespace {

// libjpeg reports fatal errors through error_exit, which must not return: it
// jumps back to decode(). Everything with a destructor lives in this struct,
// created before the jump point, so the jump skips no destructor.
struct Decoder {
  jpeg_decompress_struct info{};
  jpeg_error_mgr errors{};
  std::jmp_buf jump{};
  std::string message;  // libjpeg's text of the first error or warning
  bool created = false;
  bool damaged = false;  // stopped at a warning about corrupt data
  std::vector<unsigned char> bytes;
  cv::Mat image;

  ~Decoder() {
    if (created) jpeg_destroy_decompress(&info);
  }
};

Decoder* owner(j_common_ptr info) { return static_cast<Decoder*>(info->client_data); }

void remember(j_common_ptr info) {
  Decoder* d = owner(info);
  if (!d->message.empty()) return;
  char text[JMSG_LENGTH_MAX];
  (*info->err->format_message)(info, text);
  d->message = text;
}

void on_error(j_common_ptr info) {
  remember(info);
  std::longjmp(owner(info)->jump, 1);
}

// Warnings that mean the pixels are not what was recorded (libjpeg filled in
// grey or resynchronised); the others are about metadata (an unknown JFIF
// revision, an Adobe transform code, a bad ICC profile) and are let pass.
bool pixels_damaged(int code) {
  switch (code) {
    case JWRN_ARITH_BAD_CODE:
    case JWRN_BOGUS_PROGRESSION:
    case JWRN_EXTRANEOUS_DATA:
    case JWRN_HIT_MARKER:
    case JWRN_HUFF_BAD_CODE:
    case JWRN_JPEG_EOF:
    case JWRN_MUST_RESYNC:
    case JWRN_NOT_SEQUENTIAL:
      return true;
    default:
      return false;
  }
}

// msg_level -1 is a warning; >= 0 are traces. A damaged frame stops the
// decode at once: the rest would be grey fill, and on a header that claims a
// huge image decoding it all takes seconds (found by fuzzing).
void on_message(j_common_ptr info, int msg_level) {
  if (msg_level >= 0 || !pixels_damaged(info->err->msg_code)) return;
  ++info->err->num_warnings;
  remember(info);
  owner(info)->damaged = true;
  std::longjmp(owner(info)->jump, 1);
}

// Returns an empty string on success, else what went wrong.
std::string decode(Decoder& d) {
  d.info.err = jpeg_std_error(&d.errors);
  d.errors.error_exit = on_error;
  d.errors.emit_message = on_message;
  d.info.client_data = &d;
  if (setjmp(d.jump)) {
    if (d.damaged) return "corrupt JPEG data: " + d.message;
    return d.message.empty() ? "libjpeg error" : d.message;
  }
  jpeg_create_decompress(&d.info);
  d.created = true;
  jpeg_mem_src(&d.info, d.bytes.data(), static_cast<unsigned long>(d.bytes.size()));
  jpeg_read_header(&d.info, TRUE);
  if (d.info.num_components == 1) d.info.out_color_space = JCS_GRAYSCALE;
  else if (d.info.num_components == 3) d.info.out_color_space = JCS_EXT_BGR;
  else return std::to_string(d.info.num_components) + "-component JPEG (CMYK?) is not supported: use grey or RGB";
  const double pixels = static_cast<double>(d.info.image_width) * d.info.image_height;
  if (pixels > static_cast<double>(kMaxFramePixels))
    return "image is " + std::to_string(d.info.image_width) + "x" + std::to_string(d.info.image_height) +
           " px, more than the " + std::to_string(kMaxFramePixels) + " px a frame may have";
  jpeg_start_decompress(&d.info);
  d.image.create(static_cast<int>(d.info.output_height), static_cast<int>(d.info.output_width),
                 d.info.output_components == 1 ? CV_8UC1 : CV_8UC3);
  while (d.info.output_scanline < d.info.output_height) {
    JSAMPROW row = d.image.ptr<unsigned char>(static_cast<int>(d.info.output_scanline));
    jpeg_read_scanlines(&d.info, &row, 1);
  }
  jpeg_finish_decompress(&d.info);  // may still warn (data after the last row): on_message jumps
  return "";
}

}  // namespace

cv::Mat read_jpeg_strict(const std::filesystem::path& file) {
  auto d = std::make_unique<Decoder>();
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(describe(file.string(), "cannot open image file"));
    d->bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (d->bytes.empty()) throw InputError(describe(file.string(), "empty file (not a JPEG image)"));
  const std::string problem = decode(*d);
  if (!problem.empty()) throw InputError(describe(file.string(), "cannot read image: " + problem));
  return d->image;
}

}  // namespace ptv::io::detail
