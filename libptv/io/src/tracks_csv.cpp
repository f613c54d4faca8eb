#include "ptv/io/tracks_csv.hpp"

#include "ptv/core/error.hpp"

namespace ptv::io {
void write_tracks_csv(const std::filesystem::path& path, const PixelTracks&, const Trajectories*) {
  throw Error(path.string() + ": write_tracks_csv not implemented yet");
}
TracksCsv read_tracks_csv(const std::filesystem::path& path) {
  throw Error(path.string() + ": read_tracks_csv not implemented yet");
}
std::size_t CsvTable::column(const std::string& name) const { throw Error(where + ": column " + name + " not implemented yet"); }
double CsvTable::number(std::size_t, std::size_t) const { throw Error(where + ": not implemented yet"); }
std::size_t CsvTable::line_of(std::size_t row) const { return row < lines.size() ? lines[row] : 0; }
CsvTable read_csv(const std::filesystem::path& path) { throw Error(path.string() + ": read_csv not implemented yet"); }
}  // namespace ptv::io
