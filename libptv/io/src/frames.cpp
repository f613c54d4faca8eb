#include "ptv/io/frames.hpp"

#include "ptv/core/error.hpp"

namespace ptv::io {
std::unique_ptr<FrameSource> open_frames(const std::filesystem::path& input, const FrameSourceOptions&) {
  throw Error(input.string() + ": open_frames not implemented yet");
}
}  // namespace ptv::io
