#pragma once
// A small, independent oracle for unit tests: an anti-aliased disk drawn by
// brute-force area sampling (32 x 32 subpixels per pixel), pixel convention of
// core/tables.hpp (pixel (i, j) covers [j-0.5, j+0.5] x [i-0.5, i+0.5]).
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>

namespace ptv::imaging::test {

struct TestDisk {
  double x, y, r;
};

/// CV_8U image, background `bg`, disks `fg` (0..255 grey levels).
inline cv::Mat draw_disks(int width, int height, const std::vector<TestDisk>& disks, double bg = 220, double fg = 40) {
  cv::Mat img(height, width, CV_8U);
  constexpr int kSub = 32;
  for (int i = 0; i < height; ++i)
    for (int j = 0; j < width; ++j) {
      double cover = 0;
      for (const auto& d : disks) {
        if (std::abs(j - d.x) > d.r + 1 || std::abs(i - d.y) > d.r + 1) continue;
        int in = 0;
        for (int a = 0; a < kSub; ++a)
          for (int b = 0; b < kSub; ++b) {
            const double x = j - 0.5 + (b + 0.5) / kSub, y = i - 0.5 + (a + 0.5) / kSub;
            in += (x - d.x) * (x - d.x) + (y - d.y) * (y - d.y) <= d.r * d.r;
          }
        cover += static_cast<double>(in) / (kSub * kSub);
      }
      cover = std::min(cover, 1.0);
      img.at<std::uint8_t>(i, j) = cv::saturate_cast<std::uint8_t>(bg + (fg - bg) * cover);
    }
  return img;
}

}  // namespace ptv::imaging::test
