#pragma once
// Shared by the fuzz targets. A hostile input must end either in success or in
// a ptv::Error (a clean refusal naming file, field and value). Anything else is
// a finding: another exception (std::bad_alloc, cv::Exception, nlohmann's
// type_error: "ptv: internal error" for a user), a crash, or a sanitizer report.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "ptv/core/error.hpp"

namespace ptv::fuzz {

/// Runs `f`; a ptv::Error is the expected refusal, any other exception aborts
/// (libFuzzer records the input as a crash; the replay driver fails).
template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const ptv::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: escaped exception (would be 'ptv: internal error'): %s\n", e.what());
    std::abort();
  }
}

/// A scratch file of this process (one per name, overwritten at every input),
/// for the readers that take a path.
inline std::filesystem::path scratch_file(const std::string& name) {
  // Removed when the process ends normally (a crash leaves it for inspection).
  struct Dir {
    std::filesystem::path path;
    Dir() {
      const char* base = std::getenv("TMPDIR");
      path = std::filesystem::path(base && *base ? base : "/tmp") / ("ptv-fuzz-" + std::to_string(::getpid()));
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path / name;
}

inline std::filesystem::path write_scratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const auto p = scratch_file(name);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace ptv::fuzz
