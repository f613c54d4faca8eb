// A whole Photron recording through the frame source: the input is a .cih
// header, a NUL byte, then the .mraw bytes. Exercises the size checks and the
// 8/12/16-bit unpacking of every frame.
#include <cstring>

#include "../common.hpp"
#include "ptv/io/frames.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  if (!nul) return 0;
  const std::size_t header_size = static_cast<std::size_t>(nul - data);
  const auto header = ptv::fuzz::write_scratch("rec.cih", data, header_size);
  ptv::fuzz::write_scratch("rec.mraw", nul + 1, size - header_size - 1);
  ptv::fuzz::expect_clean([&] {
    auto source = ptv::io::open_frames(header);
    ptv::io::Frame f;
    while (source->next(f)) {
    }
  });
  return 0;
}
