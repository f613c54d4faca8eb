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
struct GuidedState;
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

/// Track-guided detection over a sequence (DetectParams::full_detect_every > 0).
struct GuidedReport {
  std::int64_t full_frames = 0;    ///< frames given a full detection
  std::int64_t guided_frames = 0;  ///< frames refined near the expected positions
  std::int64_t refined = 0;        ///< disks found near an expected position
  std::int64_t lost = 0;           ///< expected positions with no disk there (left the view, missed)
  std::int64_t found_new = 0;      ///< disks found where particle-like pixels were unexplained
  std::int64_t searched = 0;       ///< unexplained blobs given a full detection on a crop around them
  /// The guided refinement's first edge window as the last full pass chose it,
  /// +-px: 1 where it reproduces the 2 px window's centres (sharp outlines), else 2.
  int first_window_px = 0;
  /// Wall time of each part of the guided frames and of the full passes, s
  /// (where a frame's time goes; summed over the frames).
  double refine_s = 0;  ///< smoothing and refining the expected disks (and the half-resolution frame, in parallel)
  double search_s = 0;  ///< the mask of unexplained particle-like pixels and its blobs
  double crops_s = 0;   ///< full detection on the crops around the blobs
  double merge_s = 0;   ///< overlap suppression of refined and new disks
  double full_s = 0;    ///< the full detections (and learning the guided state from them)
};

/// {"full_frames", ..., "found_new"}.
nlohmann::json to_json(const GuidedReport& g);

/// {"kind", "learned_on_frame", values...}; null when nothing was learned.
nlohmann::json to_json(const AppearanceReport& a);

class Detector {
 public:
  /// `masks` (may be nullptr) must outlive the detector. Validates `params`.
  /// `threads` (>= 1, counting the caller): threads for the track-guided
  /// refinement (detect_guided); results do not depend on the count.
  explicit Detector(const DetectParams& params, const calib::Masks* masks = nullptr, int threads = 1);
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  /// As imaging::detect (extra seeds likewise); with method "model" the
  /// appearance is learned on the first frame with enough confident
  /// detections and kept (relearned every model_relearn_frames frames if > 0).
  FrameDetections detect(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& extra_seeds = {});

  /// Sequences with tracks: `expected` are where the active tracks expect
  /// their particles in this frame (tracking::Linker::expected_positions).
  /// With full_detect_every > 0 and method outline, a full detection runs every
  /// full_detect_every frames (and when needed, see DetectParams); in the
  /// frames between, the expected disks are refined near their expected
  /// positions and new ones searched for where particle-like pixels are left
  /// unexplained. Otherwise as detect() (the expected positions as extra seeds
  /// when seed_from_previous).
  FrameDetections detect_guided(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& expected);

  /// Whether detect_guided uses the expected positions it is given (track-guided
  /// frames, or seed_from_previous): a caller may skip computing them otherwise.
  bool uses_expected_positions() const;

  const DetectParams& params() const { return params_; }
  AppearanceReport appearance() const;
  /// Counts of the track-guided frames so far (zeros without them).
  GuidedReport guided() const;
  /// What the first frame decided (choose_radius, choose_refinement): {"radius":
  /// the scan (scale.hpp to_json), "refinement": {"chosen", "outline_detections",
  /// "model_detections", "matched", "rms_difference_px", "reason"}, "lines": what to
  /// tell the user}; null when nothing was decided (yet).
  const nlohmann::json& decisions() const { return decisions_; }

 private:
  void decide(const cv::Mat& image, std::int64_t frame);  ///< choose_radius / choose_refinement on the first frame
  bool guided_frames() const;        ///< full_detect_every > 1 with method outline
  bool model_guided_frames() const;  ///< full_detect_every > 1 with method model
  FrameDetections detect_model_guided(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& expected,
                                      const std::vector<Detection>& seeds);
  /// detect() of method model; `prepared_fit`, if given, receives the image it fitted.
  FrameDetections detect_with_model(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& extra_seeds,
                                    cv::Mat* prepared_fit);
  DetectParams params_;
  const calib::Masks* masks_ = nullptr;
  std::unique_ptr<detail::Appearance> appearance_;
  std::unique_ptr<detail::GuidedState> guided_;
  std::int64_t learned_on_ = -1, frames_since_learning_ = 0;
  bool decided_ = false;
  int decide_tries_ = 0;
  nlohmann::json decisions_;
};

}  // namespace ptv::imaging
