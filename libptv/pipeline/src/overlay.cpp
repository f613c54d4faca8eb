#include "ptv/pipeline/overlay.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ptv/core/error.hpp"

namespace ptv::pipeline {

cv::Mat draw_overlay(const cv::Mat& image, const std::vector<Detection>& dets) {
  cv::Mat grey8;
  if (image.depth() == CV_8U) {
    grey8 = image;
  } else {
    double mx = 0;
    cv::minMaxLoc(image, nullptr, &mx);
    image.convertTo(grey8, CV_8U, mx > 0 ? 255.0 / mx : 1.0);
  }
  cv::Mat bgr;
  cv::cvtColor(grey8, bgr, cv::COLOR_GRAY2BGR);
  constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px
  auto fx = [](double v) { return static_cast<int>(std::lround(v * (1 << kShift))); };
  const int thick = std::max(1, static_cast<int>(std::lround(image.cols / 800.0)));
  for (const auto& d : dets) {
    const cv::Scalar colour = d.quality >= 0.6 ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 220, 255);
    cv::circle(bgr, {fx(d.x), fx(d.y)}, fx(d.r), colour, thick, cv::LINE_AA, kShift);
    cv::drawMarker(bgr, {static_cast<int>(std::lround(d.x)), static_cast<int>(std::lround(d.y))}, cv::Scalar(0, 0, 255),
                   cv::MARKER_CROSS, 5, 1);
  }
  return bgr;
}

void write_overlay(const std::filesystem::path& png, const cv::Mat& image, const std::vector<Detection>& dets) {
  bool ok = false;
  try {
    ok = cv::imwrite(png.string(), draw_overlay(image, dets));
  } catch (const cv::Exception& e) {
    throw InputError(describe(png.string(), std::string("cannot write overlay: ") + e.what()));
  }
  if (!ok) throw InputError(describe(png.string(), "cannot write overlay PNG"));
}

}  // namespace ptv::pipeline
