#pragma once
// Detection over a sequence of frames: what is learned from the footage (the
// particle's appearance, for method = "model") is kept from frame to frame.
//
//   ptv::imaging::Detector det(params, &masks);
//   for (each frame) auto d = det.detect(frame.image, frame.index);
//
// For the other methods it is detect() frame by frame.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/imaging/detect.hpp"

namespace ptv::imaging {

namespace detail {
struct Appearance;
}

/// What the model learned about the particle's look, for reports.
struct AppearanceReport {
  std::string kind;  ///< "radial" or "shaded"; empty: nothing learned (yet)
  std::int64_t learned_on_frame = -1;
  /// Named values with units in the name: radius_px, edge_width_px, background,
  /// contrast; shaded: light_x_px, light_y_px, light_z_px, ambient, diffuse,
  /// specular, shininess, rim, rim_power, blur_px (grey levels on the frame's
  /// 1st-99th percentile scale).
  std::map<std::string, double> values;
};

/// {"kind", "learned_on_frame", values...}; null when nothing was learned.
nlohmann::json to_json(const AppearanceReport& a);

class Detector {
 public:
  /// `masks` (may be nullptr) must outlive the detector. Validates `params`.
  explicit Detector(const DetectParams& params, const calib::Masks* masks = nullptr);
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  /// As imaging::detect (extra seeds likewise); with method "model" the
  /// appearance is learned on the first frame with enough confident
  /// detections and kept (relearned every model_relearn_frames frames if > 0).
  FrameDetections detect(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& extra_seeds = {});

  const DetectParams& params() const { return params_; }
  AppearanceReport appearance() const;

 private:
  DetectParams params_;
  const calib::Masks* masks_ = nullptr;
  std::unique_ptr<detail::Appearance> appearance_;
  std::int64_t learned_on_ = -1, frames_since_learning_ = 0;
};

}  // namespace ptv::imaging
