#pragma once
// Internal: thin RAII and helpers over the HDF5 C API. Every failure throws
// with the file and the object named. Only src/ of the io module includes this.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptv::io::h5 {

/// Owns one HDF5 identifier and closes it with the right H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  void reset();
  /// Gives up ownership (the caller closes the id).
  hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// The most values one read may allocate (2^27 doubles = 1 GiB): dimensions
/// in a file are claims, checked against this before any allocation.
inline constexpr hsize_t kMaxReadValues = hsize_t{1} << 27;

/// Silences HDF5's own stderr error stack printing (we throw instead).
void quiet_errors();

/// Throws ptv::InputError "file: what (HDF5 message)" when id < 0 / status < 0.
hid_t check(hid_t id, const std::string& file, const std::string& what);
void check_status(herr_t status, const std::string& file, const std::string& what);

/// Creates `path` ("a/b/c") and missing parents; returns the group.
Handle create_groups(hid_t loc, const std::string& path, const std::string& file);
bool exists(hid_t loc, const std::string& path);

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value, const std::string& file);
void write_string_array_attribute(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                                  const std::string& file);
void write_int_array_attribute(hid_t obj, const std::string& name, const std::vector<int>& values, const std::string& file);
void write_double_attribute(hid_t obj, const std::string& name, double value, const std::string& file);
/// Scalar integer attribute (H5MD: box@dimension).
void write_int_attribute(hid_t obj, const std::string& name, int value, const std::string& file);
/// Fixed-length ASCII string attribute, scalar or 1-D (H5MD asks for these in
/// its metadata: author and creator names, creator version, box boundary).
void write_fixed_string_attribute(hid_t obj, const std::string& name, const std::string& value, const std::string& file);
void write_fixed_string_array_attribute(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                                        const std::string& file);
/// The H5MD units module's `unit` attribute: scalar variable-length ASCII string.
void write_unit_attribute(hid_t obj, const std::string& unit, const std::string& file);

/// /h5md of H5MD 1.1: version [1, 1], author (name), creator (name, version),
/// and modules/units (version [1, 0], system "SI"), which every file declares
/// because every file carries `unit` attributes.
void write_h5md_metadata(hid_t file_id, const std::string& author, const std::string& creator,
                         const std::string& creator_version, const std::string& file);

/// A contiguous dataset of doubles with the given shape ({} = scalar).
Handle write_doubles(hid_t loc, const std::string& name, const std::vector<double>& values,
                     const std::vector<std::size_t>& shape, const std::string& file);
Handle write_int64s(hid_t loc, const std::string& name, const std::vector<std::int64_t>& values,
                    const std::vector<std::size_t>& shape, const std::string& file);
/// Scalar (shape {}) or 1-D variable length UTF-8 string dataset.
Handle write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& values, bool scalar,
                     const std::string& file);

/// /parameters as nested groups + /parameters/json (the exact text).
void write_parameters(hid_t file_id, const nlohmann::json& parameters, const std::string& file);

/// Reading. `what` names the dataset in errors.
std::vector<hsize_t> shape_of(hid_t dataset, const std::string& file, const std::string& what);
std::string read_string(hid_t loc, const std::string& name, const std::string& file);
std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& file);
bool has_attribute(hid_t obj, const std::string& name);
double read_double_attribute(hid_t obj, const std::string& name, const std::string& file);
/// Reads rows [row0, row0+nrows) of a dataset of rank >= 1 (all when nrows == 0 and rank 0).
std::vector<double> read_doubles(hid_t dataset, hsize_t row0, hsize_t nrows, const std::string& file, const std::string& what);
std::vector<std::int64_t> read_int64s(hid_t dataset, hsize_t row0, hsize_t nrows, const std::string& file,
                                      const std::string& what);

/// Writes to `final_path`'s temporary sibling, renamed on commit.
std::string temporary_name(const std::string& final_path);

}  // namespace ptv::io::h5
