// ptv beverloo: fit Beverloo's 2D law Q = C (phi_b/a) sqrt(g) (W - k d)^1.5 to a runs table.
//   ptv beverloo RUNS.csv -o OUTDIR [--shape none] [--config FILE]
#include <cstdio>
#include <map>
#include <optional>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/units.hpp"
#include "ptv/flow/beverloo.hpp"
#include "ptv/flow/figures.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/runs.hpp"
#include "ptv/plot/gnuplot.hpp"

namespace {
struct Options {
  std::string runs, config, shape = "none";
  ptv::cli::OutputFlags out;
  std::optional<double> diameter_mm, density_kg_m3, phi_b;
} opt;

void run() {
  const ptv::Config config = opt.config.empty() ? ptv::Config() : ptv::Config::load(opt.config);
  config.reject_unknown_keys(ptv::flow::known_keys());
  auto bo = ptv::flow::beverloo_options_from_config(config);
  double density = config.get_positive("flow.density_kg_m3", ptv::units::steel_density_kg_m3);
  if (opt.diameter_mm) bo.diameter_mm = ptv::require_positive(*opt.diameter_mm, "--diameter-mm");
  if (opt.phi_b) bo.phi_b = ptv::require_positive(*opt.phi_b, "--phi-b");
  if (opt.density_kg_m3) density = ptv::require_positive(*opt.density_kg_m3, "--density-kg-m3");
  const auto shape = ptv::flow::parse_shape(opt.shape);
  if (!shape) throw ptv::ConfigError("--shape: unknown shape '" + opt.shape + "' (none, circle, triangle, inverted_triangle, bar)");

  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.runs, opt.config});
  const auto table = ptv::flow::read_runs_table(opt.runs);
  const double grain_g = ptv::units::sphere_mass_g(bo.diameter_mm, density);
  std::vector<ptv::flow::BeverlooPoint> pts;
  for (const auto& r : table.runs)
    if (r.shape == *shape && r.q_g_s) pts.push_back({r.W_mm, *r.q_g_s / grain_g, std::nullopt});
  if (pts.empty())
    throw ptv::InputError(ptv::describe(table.source, "no runs with shape " + opt.shape + " and a q_g_s value"));
  const auto fit = ptv::flow::fit_beverloo(pts, bo);
  auto j = ptv::flow::to_json(fit, bo);
  j["shape"] = opt.shape;
  j["source"] = table.source;
  j["grain_mass_g"] = grain_g;
  j["density_kg_m3"] = density;
  j["covariance"] = fit.weighted ? "from per-point sigmas" : "(J^T J)^-1 scaled by the residual variance chi2/dof";
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < pts.size(); ++i)
    points.push_back({{"W_mm", pts[i].W_mm}, {"q_grains_s", pts[i].q_grains_s}, {"q_g_s", pts[i].q_grains_s * grain_g},
                      {"residual_grains_s", fit.residuals[i]}});
  j["points"] = points;
  ptv::write_text_atomic(out.file("beverloo.json"), ptv::json_text(j, 2) + "\n");
  ptv::flow::plot_beverloo(pts, fit, bo, out.file("beverloo.png"),
                           "Beverloo fit (" + ptv::plot::literal(opt.shape) + ", d = " + ptv::format_sig(bo.diameter_mm, 4) +
                               " mm, {/Symbol f}_b = " + ptv::format_sig(bo.phi_b, 3) + ")");
  out.commit();
  std::printf("C = %.4f +- %.4f, k = %.3f +- %.3f (corr %.2f) from %zu runs at %zu widths; wrote %s/beverloo.json\n",
              fit.C, fit.C_stderr, fit.k, fit.k_stderr, fit.corr_Ck, fit.n_points, fit.n_widths, opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"beverloo", "Fit Beverloo's 2D law (C, k) to the flow rates of a runs table", [](CLI::App& sub) {
  sub.add_option("RUNS", opt.runs, "runs table CSV: shape,W_mm,L_mm,repeat,outcome,q_g_s")->required()->check(ptv::cli::ExistingInputFile);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.add_option("--config", opt.config, "TOML config ([beverloo] phi_b, diameter_mm; [flow] density_kg_m3)")->check(ptv::cli::ExistingInputFile);
  sub.add_option("--shape", opt.shape, "which runs to fit (default none: no obstacle)");
  sub.add_option("--diameter-mm", opt.diameter_mm, "grain diameter d, mm (default 6.35)");
  sub.add_option("--density-kg-m3", opt.density_kg_m3, "grain density, kg/m^3 (default 8000), converts g/s to grains/s");
  sub.add_option("--phi-b", opt.phi_b, "bulk packing fraction phi_b (default 0.82)");
  sub.callback(run);
}}};
}  // namespace
