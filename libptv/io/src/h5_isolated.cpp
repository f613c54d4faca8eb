// HDF5 reads in a child process (see h5_isolated.hpp for why).
#include "h5_isolated.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <type_traits>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ptv/core/error.hpp"
#include "ptv/core/inputs.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::io {
namespace detail {
namespace {

void write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent went away: nothing to tell
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

std::string read_all(int fd) {
  std::string out;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  return out;
}

// Length-prefixed blocks: a JSON header, then raw arrays of trivially copyable rows.
void put_block(std::string& out, const void* data, std::size_t bytes) {
  const std::uint64_t n = bytes;
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(static_cast<const char*>(data), bytes);
}

template <class T>
void put_vector(std::string& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put_block(out, v.data(), v.size() * sizeof(T));
}

struct Cursor {
  const std::string& bytes;
  const std::string& file;
  std::size_t at = 0;
  std::string_view block() {
    std::uint64_t n = 0;
    if (bytes.size() - at < sizeof n) fail();
    std::memcpy(&n, bytes.data() + at, sizeof n);
    at += sizeof n;
    if (bytes.size() - at < n) fail();
    const std::string_view b(bytes.data() + at, n);
    at += n;
    return b;
  }
  template <class T>
  std::vector<T> vector() {
    const auto b = block();
    if (b.size() % sizeof(T)) fail();
    std::vector<T> v(b.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), b.data(), b.size());
    return v;
  }
  [[noreturn]] void fail() const { throw InputError(describe(file, "internal: truncated result from the HDF5 reader process")); }
};

// CPU seconds the reader process may spend on `file`: 10 s, and 1 s per MB
// beyond (a 300 MB tracks.h5 of a long discharge reads in a few seconds). A corrupt
// file can send libhdf5 round a loop for good (a global heap, found by fuzzing):
// past this the child gets SIGXCPU and the file is refused.
rlim_t cpu_limit_s(const std::string& file) {
  struct stat st {};
  const double mb = ::stat(file.c_str(), &st) == 0 ? static_cast<double>(st.st_size) / 1e6 : 0.0;
  return static_cast<rlim_t>(10.0 + mb);
}

}  // namespace

std::string run_isolated(const std::string& file, const std::function<std::string()>& work) {
  // The same words for a missing file, a link loop or a FIFO as every other reader.
  if (const auto why = unreadable_reason(file); !why.empty()) throw InputError(describe(file, why));
  if (const auto why = not_regular_reason(file); !why.empty()) throw InputError(describe(file, why));
  note_input(file);
  int fds[2];
  if (::pipe(fds) != 0) throw InputError(describe(file, std::string("cannot create a pipe: ") + std::strerror(errno)));
  std::fflush(nullptr);  // the child must not flush the parent's buffered output a second time
  const rlim_t limit_s = cpu_limit_s(file);
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw InputError(describe(file, std::string("cannot start the HDF5 reader process: ") + std::strerror(errno)));
  }
  if (child == 0) {
    ::close(fds[0]);
    const struct rlimit cpu {limit_s, limit_s + 5};  // soft: SIGXCPU; hard: SIGKILL 5 s later
    ::setrlimit(RLIMIT_CPU, &cpu);
    std::string reply(1, 'R');  // result, E(rror) or (unexpected) X, then the bytes
    try {
      reply += work();
    } catch (const std::exception& e) {  // every failure goes back as text; the parent decides
      reply.assign(1, dynamic_cast<const Error*>(&e) ? 'E' : 'X');
      reply += e.what();
    }
    write_all(fds[1], reply.data(), reply.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string reply = read_all(fds[0]);
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status) && (WTERMSIG(status) == SIGXCPU || WTERMSIG(status) == SIGKILL))
    throw InputError(describe(file, "the HDF5 library did not finish reading this file within " +
                                        std::to_string(limit_s) +
                                        " s of CPU (10 s + 1 s per MB): the file is corrupt (libhdf5 loops on it)"));
  if (WIFSIGNALED(status))
    throw InputError(describe(file, "the HDF5 library crashed reading this file (signal " +
                                        std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) +
                                        "): the file is corrupt or not written by an HDF5 writer"));
  if (reply.empty()) throw InputError(describe(file, "the HDF5 reader process ended without a result"));
  const char kind = reply[0];
  reply.erase(0, 1);
  if (kind == 'E') throw InputError(reply);
  if (kind == 'X') throw InputError(describe(file, "cannot read this HDF5 file: " + reply));
  return reply;
}

std::string serialize(const H5Trajectories& h) {
  const auto& t = h.trajectories;
  const nlohmann::json header = {{"parameters", h.parameters}, {"info", to_json(t.info)}};
  std::string out;
  const std::string text = json_text(header);
  put_block(out, text.data(), text.size());
  put_vector(out, std::vector<double>{t.frame_interval_s});  // raw: it may be NaN, which JSON cannot hold
  put_vector(out, t.points);
  put_vector(out, t.vx_instantaneous_mm_s);
  put_vector(out, t.vy_instantaneous_mm_s);
  put_vector(out, h.pixels);
  return out;
}

H5Trajectories deserialize_trajectories(const std::string& bytes, const std::string& file) {
  Cursor c{bytes, file};
  const auto header = nlohmann::json::parse(c.block());
  H5Trajectories h;
  h.parameters = header["parameters"];
  h.trajectories.info = run_info_from_json(header["info"], file);
  const auto interval = c.vector<double>();
  if (interval.size() != 1) c.fail();
  h.trajectories.frame_interval_s = interval[0];
  h.trajectories.points = c.vector<TrajectoryPoint>();
  h.trajectories.vx_instantaneous_mm_s = c.vector<double>();
  h.trajectories.vy_instantaneous_mm_s = c.vector<double>();
  h.pixels = c.vector<PixelTrackPoint>();
  return h;
}

std::string serialize(const std::vector<H5Dataset>& datasets, const nlohmann::json& parameters) {
  nlohmann::json header = {{"parameters", parameters}, {"datasets", nlohmann::json::array()}};
  for (const auto& d : datasets) header["datasets"].push_back({{"path", d.path}, {"shape", d.shape}, {"unit", d.unit}});
  std::string out;
  const std::string text = json_text(header);
  put_block(out, text.data(), text.size());
  for (const auto& d : datasets) put_vector(out, d.values);
  return out;
}

std::vector<H5Dataset> deserialize_results(const std::string& bytes, const std::string& file, nlohmann::json* parameters) {
  Cursor c{bytes, file};
  const auto header = nlohmann::json::parse(c.block());
  if (parameters) *parameters = header["parameters"];
  std::vector<H5Dataset> out;
  for (const auto& d : header["datasets"]) {
    H5Dataset ds;
    ds.path = d["path"].get<std::string>();
    ds.shape = d["shape"].get<std::vector<std::size_t>>();
    ds.unit = d["unit"].get<std::string>();
    ds.values = c.vector<double>();
    out.push_back(std::move(ds));
  }
  return out;
}

}  // namespace detail

H5Trajectories read_trajectories_h5(const std::filesystem::path& path) {
  const std::string file = path.string();
  return detail::deserialize_trajectories(
      detail::run_isolated(file, [&] { return detail::serialize(detail::read_trajectories_h5_in_process(path)); }), file);
}

std::vector<H5Dataset> read_results_h5(const std::filesystem::path& path, nlohmann::json* parameters) {
  const std::string file = path.string();
  return detail::deserialize_results(detail::run_isolated(file, [&] {
                                       nlohmann::json p;
                                       auto d = detail::read_results_h5_in_process(path, &p);
                                       return detail::serialize(d, p);
                                     }),
                                     file, parameters);
}

std::string h5_outline(const std::filesystem::path& path) {
  return detail::run_isolated(path.string(), [&] { return detail::h5_outline_in_process(path); });
}

}  // namespace ptv::io
