#pragma once
// Output folders that appear whole or not at all.
//
// A run writes into a hidden staging folder beside the target; commit() renames
// it into place. If the run throws, the destructor removes the staging folder,
// so a failed run never leaves output that looks complete.
#include <filesystem>
#include <string>

namespace ptv {

class OutputDir {
 public:
  /// Refuses (ConfigError) an existing `final_path` unless overwrite is true.
  /// The check is repeated at commit().
  OutputDir(std::filesystem::path final_path, bool overwrite);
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
  std::filesystem::path final_, staging_;
  bool overwrite_ = false;
  bool committed_ = false;
};

/// Writes `content` to `path` through a temporary file in the same folder and a
/// rename, so readers never see a half-written file. Throws InputError on failure.
void write_text_atomic(const std::filesystem::path& path, const std::string& content);

/// Reads a whole text file; throws InputError naming the file when it cannot.
std::string read_text(const std::filesystem::path& path);

}  // namespace ptv
