// A LAMMPS text dump read into physical trajectories.
#include "../common.hpp"
#include "ptv/lammps/dump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = ptv::fuzz::write_scratch("silo.dump", data, size);
  ptv::fuzz::expect_clean([&] {
    ptv::lammps::DumpOptions o;
    o.dt = 4e-4;
    (void)ptv::lammps::read_dump(path, o);
  });
  return 0;
}
