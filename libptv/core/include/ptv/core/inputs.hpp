#pragma once
// The run's inputs, as far as an output folder is concerned.
//
// One rule for every command: an output folder that holds any file the run
// reads (a positional argument, a flag's file, a config, the files a header or
// a folder points to, symbolic links resolved) is never replaced, whatever
// flag is given. Paths reach the rule two ways: `ptv` notes every path-valued
// argument of the command line before the command starts, and the readers note
// what they open (read_text, the CSV reader, Config::load, the Photron and
// HDF5 readers); OutputDir checks both when it is opened and again at commit.
#include <filesystem>
#include <optional>
#include <vector>

namespace ptv {

/// Whether note_input records anything: off by default, so that a library user
/// (the Python module, a test) who reads a file and later replaces its folder
/// on purpose is not refused; `ptv` turns it on first thing (one run a process).
void set_noting_inputs(bool on);

/// Records `path` as read by this process when noting is on (thread-safe; kept
/// for the process's life).
void note_input(const std::filesystem::path& path);

/// Everything note_input recorded, in order, without repeats.
std::vector<std::filesystem::path> noted_inputs();

/// The first of `inputs` that lies in `folder` (is it or is below it), or that
/// points there: for a folder input its entries, for a file input the files
/// beside it with the same name and another extension (a .cih's .mraw), every
/// path after resolving symbolic links. nullopt when none does.
std::optional<std::filesystem::path> input_inside(const std::filesystem::path& folder,
                                                  const std::vector<std::filesystem::path>& inputs);

}  // namespace ptv
