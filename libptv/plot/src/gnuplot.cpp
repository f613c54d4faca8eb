#include "ptv/plot/gnuplot.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;

namespace ptv::plot {

bool gnuplot_available() {
  static const bool ok = std::system("gnuplot -e \"set terminal pngcairo\" >/dev/null 2>&1") == 0;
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
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot '" + stem + ".gp' >'" + log + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  if (rc != 0 || !fs::exists(fig.png)) {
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
