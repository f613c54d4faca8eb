// An HDF5 file as `ptv stats` and `ptv probe` read it: H5MD trajectories, the
// calibration and run metadata in /parameters, the outline, a results file.
// The readers are called in this process (the public ones fork a child per
// file, which would hide libhdf5's and our coverage from libFuzzer); crashes
// inside libhdf5 itself are therefore findings here, and the public readers
// must turn each into a clean InputError (fuzz/regressions/h5md/ run the
// public path, see h5md_isolated.cpp).
#include "../common.hpp"
#include "h5_isolated.hpp"
#include "ptv/calib/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ptv::fuzz::write_scratch("tracks.h5", data, size);
  using namespace ptv::io::detail;
  ptv::fuzz::expect_clean([&] {
    const auto h = read_trajectories_h5_in_process(path);
    if (h.parameters.contains("calibration"))
      (void)ptv::calib::calibration_from_json(h.parameters["calibration"], path.string());
  });
  ptv::fuzz::expect_clean([&] { (void)h5_outline_in_process(path); });
  ptv::fuzz::expect_clean([&] { (void)read_results_h5_in_process(path, nullptr); });
  return 0;
}
