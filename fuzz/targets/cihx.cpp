// Photron .cihx header (a first line, then XML): parse, check, size arithmetic.
#include "../common.hpp"
#include "photron_header.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ptv::fuzz::expect_clean([&] {
    using namespace ptv::io::detail;
    const PhotronHeader h = parse_cihx(ptv::fuzz::as_text(data, size), "fuzz.cihx");
    check_photron_header(h, "fuzz.cihx");
    (void)mraw_bytes(h, "fuzz.cihx");
  });
  return 0;
}
