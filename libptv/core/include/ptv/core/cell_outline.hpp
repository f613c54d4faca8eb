#pragma once
// The silo's walls, floor and obstacle in the physical frame (mm, y down,
// origin at the exit centre on the floor surface). A DEM run knows them
// (trajectories.h5 /parameters/geometry_mm); the field figures draw them;
// footage has none.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptv {

struct CellOutline {
  std::optional<std::array<double, 2>> walls_x_mm;        ///< side walls x = left, right
  std::optional<double> exit_width_mm;                    ///< floor y = 0 with this gap centred on x = 0
  std::vector<std::array<double, 3>> obstacle_circles_mm; ///< x, y, r of the obstacle's spheres
  bool empty() const { return !walls_x_mm && !exit_width_mm && obstacle_circles_mm.empty(); }
};

nlohmann::json to_json(const CellOutline& c);
/// InputError naming `where` and the field on a malformed object.
CellOutline cell_outline_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace ptv
