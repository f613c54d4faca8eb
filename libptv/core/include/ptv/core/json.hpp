#pragma once
// JSON helpers shared by every module that writes run.json / summary.json / stats.json.
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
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

/// `bytes` with every byte that is not part of valid UTF-8 written as the four
/// characters \xHH: paths are bytes on Linux (a frame named "f\xff.png"),
/// JSON text is UTF-8. Valid UTF-8 comes back unchanged.
std::string utf8_escaped(std::string_view bytes);

/// j.dump(indent) with every string and key passed through utf8_escaped: the
/// one way run.json, stats.json and the HDF5 /parameters are written, so a
/// non-UTF-8 path never stops a run (nlohmann's type_error.316).
std::string json_text(const nlohmann::json& j, int indent = -1);

}  // namespace ptv
