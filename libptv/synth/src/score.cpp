#include "ptv/synth/score.hpp"
#include "ptv/core/error.hpp"
namespace ptv::synth {
DetectionScore score_detections(const std::vector<FrameDetections>&, const PixelTracks&, int, int, double) { throw Error("synth::score_detections: not implemented yet"); }
LinkScore score_links(const PixelTracks&, const PixelTracks&, int, int, double) { throw Error("synth::score_links: not implemented yet"); }
}
