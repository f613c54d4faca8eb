#pragma once
// Footage written as a Photron camera stores it: a .cih text header and a
// .mraw of raw frames (8 bits, or 16 bits little-endian), the layout
// open_frames reads. For rendered test footage and benchmarks (`ptv render
// --format mraw`); 12-bit packing is not written.
//
//   ptv::io::PhotronWriter w("run/flow.cih", 832, 880, 8, 500.0);
//   for (...) w.add(frame);   // CV_8U (8 bits) or CV_16U (16 bits), 832 x 880
//   w.finish();               // both files appear only now
#include <cstdint>
#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>

namespace ptv::io {

class PhotronWriter {
 public:
  /// `cih`: the header's path (.cih); the data goes beside it (.mraw).
  /// Throws ConfigError on a bit depth other than 8 or 16, a non-positive size
  /// or fps, InputError when the files cannot be opened.
  PhotronWriter(const std::filesystem::path& cih, int width, int height, int bit_depth, double fps);
  /// Unfinished: the temporary files are removed, nothing appears.
  ~PhotronWriter();
  PhotronWriter(const PhotronWriter&) = delete;
  PhotronWriter& operator=(const PhotronWriter&) = delete;

  /// Appends one frame; InputError naming the file on a wrong size or type,
  /// or a failed write (disk full).
  void add(const cv::Mat& frame);
  /// Writes the header (Total Frame = frames added, >= 1) and moves both files into place.
  void finish();
  std::int64_t frames() const { return frames_; }

 private:
  std::filesystem::path cih_, mraw_, cih_tmp_, mraw_tmp_;
  int width_, height_, bits_;
  double fps_;
  std::int64_t frames_ = 0;
  std::ofstream data_;
  bool finished_ = false;
};

}  // namespace ptv::io
