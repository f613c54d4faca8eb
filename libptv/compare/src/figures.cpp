#include "ptv/compare/figures.hpp"

#include <limits>
#include <sstream>

#include "pdf.hpp"
#include "ptv/core/format.hpp"
#include "ptv/plot/gnuplot.hpp"

namespace fs = std::filesystem;

namespace ptv::compare {

using detail::Pdf;
using detail::pdf_of;

std::vector<fs::path> write_figures(const fs::path& dir, const std::vector<Run>& runs) {
  std::vector<fs::path> out;
  for (const char* comp : {"vx", "vy"}) {
    const std::string axis = comp[1] == 'x' ? "V_x" : "V_y";
    std::vector<std::pair<std::size_t, Pdf>> pdfs;  // (run, its PDF) for the runs that have one
    double lowest = 0;  // smallest positive density of all runs: the bottom of the logarithmic axis
    for (std::size_t k = 0; k < runs.size(); ++k)
      if (auto pdf = pdf_of(runs[k].stats, std::string("pdf_") + comp)) {
        for (double d : pdf->density)
          if (d > 0 && (lowest == 0 || d < lowest)) lowest = d;
        pdfs.emplace_back(k, std::move(*pdf));
      }
    if (pdfs.empty()) continue;
    const std::string floor = format_exact(lowest / 3);
    plot::Figure fig;
    fig.png = dir / (std::string("pdf_") + comp + "_compare.png");
    std::ostringstream b;
    b << "set logscale y\nset format y '10^{%L}'\nset yrange [" << floor << ":*]\n"
      << "set xlabel '" << axis << " (mm/s)'\nset ylabel 'PDF (s/mm)'\nset key top right\nset grid\n"
      << "set title 'PDF of " << axis << " in region A (bars: standard errors)'\nplot ";
    for (const auto& [k, pdf] : pdfs) {
      const bool bars = !pdf.density_stderr.empty();
      std::ostringstream data;
      data << "# " << runs[k].label << "\n# bin_centre_mm_s density_s_mm density_stderr_s_mm (NaN: unknown)\n";
      for (std::size_t i = 0; i < pdf.density.size(); ++i)
        if (pdf.density[i] > 0)
          data << format_exact(0.5 * (pdf.edges[i] + pdf.edges[i + 1])) << " " << format_exact(pdf.density[i]) << " "
               << format_exact(bars ? pdf.density_stderr[i] : std::numeric_limits<double>::quiet_NaN()) << "\n";
      const std::string name = plot::quote(fig.png.stem().string() + "_" + std::to_string(k) + ".dat");
      fig.data.push_back({fig.png.stem().string() + "_" + std::to_string(k) + ".dat", data.str()});
      const std::string colour = " lc " + std::to_string(k + 1);
      // An error bar reaching below the axis (density consistent with zero) is drawn to the axis.
      b << (k == pdfs.front().first ? "" : ", \\\n  ") << name << " using 1:2 with lines lw 1.5" << colour
        << " notitle, \\\n  " << name << " using 1:2:($2 - $3 > " << floor << " ? $2 - $3 : " << floor
        << "):($2 + $3) with yerrorbars pt 7 ps 0.6" << colour << " title " << plot::quote(plot::literal(runs[k].label));
    }
    b << "\n";
    fig.body = b.str();
    if (plot::render(fig)) out.push_back(fig.png);
  }
  return out;
}

}  // namespace ptv::compare
