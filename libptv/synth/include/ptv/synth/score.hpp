#pragma once
// Scores detections and links against ground truth (rules in docs/synth.md, "Scoring rules").
#include <cstddef>
#include <vector>

#include "ptv/core/tables.hpp"

namespace ptv::synth {

struct DetectionScore {
  std::size_t n_true = 0;     ///< true particles scored (inside the border margin)
  std::size_t n_found = 0;    ///< detections scored (inside the border margin)
  std::size_t n_matched = 0;  ///< one-to-one matches
  double recall = 0;          ///< n_matched / n_true (0 when n_true = 0)
  double precision = 0;       ///< n_matched / n_found (0 when n_found = 0)
  double rmse_px = 0;         ///< RMS of the 2D centre error over matches, px
  double max_error_px = 0;    ///< largest 2D centre error over matches, px
  double bias_x_px = 0;       ///< mean (found - true) x over matches, px (0 without matches)
  double bias_y_px = 0;       ///< mean (found - true) y over matches, px (y down)
};

/// A detection matches a true particle when their centres are within half the
/// true diameter (distance <= true radius), one to one per frame, by greedy
/// assignment in increasing distance over all candidate pairs of the frame
/// (not the optimal assignment; ties broken by order). Matching uses every
/// point; scoring then skips the border: a true particle is scored when its
/// centre is inside the margin, border_px <= x <= width-1-border_px and the
/// same for y (pixel-centre coordinates). A detection is scored when it is
/// matched to a scored true particle, or when it is unmatched and its own
/// centre is inside the margin (a false detection); a detection matched to an
/// unscored (border) particle is ignored, so precision <= 1 always. Frames are
/// the union of both inputs: a truth frame absent from `found` has no
/// detections, a found frame absent from `truth` has no true particles.
DetectionScore score_detections(const std::vector<FrameDetections>& found, const PixelTracks& truth,
                                int width, int height, double border_px = 15.0);

struct LinkScore {
  std::size_t true_links = 0;         ///< scored true links (both ends inside the margin)
  std::size_t reproduced = 0;         ///< true links reproduced by a found track
  std::size_t wrong_links = 0;        ///< scored found links whose ends are not the same true particle
  std::size_t identity_switches = 0;  ///< found links joining two different true particles
  double fraction_reproduced = 0;     ///< reproduced / true_links (0 when none)
};

/// Found points are matched to true particles per frame exactly as
/// score_detections does (same scored/unscored rule). A true link is
/// (particle p in frame f) -> (p in frame f+1), counted when both ends are
/// scored; it is reproduced when the found points matched to both ends belong
/// to one found track (consecutive points, as a track has one point per frame).
/// A found link is two consecutive points (in frame order) of a found track,
/// counted when both ends are scored. It is wrong unless both ends match the
/// same true particle (so a link to a false detection is wrong, a gap-closing
/// link f -> f+2 of the same particle is not); it is an identity switch when
/// both ends match true particles and they differ. Throws InputError when a
/// found track has two points in one frame.
LinkScore score_links(const PixelTracks& found, const PixelTracks& truth, int width, int height,
                      double border_px = 15.0);

}  // namespace ptv::synth
