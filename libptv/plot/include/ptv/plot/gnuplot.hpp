#pragma once
// Figures through gnuplot (Debian package gnuplot-nox, pngcairo terminal).
//
// Each figure FIG.png is written with its data (FIG.dat or named blocks) and its
// script FIG.gp beside it, so a user can restyle it by editing FIG.gp and
// running `gnuplot FIG.gp` in that folder. Plotting is a side output: if
// gnuplot is missing, render() warns once and returns false; it never fails a run.
#include <filesystem>
#include <string>
#include <vector>

namespace ptv::plot {

struct DataFile {
  std::string name;     ///< file name beside the figure, e.g. "pdf_vx.dat"
  std::string content;  ///< whitespace-separated columns, '#' header lines
};

struct Figure {
  std::filesystem::path png;       ///< output path; FIG.gp written beside it
  int width_px = 900, height_px = 650;
  std::string body;                ///< gnuplot commands after terminal/output lines
  std::vector<DataFile> data;
};

/// True if a gnuplot executable with the pngcairo terminal is on PATH.
bool gnuplot_available();

/// Writes data and script, runs gnuplot; returns true if the PNG was produced.
/// On a gnuplot error the message (from FIG.gp.log) is printed as a warning.
bool render(const Figure& fig);

/// Quotes a string for use inside a gnuplot script ('...' with '' escaping).
/// The text inside is still read as enhanced text (T_{gx}, {/Symbol f}).
std::string quote(const std::string& s);

/// Plain text (a run label, a status, a file name) escaped so that enhanced
/// text shows it as written: "sim_stats" stays sim_stats, not sim with a
/// subscript. Combine with markup and quote(): quote(literal(label) + " T_{gx}").
std::string literal(const std::string& s);

/// Numbers in data files and scripts: ptv::format_exact (ptv/core/format.hpp).

}  // namespace ptv::plot
