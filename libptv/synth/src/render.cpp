#include "ptv/synth/render.hpp"
#include "ptv/core/error.hpp"
namespace ptv::synth {
void validate(const RenderOptions&) {}
cv::Mat render_frame(const std::vector<Disk>&, const RenderOptions&, std::int64_t) { throw Error("synth::render_frame: not implemented yet"); }
std::vector<std::vector<Disk>> disks_by_frame(const PixelTracks&, std::vector<std::int64_t>*) { throw Error("synth::disks_by_frame: not implemented yet"); }
void render_sequence(const PixelTracks&, const RenderOptions&, const std::filesystem::path&) { throw Error("synth::render_sequence: not implemented yet"); }
void write_truth_csv(const PixelTracks&, const std::filesystem::path&) { throw Error("synth::write_truth_csv: not implemented yet"); }
}
