// h5md_check FILE...: prints every H5MD 1.1 rule each file breaks (see
// h5md_check.hpp); exit status 1 if any file breaks one.
#include <cstdio>

#include "h5md_check.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: h5md_check FILE.h5...\n");
    return 2;
  }
  int bad = 0;
  for (int k = 1; k < argc; ++k) {
    const auto v = ptv::test::h5md_violations(argv[k]);
    for (const auto& line : v) std::printf("%s: %s\n", argv[k], line.c_str());
    if (v.empty()) std::printf("%s: H5MD 1.1 layout ok\n", argv[k]);
    bad += v.empty() ? 0 : 1;
  }
  return bad ? 1 : 0;
}
