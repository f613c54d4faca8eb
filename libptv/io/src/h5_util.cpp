#include <limits>
#include "h5_util.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::io::h5 {

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = H5I_INVALID_HID;
}

void quiet_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

namespace {
// libhdf5 closes what is still open at process exit (H5_term_library); after a
// write failed on a full disk that crashed (SIGSEGV in H5F__close_cb) once the
// error had been printed. Files are closed explicitly or abandoned by their
// writers, so the exit handler is not installed (before any other HDF5 call).
[[maybe_unused]] const herr_t kNoExitHandler = H5dont_atexit();
}  // namespace

namespace {
struct Stack {
  std::string innermost, system;  // the top message, and the system's reason if the stack has one
};
herr_t walk(unsigned n, const H5E_error2_t* e, void* out) {
  auto& s = *static_cast<Stack*>(out);
  if (!e->desc) return 0;
  const std::string d = e->desc;
  if (n == 0) s.innermost = d;
  // The low-level driver's message: "... errno = 28, error message = 'No space left on device', ..."
  const std::string tag = "error message = '";
  if (const auto at = d.find(tag); at != std::string::npos && s.system.empty()) {
    const auto end = d.find('\'', at + tag.size());
    s.system = d.substr(at + tag.size(), end == std::string::npos ? std::string::npos : end - at - tag.size());
  }
  return 0;
}
std::string hdf5_message() {
  Stack s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk, &s);
  H5Eclear2(H5E_DEFAULT);
  if (!s.system.empty()) return s.innermost + ": " + s.system;
  return s.innermost;
}
}  // namespace

hid_t check(hid_t id, const std::string& file, const std::string& what) {
  if (id < 0) {
    const std::string m = hdf5_message();
    // The file as the user will see it, not the staging folder it is written in.
    throw InputError(describe(display_path(file).string(), what + (m.empty() ? "" : " (HDF5: " + m + ")")));
  }
  return id;
}

void check_status(herr_t status, const std::string& file, const std::string& what) {
  if (status < 0) check(-1, file, what);
}

bool exists(hid_t loc, const std::string& path) {
  // H5Lexists needs each parent to exist: walk the path one link at a time.
  std::string partial;
  std::size_t start = 0;
  while (start <= path.size()) {
    const auto slash = path.find('/', start);
    partial += (partial.empty() ? "" : "/") + path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (H5Lexists(loc, partial.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

Handle create_groups(hid_t loc, const std::string& path, const std::string& file) {
  if (exists(loc, path)) return Handle(check(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), file, "cannot open group '" + path + "'"));
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8);
  return Handle(check(H5Gcreate2(loc, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                      "cannot create group '" + path + "'"));
}

namespace {
Handle utf8_string_type() {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

Handle simple_space(const std::vector<std::size_t>& shape) {
  if (shape.empty()) return Handle(H5Screate(H5S_SCALAR));
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
}

std::size_t product(const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (auto s : shape) n *= s;
  return n;
}

Handle dataset_create_lcpl() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

template <class T>
Handle write_numbers(hid_t loc, const std::string& name, const std::vector<T>& values, const std::vector<std::size_t>& shape,
                     hid_t type, const std::string& file) {
  if (values.size() != product(shape))
    throw Error(describe(file, "dataset '" + name + "': " + std::to_string(values.size()) + " values do not fit its shape"));
  auto space = simple_space(shape);
  auto lcpl = dataset_create_lcpl();
  Handle d(check(H5Dcreate2(loc, name.c_str(), type, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create dataset '" + name + "'"));
  if (!values.empty())
    check_status(H5Dwrite(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), file,
                 "cannot write dataset '" + name + "'");
  return d;
}
}  // namespace

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value, const std::string& file) {
  auto type = utf8_string_type();
  Handle space(H5Screate(H5S_SCALAR));
  Handle a(check(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create attribute '" + name + "'"));
  const char* p = value.c_str();
  check_status(H5Awrite(a.get(), type.get(), &p), file, "cannot write attribute '" + name + "'");
}

void write_string_array_attribute(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                                  const std::string& file) {
  auto type = utf8_string_type();
  auto space = simple_space({values.size()});
  Handle a(check(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create attribute '" + name + "'"));
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  check_status(H5Awrite(a.get(), type.get(), p.data()), file, "cannot write attribute '" + name + "'");
}

void write_int_array_attribute(hid_t obj, const std::string& name, const std::vector<int>& values, const std::string& file) {
  auto space = simple_space({values.size()});
  Handle a(check(H5Acreate2(obj, name.c_str(), H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create attribute '" + name + "'"));
  check_status(H5Awrite(a.get(), H5T_NATIVE_INT, values.data()), file, "cannot write attribute '" + name + "'");
}

void write_double_attribute(hid_t obj, const std::string& name, double value, const std::string& file) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle a(check(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create attribute '" + name + "'"));
  check_status(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value), file, "cannot write attribute '" + name + "'");
}

void write_int_attribute(hid_t obj, const std::string& name, int value, const std::string& file) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle a(check(H5Acreate2(obj, name.c_str(), H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create attribute '" + name + "'"));
  check_status(H5Awrite(a.get(), H5T_NATIVE_INT, &value), file, "cannot write attribute '" + name + "'");
}

namespace {
void write_fixed_strings(hid_t obj, const std::string& name, const std::vector<std::string>& values, bool scalar,
                         const std::string& file) {
  std::size_t size = 1;
  for (const auto& v : values) size = std::max(size, v.size() + 1);
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), size);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  H5Tset_cset(type.get(), H5T_CSET_ASCII);
  auto space = scalar ? Handle(H5Screate(H5S_SCALAR)) : simple_space({values.size()});
  Handle a(check(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create attribute '" + name + "'"));
  std::vector<char> buffer(size * values.size(), '\0');
  for (std::size_t k = 0; k < values.size(); ++k) std::copy(values[k].begin(), values[k].end(), buffer.begin() + k * size);
  check_status(H5Awrite(a.get(), type.get(), buffer.data()), file, "cannot write attribute '" + name + "'");
}
}  // namespace

void write_fixed_string_attribute(hid_t obj, const std::string& name, const std::string& value, const std::string& file) {
  write_fixed_strings(obj, name, {value}, true, file);
}

void write_fixed_string_array_attribute(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                                        const std::string& file) {
  write_fixed_strings(obj, name, values, false, file);
}

void write_unit_attribute(hid_t obj, const std::string& unit, const std::string& file) {
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_ASCII);
  Handle space(H5Screate(H5S_SCALAR));
  Handle a(check(H5Acreate2(obj, "unit", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create attribute 'unit'"));
  const char* p = unit.c_str();
  check_status(H5Awrite(a.get(), type.get(), &p), file, "cannot write attribute 'unit'");
}

void write_h5md_metadata(hid_t file_id, const std::string& author, const std::string& creator,
                         const std::string& creator_version, const std::string& file) {
  auto h5md = create_groups(file_id, "h5md", file);
  write_int_array_attribute(h5md.get(), "version", {1, 1}, file);
  auto a = create_groups(h5md.get(), "author", file);
  write_fixed_string_attribute(a.get(), "name", author, file);
  auto c = create_groups(h5md.get(), "creator", file);
  write_fixed_string_attribute(c.get(), "name", creator, file);
  write_fixed_string_attribute(c.get(), "version", creator_version, file);
  auto units = create_groups(h5md.get(), "modules/units", file);
  write_int_array_attribute(units.get(), "version", {1, 0}, file);
  // `system` is a variable-length string like `unit` (units module 1.0).
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_ASCII);
  Handle space(H5Screate(H5S_SCALAR));
  Handle s(check(H5Acreate2(units.get(), "system", type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create attribute 'system'"));
  const char* si = "SI";
  check_status(H5Awrite(s.get(), type.get(), &si), file, "cannot write attribute 'system'");
}

Handle write_doubles(hid_t loc, const std::string& name, const std::vector<double>& values,
                     const std::vector<std::size_t>& shape, const std::string& file) {
  return write_numbers(loc, name, values, shape, H5T_NATIVE_DOUBLE, file);
}

Handle write_int64s(hid_t loc, const std::string& name, const std::vector<std::int64_t>& values,
                    const std::vector<std::size_t>& shape, const std::string& file) {
  return write_numbers(loc, name, values, shape, H5T_NATIVE_INT64, file);
}

Handle write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& values, bool scalar,
                     const std::string& file) {
  auto type = utf8_string_type();
  auto space = scalar ? Handle(H5Screate(H5S_SCALAR)) : simple_space({values.size()});
  auto lcpl = dataset_create_lcpl();
  Handle d(check(H5Dcreate2(loc, name.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                 "cannot create dataset '" + name + "'"));
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  if (!p.empty())
    check_status(H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), file,
                 "cannot write dataset '" + name + "'");
  return d;
}

namespace {
/// HDF5 link names cannot contain '/' and "." is reserved.
std::string link_name(const std::string& key) {
  std::string s = key;
  for (auto& c : s)
    if (c == '/') c = '_';
  return s;
}

void write_json_value(hid_t group, const std::string& name, const nlohmann::json& v, const std::string& file) {
  if (name.empty() || name == ".") return;  // not representable as a link; the JSON text keeps it
  if (v.is_object()) {
    auto g = create_groups(group, name, file);
    for (const auto& [key, value] : v.items()) write_json_value(g.get(), link_name(key), value, file);
  } else if (v.is_string()) {
    write_strings(group, name, {v.get<std::string>()}, true, file);
  } else if (v.is_boolean()) {
    write_int64s(group, name, {v.get<bool>() ? 1 : 0}, {}, file);
  } else if (v.is_number_integer()) {
    write_int64s(group, name, {v.is_number_unsigned() ? static_cast<std::int64_t>(v.get<std::uint64_t>()) : v.get<std::int64_t>()}, {}, file);
  } else if (v.is_number()) {
    write_doubles(group, name, {v.get<double>()}, {}, file);
  } else if (v.is_array()) {
    bool numbers = !v.empty(), strings = !v.empty();
    for (const auto& e : v) {
      numbers = numbers && e.is_number();
      strings = strings && e.is_string();
    }
    if (numbers) {
      std::vector<double> d;
      for (const auto& e : v) d.push_back(e.get<double>());
      write_doubles(group, name, d, {d.size()}, file);
    } else if (strings) {
      std::vector<std::string> s;
      for (const auto& e : v) s.push_back(e.get<std::string>());
      write_strings(group, name, s, false, file);
    } else {
      // Mixed or nested arrays: kept as their JSON text.
      write_strings(group, name, {json_text(v)}, true, file);
    }
  }
  // null: nothing to store as a dataset (the JSON text has it).
}
}  // namespace

void write_parameters(hid_t file_id, const nlohmann::json& parameters, const std::string& file) {
  auto g = create_groups(file_id, "parameters", file);
  if (parameters.is_object()) {
    for (const auto& [key, value] : parameters.items())
      if (key != "json") write_json_value(g.get(), link_name(key), value, file);
  }
  write_strings(g.get(), "json", {json_text(parameters)}, true, file);
}

std::vector<hsize_t> shape_of(hid_t dataset, const std::string& file, const std::string& what) {
  Handle space(check(H5Dget_space(dataset), file, "cannot read the shape of " + what));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) check(-1, file, "cannot read the shape of " + what);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

namespace {
std::string read_vlen_or_fixed(hid_t obj, bool attribute, const std::string& file, const std::string& what) {
  Handle type(check(attribute ? H5Aget_type(obj) : H5Dget_type(obj), file, "cannot read the type of " + what));
  if (H5Tget_class(type.get()) != H5T_STRING) throw InputError(describe(file, what + " is not a string"));
  Handle space(attribute ? H5Aget_space(obj) : H5Dget_space(obj));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) throw InputError(describe(file, what + " is not a single string"));
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem = utf8_string_type();
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));  // ASCII (H5MD units) or UTF-8, as stored
    char* p = nullptr;
    check_status(attribute ? H5Aread(obj, mem.get(), &p) : H5Dread(obj, mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), file,
                 "cannot read " + what);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(type.get());
  if (n > kMaxReadValues) throw InputError(describe(file, what + " claims a string of " + std::to_string(n) + " bytes"));
  std::string s(n, '\0');
  check_status(attribute ? H5Aread(obj, type.get(), s.data()) : H5Dread(obj, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()),
               file, "cannot read " + what);
  s.resize(s.find('\0') == std::string::npos ? n : s.find('\0'));
  return s;
}
}  // namespace

std::string read_string(hid_t loc, const std::string& name, const std::string& file) {
  Handle d(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), file, "cannot open dataset '" + name + "'"));
  return read_vlen_or_fixed(d.get(), false, file, "dataset '" + name + "'");
}

bool has_attribute(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& file) {
  Handle a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), file, "cannot open attribute '" + name + "'"));
  return read_vlen_or_fixed(a.get(), true, file, "attribute '" + name + "'");
}

double read_double_attribute(hid_t obj, const std::string& name, const std::string& file) {
  Handle a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), file, "cannot open attribute '" + name + "'"));
  double v = 0;
  check_status(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), file, "cannot read attribute '" + name + "' as a number");
  return v;
}

namespace {
template <class T>
std::vector<T> read_rows(hid_t dataset, hsize_t row0, hsize_t nrows, hid_t mem_type, const std::string& file,
                         const std::string& what) {
  Handle type(check(H5Dget_type(dataset), file, "cannot read the type of " + what));
  const auto cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw InputError(describe(file, what + " is not numeric"));
  auto dims = shape_of(dataset, file, what);
  if (dims.empty()) {
    std::vector<T> v(1);
    check_status(H5Dread(dataset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), file, "cannot read " + what);
    return v;
  }
  if (row0 > dims[0] || nrows > dims[0] - row0) throw InputError(describe(file, what + ": rows past the end of the dataset"));
  // A file's dimensions are claims (an extensible dataset can say 2^60 rows of
  // fill value): bound the allocation before making it.
  hsize_t values = nrows;
  for (std::size_t k = 1; k < dims.size(); ++k)
    if (__builtin_mul_overflow(values, dims[k], &values)) values = std::numeric_limits<hsize_t>::max();
  if (values > kMaxReadValues)
    throw InputError(describe(file, what + " is too large to read: " + std::to_string(nrows) + " rows of " +
                                        std::to_string(dims.size() > 1 ? values / std::max<hsize_t>(nrows, 1) : 1) +
                                        " values (at most " + std::to_string(kMaxReadValues) + " values at once)"));
  std::vector<T> v(static_cast<std::size_t>(values));
  if (v.empty()) return v;
  Handle file_space(H5Dget_space(dataset));
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = row0;
  count[0] = nrows;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  check_status(H5Dread(dataset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, v.data()), file,
               "cannot read " + what);
  return v;
}
}  // namespace

std::vector<double> read_doubles(hid_t dataset, hsize_t row0, hsize_t nrows, const std::string& file, const std::string& what) {
  return read_rows<double>(dataset, row0, nrows, H5T_NATIVE_DOUBLE, file, what);
}

std::vector<std::int64_t> read_int64s(hid_t dataset, hsize_t row0, hsize_t nrows, const std::string& file,
                                      const std::string& what) {
  return read_rows<std::int64_t>(dataset, row0, nrows, H5T_NATIVE_INT64, file, what);
}

std::string temporary_name(const std::string& final_path) {
  std::random_device rd;
  return final_path + ".tmp-" + std::to_string(rd() % 1000000000u);
}

}  // namespace ptv::io::h5
