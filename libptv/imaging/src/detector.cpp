#include "ptv/imaging/detector.hpp"

#include <chrono>

#include "guided.hpp"
#include "internal.hpp"
#include "model.hpp"
#include "ptv/core/error.hpp"

namespace ptv::imaging {

Detector::Detector(const DetectParams& params, const calib::Masks* masks, int threads)
    : params_(params),
      masks_(masks),
      appearance_(std::make_unique<detail::Appearance>()),
      guided_(std::make_unique<detail::GuidedState>()) {
  validate(params_);
  if (threads < 1)
    throw ConfigError(describe("imaging::Detector", "threads must be >= 1, got " + std::to_string(threads)));
  if (threads > 1) guided_->pool = std::make_unique<ThreadPool>(threads, "track-guided detection");
}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

FrameDetections Detector::detect(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& extra_seeds) {
  if (params_.refinement != Refinement::Model) return imaging::detect(image, frame, params_, masks_, extra_seeds);
  if (params_.model_relearn_frames > 0 && frames_since_learning_ >= params_.model_relearn_frames) {
    *appearance_ = detail::Appearance{};
    frames_since_learning_ = 0;
  }
  const bool had = !appearance_->empty();
  FrameDetections d = detail::detect_model(image, frame, params_, masks_, extra_seeds, appearance_.get());
  if (!had && !appearance_->empty()) learned_on_ = frame;
  if (!appearance_->empty()) ++frames_since_learning_;
  return d;
}

FrameDetections Detector::detect_guided(const cv::Mat& image, std::int64_t frame, const std::vector<Detection>& expected) {
  const std::vector<Detection> none;
  const std::vector<Detection>& seeds = params_.seed_from_previous ? expected : none;
  if (!guided_frames()) return detect(image, frame, seeds);
  detail::GuidedState& s = *guided_;
  const bool full = !s.ready || s.force_full || expected.empty() || s.frames_since_full + 1 >= params_.full_detect_every;
  if (!full) {
    ++s.frames_since_full;
    return detail::to_frame_detections(detail::detect_guided_frame(image, expected, params_, s), frame, masks_);
  }
  const auto t0 = std::chrono::steady_clock::now();
  detail::OutlineStage stage = detail::outline_stage(detail::prepare(image, params_), params_, seeds);
  detail::learn_guided(image, stage, params_, s);
  ++s.report.full_frames;
  s.report.full_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return detail::to_frame_detections(stage.accepted, frame, masks_);
}

bool Detector::guided_frames() const {
  return params_.full_detect_every > 1 && params_.refinement == Refinement::Outline;
}

bool Detector::uses_expected_positions() const { return params_.seed_from_previous || guided_frames(); }

GuidedReport Detector::guided() const { return guided_->report; }

nlohmann::json to_json(const GuidedReport& g) {
  return {{"full_frames", g.full_frames}, {"guided_frames", g.guided_frames}, {"refined", g.refined},
          {"lost", g.lost}, {"found_new", g.found_new}, {"searched", g.searched}, {"first_window_px", g.first_window_px},
          {"seconds", {{"refine", g.refine_s}, {"search", g.search_s}, {"crops", g.crops_s}, {"merge", g.merge_s},
                       {"full", g.full_s}}}};
}

nlohmann::json to_json(const AppearanceReport& a) {
  if (a.kind.empty()) return nullptr;
  nlohmann::json j = {{"kind", a.kind}, {"learned_on_frame", a.learned_on_frame}};
  for (const auto& [k, v] : a.values) j[k] = v;
  return j;
}

AppearanceReport Detector::appearance() const {
  AppearanceReport r;
  const detail::Appearance& a = *appearance_;
  if (a.empty()) return r;
  r.kind = a.has_shaded ? "shaded" : "radial";
  r.learned_on_frame = learned_on_;
  r.values = {{"radius_px", a.radius_px},
              {"edge_width_px", a.edge_width_px},
              {"background", a.background},
              {"contrast", a.contrast},
              {"support_radius_px", a.rmax()}};
  if (a.has_shaded) {
    const auto& s = a.shaded;
    r.values.insert({{"light_x_px", s.light_x},
                     {"light_y_px", s.light_y},
                     {"light_z_px", s.light_z},
                     {"ambient", s.ambient},
                     {"diffuse", s.diffuse},
                     {"specular", s.specular},
                     {"shininess", s.shininess},
                     {"rim", s.rim},
                     {"rim_power", s.rim_power},
                     {"blur_px", s.blur}});
  }
  return r;
}

}  // namespace ptv::imaging
