// tracks.csv: the reader, then what `ptv stats` does with it (calibration to
// the physical frame, table validation).
#include <algorithm>

#include "../common.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/io/tracks_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ptv::fuzz::write_scratch("tracks.csv", data, size);
  ptv::fuzz::expect_clean([&] {
    const auto t = ptv::io::read_tracks_csv(path);
    if (t.physical) ptv::validate(*t.physical, path.string());
    auto pixels = t.pixels;
    std::sort(pixels.begin(), pixels.end(), [](const auto& a, const auto& b) {
      return a.frame != b.frame ? a.frame < b.frame : a.particle < b.particle;
    });
    const auto traj = ptv::calib::to_physical(pixels, ptv::calib::Calibration{}, 832, 880, ptv::RunInfo{});
    ptv::validate(traj, path.string());
  });
  return 0;
}
