#include "h5md_check.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

namespace ptv::test {
namespace {

// ---- small RAII and readers over the C API (independent of libptv's io module)

struct Id {
  hid_t id = H5I_INVALID_HID;
  explicit Id(hid_t i = H5I_INVALID_HID) : id(i) {}
  ~Id() {
    if (id < 0) return;
    switch (H5Iget_type(id)) {
      case H5I_FILE: H5Fclose(id); break;
      case H5I_GROUP: H5Gclose(id); break;
      case H5I_DATASET: H5Dclose(id); break;
      case H5I_DATASPACE: H5Sclose(id); break;
      case H5I_DATATYPE: H5Tclose(id); break;
      case H5I_ATTR: H5Aclose(id); break;
      default: break;
    }
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  explicit operator bool() const { return id >= 0; }
};

std::vector<std::string> members(hid_t group) {
  std::vector<std::string> names;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
             [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
               static_cast<std::vector<std::string>*>(out)->push_back(name);
               return 0;
             },
             &names);
  return names;
}

bool has_link(hid_t loc, const std::string& name) { return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0; }

H5I_type_t kind_of(hid_t loc, const std::string& name) {
  Id o(H5Oopen(loc, name.c_str(), H5P_DEFAULT));
  return o ? H5Iget_type(o.id) : H5I_BADID;
}

std::vector<hsize_t> dims_of(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> d(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, d.data(), nullptr);
  return d;
}

struct Strings {
  bool ok = false;         // a string attribute at all
  bool fixed = false;      // fixed-length
  bool ascii = false;      // ASCII character set
  bool scalar = false;
  std::vector<std::string> values;
};

Strings read_strings(hid_t attr) {
  Strings s;
  Id type(H5Aget_type(attr));
  if (H5Tget_class(type.id) != H5T_STRING) return s;
  s.ok = true;
  s.fixed = H5Tis_variable_str(type.id) <= 0;
  s.ascii = H5Tget_cset(type.id) == H5T_CSET_ASCII;
  Id space(H5Aget_space(attr));
  s.scalar = H5Sget_simple_extent_type(space.id) == H5S_SCALAR;
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id));
  if (s.fixed) {
    const std::size_t size = H5Tget_size(type.id);
    std::string buffer(size * n, '\0');
    H5Aread(attr, type.id, buffer.data());
    for (std::size_t k = 0; k < n; ++k) {
      std::string v = buffer.substr(k * size, size);
      s.values.push_back(v.substr(0, v.find('\0')));
    }
  } else {
    std::vector<char*> p(n, nullptr);
    Id mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.id, H5T_VARIABLE);
    H5Tset_cset(mem.id, H5Tget_cset(type.id));
    H5Aread(attr, mem.id, p.data());
    for (auto* c : p) {
      s.values.push_back(c ? c : "");
      H5free_memory(c);
    }
  }
  return s;
}

struct Checker {
  std::vector<std::string> out;
  bool units_declared = false;
  std::vector<std::string> unit_paths;  // objects with a unit attribute

  void fail(const std::string& where, const std::string& what) { out.push_back(where + ": " + what); }

  // A scalar fixed-length string attribute (H5MD metadata).
  void fixed_string_attribute(hid_t obj, const std::string& where, const char* name, bool required = true) {
    if (H5Aexists(obj, name) <= 0) {
      if (required) fail(where, std::string("missing attribute '") + name + "'");
      return;
    }
    Id a(H5Aopen(obj, name, H5P_DEFAULT));
    const auto s = read_strings(a.id);
    if (!s.ok) return fail(where + "@" + name, "not a string");
    if (!s.scalar) fail(where + "@" + name, "not a scalar");
    if (!s.fixed) fail(where + "@" + name, "not a fixed-length string (H5MD metadata)");
  }

  void integer_pair_attribute(hid_t obj, const std::string& where, const char* name, int major, int minor) {
    if (H5Aexists(obj, name) <= 0) return fail(where, std::string("missing attribute '") + name + "'");
    Id a(H5Aopen(obj, name, H5P_DEFAULT));
    Id type(H5Aget_type(a.id));
    Id space(H5Aget_space(a.id));
    if (H5Tget_class(type.id) != H5T_INTEGER) return fail(where + "@" + name, "not of Integer type");
    if (dims_of(space.id) != std::vector<hsize_t>{2}) return fail(where + "@" + name, "not of rank 1 and size 2");
    int v[2] = {0, 0};
    H5Aread(a.id, H5T_NATIVE_INT, v);
    if (major >= 0 && (v[0] != major || v[1] != minor))
      fail(where + "@" + name, "is [" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + "], expected [" +
                                   std::to_string(major) + ", " + std::to_string(minor) + "]");
  }

  void check_h5md(hid_t file) {
    if (kind_of(file, "h5md") != H5I_GROUP) return fail("/h5md", "missing (the one mandatory group)");
    Id g(H5Gopen2(file, "h5md", H5P_DEFAULT));
    integer_pair_attribute(g.id, "/h5md", "version", 1, 1);
    if (kind_of(g.id, "author") != H5I_GROUP) fail("/h5md/author", "missing");
    else {
      Id a(H5Gopen2(g.id, "author", H5P_DEFAULT));
      fixed_string_attribute(a.id, "/h5md/author", "name");
      fixed_string_attribute(a.id, "/h5md/author", "email", false);
    }
    if (kind_of(g.id, "creator") != H5I_GROUP) fail("/h5md/creator", "missing");
    else {
      Id c(H5Gopen2(g.id, "creator", H5P_DEFAULT));
      fixed_string_attribute(c.id, "/h5md/creator", "name");
      fixed_string_attribute(c.id, "/h5md/creator", "version");
    }
    if (kind_of(g.id, "modules") == H5I_GROUP) {
      Id m(H5Gopen2(g.id, "modules", H5P_DEFAULT));
      for (const auto& name : members(m.id)) {
        const std::string where = "/h5md/modules/" + name;
        if (kind_of(m.id, name) != H5I_GROUP) {
          fail(where, "a module is a group");
          continue;
        }
        Id mod(H5Gopen2(m.id, name.c_str(), H5P_DEFAULT));
        if (name == "units") {
          integer_pair_attribute(mod.id, where, "version", 1, 0);
          units_declared = true;
          if (H5Aexists(mod.id, "system") <= 0) fail(where, "missing attribute 'system'");
          else {
            Id s(H5Aopen(mod.id, "system", H5P_DEFAULT));
            const auto v = read_strings(s.id);
            if (!v.ok || v.fixed || !v.scalar) fail(where + "@system", "not a scalar variable-length string");
          }
        } else {
          integer_pair_attribute(mod.id, where, "version", -1, -1);
        }
      }
    }
  }

  // A time-dependent element: step, (time), value. Returns the number of samples (or -1).
  long long check_time_dependent(hid_t group, const std::string& where, int min_value_rank) {
    if (kind_of(group, "step") != H5I_DATASET) {
      fail(where, "time-dependent element without a 'step' dataset");
      return -1;
    }
    if (kind_of(group, "value") != H5I_DATASET) {
      fail(where, "time-dependent element without a 'value' dataset");
      return -1;
    }
    Id step(H5Dopen2(group, "step", H5P_DEFAULT));
    Id step_type(H5Dget_type(step.id));
    Id step_space(H5Dget_space(step.id));
    if (H5Tget_class(step_type.id) != H5T_INTEGER) fail(where + "/step", "not of Integer type");
    const auto sd = dims_of(step_space.id);
    const bool fixed = H5Sget_simple_extent_type(step_space.id) == H5S_SCALAR;
    Id value(H5Dopen2(group, "value", H5P_DEFAULT));
    Id value_space(H5Dget_space(value.id));
    const auto vd = dims_of(value_space.id);
    if (static_cast<int>(vd.size()) < min_value_rank)
      fail(where + "/value", "rank " + std::to_string(vd.size()) + ", expected at least " + std::to_string(min_value_rank));
    if (vd.empty()) {
      fail(where + "/value", "has no [variable] time dimension");
      return -1;
    }
    long long n = static_cast<long long>(vd[0]);
    if (fixed) {
      if (H5Aexists(step.id, "offset") > 0) {
        Id off(H5Aopen(step.id, "offset", H5P_DEFAULT));
        Id t(H5Aget_type(off.id));
        if (H5Tget_class(t.id) != H5T_INTEGER) fail(where + "/step@offset", "not of Integer type");
      }
    } else if (sd.size() != 1) {
      fail(where + "/step", "neither [variable] nor scalar");
    } else {
      if (sd[0] != vd[0])
        fail(where, "value has " + std::to_string(vd[0]) + " rows but step has " + std::to_string(sd[0]));
      std::vector<long long> s(static_cast<std::size_t>(sd[0]));
      if (!s.empty()) H5Dread(step.id, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
      for (std::size_t k = 1; k < s.size(); ++k)
        if (s[k] <= s[k - 1]) {
          fail(where + "/step", "not increasing at row " + std::to_string(k));
          break;
        }
    }
    if (has_link(group, "time")) {
      if (kind_of(group, "time") != H5I_DATASET) fail(where + "/time", "not a dataset");
      else {
        Id time(H5Dopen2(group, "time", H5P_DEFAULT));
        Id tt(H5Dget_type(time.id));
        Id ts(H5Dget_space(time.id));
        const auto cls = H5Tget_class(tt.id);
        if (cls != H5T_FLOAT && cls != H5T_INTEGER) fail(where + "/time", "neither Float nor Integer");
        const auto td = dims_of(ts.id);
        const bool tfixed = H5Sget_simple_extent_type(ts.id) == H5S_SCALAR;
        if (tfixed != fixed) fail(where + "/time", "not in the storage mode of step");
        else if (!fixed) {
          if (td != sd) fail(where + "/time", "shape differs from step's");
          else {
            std::vector<double> t(static_cast<std::size_t>(td[0]));
            if (!t.empty()) H5Dread(time.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data());
            for (std::size_t k = 1; k < t.size(); ++k)
              if (!(t[k] >= t[k - 1])) {
                fail(where + "/time", "not increasing at row " + std::to_string(k));
                break;
              }
          }
        }
      }
    }
    return n;
  }

  // particles/<group>
  void check_particle_group(hid_t g, const std::string& where) {
    int dimension = -1;
    if (kind_of(g, "box") != H5I_GROUP) fail(where + "/box", "missing (each particles group has a box)");
    else {
      Id box(H5Gopen2(g, "box", H5P_DEFAULT));
      const std::string w = where + "/box";
      if (H5Aexists(box.id, "dimension") <= 0) fail(w, "missing attribute 'dimension'");
      else {
        Id a(H5Aopen(box.id, "dimension", H5P_DEFAULT));
        Id t(H5Aget_type(a.id));
        Id s(H5Aget_space(a.id));
        if (H5Tget_class(t.id) != H5T_INTEGER) fail(w + "@dimension", "not of Integer type");
        else if (H5Sget_simple_extent_type(s.id) != H5S_SCALAR) fail(w + "@dimension", "not a scalar");
        else H5Aread(a.id, H5T_NATIVE_INT, &dimension);
      }
      bool all_none = true;
      if (H5Aexists(box.id, "boundary") <= 0) fail(w, "missing attribute 'boundary'");
      else {
        Id a(H5Aopen(box.id, "boundary", H5P_DEFAULT));
        const auto s = read_strings(a.id);
        if (!s.ok) fail(w + "@boundary", "not a string array");
        else {
          if (!s.fixed) fail(w + "@boundary", "not fixed-length strings");
          if (s.scalar || (dimension > 0 && static_cast<int>(s.values.size()) != dimension))
            fail(w + "@boundary", "not of rank 1 and size D = " + std::to_string(dimension));
          for (const auto& v : s.values) {
            if (v != "periodic" && v != "none") fail(w + "@boundary", "value '" + v + "' is neither periodic nor none");
            all_none = all_none && v == "none";
          }
        }
      }
      if (has_link(box.id, "edges")) {
        if (kind_of(box.id, "edges") == H5I_DATASET) {
          Id e(H5Dopen2(box.id, "edges", H5P_DEFAULT));
          Id s(H5Dget_space(e.id));
          const auto d = dims_of(s.id);
          const auto D = static_cast<hsize_t>(dimension);
          if (!(d == std::vector<hsize_t>{D} || d == std::vector<hsize_t>{D, D}))
            fail(w + "/edges", "shape is neither [D] nor [D][D]");
        } else {
          Id e(H5Gopen2(box.id, "edges", H5P_DEFAULT));
          check_time_dependent(e.id, w + "/edges", 2);
        }
      } else if (!all_none) {
        fail(w, "edges missing while a boundary is periodic");
      }
    }
    for (const auto& name : members(g)) {
      if (name == "box") continue;
      const std::string w = where + "/" + name;
      const auto k = kind_of(g, name);
      if (k == H5I_DATASET) continue;  // time-independent element
      if (k != H5I_GROUP) {
        fail(w, "neither a dataset nor a group");
        continue;
      }
      Id e(H5Gopen2(g, name.c_str(), H5P_DEFAULT));
      const auto n = check_time_dependent(e.id, w, 2);
      if (n < 0) continue;
      Id value(H5Dopen2(e.id, "value", H5P_DEFAULT));
      Id vt(H5Dget_type(value.id));
      Id vs(H5Dget_space(value.id));
      const auto vd = dims_of(vs.id);
      if ((name == "position" || name == "velocity" || name == "force" || name == "image") &&
          (vd.size() != 3 || static_cast<int>(vd[2]) != dimension))
        fail(w + "/value", "expected [variable][N][D] with D = " + std::to_string(dimension));
      if ((name == "id" || name == "species") && H5Tget_class(vt.id) != H5T_INTEGER)
        fail(w + "/value", "not of Integer type");
    }
  }

  void check_observables(hid_t g, const std::string& where) {
    for (const auto& name : members(g)) {
      const std::string w = where + "/" + name;
      const auto k = kind_of(g, name);
      if (k == H5I_DATASET) {
        if (name == "step" || name == "time")
          fail(w, "a '" + name + "' dataset in a group that is not a time-dependent element (no 'value')");
        continue;
      }
      if (k != H5I_GROUP) {
        fail(w, "neither a dataset nor a group");
        continue;
      }
      Id sub(H5Gopen2(g, name.c_str(), H5P_DEFAULT));
      if (has_link(sub.id, "value") || has_link(sub.id, "step")) check_time_dependent(sub.id, w, 1);
      else check_observables(sub.id, w);  // a subgroup of observables
    }
  }

  // Every object in the file, for unit attributes.
  void collect_units(hid_t loc, const std::string& where) {
    for (const auto& name : members(loc)) {
      const std::string w = where + "/" + name;
      Id o(H5Oopen(loc, name.c_str(), H5P_DEFAULT));
      if (!o) continue;
      if (H5Aexists(o.id, "unit") > 0) {
        unit_paths.push_back(w);
        Id a(H5Aopen(o.id, "unit", H5P_DEFAULT));
        const auto s = read_strings(a.id);
        if (!s.ok || s.fixed || !s.scalar || !s.ascii)
          fail(w + "@unit", "not a scalar variable-length ASCII string");
        else if (!valid_h5md_unit(s.values.at(0)))
          fail(w + "@unit", "'" + s.values.at(0) + "' is not in the units module's notation");
      }
      if (H5Iget_type(o.id) == H5I_GROUP) collect_units(o.id, w);
    }
  }
};

bool is_number(const std::string& t) {
  // integer or decimal fraction, optionally with a signed power: "60", "0.5", "10+3"
  std::size_t i = 0;
  auto digits = [&] {
    const auto start = i;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
    return i > start;
  };
  if (!digits()) return false;
  if (i < t.size() && t[i] == '.') {
    ++i;
    if (!digits()) return false;
  }
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) {
    ++i;
    if (!digits()) return false;
  }
  return i == t.size();
}

bool is_symbol(const std::string& s) {
  static const std::set<std::string> base = {"m",   "Ang", "L",  "s",   "Hz",  "kg",  "g",     "u",      "N",
                                             "dyn", "Pa",  "bar", "atm", "poise", "J",  "cal",   "erg",    "eV",
                                             "W",   "K",   "mol", "A",   "C",   "V",   "cd",    "rad",    "degree",
                                             "pi",  "kB",  "Nav", "c",   "e"};
  static const std::vector<std::string> prefixes = {"E", "P", "T", "G", "M", "k", "h", "da",
                                                    "d", "c", "m", "u", "n", "p", "f", "a"};
  if (base.count(s)) return true;
  for (const auto& p : prefixes)
    if (s.size() > p.size() && s.compare(0, p.size(), p) == 0 && base.count(s.substr(p.size()))) return true;
  return false;
}

}  // namespace

bool valid_h5md_unit(const std::string& unit) {
  if (unit.empty()) return false;
  std::vector<std::string> tokens;
  std::size_t start = 0;
  while (true) {
    const auto space = unit.find(' ', start);
    tokens.push_back(unit.substr(start, space == std::string::npos ? std::string::npos : space - start));
    if (space == std::string::npos) break;
    start = space + 1;
  }
  std::set<std::string> seen;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const auto& t = tokens[k];
    if (t.empty()) return false;  // two spaces, or a leading/trailing one
    if (std::isdigit(static_cast<unsigned char>(t[0]))) {
      if (k != 0 || !is_number(t)) return false;  // at most one number, first
      continue;
    }
    // symbol, then an optional signed non-zero power
    std::size_t end = t.find_first_of("+-");
    const std::string symbol = t.substr(0, end);
    if (end != std::string::npos) {
      const std::string power = t.substr(end + 1);
      if (power.empty() || !std::all_of(power.begin(), power.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }) ||
          std::stoll(power) == 0)
        return false;
    }
    if (!is_symbol(symbol) || !seen.insert(symbol).second) return false;
  }
  return true;
}

std::vector<std::string> h5md_violations(const std::filesystem::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Checker c;
  Id file(H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file) return {path.string() + ": cannot open as HDF5"};
  c.check_h5md(file.id);
  if (has_link(file.id, "particles")) {
    Id p(H5Gopen2(file.id, "particles", H5P_DEFAULT));
    for (const auto& name : members(p.id)) {
      if (kind_of(p.id, name) != H5I_GROUP) {
        c.fail("/particles/" + name, "not a group (particles holds one group per subset)");
        continue;
      }
      Id g(H5Gopen2(p.id, name.c_str(), H5P_DEFAULT));
      c.check_particle_group(g.id, "/particles/" + name);
    }
  }
  if (has_link(file.id, "observables")) {
    Id o(H5Gopen2(file.id, "observables", H5P_DEFAULT));
    c.check_observables(o.id, "/observables");
  }
  c.collect_units(file.id, "");
  if (!c.unit_paths.empty() && !c.units_declared)
    c.fail("/h5md/modules/units", "missing, but " + c.unit_paths.front() + " (and " +
                                      std::to_string(c.unit_paths.size() - 1) + " more) carry a unit attribute");
  return c.out;
}

}  // namespace ptv::test
