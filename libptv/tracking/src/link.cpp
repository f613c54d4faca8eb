#include "ptv/tracking/link.hpp"
#include "ptv/core/error.hpp"
namespace ptv::tracking {
struct Linker::State {};
Linker::Linker(LinkParams) : state_(std::make_unique<State>()) {}
Linker::~Linker() = default;
Linker::Linker(Linker&&) noexcept = default;
Linker& Linker::operator=(Linker&&) noexcept = default;
std::vector<PixelTrackPoint> Linker::add_frame(const FrameDetections&) { throw Error("tracking: not implemented yet"); }
PixelTracks Linker::drain_finished() { throw Error("tracking: not implemented yet"); }
PixelTracks Linker::finish() { throw Error("tracking: not implemented yet"); }
std::int64_t Linker::tracks_started() const { return 0; }
std::size_t Linker::active_tracks() const { return 0; }
PixelTracks link(const std::vector<FrameDetections>&, const LinkParams&) { throw Error("tracking: not implemented yet"); }
}
