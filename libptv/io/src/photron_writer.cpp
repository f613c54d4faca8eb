#include "ptv/io/photron_writer.hpp"

#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;

namespace ptv::io {

PhotronWriter::PhotronWriter(const fs::path& cih, int width, int height, int bit_depth, double fps)
    : cih_(cih), width_(width), height_(height), bits_(bit_depth), fps_(fps) {
  const std::string where = "PhotronWriter " + cih.string();
  if (bit_depth != 8 && bit_depth != 16)
    throw ConfigError(describe(where, "bit depth " + std::to_string(bit_depth) + ": 8 or 16 are written"));
  if (width <= 0 || height <= 0)
    throw ConfigError(describe(where, "frame size " + std::to_string(width) + "x" + std::to_string(height) + " px"));
  if (!(fps > 0) || !std::isfinite(fps)) throw ConfigError(describe(where, "fps " + format_exact(fps) + ": must be > 0"));
  mraw_ = fs::path(cih).replace_extension(".mraw");
  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  cih_tmp_ = cih_;
  cih_tmp_ += suffix;
  mraw_tmp_ = mraw_;
  mraw_tmp_ += suffix;
  data_.open(mraw_tmp_, std::ios::binary);
  if (!data_) throw InputError(describe(mraw_.string(), "cannot open for writing"));
}

PhotronWriter::~PhotronWriter() {
  if (finished_) return;
  data_.close();
  std::error_code ec;
  fs::remove(mraw_tmp_, ec);
  fs::remove(cih_tmp_, ec);
}

void PhotronWriter::add(const cv::Mat& frame) {
  const int type = bits_ == 8 ? CV_8UC1 : CV_16UC1;
  if (frame.type() != type || frame.cols != width_ || frame.rows != height_)
    throw InputError(describe(mraw_.string(), "frame " + std::to_string(frames_) + " is " + std::to_string(frame.cols) +
                                                  "x" + std::to_string(frame.rows) + " px of OpenCV type " +
                                                  std::to_string(frame.type()) + "; expected " + std::to_string(width_) +
                                                  "x" + std::to_string(height_) + " px, " + std::to_string(bits_) +
                                                  "-bit monochrome"));
  std::vector<char> row(static_cast<std::size_t>(width_) * (bits_ / 8));
  for (int i = 0; i < height_; ++i) {
    if (bits_ == 8) {
      const auto* p = frame.ptr<std::uint8_t>(i);
      std::copy(p, p + width_, row.begin());
    } else {  // little-endian, whatever the host order
      const auto* p = frame.ptr<std::uint16_t>(i);
      for (int j = 0; j < width_; ++j) {
        row[2 * j] = static_cast<char>(p[j] & 0xFF);
        row[2 * j + 1] = static_cast<char>(p[j] >> 8);
      }
    }
    data_.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
  if (!data_) throw InputError(describe(mraw_.string(), "write failed at frame " + std::to_string(frames_) + " (disk full?)"));
  ++frames_;
}

void PhotronWriter::finish() {
  if (frames_ < 1) throw InputError(describe(cih_.string(), "no frames were added"));
  data_.close();
  if (!data_) throw InputError(describe(mraw_.string(), "write failed (disk full?)"));
  std::string h = "#Camera Information Header\r\n";
  h += "Camera Type : libptv PhotronWriter\r\n";
  h += "Record Rate(fps) : " + format_exact(fps_) + "\r\n";
  h += "Total Frame : " + std::to_string(frames_) + "\r\n";
  h += "Start Frame : 0\r\n";
  h += "Image Width : " + std::to_string(width_) + "\r\nImage Height : " + std::to_string(height_) + "\r\n";
  h += "Color Type : Mono\r\nColor Bit : " + std::to_string(bits_) + "\r\nFile Format : MRaw\r\n#END\r\n";
  write_text_atomic(cih_tmp_, h);
  std::error_code ec;
  fs::rename(mraw_tmp_, mraw_, ec);
  if (!ec) fs::rename(cih_tmp_, cih_, ec);  // the header last: a .cih always has its whole .mraw
  if (ec) throw InputError(describe(cih_.string(), "cannot move the written files into place: " + ec.message()));
  finished_ = true;
}

}  // namespace ptv::io
