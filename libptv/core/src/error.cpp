#include "ptv/core/error.hpp"

#include <cmath>

#include "ptv/core/format.hpp"

namespace ptv {

std::string describe(const std::string& where, const std::string& what) {
  return where.empty() ? what : where + ": " + what;
}

double require_finite(double value, const std::string& where) {
  if (!std::isfinite(value)) throw ConfigError(describe(where, "must be a finite number, got " + format_exact(value)));
  return value;
}

double require_positive(double value, const std::string& where) {
  if (!std::isfinite(value) || value <= 0)
    throw ConfigError(describe(where, "must be a positive number, got " + format_exact(value)));
  return value;
}

double require_non_negative(double value, const std::string& where) {
  if (!std::isfinite(value) || value < 0)
    throw ConfigError(describe(where, "must be >= 0, got " + format_exact(value)));
  return value;
}

}  // namespace ptv
