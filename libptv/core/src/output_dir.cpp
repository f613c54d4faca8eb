#include "ptv/core/output_dir.hpp"

#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

#include "ptv/core/error.hpp"

namespace fs = std::filesystem;

namespace ptv {

namespace {
std::string unique_suffix() {
  std::random_device rd;
  std::ostringstream s;
  s << ::getpid() << "-" << std::hex << rd();
  return s.str();
}
}  // namespace

OutputDir::OutputDir(fs::path final_path, bool overwrite) : final_(std::move(final_path)), overwrite_(overwrite) {
  if (final_.empty()) throw ConfigError("output folder: no path given (-o OUTDIR)");
  if (fs::exists(final_) && !overwrite_)
    throw ConfigError(describe(final_.string(), "output folder exists; pass --overwrite to replace it"));
  fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(describe(parent.string(), "cannot create folder: " + ec.message()));
  staging_ = parent / ("." + final_.filename().string() + ".partial-" + unique_suffix());
  fs::create_directory(staging_, ec);
  if (ec) throw InputError(describe(staging_.string(), "cannot create staging folder: " + ec.message()));
}

OutputDir::~OutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

fs::path OutputDir::file(const std::string& name) const { return staging_ / name; }

void OutputDir::commit() {
  if (committed_) return;
  std::error_code ec;
  if (fs::exists(final_)) {
    if (!overwrite_)
      throw ConfigError(describe(final_.string(), "output folder appeared during the run; not replacing it"));
    fs::path old = final_.parent_path() / ("." + final_.filename().string() + ".old-" + unique_suffix());
    fs::rename(final_, old, ec);
    if (ec) throw InputError(describe(final_.string(), "cannot move the old output aside: " + ec.message()));
    fs::rename(staging_, final_, ec);
    if (ec) throw InputError(describe(final_.string(), "cannot move the new output into place: " + ec.message()));
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, final_, ec);
    if (ec) throw InputError(describe(final_.string(), "cannot move the output into place: " + ec.message()));
  }
  committed_ = true;
}

void write_text_atomic(const fs::path& path, const std::string& content) {
  fs::path tmp = path;
  tmp += ".tmp-" + unique_suffix();
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(describe(path.string(), "cannot open for writing"));
    out << content;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(describe(path.string(), "write failed (disk full?)"));
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(describe(path.string(), "cannot rename temporary file into place"));
  }
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(describe(path.string(), "cannot open for reading"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace ptv
