// ptv flowrate: steady flow rate, clogs and avalanches from one load-cell series.
//   ptv flowrate SERIES.csv [--config FILE] -o OUTDIR
//   ptv flowrate --write-synthetic OUT.csv [--config FILE] [--seed N]
#include <cstdio>
#include <optional>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/units.hpp"
#include "ptv/flow/figures.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/synthetic.hpp"

namespace {
struct Options {
  std::string series, config, write_synthetic;
  ptv::cli::OutputFlags out;
  std::optional<std::string> time_column, mass_column, signal_column;
  std::optional<double> offset, gain, saturation_g, diameter_mm, density_kg_m3, total_mass_g, total_grains;
  std::uint64_t seed = 1;
  bool full_figure_data = false;
} opt;

void run() {
  const ptv::Config config = opt.config.empty() ? ptv::Config() : ptv::Config::load(opt.config);
  config.reject_unknown_keys(ptv::flow::known_keys());  // a typo, or a file of another kind (a DEM scene)
  if (!opt.write_synthetic.empty()) {
    const auto params = ptv::flow::synthetic_params_from_config(config);
    const auto s = ptv::flow::synthetic_series(params, opt.seed);
    ptv::flow::write_mass_series(opt.write_synthetic, s.series);
    std::printf("wrote %zu samples (Q = %g g/s, seed %llu) to %s\n", s.series.size(), params.q_g_s,
                static_cast<unsigned long long>(opt.seed), opt.write_synthetic.c_str());
    return;
  }
  if (opt.series.empty()) throw ptv::ConfigError("ptv flowrate: give SERIES.csv (or --write-synthetic OUT.csv)");
  if (opt.out.outdir.empty()) throw ptv::ConfigError("ptv flowrate: -o OUTDIR is required");
  auto read = ptv::flow::series_options_from_config(config);
  if (opt.time_column) read.time_column = *opt.time_column;
  if (opt.mass_column) read.mass_column = *opt.mass_column;
  if (opt.signal_column) read.signal_column = *opt.signal_column;
  if (opt.offset) read.offset = *opt.offset;
  if (opt.gain) read.gain = *opt.gain;
  if (opt.saturation_g) read.saturation_g = *opt.saturation_g;
  auto flow = ptv::flow::flow_options_from_config(config);
  if (opt.diameter_mm) flow.diameter_mm = ptv::require_positive(*opt.diameter_mm, "--diameter-mm");
  if (opt.density_kg_m3) flow.density_kg_m3 = ptv::require_positive(*opt.density_kg_m3, "--density-kg-m3");
  if (opt.total_mass_g && opt.total_grains) throw ptv::ConfigError("give --total-mass-g or --total-grains, not both");
  if (opt.total_mass_g) flow.total_mass_g = ptv::require_positive(*opt.total_mass_g, "--total-mass-g");
  if (opt.total_grains)
    flow.total_mass_g = ptv::require_positive(*opt.total_grains, "--total-grains") *
                        ptv::units::sphere_mass_g(flow.diameter_mm, flow.density_kg_m3);

  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.series, opt.config});
  const auto series = ptv::flow::read_mass_series(opt.series, read);
  const auto result = ptv::flow::analyse_flow(series, flow);
  auto j = ptv::flow::to_json(result);
  j["config"] = config.to_json();
  j["diameter_mm"] = flow.diameter_mm;
  j["density_kg_m3"] = flow.density_kg_m3;
  ptv::write_text_atomic(out.file("flowrate.json"), ptv::json_text(j, 2) + "\n");
  ptv::flow::plot_flow_series(series, result, out.file("flowrate.png"), opt.full_figure_data);
  out.commit();
  if (result.q_g_s)
    std::printf("Q = %.4f +- %.4f g/s = %.2f +- %.2f grains/s, window %.2f-%.2f s, %zu clog(s)\n", *result.q_g_s,
                *result.q_g_s_stderr, *result.q_grains_s, *result.q_grains_s_stderr, *result.window_start_s,
                *result.window_end_s, result.clogs.size());
  else
    std::printf("no flow rate: %s\n", result.status.c_str());
  if (!opt.out.quiet)
    for (const auto& n : result.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
  std::printf("wrote %s/flowrate.json\n", opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"flowrate", "Steady flow rate (g/s, grains/s), clogs and avalanches from a load-cell series",
                         [](CLI::App& sub) {
  sub.add_option("SERIES", opt.series, "CSV with time_s, mass_g (or a raw signal column, see --signal-column)");
  sub.add_option("--config", opt.config, "TOML config ([loadcell], [flow], [synthetic])")->check(ptv::cli::ExistingInputFile);
  sub.add_option("-o,--output", opt.out.outdir, "output folder (refused if it exists, unless --overwrite)");
  sub.add_flag("--overwrite", opt.out.overwrite, "replace an existing output folder");
  sub.add_flag("-q,--quiet", opt.out.quiet, "no notes on stderr (results still go to stdout)");
  sub.add_option("--time-column", opt.time_column, "time column name (default time_s)");
  sub.add_option("--mass-column", opt.mass_column, "calibrated mass column name, g (default mass_g)");
  sub.add_option("--signal-column", opt.signal_column, "raw signal column; mass_g = gain * (raw - offset)");
  sub.add_option("--offset", opt.offset, "raw reading at zero load (raw units, default 0)");
  sub.add_option("--gain", opt.gain, "g per raw unit (default 1)");
  sub.add_option("--saturation-g", opt.saturation_g, "mass (g) at which the load cell saturates");
  sub.add_option("--diameter-mm", opt.diameter_mm, "grain diameter, mm (default 6.35)");
  sub.add_option("--density-kg-m3", opt.density_kg_m3, "grain density, kg/m^3 (default 8000)");
  sub.add_option("--total-mass-g", opt.total_mass_g, "mass in the silo, g: tells an emptied silo from a final clog");
  sub.add_option("--total-grains", opt.total_grains, "grains in the silo (alternative to --total-mass-g)");
  sub.add_option("--write-synthetic", opt.write_synthetic, "write a synthetic series ([synthetic] in --config) to this CSV and exit");
  sub.add_option("--seed", opt.seed, "seed of --write-synthetic (default 1)");
  sub.add_flag("--full-figure-data", opt.full_figure_data,
               "every sample in flowrate_series.dat and the figure (default: first, last, min, max per pixel column)");
  sub.callback(run);
}}};
}  // namespace
