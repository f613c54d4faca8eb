#include "ptv/core/error.hpp"
#include "ptv/imaging/detect.hpp"
namespace ptv::imaging {
FrameDetections detect(const cv::Mat&, std::int64_t frame, const DetectParams&, const calib::Masks*) {
  (void)frame;
  throw Error("imaging::detect: not implemented yet");
}
Polarity estimate_polarity(const cv::Mat&) { return Polarity::DarkOnBright; }
}  // namespace ptv::imaging
