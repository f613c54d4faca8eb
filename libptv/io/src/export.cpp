// Trajectories as CSV, extended XYZ, LAMMPS dump and VTK (see export.hpp).
#include "ptv/io/export.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <limits>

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

void write_xyz(const Trajectories& t, const fs::path& path, double ys) {
  File f(path);
  for (const auto& [b, e] : frames_of(t)) {
    f << std::to_string(e - b) << "\n";
    f << "Properties=id:I:1:pos:R:3:radius:R:1 Time=" + num(t.points[b].time_s) +
             " Frame=" + std::to_string(t.points[b].frame) + " pbc=\"F F F\" units=\"mm s\"\n";
    for (std::size_t k = b; k < e; ++k) {
      const auto& p = t.points[k];
      f << std::to_string(p.id) + " " + num(p.x_mm) + " " + num(ys * p.y_mm) + " 0 " + num(p.r_mm) + "\n";
    }
  }
  f.close();
}

void write_lammps_dump(const Trajectories& t, const fs::path& path, double ys) {
  // One box for the whole run: the data's extent, widened by the largest radius.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0, r = 0;
  for (const auto& p : t.points) {
    x0 = std::min(x0, p.x_mm), x1 = std::max(x1, p.x_mm);
    y0 = std::min(y0, ys * p.y_mm), y1 = std::max(y1, ys * p.y_mm);
    r = std::max(r, p.r_mm);
  }
  if (t.points.empty()) x0 = x1 = y0 = y1 = 0;
  const double pad = r > 0 ? r : 0.5;
  const std::string box = "ITEM: BOX BOUNDS ff ff ff\n" + num(x0 - pad) + " " + num(x1 + pad) + "\n" + num(y0 - pad) +
                          " " + num(y1 + pad) + "\n" + num(-pad) + " " + num(pad) + "\n";
  File f(path);
  for (const auto& [b, e] : frames_of(t)) {
    f << "ITEM: TIMESTEP\n" + std::to_string(t.points[b].frame) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(e - b) +
             "\n" + box + "ITEM: ATOMS id type x y z radius\n";
    for (std::size_t k = b; k < e; ++k) {
      const auto& p = t.points[k];
      f << std::to_string(p.id) + " 1 " + num(p.x_mm) + " " + num(ys * p.y_mm) + " 0 " + num(p.r_mm) + "\n";
    }
  }
  f.close();
}

std::string vtp_name(std::int64_t frame) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "frame_%06lld.vtp", static_cast<long long>(frame));
  return buf;
}

std::vector<std::string> write_vtk(const Trajectories& t, const fs::path& dir, double ys) {
  std::vector<std::string> names;
  fs::create_directories(dir / "frames");
  std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& [b, e] : frames_of(t)) {
    const std::string name = "frames/" + vtp_name(t.points[b].frame);
    const std::string n = std::to_string(e - b);
    std::string points, ids, radii, conn, offsets;
    for (std::size_t k = b; k < e; ++k) {
      const auto& p = t.points[k];
      points += num(p.x_mm) + " " + num(ys * p.y_mm) + " 0\n";
      ids += std::to_string(p.id) + " ";
      radii += num(p.r_mm) + " ";
      conn += std::to_string(k - b) + " ";
      offsets += std::to_string(k - b + 1) + " ";
    }
    File f(dir / name);
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <PolyData>\n    <Piece NumberOfPoints=\"" + n + "\" NumberOfVerts=\"" + n +
             "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
             "      <PointData Scalars=\"radius_mm\">\n"
             "        <DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">" + ids + "</DataArray>\n"
             "        <DataArray type=\"Float64\" Name=\"radius_mm\" format=\"ascii\">" + radii + "</DataArray>\n"
             "      </PointData>\n      <Points>\n"
             "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n" + points +
             "        </DataArray>\n      </Points>\n      <Verts>\n"
             "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" + conn + "</DataArray>\n"
             "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" + offsets + "</DataArray>\n"
             "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
    f.close();
    pvd += "    <DataSet timestep=\"" + num(t.points[b].time_s) + "\" part=\"0\" file=\"" + name + "\"/>\n";
    names.push_back(name);
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  File f(dir / "trajectories.pvd");
  f << pvd;
  f.close();
  names.insert(names.begin(), "trajectories.pvd");
  return names;
}

}  // namespace

std::vector<std::string> export_trajectories(const Trajectories& t, const fs::path& dir, const ExportOptions& o) {
  const double ys = o.y_up ? -1.0 : 1.0;
  switch (o.format) {
    case ExportFormat::csv: write_csv(t, dir / "trajectories.csv"); return {"trajectories.csv"};
    case ExportFormat::xyz: write_xyz(t, dir / "trajectories.xyz", ys); return {"trajectories.xyz"};
    case ExportFormat::lammps_dump: write_lammps_dump(t, dir / "trajectories.dump", ys); return {"trajectories.dump"};
    case ExportFormat::vtk: return write_vtk(t, dir, ys);
  }
  return {};
}

}  // namespace ptv::io
