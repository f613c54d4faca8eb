#include "ptv/core/cell_outline.hpp"

#include "ptv/core/error.hpp"

namespace ptv {

namespace {

std::optional<double> number_at(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  if (!j[key].is_number()) throw InputError(describe(where, std::string("field '") + key + "' must be a number"));
  return j[key].get<double>();
}

}  // namespace

nlohmann::json to_json(const CellOutline& c) {
  nlohmann::json j = nlohmann::json::object();
  if (c.walls_x_mm) j["walls_x_mm"] = {(*c.walls_x_mm)[0], (*c.walls_x_mm)[1]};
  if (c.exit_width_mm) j["exit_width_mm"] = *c.exit_width_mm;
  nlohmann::json circles = nlohmann::json::array();
  for (const auto& o : c.obstacle_circles_mm) circles.push_back({o[0], o[1], o[2]});
  j["obstacle_circles_mm"] = circles;
  j["frame"] = "mm, origin at the exit centre on the floor, x right, y down; circles x, y, r";
  return j;
}

CellOutline cell_outline_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(describe(where, "cell outline is not a JSON object"));
  auto numbers = [&](const nlohmann::json& a, std::size_t n, const std::string& field) {
    if (!a.is_array() || a.size() != n) throw InputError(describe(where, field + ": expected " + std::to_string(n) + " numbers"));
    std::vector<double> v;
    for (const auto& e : a) {
      if (!e.is_number()) throw InputError(describe(where, field + ": not a number"));
      v.push_back(e.get<double>());
    }
    return v;
  };
  CellOutline c;
  if (j.contains("walls_x_mm")) {
    const auto w = numbers(j["walls_x_mm"], 2, "walls_x_mm");
    c.walls_x_mm = std::array<double, 2>{w[0], w[1]};
  }
  c.exit_width_mm = number_at(j, "exit_width_mm", where);
  if (j.contains("obstacle_circles_mm")) {
    if (!j["obstacle_circles_mm"].is_array()) throw InputError(describe(where, "obstacle_circles_mm: not an array"));
    for (const auto& o : j["obstacle_circles_mm"]) {
      const auto v = numbers(o, 3, "obstacle_circles_mm");
      c.obstacle_circles_mm.push_back({v[0], v[1], v[2]});
    }
  }
  return c;
}

}  // namespace ptv
