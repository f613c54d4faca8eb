#include "ptv/core/error.hpp"
#include "ptv/io/h5md.hpp"

namespace ptv::io {
struct H5mdWriter::Impl {};
H5mdWriter::H5mdWriter(const std::filesystem::path& path, const H5mdOptions&) {
  throw Error(path.string() + ": H5mdWriter not implemented yet");
}
H5mdWriter::~H5mdWriter() = default;
void H5mdWriter::set_parameters(const nlohmann::json&) {}
void H5mdWriter::append_frame(std::int64_t, double, const std::vector<TrajectoryPoint>&, const std::vector<PixelTrackPoint>*,
                              const std::vector<double>*, const std::vector<double>*) {}
void H5mdWriter::write_observable(const std::string&, const std::vector<double>&, const std::vector<std::size_t>&,
                                  const std::string&) {}
void H5mdWriter::close() {}
void write_trajectories_h5(const std::filesystem::path& path, const Trajectories&, const PixelTracks*, const nlohmann::json&,
                           const H5mdOptions&) {
  throw Error(path.string() + ": write_trajectories_h5 not implemented yet");
}
H5Trajectories read_trajectories_h5(const std::filesystem::path& path) {
  throw Error(path.string() + ": read_trajectories_h5 not implemented yet");
}
void write_results_h5(const std::filesystem::path& path, const nlohmann::json&, const std::vector<H5Dataset>&) {
  throw Error(path.string() + ": write_results_h5 not implemented yet");
}
std::vector<H5Dataset> read_results_h5(const std::filesystem::path& path, nlohmann::json*) {
  throw Error(path.string() + ": read_results_h5 not implemented yet");
}
}  // namespace ptv::io
