#include "ptv/synth/scenes.hpp"
#include "ptv/core/error.hpp"
namespace ptv::synth {
std::vector<Disk> dense_packing(int, int, double, double, std::uint64_t, double) { throw Error("synth::dense_packing: not implemented yet"); }
PixelTracks flow_tracks(int, int, double, double, int, double, std::uint64_t) { throw Error("synth::flow_tracks: not implemented yet"); }
}
