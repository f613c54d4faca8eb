// ptv::io::export_trajectories: each format written, then parsed back by a
// reader written here from the format's description (the LAMMPS dump by the
// project's own reader, libptv/lammps), and compared value by value with the
// table that was written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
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
  ASSERT_EQ(files.size(), 10u);  // the .pvd and one .vtp per frame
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
