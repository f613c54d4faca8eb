#include "ptv/core/inputs.hpp"

#include <mutex>
#include <set>

namespace fs = std::filesystem;

namespace ptv {

namespace {

struct Noted {
  std::mutex mutex;
  bool on = false;
  std::vector<fs::path> order;
  std::set<fs::path> seen;
};

Noted& noted() {
  static Noted n;
  return n;
}

fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p, ec).lexically_normal() : r;
}

/// True when `inner` (resolved) is `folder` (resolved) or lies below it.
bool below(const fs::path& inner, const fs::path& folder) {
  auto i = folder.begin(), j = inner.begin();
  for (; i != folder.end(); ++i, ++j) {
    if (i->empty()) continue;  // a trailing separator
    if (j == inner.end() || *i != *j) return false;
  }
  return true;
}

// A folder's entries that leave it: only symbolic links can (a plain entry lies
// wherever its folder lies), so only those are resolved; 100,000 frames cost one listing.
bool folder_points_into(const fs::path& dir, const fs::path& target) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_symlink(ec) && below(resolved(it->path()), target)) return true;
  return false;
}

// Files beside `file` named like it with another extension (x.cih -> x.mraw),
// through the name as given: the companion's own link may lead elsewhere.
bool companion_points_into(const fs::path& file, const fs::path& target) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const fs::path stem = file.stem();
  if (stem.empty()) return false;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.stem() != stem || p.filename() == file.filename() || it->is_directory(ec)) continue;  // "x/" is no companion of x.csv
    if (below(resolved(p), target)) return true;
  }
  return false;
}

}  // namespace

void set_noting_inputs(bool on) {
  auto& n = noted();
  const std::lock_guard lock(n.mutex);
  n.on = on;
}

void note_input(const fs::path& path) {
  if (path.empty()) return;
  std::error_code ec;
  fs::path key = fs::absolute(path, ec);
  if (ec) return;
  auto& n = noted();
  const std::lock_guard lock(n.mutex);
  if (n.on && n.seen.insert(key).second) n.order.push_back(key);
}

std::vector<fs::path> noted_inputs() {
  auto& n = noted();
  const std::lock_guard lock(n.mutex);
  return n.order;
}

std::optional<fs::path> input_inside(const fs::path& folder, const std::vector<fs::path>& inputs) {
  const fs::path target = resolved(folder);
  std::error_code ec;
  for (const auto& input : inputs) {
    if (input.empty()) continue;
    const fs::path real = resolved(input);
    if (below(real, target)) return input;
    const auto status = fs::status(real, ec);
    if (fs::is_directory(status) && folder_points_into(real, target)) return input;
    if (fs::is_regular_file(status) && companion_points_into(input, target)) return input;
  }
  return std::nullopt;
}

}  // namespace ptv
