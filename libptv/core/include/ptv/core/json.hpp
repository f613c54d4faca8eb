#pragma once
// JSON helpers shared by every module that writes run.json / summary.json / stats.json.
#include <cmath>
#include <optional>
#include <type_traits>

#include <nlohmann/json.hpp>

namespace ptv {

/// The value, or JSON null when it is absent or (for floating point) not finite:
/// JSON has no NaN or infinity, and a reader must see "unknown", not a number.
template <class T>
nlohmann::json json_or_null(const std::optional<T>& v) {
  if (!v) return nlohmann::json(nullptr);
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(*v)) return nlohmann::json(nullptr);
  }
  return nlohmann::json(*v);
}

/// A finite number, or JSON null.
inline nlohmann::json json_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace ptv
