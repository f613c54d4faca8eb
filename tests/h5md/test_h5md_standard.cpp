// The H5MD 1.1 checker (h5md_check.hpp) against files written by hand with
// the HDF5 C API after the specification, against broken variants of them
// (each rule must fire), and against every kind of file libptv's writers make.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "h5md_check.hpp"
#include "ptv/io/h5md.hpp"

namespace fs = std::filesystem;
using ptv::test::h5md_violations;
using ptv::test::valid_h5md_unit;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(PTV_TEST_TMP) / "h5md_standard" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}

bool mentions(const std::vector<std::string>& v, const std::string& what) {
  for (const auto& l : v)
    if (l.find(what) != std::string::npos) return true;
  return false;
}

// ---- a hand-made H5MD file, piece by piece (options break one rule each)
struct Spec {
  bool h5md = true;
  int version_minor = 1;
  bool vl_author = false;            // author name as a variable-length string
  bool box_dimension_array = false;  // dimension as Integer[1] instead of a scalar
  bool units_module = true;
  std::string position_unit = "mm";
  bool loadcell_as_plain_datasets = false;  // /observables/loadcell/{time, mass}
  bool decreasing_step = false;
  bool short_value = false;          // value has fewer rows than step
};

void fixed_attr(hid_t obj, const char* name, const std::vector<std::string>& v, bool scalar) {
  std::size_t size = 1;
  for (const auto& s : v) size = std::max(size, s.size() + 1);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, size);
  hsize_t n = v.size();
  hid_t sp = scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  std::vector<char> buf(size * v.size(), '\0');
  for (std::size_t k = 0; k < v.size(); ++k) std::copy(v[k].begin(), v[k].end(), buf.begin() + k * size);
  hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, t, buf.data());
  H5Aclose(a), H5Sclose(sp), H5Tclose(t);
}

void vl_attr(hid_t obj, const char* name, const std::string& v) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = v.c_str();
  H5Awrite(a, t, &p);
  H5Aclose(a), H5Sclose(sp), H5Tclose(t);
}

void int_attr(hid_t obj, const char* name, const std::vector<int>& v, bool scalar) {
  hsize_t n = v.size();
  hid_t sp = scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  hid_t a = H5Acreate2(obj, name, H5T_STD_I32LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT, v.data());
  H5Aclose(a), H5Sclose(sp);
}

hid_t dataset(hid_t loc, const char* name, hid_t type, const std::vector<hsize_t>& dims, const void* data) {
  hid_t sp = dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t d = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, type == H5T_STD_I64LE ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Sclose(sp);
  return d;
}

fs::path write_by_hand(const fs::path& path, const Spec& s) {
  hid_t f = H5Fcreate(path.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (s.h5md) {
    hid_t h = H5Gcreate2(f, "h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int_attr(h, "version", {1, s.version_minor}, false);
    hid_t a = H5Gcreate2(h, "author", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (s.vl_author) vl_attr(a, "name", "Someone");
    else fixed_attr(a, "name", {"Someone"}, true);
    hid_t c = H5Gcreate2(h, "creator", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    fixed_attr(c, "name", {"by hand"}, true);
    fixed_attr(c, "version", {"1"}, true);
    if (s.units_module) {
      hid_t m = H5Gcreate2(h, "modules", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      hid_t u = H5Gcreate2(m, "units", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      int_attr(u, "version", {1, 0}, false);
      vl_attr(u, "system", "SI");
      H5Gclose(u), H5Gclose(m);
    }
    H5Gclose(c), H5Gclose(a), H5Gclose(h);
  }
  hid_t p = H5Gcreate2(f, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t g = H5Gcreate2(p, "grains", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t box = H5Gcreate2(g, "box", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int_attr(box, "dimension", {2}, !s.box_dimension_array);
  fixed_attr(box, "boundary", {"none", "none"}, false);
  H5Gclose(box);
  hid_t pos = H5Gcreate2(g, "position", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const std::vector<long long> step = s.decreasing_step ? std::vector<long long>{0, 2, 1} : std::vector<long long>{0, 1, 2};
  const std::vector<double> time{0, 0.002, 0.004};
  const std::vector<double> xy(3 * 2 * 2, 1.0);
  H5Dclose(dataset(pos, "step", H5T_STD_I64LE, {3}, step.data()));
  hid_t t = dataset(pos, "time", H5T_IEEE_F64LE, {3}, time.data());
  hid_t v = dataset(pos, "value", H5T_IEEE_F64LE, {s.short_value ? hsize_t{2} : hsize_t{3}, 2, 2}, xy.data());
  vl_attr(t, "unit", "s");
  vl_attr(v, "unit", s.position_unit);
  H5Dclose(t), H5Dclose(v), H5Gclose(pos), H5Gclose(g), H5Gclose(p);
  hid_t o = H5Gcreate2(f, "observables", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  hid_t lc = H5Gcreate2(o, s.loadcell_as_plain_datasets ? "loadcell" : "loadcell_mass", H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT);
  const std::vector<double> m{0, 1, 2};
  if (s.loadcell_as_plain_datasets) {
    H5Dclose(dataset(lc, "time", H5T_IEEE_F64LE, {3}, time.data()));
    H5Dclose(dataset(lc, "mass", H5T_IEEE_F64LE, {3}, m.data()));
  } else {
    H5Dclose(dataset(lc, "step", H5T_STD_I64LE, {3}, step.data()));
    H5Dclose(dataset(lc, "time", H5T_IEEE_F64LE, {3}, time.data()));
    hid_t mv = dataset(lc, "value", H5T_IEEE_F64LE, {3}, m.data());
    vl_attr(mv, "unit", "g");
    H5Dclose(mv);
  }
  const double phi = 0.8;
  H5Dclose(dataset(o, "phi", H5T_IEEE_F64LE, {}, &phi));  // a time-independent element
  H5Gclose(lc), H5Gclose(o), H5Fclose(f);
  return path;
}

}  // namespace

TEST(H5mdStandard, UnitNotation) {
  for (const char* ok : {"mm", "s", "g", "mm s-1", "mm+2 s-2", "s mm-1", "1", "60 s", "10+3 m", "nm+3", "um+2 s-1",
                         "kg m s-2", "degree"})
    EXPECT_TRUE(valid_h5md_unit(ok)) << ok;
  for (const char* bad : {"", "px", "mm2 s-2", "mm^2/s^2", "mm/s", "mm  s-1", " mm", "s s", "m+0", "2 3", "s 60",
                          "mm s-"})
    EXPECT_FALSE(valid_h5md_unit(bad)) << bad;
}

TEST(H5mdStandard, HandWrittenFileFollowsTheLayout) {
  const auto dir = scratch("by_hand");
  const auto v = h5md_violations(write_by_hand(dir / "ok.h5", {}));
  EXPECT_TRUE(v.empty()) << joined(v);
}

TEST(H5mdStandard, EachBrokenRuleIsReported) {
  const auto dir = scratch("broken");
  struct Case {
    const char* name;
    std::function<void(Spec&)> breaks;
    const char* expect;
  };
  const std::vector<Case> cases = {
      {"no_h5md", [](Spec& s) { s.h5md = false; }, "/h5md: missing"},
      {"version", [](Spec& s) { s.version_minor = 0; }, "/h5md@version"},
      {"vl_author", [](Spec& s) { s.vl_author = true; }, "/h5md/author@name: not a fixed-length string"},
      {"box_dimension", [](Spec& s) { s.box_dimension_array = true; }, "box@dimension: not a scalar"},
      {"no_units_module", [](Spec& s) { s.units_module = false; }, "/h5md/modules/units: missing"},
      {"bad_unit", [](Spec& s) { s.position_unit = "mm2"; }, "position/value@unit: 'mm2'"},
      {"px_unit", [](Spec& s) { s.position_unit = "px"; }, "position/value@unit: 'px'"},
      {"loadcell", [](Spec& s) { s.loadcell_as_plain_datasets = true; }, "/observables/loadcell/time"},
      {"step", [](Spec& s) { s.decreasing_step = true; }, "position/step: not increasing"},
      {"rows", [](Spec& s) { s.short_value = true; }, "value has 2 rows but step has 3"},
  };
  for (const auto& c : cases) {
    Spec s;
    c.breaks(s);
    const auto v = h5md_violations(write_by_hand(dir / (std::string(c.name) + ".h5"), s));
    EXPECT_TRUE(mentions(v, c.expect)) << c.name << ": expected '" << c.expect << "' among\n" << joined(v);
  }
  EXPECT_FALSE(h5md_violations(dir / "absent.h5").empty());
}

TEST(H5mdStandard, LibptvWritersFollowTheLayout) {
  const auto dir = scratch("writers");
  // tracks.h5 as `ptv track` writes it: pixels, quality, particles entering and leaving.
  ptv::Trajectories t;
  t.frame_interval_s = 0.002;
  ptv::PixelTracks px;
  for (std::int64_t f = 0; f < 40; ++f)
    for (std::int64_t id = f / 10; id < f / 10 + 3; ++id) {
      t.points.push_back({f, 0.002 * static_cast<double>(f), id, 1.0 * static_cast<double>(id), -2.0, 3.175});
      px.push_back({f, id, 100.0 + static_cast<double>(id), 50.0, 12.2, 0.9});
      t.vx_instantaneous_mm_s.push_back(1.0);
      t.vy_instantaneous_mm_s.push_back(2.0);
    }
  ptv::io::H5mdOptions o;
  o.with_instantaneous_velocity = true;
  ptv::io::write_trajectories_h5(dir / "tracks.h5", t, &px, {{"run", {{"source_kind", "footage"}}}}, o);
  auto v = h5md_violations(dir / "tracks.h5");
  EXPECT_TRUE(v.empty()) << joined(v);

  // A streamed DEM-like file with time-dependent and time-independent observables.
  {
    ptv::io::H5mdWriter w(dir / "trajectories.h5", {});
    w.append_frame(0, 0.0, {{0, 0.0, 1, 0, -3, 3.175}});
    w.append_frame(1, 0.002, {{1, 0.002, 1, 0, -2.9, 3.175}});
    w.write_observable_series("loadcell_mass", {0.0, 0.01, 0.02}, std::vector<double>{0, 1.0, 2.0}, "g");
    w.write_observable_series("exits", {0.5, 0.5, 0.7}, std::vector<std::int64_t>{1, 2, 3}, "");
    w.write_observable("flow_rate", {12.5}, {}, "g s-1");
    w.close();
  }
  v = h5md_violations(dir / "trajectories.h5");
  EXPECT_TRUE(v.empty()) << joined(v);

  // stats.h5
  ptv::io::write_results_h5(dir / "stats.h5", {{"stats", {{"phi", 0.8}}}},
                            {{"observables/tgx_mm2_s2", {1234.5}, {}, "mm+2 s-2"},
                             {"observables/pdf_vx/density", {0.1, 0.2}, {2}, "s mm-1"},
                             {"observables/field/count", {1, 2, 3, 4}, {2, 2}, "1"}});
  v = h5md_violations(dir / "stats.h5");
  EXPECT_TRUE(v.empty()) << joined(v);
}
