#pragma once
// Running the `ptv` command from a test as a user would: in a folder, with
// stdout and stderr captured. Needs PTV_BIN (the command's path) defined by
// the test target, as tests/*/CMakeLists.txt do for their CLI tests.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "ptv/core/output_dir.hpp"

namespace ptv::test {

struct Outcome {
  int status = -1;
  std::string output;  // stdout and stderr
};

/// Runs `ptv ARGS` in `dir` (created), output captured.
inline Outcome run_ptv(const std::filesystem::path& dir, const std::string& args) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path log = dir / ".ptv.log";
  const std::string cmd = "cd '" + dir.string() + "' && '" PTV_BIN "' " + args + " >'" + log.string() + "' 2>&1";
  const int raw = std::system(cmd.c_str());
  Outcome r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.output = read_text(log);
  std::filesystem::remove(log);
  return r;
}

/// An empty folder PTV_TEST_TMP/GROUP/NAME.
inline std::filesystem::path fresh_folder(const std::string& group, const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(PTV_TEST_TMP) / group / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

/// `p` quoted for the shell (appended: gcc 12 -Wrestrict is wrong on "'" + s).
inline std::string q(const std::filesystem::path& p) {
  std::string out(1, '\'');
  out += p.string();
  out += '\'';
  return out;
}

inline bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace ptv::test
