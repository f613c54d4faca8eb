// h5dump -H style outline of an HDF5 file (h5dump itself is not installed).
#include <algorithm>
#include <sstream>

#include "h5_isolated.hpp"
#include "h5_util.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/io/h5md.hpp"

namespace ptv::io {
namespace {

std::string type_name(hid_t type) {
  const auto cls = H5Tget_class(type);
  const auto size = H5Tget_size(type);
  switch (cls) {
    case H5T_INTEGER: return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * size);
    case H5T_FLOAT: return "float" + std::to_string(8 * size);
    case H5T_STRING: return H5Tis_variable_str(type) > 0 ? "string" : "string[" + std::to_string(size) + "]";
    default: return "other";
  }
}

std::string shape_text(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank <= 0) return "scalar";
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), max(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), max.data());
  std::string s = "(";
  for (int k = 0; k < rank; ++k) {
    s += (k ? ", " : "") + std::to_string(dims[static_cast<std::size_t>(k)]);
    if (max[static_cast<std::size_t>(k)] == H5S_UNLIMITED) s += "/inf";
  }
  return s + ")";
}

/// Attribute value as text when it is short (strings, numbers, small arrays).
std::string attribute_value(hid_t obj, const char* name, const std::string& file) {
  h5::Handle a(H5Aopen(obj, name, H5P_DEFAULT));
  h5::Handle type(H5Aget_type(a.get()));
  h5::Handle space(H5Aget_space(a.get()));
  const auto n = H5Sget_simple_extent_npoints(space.get());
  const auto cls = H5Tget_class(type.get());
  if (cls == H5T_STRING && n == 1) return "\"" + h5::read_string_attribute(obj, name, file) + "\"";
  if (cls == H5T_STRING && H5Tis_variable_str(type.get()) > 0 && n <= 8) {
    h5::Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    std::vector<char*> p(static_cast<std::size_t>(n), nullptr);
    H5Aread(a.get(), mem.get(), p.data());
    std::string s = "[";
    for (std::size_t i = 0; i < p.size(); ++i) s += (i ? ", \"" : "\"") + std::string(p[i] ? p[i] : "") + "\"";
    H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, p.data());
    return s + "]";
  }
  if ((cls == H5T_INTEGER || cls == H5T_FLOAT) && n <= 8) {
    std::vector<double> v(static_cast<std::size_t>(n));
    H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data());
    std::ostringstream s;
    if (n != 1) s << "[";
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << format_sig(v[i], 10);
    if (n != 1) s << "]";
    return s.str();
  }
  return type_name(type.get()) + " " + shape_text(space.get());
}

struct Outline {
  std::ostringstream out;
  std::string file;
};

herr_t attribute_line(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto* o = static_cast<Outline*>(data);
  o->out << "      @" << name << " = " << attribute_value(obj, name, o->file) << "\n";
  return 0;
}

void object_line(hid_t root, const char* name, Outline* o) {
  const std::string path = std::string("/") + (std::string(name) == "." ? "" : name);
  h5::Handle obj(H5Oopen(root, name, H5P_DEFAULT));
  if (!obj) return;
  const auto kind = H5Iget_type(obj.get());
  if (kind == H5I_GROUP) {
    o->out << "GROUP   " << path << "\n";
  } else if (kind == H5I_DATASET) {
    h5::Handle type(H5Dget_type(obj.get()));
    h5::Handle space(H5Dget_space(obj.get()));
    o->out << "DATASET " << path << "  " << type_name(type.get()) << " " << shape_text(space.get());
    h5::Handle dcpl(H5Dget_create_plist(obj.get()));
    if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
      const int rank = H5Sget_simple_extent_ndims(space.get());
      std::vector<hsize_t> chunk(static_cast<std::size_t>(std::max(rank, 1)));
      H5Pget_chunk(dcpl.get(), rank, chunk.data());
      o->out << " chunk(";
      for (int k = 0; k < rank; ++k) o->out << (k ? ", " : "") << chunk[static_cast<std::size_t>(k)];
      o->out << ")";
      H5D_fill_value_t defined;
      H5Pfill_value_defined(dcpl.get(), &defined);
      const auto cls = H5Tget_class(type.get());
      if (defined == H5D_FILL_VALUE_USER_DEFINED && (cls == H5T_INTEGER || cls == H5T_FLOAT)) {
        double fill = 0;
        H5Pget_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &fill);
        o->out << " fill " << fill;
      }
    }
    o->out << "\n";
  } else {
    return;
  }
  hsize_t index = 0;
  H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, &index, attribute_line, o);
}

herr_t link_line(hid_t root, const char* name, const H5L_info_t* info, void* data) {
  if (info->type == H5L_TYPE_HARD) object_line(root, name, static_cast<Outline*>(data));
  return 0;
}

}  // namespace

std::string detail::h5_outline_in_process(const std::filesystem::path& path) {
  h5::quiet_errors();
  const std::string file = path.string();
  if (H5Fis_hdf5(file.c_str()) <= 0) throw InputError(describe(file, "not an HDF5 file"));
  h5::Handle f(h5::check(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), file, "cannot open HDF5 file"));
  Outline o;
  o.file = file;
  // Every link is listed, so datasets shared by hard links (step, time)
  // appear under each element, as a reader sees them.
  object_line(f.get(), ".", &o);
  h5::check_status(H5Lvisit(f.get(), H5_INDEX_NAME, H5_ITER_INC, link_line, &o), file, "cannot walk the file");
  return o.out.str();
}

}  // namespace ptv::io
