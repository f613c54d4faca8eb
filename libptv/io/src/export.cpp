// Trajectories as CSV, extended XYZ, LAMMPS dump and VTK (see export.hpp).
#include "ptv/io/export.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::io {

namespace fs = std::filesystem;

std::string to_string(ExportFormat f) {
  switch (f) {
    case ExportFormat::csv: return "csv";
    case ExportFormat::xyz: return "xyz";
    case ExportFormat::lammps_dump: return "lammps-dump";
    case ExportFormat::vtk: return "vtk";
  }
  return "?";
}

ExportFormat parse_export_format(const std::string& text, const std::string& where) {
  for (auto f : {ExportFormat::csv, ExportFormat::xyz, ExportFormat::lammps_dump, ExportFormat::vtk})
    if (text == to_string(f)) return f;
  throw ConfigError(describe(where, "expected csv, xyz, lammps-dump or vtk (" + text + ")"));
}

namespace {

// Shortest text that reads back as the same double.
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

class File {
 public:
  explicit File(const fs::path& path) : path_(path), out_(path, std::ios::binary) {
    if (!out_) throw InputError(describe(display_path(path).string(), "cannot create file" + errno_text()));
  }
  File& operator<<(const std::string& s) {
    out_ << s;
    return *this;
  }
  void close() {
    out_.flush();
    if (!out_) throw InputError(describe(display_path(path_).string(), "cannot write (disk full?)" + errno_text()));
    out_.close();
  }

 private:
  fs::path path_;
  std::ofstream out_;
};

// Rows [begin, end) of each frame.
std::vector<std::pair<std::size_t, std::size_t>> frames_of(const Trajectories& t) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < t.points.size();) {
    std::size_t j = i;
    while (j < t.points.size() && t.points[j].frame == t.points[i].frame) ++j;
    out.emplace_back(i, j);
    i = j;
  }
  return out;
}

void write_csv(const Trajectories& t, const fs::path& path) {
  File f(path);
  const bool v = !t.vx_instantaneous_mm_s.empty();
  f << std::string("frame,particle,time_s,x_mm,y_mm,r_mm") + (v ? ",vx_instantaneous_mm_s,vy_instantaneous_mm_s" : "") +
           "\n";
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const auto& p = t.points[k];
    std::string row = std::to_string(p.frame) + "," + std::to_string(p.id) + "," + num(p.time_s) + "," + num(p.x_mm) +
                      "," + num(p.y_mm) + "," + num(p.r_mm);
    if (v) row += "," + num(t.vx_instantaneous_mm_s[k]) + "," + num(t.vy_instantaneous_mm_s[k]);
    f << row << "\n";
  }
  f.close();
}

// Every particle of the run in every frame (ExportOptions::constant_count):
// the rows, and for each whether the particle is in view (1) or parked (0).
struct Padded {
  Trajectories t;
  std::vector<char> present;
};

// The data's extent in the physical frame (mm) and the largest radius.
struct Extent {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0, r = 0;
};

Extent extent_of(const Trajectories& t, const std::vector<char>* present) {
  Extent e{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), 0.0};
  bool any = false;
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    if (present && !(*present)[k]) continue;
    const auto& p = t.points[k];
    e.x0 = std::min(e.x0, p.x_mm), e.x1 = std::max(e.x1, p.x_mm);
    e.y0 = std::min(e.y0, p.y_mm), e.y1 = std::max(e.y1, p.y_mm);
    e.r = std::max(e.r, p.r_mm);
    any = true;
  }
  if (!any) e = Extent{};
  return e;
}

Padded constant_count(const Trajectories& t) {
  std::map<std::int64_t, double> radius;  // each particle's first radius, for its parked rows
  for (const auto& p : t.points) radius.emplace(p.id, p.r_mm);
  // Parked beyond the box's corner (x right, y down: below-right of the data,
  // four pads out), where the LAMMPS box (extent + pad) does not reach.
  const Extent e = extent_of(t, nullptr);
  const double pad = e.r > 0 ? e.r : 0.5;
  const double park_x = e.x1 + 4 * pad, park_y = e.y1 + 4 * pad;
  Padded out;
  out.t.frame_interval_s = t.frame_interval_s;
  out.t.info = t.info;
  for (const auto& [b, end] : frames_of(t)) {
    std::size_t k = b;
    for (const auto& [id, r] : radius) {
      while (k < end && t.points[k].id < id) ++k;  // rows are sorted by id within a frame
      const bool here = k < end && t.points[k].id == id;
      out.t.points.push_back(here ? t.points[k]
                                  : TrajectoryPoint{t.points[b].frame, t.points[b].time_s, id, park_x, park_y, r});
      out.present.push_back(here ? 1 : 0);
    }
  }
  return out;
}

void write_xyz(const Trajectories& t, const fs::path& path, double ys, const std::vector<char>* present) {
  File f(path);
  const std::string properties = present ? "id:I:1:pos:R:3:radius:R:1:present:I:1" : "id:I:1:pos:R:3:radius:R:1";
  for (const auto& [b, e] : frames_of(t)) {
    f << std::to_string(e - b) << "\n";
    f << "Properties=" + properties + " Time=" + num(t.points[b].time_s) +
             " Frame=" + std::to_string(t.points[b].frame) + " pbc=\"F F F\" units=\"mm s\"\n";
    for (std::size_t k = b; k < e; ++k) {
      const auto& p = t.points[k];
      f << std::to_string(p.id) + " " + num(p.x_mm) + " " + num(ys * p.y_mm) + " 0 " + num(p.r_mm) +
               (present ? ((*present)[k] ? " 1" : " 0") : "") + "\n";
    }
  }
  f.close();
}

void write_lammps_dump(const Trajectories& t, const fs::path& path, double ys, const std::vector<char>* present) {
  // One box for the whole run: the extent of the particles in view, widened by the largest radius.
  const Extent ext = extent_of(t, present);
  const double x0 = ext.x0, x1 = ext.x1, y0 = std::min(ys * ext.y0, ys * ext.y1), y1 = std::max(ys * ext.y0, ys * ext.y1);
  const double pad = ext.r > 0 ? ext.r : 0.5;
  const std::string box = "ITEM: BOX BOUNDS ff ff ff\n" + num(x0 - pad) + " " + num(x1 + pad) + "\n" + num(y0 - pad) +
                          " " + num(y1 + pad) + "\n" + num(-pad) + " " + num(pad) + "\n";
  File f(path);
  for (const auto& [b, e] : frames_of(t)) {
    f << "ITEM: TIMESTEP\n" + std::to_string(t.points[b].frame) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(e - b) +
             "\n" + box + (present ? "ITEM: ATOMS id type x y z radius present\n" : "ITEM: ATOMS id type x y z radius\n");
    for (std::size_t k = b; k < e; ++k) {
      const auto& p = t.points[k];
      // Parked particles are type 2 (and present 0): a viewer hides them by type.
      const bool here = !present || (*present)[k];
      f << std::to_string(p.id) + (here ? " 1 " : " 2 ") + num(p.x_mm) + " " + num(ys * p.y_mm) + " 0 " + num(p.r_mm) +
               (present ? (here ? " 1" : " 0") : "") + "\n";
    }
  }
  f.close();
}

std::string vtp_name(std::int64_t frame) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "frame_%06lld.vtp", static_cast<long long>(frame));
  return buf;
}

std::string vtu_name(std::int64_t frame) {
  std::string name = vtp_name(frame);
  return name.replace(name.size() - 4, 4, ".vtu");
}

// One frame's arrays as VTK XML ascii text.
struct VtkArrays {
  std::string n, points, ids, radii, conn, offsets, types;
};

VtkArrays vtk_arrays(const Trajectories& t, std::size_t b, std::size_t e, double ys) {
  VtkArrays a;
  a.n = std::to_string(e - b);
  for (std::size_t k = b; k < e; ++k) {
    const auto& p = t.points[k];
    a.points += num(p.x_mm) + " " + num(ys * p.y_mm) + " 0\n";
    a.ids += std::to_string(p.id) + " ";
    a.radii += num(p.r_mm) + " ";
    a.conn += std::to_string(k - b) + " ";
    a.offsets += std::to_string(k - b + 1) + " ";
    a.types += "1 ";  // VTK_VERTEX
  }
  return a;
}

std::string point_data(const VtkArrays& a) {
  return "      <PointData Scalars=\"radius_mm\">\n"
         "        <DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">" + a.ids + "</DataArray>\n"
         "        <DataArray type=\"Float64\" Name=\"radius_mm\" format=\"ascii\">" + a.radii + "</DataArray>\n"
         "      </PointData>\n      <Points>\n"
         "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n" + a.points +
         "        </DataArray>\n      </Points>\n";
}

// PolyData (.vtp, ParaView's series) with the points as vertices.
std::string vtp_text(const VtkArrays& a) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <PolyData>\n    <Piece NumberOfPoints=\"" + a.n + "\" NumberOfVerts=\"" + a.n +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n" + point_data(a) +
         "      <Verts>\n"
         "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" + a.conn + "</DataArray>\n"
         "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" + a.offsets + "</DataArray>\n"
         "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

// UnstructuredGrid (.vtu) of vertex cells: the same frame for readers without
// PolyData (meshio).
std::string vtu_text(const VtkArrays& a) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" + a.n + "\" NumberOfCells=\"" + a.n + "\">\n" +
         point_data(a) + "      <Cells>\n"
         "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" + a.conn + "</DataArray>\n"
         "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" + a.offsets + "</DataArray>\n"
         "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" + a.types + "</DataArray>\n"
         "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

std::vector<std::string> write_vtk(const Trajectories& t, const fs::path& dir, double ys) {
  std::vector<std::string> names, vtu_names;
  fs::create_directories(dir / "frames");
  std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& [b, e] : frames_of(t)) {
    const std::string name = "frames/" + vtp_name(t.points[b].frame), vtu = "frames/" + vtu_name(t.points[b].frame);
    const VtkArrays a = vtk_arrays(t, b, e, ys);
    File f(dir / name);
    f << vtp_text(a);
    f.close();
    File g(dir / vtu);
    g << vtu_text(a);
    g.close();
    pvd += "    <DataSet timestep=\"" + num(t.points[b].time_s) + "\" part=\"0\" file=\"" + name + "\"/>\n";
    names.push_back(name);
    vtu_names.push_back(vtu);
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  File f(dir / "trajectories.pvd");
  f << pvd;
  f.close();
  names.insert(names.begin(), "trajectories.pvd");
  names.insert(names.end(), vtu_names.begin(), vtu_names.end());
  return names;
}

}  // namespace

std::vector<std::string> export_trajectories(const Trajectories& t, const fs::path& dir, const ExportOptions& o) {
  const double ys = o.y_up ? -1.0 : 1.0;
  const bool padded_format = o.format == ExportFormat::xyz || o.format == ExportFormat::lammps_dump;
  if (o.constant_count && !padded_format)
    throw ConfigError(describe("constant_count", "applies to xyz and lammps-dump only (" + to_string(o.format) + ")"));
  Padded padded;
  if (o.constant_count) padded = constant_count(t);
  const Trajectories& rows = o.constant_count ? padded.t : t;
  const std::vector<char>* present = o.constant_count ? &padded.present : nullptr;
  switch (o.format) {
    case ExportFormat::csv: write_csv(t, dir / "trajectories.csv"); return {"trajectories.csv"};
    case ExportFormat::xyz: write_xyz(rows, dir / "trajectories.xyz", ys, present); return {"trajectories.xyz"};
    case ExportFormat::lammps_dump:
      write_lammps_dump(rows, dir / "trajectories.dump", ys, present);
      return {"trajectories.dump"};
    case ExportFormat::vtk: return write_vtk(t, dir, ys);
  }
  return {};
}

}  // namespace ptv::io
