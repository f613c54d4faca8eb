#pragma once
// One-to-one assignment of tracks to detections from candidate pairs. Internal.
#include <vector>

#include "candidates.hpp"

namespace ptv::tracking::detail {

/// Statistics of one assignment, for tests and docs.
struct AssignStats {
  int subnets_seen = 0;     ///< components with >= 2 tracks and >= 2 detections
  int subnets_solved = 0;   ///< of those, solved exactly
  int subnets_changed = 0;  ///< of those solved, where the exact answer differs from greedy
};

/// Returns, for each of n_tracks tracks, the detection it takes or -1.
/// 1. Global greedy: all candidates sorted by (distance, track, detection);
///    a pair is taken when neither end is taken yet.
/// 2. Every connected conflict subnetwork (tracks and detections joined by
///    candidates) with >= 2 tracks, >= 2 detections and <= max_subnet_tracks
///    tracks is re-solved exactly: minimum of sum(d^2) over links plus
///    null_cost_px2 per unlinked track (branch and bound, greedy as the first
///    bound). The exact answer replaces greedy only when strictly cheaper; a
///    search that exceeds a node budget keeps greedy.
std::vector<int> assign(std::vector<Candidate> candidates, int n_tracks, int n_detections, double null_cost_px2,
                        int max_subnet_tracks, AssignStats* stats = nullptr);

}  // namespace ptv::tracking::detail
