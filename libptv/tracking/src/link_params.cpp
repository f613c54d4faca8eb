#include "ptv/tracking/link.hpp"
#include "ptv/core/error.hpp"
namespace ptv::tracking {
void LinkParams::validate(const std::string&) const {}
LinkParams link_params(const Config&, const calib::Calibration&) { throw Error("tracking: not implemented yet"); }
}
