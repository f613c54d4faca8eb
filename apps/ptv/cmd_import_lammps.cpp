// ptv import-lammps: a LAMMPS text dump of the silo (bench/lammps/silo.in) ->
// OUTDIR/trajectories.h5 (H5MD, physical frame) + run.json, so that
// `ptv stats OUTDIR/trajectories.h5 -o ...` runs on LAMMPS output unchanged.
//
//   ptv import-lammps dump.silo.lammpstrj --dt-lj 4e-4 -o runs/lammps_none
//   ptv import-lammps dump.lammpstrj --dt-lj 4e-4 --shape bar --exit-width-mm 30
//       --obstacle-height-mm 31.75 -o runs/lammps_bar --overwrite   (one line)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/lammps/dump.hpp"

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string dump;
  ptv::cli::OutputFlags out;
  double dt = 0;
  double d_mm = 6.35;
  std::string shape = "none";
  std::optional<double> exit_width_mm, obstacle_height_mm;
} opt;

void import_lammps() {
  using namespace ptv;
  const std::string shapes[] = {"none", "circle", "triangle", "inverted_triangle", "bar"};
  if (std::find(std::begin(shapes), std::end(shapes), opt.shape) == std::end(shapes))
    throw ConfigError(
        describe("--shape", "must be none, circle, triangle, inverted_triangle or bar (" + opt.shape + ")"));
  if (opt.shape != "none" && !opt.obstacle_height_mm)
    throw ConfigError(describe("--obstacle-height-mm", "needed with --shape " + opt.shape));
  if (opt.exit_width_mm) require_positive(*opt.exit_width_mm, "--exit-width-mm");
  if (opt.obstacle_height_mm) require_positive(*opt.obstacle_height_mm, "--obstacle-height-mm");

  OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.dump});  // refuses an existing OUTDIR before reading
  lammps::DumpOptions o;
  o.dt = require_positive(opt.dt, "--dt-lj");
  o.d_mm = require_positive(opt.d_mm, "--diameter-mm");
  Trajectories t = lammps::read_dump(opt.dump, o);
  t.info.source = fs::absolute(opt.dump).string();
  t.info.obstacle_shape = opt.shape;
  t.info.exit_width_mm = opt.exit_width_mm;
  if (opt.shape != "none") t.info.obstacle_height_mm = opt.obstacle_height_mm;

  const bool vel = !t.vx_instantaneous_mm_s.empty();
  io::H5mdOptions ho;
  ho.creator = "libptv lammps (ptv import-lammps)";
  ho.frame_interval_s = t.frame_interval_s;
  ho.with_instantaneous_velocity = vel;
  nlohmann::json params;
  params["run"] = to_json(t.info);
  params["lammps"] = {{"dump", t.info.source},
                      {"frame_interval_s", t.frame_interval_s},
                      {"effective_fps", 1.0 / t.frame_interval_s},
                      {"conversion", "time_s = step dt sqrt(d/g); x_mm = x d; y_mm = -y d; r_mm = radius d"}};
  io::write_trajectories_h5(out.file("trajectories.h5"), t, nullptr, params, ho);
  const nlohmann::json runj{{"run", to_json(t.info)}};
  write_text_atomic(out.file("run.json"), ptv::json_text(runj, 2) + "\n");
  out.commit();
  const auto& x = t.info.extra;
  std::printf("ptv import-lammps %s: %lld frames (steps %lld..%lld), %zu samples, frame interval %.6g ms (%.5g fps)%s\n"
              "dt %.6g sqrt(d/g) = %.6g s (sqrt(d/g) = %.8g s, d = %.4g mm)\nwrote %s\n",
              opt.dump.c_str(), x["frames"].get<long long>(), x["first_step"].get<long long>(),
              x["last_step"].get<long long>(), t.points.size(), t.frame_interval_s * 1e3, 1.0 / t.frame_interval_s,
              vel ? "; instantaneous velocities stored as velocity_instantaneous (not camera-comparable)" : "",
              o.dt, o.dt * o.time_unit_s(), o.time_unit_s(), o.d_mm,
              (fs::path(opt.out.outdir) / "trajectories.h5").string().c_str());
}

ptv::cli::Registrar reg{{"import-lammps", "Convert a LAMMPS dump of the silo to trajectories.h5 (physical frame)",
                         [](CLI::App& sub) {
  sub.add_option("DUMP", opt.dump, "LAMMPS text dump (dump custom: id x y [vx vy] radius)")
      ->required()
      ->check(ptv::cli::ExistingInputFile);
  sub.add_option("--dt-lj", opt.dt,
                 "LAMMPS time step in its lj time unit, sqrt(d/g) for the silo (printed by silo.in; not in the dump)")
      ->required();
  sub.add_option("--diameter-mm", opt.d_mm, "grain diameter d in mm (LAMMPS length unit)")->default_val(6.35);
  sub.add_option("--shape", opt.shape, "obstacle: none, circle, triangle, inverted_triangle, bar")->default_val("none");
  sub.add_option("--exit-width-mm", opt.exit_width_mm, "exit width W, mm (metadata for stats and series)");
  sub.add_option("--obstacle-height-mm", opt.obstacle_height_mm,
                 "obstacle height L, mm (floor surface -> lowest point)");
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback(import_lammps);
}}};

}  // namespace
