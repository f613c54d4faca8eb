// ptv export: a trajectory table in formats other programs read (the work is
// ptv::io::export_trajectories, libptv/io/include/ptv/io/export.hpp).
//
//   ptv export run1/tracks.h5 --to csv -o run1/csv
//   ptv export runs/none/trajectories.h5 --to xyz -o runs/none/ovito           (OVITO)
//   ptv export runs/none/trajectories.h5 --to lammps-dump -o runs/none/dump    (OVITO, LAMMPS tools)
//   ptv export run1/tracks.h5 --to xyz --constant-count -o run1/mda            (MDAnalysis: same atoms every frame)
//   ptv export runs/none/trajectories.h5 --to vtk -o runs/none/paraview        (ParaView: open trajectories.pvd;
//                                                                               meshio: frames/*.vtu)
#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/export.hpp"
#include "ptv/io/h5md.hpp"

namespace fs = std::filesystem;

namespace {

struct Options {
  std::string input, to;
  bool y_down = false, constant_count = false;
  ptv::cli::OutputFlags out;
} opt;

void run() {
  using namespace ptv;
  io::ExportOptions o;
  o.format = io::parse_export_format(opt.to, "--to");
  o.y_up = !opt.y_down;
  o.constant_count = opt.constant_count;
  if (o.constant_count && o.format != io::ExportFormat::xyz && o.format != io::ExportFormat::lammps_dump)
    throw ConfigError(describe("--constant-count", "applies to --to xyz and lammps-dump only (" + opt.to + ")"));
  const std::string ext = fs::path(opt.input).extension().string();
  if (ext != ".h5" && ext != ".hdf5")
    throw InputError(describe(opt.input, "expected a tracks.h5 or trajectories.h5 (extension '" + ext +
                                             "'; a tracks.csv has no radii in mm)"));
  OutputDir out(opt.out.outdir, opt.out.overwrite);  // refuses an existing OUTDIR before reading
  const auto h = io::read_trajectories_h5(opt.input);
  const auto& t = h.trajectories;
  if (t.points.empty()) throw InputError(describe(opt.input, "no trajectory points to export"));
  const auto files = io::export_trajectories(t, out.staging(), o);
  const bool viewer = o.format != io::ExportFormat::csv;
  nlohmann::json meta{{"command", "export"},
                      {"source", opt.input},
                      {"format", io::to_string(o.format)},
                      {"files", files.size() > 20 ? nlohmann::json{files.front(), "...", files.back()} : nlohmann::json(files)},
                      {"rows", t.points.size()},
                      {"constant_count", o.constant_count},
                      {"frames", t.points.back().frame - t.points.front().frame + 1},
                      {"units", {{"length", "mm"}, {"time", "s"}}},
                      {"frame", viewer && o.y_up ? "origin at the exit centre, x right, y UP (y = -y_mm), z = 0"
                                                 : "origin at the exit centre, x right, y down (the physical frame)"},
                      {"run", to_json(t.info)}};
  write_text_atomic(out.file("export.json"), ptv::json_text(meta, 2) + "\n");
  out.commit();
  if (!opt.out.quiet)
    std::printf("exported %zu points of %s as %s: %s%s\n", t.points.size(), opt.input.c_str(), io::to_string(o.format).c_str(),
                (fs::path(opt.out.outdir) / files.front()).string().c_str(), files.size() > 1 ? " (and frames/)" : "");
}

ptv::cli::Registrar reg{{"export", "Write trajectories as csv, extended xyz (OVITO), a LAMMPS dump or VTK (ParaView)",
                         [](CLI::App& sub) {
  sub.add_option("TRAJECTORIES", opt.input, "tracks.h5 or trajectories.h5")->required();
  sub.add_option("--to", opt.to, "csv | xyz | lammps-dump | vtk")->required();
  sub.add_flag("--constant-count", opt.constant_count,
               "xyz, lammps-dump: every particle in every frame, those not in view parked outside the box "
               "(present = 0, LAMMPS type 2), for readers that need a constant count (MDAnalysis)");
  sub.add_flag("--y-down", opt.y_down,
               "xyz, lammps-dump, vtk: keep y pointing down (the physical frame) instead of y = -y_mm");
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback(run);
}}};

}  // namespace
