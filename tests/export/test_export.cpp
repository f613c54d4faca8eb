// ptv::io::export_trajectories: each format written, then parsed back by a
// reader written here from the format's description (the LAMMPS dump by the
// project's own reader, libptv/lammps), and compared value by value with the
// table that was written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/io/export.hpp"
#include "ptv/lammps/dump.hpp"

namespace fs = std::filesystem;
using namespace ptv;
using namespace ptv::io;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PTV_TEST_TMP) / "export" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Particles entering and leaving, full-mantissa values, an irregular clock.
Trajectories fixture() {
  Trajectories t;
  t.frame_interval_s = 0.002;
  for (std::int64_t f = 3; f < 12; ++f)
    for (std::int64_t id = f / 4; id < f / 4 + 3; ++id) {
      const double x = std::sin(1.0 + static_cast<double>(f * 7 + id)) * 20.0;
      const double y = -std::cos(0.3 + static_cast<double>(f * 3 + id)) * 15.0 - 15.0;
      t.points.push_back({f, 0.002 * static_cast<double>(f) + 1e-7 * static_cast<double>(f * f), id, x, y,
                          3.175 + 0.001 * static_cast<double>(id)});
      t.vx_instantaneous_mm_s.push_back(x * 3.0);
      t.vy_instantaneous_mm_s.push_back(y / 7.0);
    }
  return t;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double d(const std::string& s) {
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  EXPECT_EQ(used, s.size()) << s;
  return v;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  return out;
}

}  // namespace

TEST(Export, FormatNames) {
  EXPECT_EQ(parse_export_format("lammps-dump", "--to"), ExportFormat::lammps_dump);
  for (auto f : {ExportFormat::csv, ExportFormat::xyz, ExportFormat::lammps_dump, ExportFormat::vtk})
    EXPECT_EQ(parse_export_format(to_string(f), "--to"), f);
  try {
    parse_export_format("pdb", "--to");
    ADD_FAILURE() << "pdb accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--to"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pdb"), std::string::npos) << e.what();
  }
}

TEST(Export, CsvReadsBackExactly) {
  const auto t = fixture();
  const auto dir = scratch("csv");
  EXPECT_EQ(export_trajectories(t, dir, {ExportFormat::csv}), std::vector<std::string>{"trajectories.csv"});
  std::istringstream in(slurp(dir / "trajectories.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,particle,time_s,x_mm,y_mm,r_mm,vx_instantaneous_mm_s,vy_instantaneous_mm_s");
  std::size_t k = 0;
  while (std::getline(in, line)) {
    const auto c = split(line, ',');
    ASSERT_EQ(c.size(), 8u) << line;
    ASSERT_LT(k, t.points.size());
    const auto& p = t.points[k];
    EXPECT_EQ(std::stoll(c[0]), p.frame);
    EXPECT_EQ(std::stoll(c[1]), p.id);
    EXPECT_EQ(d(c[2]), p.time_s);  // bit for bit
    EXPECT_EQ(d(c[3]), p.x_mm);
    EXPECT_EQ(d(c[4]), p.y_mm);  // the physical frame: y down, as written
    EXPECT_EQ(d(c[5]), p.r_mm);
    EXPECT_EQ(d(c[6]), t.vx_instantaneous_mm_s[k]);
    EXPECT_EQ(d(c[7]), t.vy_instantaneous_mm_s[k]);
    ++k;
  }
  EXPECT_EQ(k, t.points.size());
}

TEST(Export, ExtendedXyzBlocksPerFrame) {
  const auto t = fixture();
  const auto dir = scratch("xyz");
  export_trajectories(t, dir, {ExportFormat::xyz});
  std::istringstream in(slurp(dir / "trajectories.xyz"));
  std::string line;
  std::size_t k = 0, blocks = 0;
  const std::regex comment(R"(^Properties=id:I:1:pos:R:3:radius:R:1 Time=(\S+) Frame=(\d+) .*$)");
  while (std::getline(in, line)) {
    const std::size_t n = std::stoul(line);
    ASSERT_TRUE(std::getline(in, line));
    std::smatch m;
    ASSERT_TRUE(std::regex_match(line, m, comment)) << line;
    ASSERT_LT(k, t.points.size());
    EXPECT_EQ(d(m[1]), t.points[k].time_s);
    EXPECT_EQ(std::stoll(m[2]), t.points[k].frame);
    for (std::size_t i = 0; i < n; ++i, ++k) {
      ASSERT_TRUE(std::getline(in, line));
      const auto c = split(line, ' ');
      ASSERT_EQ(c.size(), 5u) << line;
      const auto& p = t.points[k];
      EXPECT_EQ(std::stoll(c[0]), p.id);
      EXPECT_EQ(d(c[1]), p.x_mm);
      EXPECT_EQ(d(c[2]), -p.y_mm);  // viewers: y up
      EXPECT_EQ(d(c[3]), 0.0);
      EXPECT_EQ(d(c[4]), p.r_mm);
    }
    ++blocks;
  }
  EXPECT_EQ(k, t.points.size());
  EXPECT_EQ(blocks, 9u);
}

TEST(Export, LammpsDumpReadsBackThroughTheProjectsReader) {
  const auto t = fixture();
  const auto dir = scratch("dump");
  export_trajectories(t, dir, {ExportFormat::lammps_dump});
  // The reader takes LAMMPS units (length d, y up): d = 1 mm gives millimetres back.
  lammps::DumpOptions o;
  o.dt = 1.0;
  o.d_mm = 1.0;
  lammps::DumpReader reader(dir / "trajectories.dump", o);
  lammps::DumpFrame f;
  std::size_t k = 0;
  while (reader.next(f)) {
    ASSERT_LT(k, t.points.size());
    EXPECT_EQ(f.step, t.points[k].frame);  // TIMESTEP = frame number
    for (const auto& p : f.points) {
      ASSERT_LT(k, t.points.size());
      const auto& q = t.points[k++];
      EXPECT_EQ(p.id, q.id);
      EXPECT_EQ(p.x_mm, q.x_mm);
      EXPECT_EQ(p.y_mm, q.y_mm);  // the reader flips y back
      EXPECT_EQ(p.r_mm, q.r_mm);
    }
  }
  EXPECT_EQ(k, t.points.size());
  // The header the format asks for, and a box holding every disk.
  const auto text = slurp(dir / "trajectories.dump");
  EXPECT_EQ(text.rfind("ITEM: TIMESTEP\n3\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n", 0), 0u);
  EXPECT_NE(text.find("ITEM: ATOMS id type x y z radius\n"), std::string::npos);
}

TEST(Export, VtkSeriesOfPolyDataWithTimes) {
  const auto t = fixture();
  const auto dir = scratch("vtk");
  const auto files = export_trajectories(t, dir, {ExportFormat::vtk});
  ASSERT_EQ(files.size(), 19u);  // the .pvd, one .vtp and one .vtu per frame
  EXPECT_EQ(files[0], "trajectories.pvd");
  const std::string pvd = slurp(dir / "trajectories.pvd");
  const std::regex dataset(R"re(<DataSet timestep="([^"]+)" part="0" file="([^"]+)"/>)re");
  std::size_t k = 0, n_frames = 0;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), dataset); it != std::sregex_iterator(); ++it) {
    const double time = d((*it)[1]);
    const std::string vtp = slurp(dir / (*it)[2].str());
    ASSERT_FALSE(vtp.empty()) << (*it)[2];
    std::smatch m;
    ASSERT_TRUE(std::regex_search(vtp, m, std::regex(R"re(NumberOfPoints="(\d+)" NumberOfVerts="(\d+)")re")));
    const std::size_t n = std::stoul(m[1]);
    EXPECT_EQ(std::stoul(m[2]), n);
    auto array = [&](const std::string& name) {
      std::smatch a;
      EXPECT_TRUE(std::regex_search(vtp, a, std::regex("Name=\"" + name + "\" format=\"ascii\">([^<]*)<"))) << name;
      std::istringstream in(a[1].str());
      std::vector<std::string> v;
      for (std::string s; in >> s;) v.push_back(s);
      return v;
    };
    const auto ids = array("id"), radii = array("radius_mm"), offsets = array("offsets");
    std::smatch pts;
    ASSERT_TRUE(std::regex_search(vtp, pts, std::regex(R"re(NumberOfComponents="3" format="ascii">([^<]*)<)re")));
    std::istringstream pin(pts[1].str());
    std::vector<std::string> xyz;
    for (std::string s; pin >> s;) xyz.push_back(s);
    ASSERT_EQ(ids.size(), n);
    ASSERT_EQ(xyz.size(), 3 * n);
    ASSERT_EQ(offsets.size(), n);
    for (std::size_t i = 0; i < n; ++i, ++k) {
      ASSERT_LT(k, t.points.size());
      const auto& p = t.points[k];
      EXPECT_EQ(time, p.time_s);
      EXPECT_EQ(std::stoll(ids[i]), p.id);
      EXPECT_EQ(d(radii[i]), p.r_mm);
      EXPECT_EQ(d(xyz[3 * i]), p.x_mm);
      EXPECT_EQ(d(xyz[3 * i + 1]), -p.y_mm);
      EXPECT_EQ(std::stoul(offsets[i]), i + 1);
    }
    ++n_frames;
  }
  EXPECT_EQ(n_frames, 9u);
  EXPECT_EQ(k, t.points.size());
}

TEST(Export, YDownKeepsThePhysicalFrame) {
  const auto t = fixture();
  const auto dir = scratch("ydown");
  export_trajectories(t, dir, {ExportFormat::xyz, false});
  std::istringstream in(slurp(dir / "trajectories.xyz"));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::getline(in, line);
  EXPECT_EQ(d(split(line, ' ')[2]), t.points[0].y_mm);
}

// Every frame's .vtu (for meshio) holds what its .vtp holds, as vertex cells.
TEST(Export, VtkUnstructuredGridBesideEachPolyData) {
  const auto t = fixture();
  const auto dir = scratch("vtu");
  const auto files = export_trajectories(t, dir, {ExportFormat::vtk});
  std::size_t vtu = 0, k = 0;
  for (const auto& name : files) {
    if (fs::path(name).extension() != ".vtu") continue;
    ++vtu;
    const std::string text = slurp(dir / name);
    const std::string twin = slurp(dir / fs::path(name).replace_extension(".vtp"));
    ASSERT_NE(text.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos) << name;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, std::regex(R"re(NumberOfPoints="(\d+)" NumberOfCells="(\d+)")re")));
    const std::size_t n = std::stoul(m[1]);
    EXPECT_EQ(std::stoul(m[2]), n);
    // Points and point data are the .vtp's, character for character.
    const auto between = [](const std::string& s, const std::string& a, const std::string& b) {
      const auto i = s.find(a), j = s.find(b);
      return i == std::string::npos || j == std::string::npos ? std::string() : s.substr(i, j - i);
    };
    const std::string body = between(text, "<PointData", "</Points>");
    EXPECT_FALSE(body.empty());
    EXPECT_EQ(body, between(twin, "<PointData", "</Points>"));
    std::smatch types;
    ASSERT_TRUE(std::regex_search(text, types, std::regex(R"re(Name="types" format="ascii">([^<]*)<)re")));
    std::istringstream in(types[1].str());
    std::size_t count = 0;
    for (std::string s; in >> s; ++count) EXPECT_EQ(s, "1");  // VTK_VERTEX
    EXPECT_EQ(count, n);
    k += n;
  }
  EXPECT_EQ(vtu, 9u);
  EXPECT_EQ(k, t.points.size());
}

// constant_count: every frame holds the run's every particle; those not in
// view are parked at one point outside the dump's box and flagged.
TEST(Export, ConstantCountParksAbsentParticlesOutsideTheBox) {
  const auto t = fixture();
  std::map<std::int64_t, double> first_radius;
  for (const auto& p : t.points) first_radius.emplace(p.id, p.r_mm);
  const std::size_t n_ids = first_radius.size();  // ids 0..4 over the run, 3 in view per frame
  ASSERT_EQ(n_ids, 5u);
  const auto dir = scratch("constant");
  ExportOptions o{ExportFormat::lammps_dump};
  o.constant_count = true;
  export_trajectories(t, dir, o);
  lammps::DumpOptions d_opt;
  d_opt.dt = 1.0;
  d_opt.d_mm = 1.0;
  lammps::DumpReader reader(dir / "trajectories.dump", d_opt);
  lammps::DumpFrame f;
  std::size_t frames = 0, in_view = 0;
  std::optional<std::pair<double, double>> park;
  std::size_t k = 0;
  while (reader.next(f)) {
    ++frames;
    ASSERT_EQ(f.points.size(), n_ids) << "frame " << f.step;
    for (const auto& p : f.points) {
      const bool here = k < t.points.size() && t.points[k].frame == f.step && t.points[k].id == p.id;
      if (here) {
        EXPECT_EQ(p.x_mm, t.points[k].x_mm);
        EXPECT_EQ(p.y_mm, t.points[k].y_mm);
        ++k, ++in_view;
      } else {
        EXPECT_EQ(p.r_mm, first_radius[p.id]);
        if (!park) park = {p.x_mm, p.y_mm};
        EXPECT_EQ(std::make_pair(p.x_mm, p.y_mm), *park);  // one parking point
      }
    }
  }
  EXPECT_EQ(frames, 9u);
  EXPECT_EQ(in_view, t.points.size());
  ASSERT_TRUE(park);
  // Outside the box of the first frame's header (viewer frame: y = -y_mm), and
  // the flags: type 2 and present 0 exactly for the parked rows.
  const auto text = slurp(dir / "trajectories.dump");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(BOX BOUNDS ff ff ff\n(\S+) (\S+)\n(\S+) (\S+)\n)")));
  EXPECT_TRUE(park->first > d(m[2]) || -park->second < d(m[3])) << park->first << " " << park->second;
  EXPECT_NE(text.find("ITEM: ATOMS id type x y z radius present\n"), std::string::npos);
  std::size_t parked_rows = 0, flagged = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto c = split(line, ' ');
    if (c.size() != 7 || line.rfind("ITEM", 0) == 0) continue;
    const bool parked = d(c[2]) == park->first && d(c[3]) == -park->second;
    parked_rows += parked;
    flagged += c[1] == "2" && c[6] == "0";
    EXPECT_EQ(c[1] == "2", parked) << line;
    EXPECT_EQ(c[6] == "0", parked) << line;
  }
  EXPECT_EQ(parked_rows, frames * n_ids - t.points.size());
  EXPECT_EQ(flagged, parked_rows);

  // xyz: the same count per block and the present column.
  ExportOptions x{ExportFormat::xyz};
  x.constant_count = true;
  export_trajectories(t, dir, x);
  std::istringstream xin(slurp(dir / "trajectories.xyz"));
  std::string line;
  std::size_t blocks = 0;
  while (std::getline(xin, line)) {
    EXPECT_EQ(std::stoul(line), n_ids);
    ASSERT_TRUE(std::getline(xin, line));
    EXPECT_EQ(line.rfind("Properties=id:I:1:pos:R:3:radius:R:1:present:I:1 ", 0), 0u) << line;
    for (std::size_t i = 0; i < n_ids; ++i) ASSERT_TRUE(std::getline(xin, line));
    ++blocks;
  }
  EXPECT_EQ(blocks, 9u);
  // Formats with no use for it refuse it.
  ExportOptions v{ExportFormat::vtk};
  v.constant_count = true;
  EXPECT_THROW(export_trajectories(t, dir, v), ConfigError);
}
