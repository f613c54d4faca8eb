#pragma once
// Output folders that appear whole or not at all.
//
// A run writes into a hidden staging folder beside the target,
// `.NAME.partial-HOST-PID-HEX`; commit() renames it into place. If the run
// throws, the destructor removes the staging folder, so a failed run never
// leaves output that looks complete. A run killed outright (kill -9, power
// loss) cannot clean up: the next OutputDir in the same folder removes staging
// folders whose process no longer runs on this machine.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ptv {

class OutputDir {
 public:
  /// `final_path` may end in '/' or be "." (it names the folder either way).
  /// Refuses (ConfigError) an existing `final_path` unless overwrite is true;
  /// with overwrite, refuses one that is not a folder, or that holds one of
  /// `inputs`, of the inputs noted by the command line and the readers
  /// (refuse_replacing_inputs), or the current folder (replacing it would
  /// delete the run's own input). The checks are repeated at commit(), when
  /// every file the run read has been noted.
  OutputDir(std::filesystem::path final_path, bool overwrite, std::vector<std::filesystem::path> inputs = {});
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Path of `name` inside the staging folder (write outputs there).
  std::filesystem::path file(const std::string& name) const;
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }

  /// Moves the staging folder into place (replacing an old one if allowed).
  void commit();

  /// What the clean-up at a termination signal needs to know (clean_up_on_termination_signals).
  struct Staged {
    std::filesystem::path staging, final, old;  // old: the previous output while it is moved aside
    bool committed = false;
  };

 private:
  void check_target() const;

  std::filesystem::path final_, staging_;
  std::vector<std::filesystem::path> inputs_;
  bool overwrite_ = false;
  bool committed_ = false;
  Staged staged_;
};

/// From the first call on, SIGINT, SIGTERM and SIGHUP end the process after
/// removing the staging folder of every open OutputDir and putting back an old
/// output that a commit had moved aside; the exit status is 128 + the signal
/// (130 for Ctrl-C, 143 for SIGTERM, 129 for SIGHUP). The clean-up runs on a
/// thread of its own, not in the handler. Forked children get the default
/// actions back. Call it before starting threads (the `ptv` command calls it first).
void clean_up_on_termination_signals();

/// A child process the clean-up at a termination signal ends too (SIGTERM), so a
/// gnuplot started by a run that was told to stop does not draw on alone.
/// Note it after fork, forget it once it is reaped.
void note_child_process(int pid);
void forget_child_process(int pid);

/// True once the termination-signal handler has received SIGINT, SIGTERM or SIGHUP:
/// the clean-up thread is ending the process.
bool termination_signal_received();

/// Blocks while the clean-up thread ends the process (after a child died of the
/// same Ctrl-C, so the run does not go on to report or commit); returns at once
/// when no termination signal was received.
void await_termination_clean_up();

/// The folder an -o value names: "run/" and "run//" are "run"; ".", ".." and
/// "" are made absolute so that the folder has a name (OutputDir uses it too).
std::filesystem::path output_folder_path(const std::filesystem::path& given);

/// Throws ConfigError when `folder` holds (or a link in it leads to) one of
/// `inputs` or of the inputs noted so far (ptv/core/inputs.hpp): the one rule,
/// whatever the flag, that replacing an output never deletes the run's input.
void refuse_replacing_inputs(const std::filesystem::path& folder, const std::vector<std::filesystem::path>& inputs = {});

/// `path` as the user will see it once the run is committed: a staging folder
/// (`.NAME.partial-...`) shown as the output folder NAME it becomes. For
/// messages about files being written.
std::filesystem::path display_path(const std::filesystem::path& path);

/// ": " + the system's reason for the last failed call (strerror(errno)), or ""
/// when errno is 0: appended to a write error right after the failed write.
std::string errno_text();

/// Writes `content` to `path` through a temporary file in the same folder and a
/// rename, so readers never see a half-written file. Throws InputError on failure.
void write_text_atomic(const std::filesystem::path& path, const std::string& content);

/// Why `path` cannot be opened as an input: "no such file or folder", "a
/// symbolic link loop", "a broken symbolic link (to ...)", "permission denied", ...;
/// empty when it exists. For messages that say what is wrong, not just "cannot open".
std::string unreadable_reason(const std::filesystem::path& path);

/// Empty for a regular file (or one that does not exist), else what it is: "a
/// folder, not a file", "not a regular file (a FIFO)", ... Devices and FIFOs never
/// end (/dev/zero) or block (a FIFO): readers refuse them by name.
std::string not_regular_reason(const std::filesystem::path& path);

/// The most read_text reads by default: configs, run.json, stats.json, runs tables.
inline constexpr std::uintmax_t kMaxTextBytes = std::uintmax_t{64} << 20;

/// Reads a whole regular text file of at most `max_bytes`; throws InputError
/// naming the file when it cannot (a device, a FIFO, too large). Notes it as an
/// input of the run (ptv/core/inputs.hpp).
std::string read_text(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxTextBytes);

}  // namespace ptv
