// Photron .cih header (Key : Value lines): parse, check, size arithmetic.
#include "../common.hpp"
#include "photron_header.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ptv::fuzz::expect_clean([&] {
    using namespace ptv::io::detail;
    const PhotronHeader h = parse_cih(ptv::fuzz::as_text(data, size), "fuzz.cih");
    check_photron_header(h, "fuzz.cih");
    (void)mraw_bytes(h, "fuzz.cih");
  });
  return 0;
}
