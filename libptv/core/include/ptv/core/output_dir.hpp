#pragma once
// Output folders that appear whole or not at all.
//
// A run writes into a hidden staging folder beside the target,
// `.NAME.partial-HOST-PID-HEX`; commit() renames it into place. If the run
// throws, the destructor removes the staging folder, so a failed run never
// leaves output that looks complete. A run killed outright (kill -9, power
// loss) cannot clean up: the next OutputDir in the same folder removes staging
// folders whose process no longer runs on this machine.
#include <filesystem>
#include <string>
#include <vector>

namespace ptv {

class OutputDir {
 public:
  /// `final_path` may end in '/' or be "." (it names the folder either way).
  /// Refuses (ConfigError) an existing `final_path` unless overwrite is true;
  /// with overwrite, refuses one that is not a folder, or that holds one of
  /// `inputs` or the current folder (replacing it would delete the run's own
  /// input). The checks are repeated at commit().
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

 private:
  void check_target() const;

  std::filesystem::path final_, staging_;
  std::vector<std::filesystem::path> inputs_;
  bool overwrite_ = false;
  bool committed_ = false;
};

/// The folder an -o value names: "run/" and "run//" are "run"; ".", ".." and
/// "" are made absolute so that the folder has a name (OutputDir uses it too).
std::filesystem::path output_folder_path(const std::filesystem::path& given);

/// `path` as the user will see it once the run is committed: a staging folder
/// (`.NAME.partial-...`) shown as the output folder NAME it becomes. For
/// messages about files being written.
std::filesystem::path display_path(const std::filesystem::path& path);

/// Writes `content` to `path` through a temporary file in the same folder and a
/// rename, so readers never see a half-written file. Throws InputError on failure.
void write_text_atomic(const std::filesystem::path& path, const std::string& content);

/// Why `path` cannot be opened as an input: "no such file or folder", "a
/// symbolic link loop", "a broken symbolic link (to ...)", "permission denied", ...;
/// empty when it exists. For messages that say what is wrong, not just "cannot open".
std::string unreadable_reason(const std::filesystem::path& path);

/// Reads a whole text file; throws InputError naming the file when it cannot.
std::string read_text(const std::filesystem::path& path);

}  // namespace ptv
