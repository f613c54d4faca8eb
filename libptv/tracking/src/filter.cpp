#include "ptv/tracking/filter.hpp"
#include "ptv/core/error.hpp"
namespace ptv::tracking {
PixelTracks filter_min_length(const PixelTracks&, std::int64_t) { throw Error("tracking: not implemented yet"); }
PixelTracks split_at_jumps(const PixelTracks&, double) { throw Error("tracking: not implemented yet"); }
}
