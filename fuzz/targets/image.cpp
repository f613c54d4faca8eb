// One image file through the frame source (JPEG through libjpeg with its
// warnings counted, other formats through OpenCV), read as grey and as one
// colour channel.
#include "../common.hpp"
#include "ptv/io/frames.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  // The file name's extension decides the decoder: take it from the first byte.
  static const char* names[] = {"frame.jpg", "frame.png", "frame.tif", "frame.bmp"};
  const auto path = ptv::fuzz::write_scratch(names[data[0] % 4], data + 1, size - 1);
  for (const char* channel : {"grey", "green"})
    ptv::fuzz::expect_clean([&] {
      ptv::io::FrameSourceOptions o;
      o.channel = channel;
      auto source = ptv::io::open_frames(path, o);
      ptv::io::Frame f;
      while (source->next(f)) {
      }
    });
  return 0;
}
