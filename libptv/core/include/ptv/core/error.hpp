#pragma once
// Error types shared by every module.
//
// Contract violations and bad input throw; data-quality outcomes (an empty
// region, a too-short series) are returned as results with diagnostics.
// Every message names where the problem is (file, field or component) and the
// offending value, so a user can fix the input without reading the code.
#include <stdexcept>
#include <string>

namespace ptv {

/// Base of all libptv errors. The CLI prints what() and exits non-zero.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Unreadable, corrupt or inconsistent input data (images, .mraw, CSV, HDF5).
class InputError : public Error {
 public:
  using Error::Error;
};

/// Missing, malformed or impossible configuration value.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A numerical instability detected at run time (NaN, blow-up, overlap).
class NumericalError : public Error {
 public:
  using Error::Error;
};

/// "where: what (value)" — the one message format used across the project.
std::string describe(const std::string& where, const std::string& what);

/// Throws ConfigError unless value is finite and > 0.
double require_positive(double value, const std::string& where);
/// Throws ConfigError unless value is finite and >= 0.
double require_non_negative(double value, const std::string& where);
/// Throws ConfigError unless value is finite.
double require_finite(double value, const std::string& where);

}  // namespace ptv
