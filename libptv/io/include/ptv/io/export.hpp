#pragma once
// Trajectories in the formats other programs read (`ptv export`):
//
//   csv          trajectories.csv: frame,particle,time_s,x_mm,y_mm,r_mm
//                [,vx_instantaneous_mm_s,vy_instantaneous_mm_s]; the project's
//                physical frame (origin at the exit centre, x right, y DOWN)
//   xyz          trajectories.xyz: extended XYZ, one block per frame (OVITO,
//                ASE): Properties=id:I:1:pos:R:3:radius:R:1, Time=<s>
//   lammps-dump  trajectories.dump: LAMMPS text dump, ITEM: TIMESTEP = frame
//                number, ITEM: ATOMS id type x y z radius (OVITO, LAMMPS tools)
//   vtk          trajectories.pvd + frames/frame_NNNNNN.vtp: one VTK XML
//                PolyData file per frame (points, id, radius_mm), the .pvd
//                giving each its time in s (ParaView opens the .pvd); and
//                frames/frame_NNNNNN.vtu, the same frame as an
//                UnstructuredGrid of vertex cells (meshio reads these)
//
// constant_count (xyz, lammps-dump): every frame holds every particle of the
// run (readers such as MDAnalysis need a constant count); a particle not in
// view is parked at one point outside the data's box (below-right of it, 4
// largest radii beyond the extent of the particles in view; outside the dump's
// BOX BOUNDS), with its first radius, flagged by a column present = 0 (and
// LAMMPS atom type 2; particles in view are type 1, present = 1).
//
// Lengths in mm, times in s. The viewer formats (xyz, lammps-dump, vtk) have
// y pointing UP (y = -y_mm, z = 0), so the silo shows upright and gravity
// points along -y as in LAMMPS; `y_up = false` keeps the physical frame.
#include <filesystem>
#include <string>
#include <vector>

#include "ptv/core/tables.hpp"

namespace ptv::io {

enum class ExportFormat { csv, xyz, lammps_dump, vtk };

/// "csv", "xyz", "lammps-dump", "vtk"; parse throws ConfigError naming `where`.
std::string to_string(ExportFormat format);
ExportFormat parse_export_format(const std::string& text, const std::string& where);

struct ExportOptions {
  ExportFormat format = ExportFormat::csv;
  bool y_up = true;  ///< viewer formats only: y = -y_mm (csv always keeps y_mm)
  bool constant_count = false;  ///< xyz, lammps-dump: every particle in every frame (above); else ConfigError
};

/// Writes `t` (sorted by (frame, id)) into the existing folder `dir`; returns
/// the names written, relative to dir. Numbers round-trip exactly (shortest
/// decimal form). Throws InputError naming the file when it cannot write.
std::vector<std::string> export_trajectories(const Trajectories& t, const std::filesystem::path& dir,
                                             const ExportOptions& options);

}  // namespace ptv::io
