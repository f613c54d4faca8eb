#pragma once
// The bindings of ptv::analysis's MSD and drift (motion.cpp): msd, drift, subtract_drift.
#include <pybind11/pybind11.h>

namespace ptvpy {

void register_motion(pybind11::module_& m);

}  // namespace ptvpy
