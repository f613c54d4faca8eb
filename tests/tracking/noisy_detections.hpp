#pragma once
// Detections made from ground-truth tracks without imaging: Gaussian position
// noise, random drop-outs and uniformly placed false detections. Keeps, for
// every detection, the true particle it came from (-1 for a false one), which
// is the independent oracle the linking scores below use.
#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include "ptv/core/tables.hpp"

namespace ptv::test {

struct NoisyDetections {
  std::vector<FrameDetections> frames;
  std::vector<std::vector<std::int64_t>> truth_id;  ///< per frame, per detection; -1 = false detection
  PixelTracks detected_truth;                       ///< truth rows that were detected (not dropped)
};

inline NoisyDetections make_noisy_detections(const PixelTracks& truth, double sigma_px, double drop_fraction,
                                             int false_per_frame, int width, int height, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, sigma_px);
  std::uniform_real_distribution<double> u(0, 1);
  NoisyDetections out;
  std::map<std::int64_t, std::size_t> slot;  // frame -> index in out.frames
  for (const PixelTrackPoint& p : truth) {
    auto [it, added] = slot.try_emplace(p.frame, out.frames.size());
    if (added) {
      out.frames.push_back({p.frame, {}});
      out.truth_id.emplace_back();
    }
    if (u(rng) < drop_fraction) continue;
    out.frames[it->second].detections.push_back({p.x + noise(rng), p.y + noise(rng), p.r, 1.0});
    out.truth_id[it->second].push_back(p.particle);
    out.detected_truth.push_back(p);
  }
  for (std::size_t k = 0; k < out.frames.size(); ++k)
    for (int i = 0; i < false_per_frame; ++i) {
      out.frames[k].detections.push_back({u(rng) * (width - 1), u(rng) * (height - 1), 12.0, 0.5});
      out.truth_id[k].push_back(-1);
    }
  return out;
}

}  // namespace ptv::test
