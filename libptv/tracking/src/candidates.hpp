#pragma once
// Candidate (track, detection) pairs within the search radius. Internal.
#include <cstdint>
#include <vector>

namespace ptv::tracking::detail {

struct Point {
  double x = 0, y = 0;  ///< px
};

/// One possible link: track `track` (index into the query points) to detection
/// `detection` (index into the frame's detections), squared distance in px^2.
struct Candidate {
  double d2 = 0;
  int track = 0;
  int detection = 0;
};

/// All pairs with |query - detection| <= radius, via a uniform grid over the
/// detections (cell size >= radius, so a query looks at the cells covering a
/// square of side 2 radius). Output order is unspecified.
std::vector<Candidate> grid_candidates(const std::vector<Point>& queries, const std::vector<Point>& detections,
                                       double radius);
/// Same pairs by checking all N*M combinations (reference / baseline).
std::vector<Candidate> brute_force_candidates(const std::vector<Point>& queries,
                                              const std::vector<Point>& detections, double radius);

}  // namespace ptv::tracking::detail
