#pragma once
// Scores detections and links against ground truth (DESIGN.md "Detection scores").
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
};

/// A detection matches a true particle when their centres are within half the
/// true diameter (i.e. within the true radius), one to one per frame, by
/// greedy assignment in increasing distance (globally over all candidate pairs
/// of the frame). True particles AND detections whose centre is within
/// border_px of the image border (x < border or x > width-1-border, same for y)
/// are not scored; a matching pair is counted only when the true particle is
/// scored, and a detection matched to an unscored true particle is not counted
/// as a false positive. Frames of `truth` absent from `found` count as frames
/// with no detections.
DetectionScore score_detections(const std::vector<FrameDetections>& found, const PixelTracks& truth,
                                int width, int height, double border_px = 15.0);

struct LinkScore {
  std::size_t true_links = 0;         ///< scored true links (both ends inside the margin)
  std::size_t reproduced = 0;         ///< true links reproduced by a found track
  std::size_t wrong_links = 0;        ///< found consecutive pairs that are not a true link
  std::size_t identity_switches = 0;  ///< found links joining two different true particles
  double fraction_reproduced = 0;     ///< reproduced / true_links (0 when none)
};

/// A true link is (particle p in frame f) -> (p in frame f+1). Found points are
/// matched to true particles per frame exactly as score_detections does. A true
/// link is reproduced when the found points matched to both ends are
/// consecutive points (in frame order) of one found track. A found link
/// (consecutive points of a found track) with both ends matched is wrong when
/// it is not a true link; it is an identity switch when the two ends match
/// different true particles. Links with an end inside the border margin are
/// not scored.
LinkScore score_links(const PixelTracks& found, const PixelTracks& truth, int width, int height,
                      double border_px = 15.0);

}  // namespace ptv::synth
