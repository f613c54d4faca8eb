#include "ptv/plot/gnuplot.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;

namespace ptv::plot {

namespace {

// Runs gnuplot ARGS in `dir` with stdout and stderr to `log`, without a shell (a folder
// named "joe's clip" is just a folder) and without ignoring SIGINT as std::system does
// (Ctrl-C while gnuplot draws then ends the run with 130, not a failed figure and 1).
// Returns the wait status, or -1 if gnuplot could not be started.
int run_gnuplot(const fs::path& dir, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  std::string name = "gnuplot";
  argv.push_back(name.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string where = dir.string(), log_path = log.string();  // no allocation after fork
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {  // only async-signal-safe calls until exec
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (::chdir(where.c_str()) != 0 || fd < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0) ::_exit(126);
    ::execvp("gnuplot", argv.data());
    ::_exit(127);
  }
  note_child_process(pid);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  forget_child_process(pid);
  return status;
}

bool died_of_termination_signal(int status) {
  return WIFSIGNALED(status) &&
         (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGHUP);
}

}  // namespace

bool gnuplot_available() {
  static const bool ok = [] {
    const int status = run_gnuplot(".", {"-e", "set terminal pngcairo"}, "/dev/null");
    return status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }();
  return ok;
}

std::string literal(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\' || c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') out += '\\';
    out += c;
  }
  return out;
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else out += c;
  }
  return out + "'";
}

bool render(const Figure& fig) {
  const fs::path dir = fig.png.has_parent_path() ? fig.png.parent_path() : fs::path(".");
  const std::string stem = fig.png.stem().string();
  for (const auto& d : fig.data) write_text_atomic(dir / d.name, d.content);
  std::ostringstream script;
  script << "# Regenerate with: gnuplot " << stem << ".gp (run in this folder)\n"
         << "set terminal pngcairo size " << fig.width_px << "," << fig.height_px
         << " enhanced font 'DejaVu Sans,11'\n"
         << "set output " << quote(fig.png.filename().string()) << "\n"
         << fig.body << "\nunset output\n";
  write_text_atomic(dir / (stem + ".gp"), script.str());
  if (!gnuplot_available()) {
    static bool warned = false;
    if (!warned) std::fprintf(stderr, "warning: gnuplot not found; figures skipped (scripts and data written)\n");
    warned = true;
    return false;
  }
  const std::string log = stem + ".gp.log";
  const int status = run_gnuplot(dir, {stem + ".gp"}, dir / log);
  // gnuplot killed by the run's own Ctrl-C: the clean-up thread is ending the process.
  if (died_of_termination_signal(status)) await_termination_clean_up();
  std::error_code ec;
  if (status < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(fig.png)) {
    std::ifstream in(dir / log);
    std::stringstream msg;
    msg << in.rdbuf();
    std::fprintf(stderr, "warning: gnuplot failed for %s:\n%s\n", fig.png.string().c_str(), msg.str().c_str());
    return false;
  }
  fs::remove(dir / log, ec);
  return true;
}

}  // namespace ptv::plot
