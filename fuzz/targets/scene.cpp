// A DEM scene file: parse and validate (no simulation).
#include "../common.hpp"
#include "ptv/core/config.hpp"
#include "ptv/dem/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ptv::fuzz::expect_clean([&] {
    const auto c = ptv::Config::parse(ptv::fuzz::as_text(data, size), "scene.toml");
    (void)ptv::dem::scene_from_config(c);
  });
  return 0;
}
