#include <cctype>
#include <stdexcept>
#include <string>

#include "ptv/io/frames.hpp"

namespace ptv::io {
bool natural_less(const std::string& a, const std::string& b) {
  (void)a; (void)b;
  throw std::logic_error("natural_less: not implemented yet");
}
}  // namespace ptv::io
