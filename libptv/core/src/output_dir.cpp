#include "ptv/core/output_dir.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <pthread.h>
#include <unistd.h>

#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/inputs.hpp"

namespace fs = std::filesystem;

namespace ptv {

namespace {

// Host names go into staging names: keep the characters a file name takes plainly.
std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof buffer - 1) != 0) return "host";
  std::string h(buffer);
  for (char& c : h)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  return h.empty() ? "host" : h;
}

const std::string& this_host() {
  static const std::string h = host_name();
  return h;
}

std::string unique_suffix() {
  std::random_device rd;
  std::ostringstream s;
  s << this_host() << "-" << ::getpid() << "-" << std::hex << rd();
  return s.str();
}

// ".NAME.KIND-HOST-PID-HEX" beside `target` (appended in steps: gcc 12 warns
// falsely, -Wrestrict, on a chain of + here).
std::string hidden_name(const fs::path& target, const char* kind) {
  std::string name = ".";
  name += target.filename().string();
  name += '.';
  name += kind;
  name += '-';
  name += unique_suffix();
  return name;
}

bool all_of(const std::string& s, int (*pred)(int)) {
  if (s.empty()) return false;
  for (unsigned char c : s)
    if (!pred(c)) return false;
  return true;
}

/// A name `.NAME.KIND-[HOST-]PID-HEX` (KIND partial or old) split up; `host`
/// is empty for names made before hosts were recorded.
struct StagingName {
  std::string name, kind, host;
  long pid = 0;
};

std::optional<StagingName> parse_staging(const std::string& entry) {
  if (entry.size() < 2 || entry[0] != '.') return std::nullopt;
  for (const std::string kind : {"partial", "old"}) {
    const std::string tag = "." + kind + "-";
    const auto at = entry.rfind(tag);
    if (at == std::string::npos || at < 2) continue;
    const std::string tail = entry.substr(at + tag.size());
    const auto hex_dash = tail.rfind('-');
    if (hex_dash == std::string::npos) continue;
    const std::string hex = tail.substr(hex_dash + 1), rest = tail.substr(0, hex_dash);
    const auto pid_dash = rest.rfind('-');
    const std::string pid = pid_dash == std::string::npos ? rest : rest.substr(pid_dash + 1);
    if (!all_of(hex, ::isxdigit) || !all_of(pid, ::isdigit) || pid.size() > 9) continue;
    StagingName s;
    s.name = entry.substr(1, at - 1);
    s.kind = kind;
    s.host = pid_dash == std::string::npos ? "" : rest.substr(0, pid_dash);
    s.pid = std::stol(pid);
    return s;
  }
  return std::nullopt;
}

bool process_alive(long pid) {
  if (pid <= 0) return true;  // not a real pid: leave it alone
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// Staging folders of runs on this machine whose process is gone: a partial
// output is removed; an old output moved aside by a run killed mid-commit is
// put back if nothing replaced it (it was the last complete output).
void clean_stale(const fs::path& parent) {
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const auto s = parse_staging(it->path().filename().string());
    if (!s || !it->is_directory(ec) || it->is_symlink(ec)) continue;
    if (!s->host.empty() && s->host != this_host()) continue;  // another machine's run on a shared folder
    if (s->pid == ::getpid() || process_alive(s->pid)) continue;
    std::error_code ignore;
    if (s->kind == "old" && !fs::exists(parent / s->name, ignore)) fs::rename(it->path(), parent / s->name, ignore);
    else fs::remove_all(it->path(), ignore);
  }
}

}  // namespace

namespace {

// The output folders open in this process, for the clean-up at a termination
// signal. Guarded by active_mutex(): commit() holds it while it swaps folders,
// so a signal never sees a half-done swap.
std::mutex& active_mutex() {
  static std::mutex m;
  return m;
}
std::vector<OutputDir::Staged*>& active() {
  static std::vector<OutputDir::Staged*> v;
  return v;
}

// Child processes (gnuplot) to end with the run; guarded by active_mutex().
std::vector<int>& children() {
  static std::vector<int> v;
  return v;
}

int signal_pipe[2] = {-1, -1};
std::atomic<bool> signal_received{false};  // lock-free: set in the handler
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_termination_signal(int sig) {
  signal_received.store(true);
  const unsigned char b = static_cast<unsigned char>(sig);
  const int saved = errno;
  if (::write(signal_pipe[1], &b, 1) < 0) ::_exit(128 + sig);  // async-signal-safe only
  errno = saved;
}

// A forked child (the HDF5 reader) is not the run: it dies of the signal as usual.
extern "C" void default_signals_in_child() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, SIG_DFL);
}

// Runs on its own thread, outside the signal handler, so it may use the file system.
[[noreturn]] void clean_up_and_exit(int sig) {
  const std::lock_guard lock(active_mutex());
  for (int pid : children()) ::kill(pid, SIGTERM);
  for (const OutputDir::Staged* s : active()) {
    std::error_code ec;
    if (!s->committed) fs::remove_all(s->staging, ec);
    if (!s->old.empty() && fs::exists(s->old, ec) && !fs::exists(s->final, ec)) fs::rename(s->old, s->final, ec);
    std::fprintf(stderr, "ptv: interrupted by signal %d (%s): %s\n", sig, strsignal(sig),
                 s->committed ? "the output was complete" : ("no output written to " + s->final.string()).c_str());
  }
  std::fflush(stderr);
  ::_exit(128 + sig);
}

}  // namespace

void clean_up_on_termination_signals() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (::pipe(signal_pipe) != 0) return;
    std::thread([] {
      unsigned char sig = 0;
      while (::read(signal_pipe[0], &sig, 1) != 1) {
      }
      clean_up_and_exit(sig);
    }).detach();
    struct sigaction sa {};
    sa.sa_handler = on_termination_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
    ::pthread_atfork(nullptr, nullptr, default_signals_in_child);
  });
}

void note_child_process(int pid) {
  const std::lock_guard lock(active_mutex());
  children().push_back(pid);
}

void forget_child_process(int pid) {
  const std::lock_guard lock(active_mutex());
  std::erase(children(), pid);
}

bool termination_signal_received() { return signal_received.load(); }

void await_termination_clean_up() {
  if (!termination_signal_received()) return;
  for (;;) ::pause();  // the clean-up thread calls _exit
}

fs::path output_folder_path(const fs::path& given) {
  fs::path p = given.lexically_normal();
  auto strip = [](fs::path q) {
    while (!q.empty() && !q.has_filename() && q != q.root_path()) q = q.parent_path();
    return q;
  };
  p = strip(p);
  if (p.empty() || p.filename() == "." || p.filename() == "..") p = strip(fs::absolute(p).lexically_normal());
  return p;
}

namespace {

fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

/// True when `inner` is `folder` or lies below it (symbolic links resolved).
bool lies_in(const fs::path& inner, const fs::path& folder) {
  const fs::path a = resolved(folder), b = resolved(inner);
  auto i = a.begin(), j = b.begin();
  for (; i != a.end(); ++i, ++j) {
    if (i->empty()) continue;  // a trailing separator
    if (j == b.end() || *i != *j) return false;
  }
  return true;
}

}  // namespace

std::string errno_text() { return errno ? std::string(": ") + std::strerror(errno) : std::string(); }

fs::path display_path(const fs::path& path) {
  fs::path out;
  for (const auto& part : path) {
    const auto s = parse_staging(part.string());
    out /= (s && s->kind == "partial") ? fs::path(s->name) : part;
  }
  return out;
}

void refuse_replacing_inputs(const fs::path& folder, const std::vector<fs::path>& inputs) {
  std::vector<fs::path> all = inputs;
  for (auto& p : noted_inputs()) all.push_back(std::move(p));
  if (const auto input = input_inside(folder, all))
    throw ConfigError(describe(folder.string(), "holds this run's input " + input->string() +
                                                    ": " + option("overwrite") + " would delete it; write the output elsewhere"));
}

OutputDir::OutputDir(fs::path final_path, bool overwrite, std::vector<fs::path> inputs)
    : inputs_(std::move(inputs)), overwrite_(overwrite) {
  if (final_path.empty()) throw ConfigError("output folder: no path given (" + option("output") + ")");
  final_ = output_folder_path(final_path);
  if (final_ == final_.root_path())
    throw ConfigError(describe(final_path.string(), "cannot write an output folder over the root folder"));
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(describe(parent.string(), "cannot create folder: " + ec.message()));
  clean_stale(parent);
  check_target();
  staging_ = parent / hidden_name(final_, "partial");
  fs::create_directory(staging_, ec);
  if (ec) throw InputError(describe(final_.string(), "cannot create the output folder (staging " +
                                                          staging_.filename().string() + "): " + ec.message()));
  staged_.staging = staging_;
  staged_.final = final_;
  const std::lock_guard lock(active_mutex());
  active().push_back(&staged_);
}

// What may not be replaced, checked when the output is opened and again at commit.
void OutputDir::check_target() const {
  std::error_code ec;
  const auto status = fs::status(final_, ec);
  if (!fs::exists(status)) return;
  if (!overwrite_) throw ConfigError(describe(final_.string(), "output folder exists; pass " + option("overwrite") + " to replace it"));
  if (!fs::is_directory(status))
    throw ConfigError(describe(final_.string(), "exists and is not a folder; " + option("overwrite") + " replaces output folders only "
                                                "(remove it or choose another " + option("output") + ")"));
  refuse_replacing_inputs(final_, inputs_);
  if (lies_in(fs::current_path(ec), final_))
    throw ConfigError(describe(final_.string(), "holds the current folder: " + option("overwrite") + " would delete it"));
}

OutputDir::~OutputDir() {
  const std::lock_guard lock(active_mutex());
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  auto& v = active();
  v.erase(std::remove(v.begin(), v.end(), &staged_), v.end());
}

fs::path OutputDir::file(const std::string& name) const { return staging_ / name; }

void OutputDir::commit() {
  if (committed_) return;
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (!overwrite_)
      throw ConfigError(describe(final_.string(), "output folder appeared during the run; not replacing it"));
    check_target();
    const fs::path old = final_.parent_path() / hidden_name(final_, "old");
    const std::lock_guard lock(active_mutex());
    staged_.old = old;  // a signal from here on puts the old output back
    fs::rename(final_, old, ec);
    if (ec) throw InputError(describe(final_.string(), "cannot move the old output aside: " + ec.message()));
    fs::rename(staging_, final_, ec);
    if (ec) {
      std::error_code undo;
      fs::rename(old, final_, undo);
      throw InputError(describe(final_.string(), "cannot move the new output into place: " + ec.message()));
    }
    staged_.committed = true;
    staged_.old.clear();
    committed_ = true;
    fs::remove_all(old, ec);
  } else {
    const std::lock_guard lock(active_mutex());
    fs::rename(staging_, final_, ec);
    if (ec) throw InputError(describe(final_.string(), "cannot move the output into place: " + ec.message()));
    staged_.committed = true;
  }
  committed_ = true;
}

void write_text_atomic(const fs::path& path, const std::string& content) {
  const std::string shown = display_path(path).string();
  fs::path tmp = path;
  tmp += ".tmp-" + unique_suffix();
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(describe(shown, "cannot open for writing" + errno_text()));
    out << content;
    out.flush();
    if (!out) {
      const std::string why = errno_text();
      std::error_code ec;
      out.close();
      fs::remove(tmp, ec);
      throw InputError(describe(shown, "write failed (disk full?)" + why));
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(describe(shown, "cannot rename temporary file into place: " + ec.message()));
  }
}

std::string unreadable_reason(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::exists(status)) {
    if (::access(path.c_str(), R_OK) != 0 && errno == EACCES) return "permission denied";
    return "";
  }
  if (ec.value() == ELOOP) return "a symbolic link loop (too many levels of symbolic links)";
  if (ec.value() == EACCES) return "permission denied (on a folder of the path)";
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    std::error_code ignore;
    return "a broken symbolic link (to " + fs::read_symlink(path, ignore).string() + ")";
  }
  if (ec && ec.value() != ENOENT && ec.value() != ENOTDIR) return ec.message();
  return "no such file or folder";
}

std::string not_regular_reason(const fs::path& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || fs::is_regular_file(st)) return "";
  if (fs::is_directory(st)) return "a folder, not a file";
  if (fs::is_character_file(st)) return "not a regular file (a character device such as /dev/zero)";
  if (fs::is_block_file(st)) return "not a regular file (a block device)";
  if (fs::is_fifo(st)) return "not a regular file (a FIFO)";
  if (fs::is_socket(st)) return "not a regular file (a socket)";
  return "not a regular file";
}

std::string read_text(const fs::path& path, std::uintmax_t max_bytes) {
  if (const auto why = unreadable_reason(path); !why.empty()) throw InputError(describe(path.string(), why));
  if (const auto why = not_regular_reason(path); !why.empty()) throw InputError(describe(path.string(), why));
  note_input(path);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw InputError(describe(path.string(), "file of " + std::to_string(size) + " bytes is larger than the " +
                                                 std::to_string(max_bytes) + " bytes read of a text file"));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(describe(path.string(), "cannot open for reading" + errno_text()));
  // Read at most max_bytes + 1 even if the size changes under us.
  std::string text(static_cast<std::size_t>(std::min<std::uintmax_t>(ec ? 0 : size, max_bytes)) + 1, '\0');
  std::size_t got = 0;
  while (in && got < max_bytes + 1) {
    if (got == text.size()) text.resize(std::min<std::uintmax_t>(text.size() * 2, max_bytes + 1));
    in.read(text.data() + got, static_cast<std::streamsize>(text.size() - got));
    got += static_cast<std::size_t>(in.gcount());
  }
  if (got > max_bytes)
    throw InputError(describe(path.string(), "more than the " + std::to_string(max_bytes) + " bytes read of a text file"));
  text.resize(got);
  return text;
}

}  // namespace ptv
