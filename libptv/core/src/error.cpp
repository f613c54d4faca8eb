#include "ptv/core/error.hpp"

#include <cmath>
#include <sstream>

namespace ptv {

std::string describe(const std::string& where, const std::string& what) {
  return where.empty() ? what : where + ": " + what;
}

namespace {
std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
}  // namespace

double require_finite(double value, const std::string& where) {
  if (!std::isfinite(value)) throw ConfigError(describe(where, "must be a finite number, got " + number(value)));
  return value;
}

double require_positive(double value, const std::string& where) {
  if (!std::isfinite(value) || value <= 0)
    throw ConfigError(describe(where, "must be a positive number, got " + number(value)));
  return value;
}

double require_non_negative(double value, const std::string& where) {
  if (!std::isfinite(value) || value < 0)
    throw ConfigError(describe(where, "must be >= 0, got " + number(value)));
  return value;
}

}  // namespace ptv
