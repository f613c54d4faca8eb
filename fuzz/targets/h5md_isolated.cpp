// The public HDF5 readers on any file: whatever libhdf5 does with it (a crash
// included, in the reader's child process), the result is the file's content
// or a ptv::Error. Replays the h5md corpus and crashes (not fuzzed itself:
// a fork per input hides coverage from libFuzzer).
#include "../common.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/io/h5md.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ptv::fuzz::write_scratch("tracks.h5", data, size);
  ptv::fuzz::expect_clean([&] {
    const auto h = ptv::io::read_trajectories_h5(path);
    if (h.parameters.contains("calibration"))
      (void)ptv::calib::calibration_from_json(h.parameters["calibration"], path.string());
  });
  ptv::fuzz::expect_clean([&] { (void)ptv::io::h5_outline(path); });
  ptv::fuzz::expect_clean([&] { (void)ptv::io::read_results_h5(path); });
  return 0;
}
