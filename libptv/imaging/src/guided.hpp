#pragma once
// Track-guided frames (DetectParams::full_detect_every > 0), private to the
// imaging module: see guided.cpp and docs/imaging.md "Track-guided frames".
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "internal.hpp"
#include "ptv/core/thread_pool.hpp"
#include "ptv/imaging/detector.hpp"

namespace ptv::imaging::detail {

/// What the last full detection tells the guided frames after it, and the
/// buffers they reuse (no allocation per frame once the sizes settle).
struct GuidedState {
  bool ready = false;          ///< a full pass has set the fields below
  int edge_sign = 1;           ///< outline edge sign of the full pass
  Polarity polarity = Polarity::DarkOnBright;
  bool hole_test = true;       ///< the full pass applied the hole test
  double full_scale = 255;     ///< grey level mapped to 1 in the guided image (the full pass frame's maximum)
  double threshold = 128;      ///< half-resolution 8-bit level between disks and background (Otsu, full pass)
  bool narrow_first = true;    ///< refine_near's +-1 px first window agrees with +-2 px on the full pass's disks
  double reference_contrast = 0;  ///< median edge strength of refine_near on the full pass's disks (grey / full_scale per px)
  int frames_since_full = 0;
  bool force_full = false;     ///< the last guided frame lost too many particles
  GuidedReport report;
  std::unique_ptr<ThreadPool> pool;  ///< threads of the guided frames (none: the caller's thread only)
  std::vector<std::vector<Candidate>> block_found, crop_found;  ///< per work item of a guided frame
  std::vector<std::int64_t> block_lost;
  cv::Mat smooth, half_native, half, particle_like, eroded, labels, stats, centroids;
  /// Model guided frames: what the particles of the last full detection left
  /// unexplained (half resolution, 255 = unexplained): walls, an obstacle,
  /// hardware. A large unexplained blob of a guided frame that is mostly not
  /// in it is particles the guided fit lost, and is searched.
  cv::Mat static_unexplained_half;
};

/// Runs item(0) .. item(n - 1) on the pool's threads (or this one when null),
/// each item claimed by the next free thread; items write only their own results.
void run_items(ThreadPool* pool, std::size_t n, const std::function<void(std::size_t)>& item);

/// The frame lightly smoothed (3 x 3 Gaussian), in its own pixel type.
void guided_image(const cv::Mat& image, GuidedState& s);

/// One disk refined near where its track expects it: `expected` gives the
/// centre and radius (px). Rays from the expected centre, the edge searched
/// within +-1 px (x r/12 for large disks) of the expected radius when
/// narrow_first, then (or else) within +-2 px if that fails, weighted
/// algebraic circle fit with the far rays trimmed; rays recast from the new
/// centre when it moved by more than 1 px. Same edge rule, tolerances and
/// quality as refine_outline. `image`: CV_8U, CV_16U or CV_32F; edge
/// strengths (the contrast) are grey levels x level_scale per px. ok = false
/// when the disk is not there (or the pixel type is another).
Candidate refine_near(const cv::Mat& image, const Candidate& expected, int edge_sign, const DetectParams& p,
                      double level_scale = 1.0, bool narrow_first = true);

/// Learns the guided state from a full pass (its stage result) on `image`.
void learn_guided(const cv::Mat& image, const OutlineStage& stage, const DetectParams& p, GuidedState& s);

/// A guided frame: the expected disks refined, new ones searched for where
/// particle-like pixels are unexplained. Candidates, not yet masked.
std::vector<Candidate> detect_guided_frame(const cv::Mat& image, const std::vector<Detection>& expected,
                                           const DetectParams& p, GuidedState& s);

/// A guided frame's counts in s.report (`expected` disks, `refined` near their
/// expected places, `found` after the search, `lost`), and s.force_full when
/// it lost more than 10 % (and more than 5) of the expected.
void count_guided_frame(GuidedState& s, std::size_t expected, std::size_t refined, std::size_t found,
                        std::int64_t lost);

struct Appearance;
/// A guided frame of the model method (detect_model.cpp): the expected
/// particles fitted with the learned appearance `a` where their tracks expect
/// them, new ones taken from the template's correlation with what they leave
/// unexplained. Candidates, not yet masked; counts and seconds in s.report
/// (refine: the fit of the expected particles; search: residual and template
/// correlation; crops: the fit of the new ones), s.force_full when many were lost.
std::vector<Candidate> detect_model_guided(const cv::Mat& image, const std::vector<Detection>& expected,
                                           const DetectParams& p, const Appearance& a, GuidedState& s);

/// After a full detection of the model method: s.static_unexplained_half,
/// what `found` leaves unexplained in `fit`, the image that detection fitted
/// (detect_model's prepared_fit).
void remember_unexplained(const cv::Mat& fit, const std::vector<Detection>& found, const Appearance& a,
                          GuidedState& s);

}  // namespace ptv::imaging::detail
