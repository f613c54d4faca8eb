#pragma once
// Internal: HDF5 reads in a child process.
//
// libhdf5 (Debian's 1.10) is not hardened against corrupt files: fuzzing the
// readers crashed it within seconds (a SEGV in H5F__accum_read under
// H5B2_open on a damaged B-tree). A crash is not an error a user can act on,
// so the public readers run the work in a forked child and get the result
// back through a pipe; a child killed by a signal becomes an InputError naming
// the file. The *_in_process functions are the readers themselves (fuzz
// targets call them directly, so that libFuzzer sees their coverage).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/io/h5md.hpp"

namespace ptv::io::detail {

/// Runs `work` in a child process and returns the bytes it produced. A
/// ptv::Error thrown in the child is rethrown here as InputError (same
/// message); a child that dies (signal, abort) or exits without a result is an
/// InputError naming `file`.
std::string run_isolated(const std::string& file, const std::function<std::string()>& work);

H5Trajectories read_trajectories_h5_in_process(const std::filesystem::path& path);
std::vector<H5Dataset> read_results_h5_in_process(const std::filesystem::path& path, nlohmann::json* parameters);
std::string h5_outline_in_process(const std::filesystem::path& path);

/// Byte forms of the readers' results, for the pipe.
std::string serialize(const H5Trajectories& t);
H5Trajectories deserialize_trajectories(const std::string& bytes, const std::string& file);
std::string serialize(const std::vector<H5Dataset>& datasets, const nlohmann::json& parameters);
std::vector<H5Dataset> deserialize_results(const std::string& bytes, const std::string& file, nlohmann::json* parameters);

}  // namespace ptv::io::detail
