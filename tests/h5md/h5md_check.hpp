#pragma once
// An H5MD 1.1 layout checker written against the HDF5 C API alone (it shares
// no code with libptv's writer), from the rules of the specification
// (https://www.nongnu.org/h5md/h5md.html, version 1.1) and of its units
// module (version 1.0):
//   - /h5md: version Integer[2] = [1, 1]; author with name, creator with
//     name and version (scalar fixed-length strings); modules/<m>@version
//     Integer[2]; modules/units@system (scalar variable-length string);
//   - /particles/<group>: box with dimension (Integer, scalar) and boundary
//     (fixed-length strings [D], "periodic" or "none"), edges [D] (or [D][D])
//     unless every boundary is none; every other member an H5MD element;
//   - an element is a dataset (time-independent) or a group with step
//     (Integer[variable], increasing, or a scalar with an optional offset),
//     optional time (Float or Integer, same shape, non-decreasing) and value
//     whose first dimension is the number of steps (and, in particles, whose
//     second is the particle slot, third D for vectors such as position);
//   - /observables: elements, or subgroups of elements; a group holding step
//     or time but no value is not an element;
//   - every `unit` attribute is a scalar variable-length ASCII string in the
//     units module's notation (factors separated by single spaces, SI symbols
//     with optional prefix and signed power, "mm s-1", "mm+2 s-2", at most
//     one leading number) and needs the units module declared.
#include <filesystem>
#include <string>
#include <vector>

namespace ptv::test {

/// Every rule the file breaks, one line each ("path: what"); empty when it
/// follows the layout. A file that cannot be opened gives one line.
std::vector<std::string> h5md_violations(const std::filesystem::path& file);

/// True when `unit` follows the units module's notation with SI symbols.
bool valid_h5md_unit(const std::string& unit);

}  // namespace ptv::test
