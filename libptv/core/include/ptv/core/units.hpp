#pragma once
// Units and physical constants, stated once.
//
// Layers and their units (conversions happen only in calib and dem/recorder):
//   imaging, tracking : pixels and frames (x = column, y = row, origin top-left, y down)
//   analysis, flow    : mm, s, mm/s, g; physical frame with origin at the exit centre,
//                       x to the right, y positive DOWNWARD (gravity direction)
//   dem (inside)      : d = m = g = 1; time in sqrt(d/g)
namespace ptv::units {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double g_m_s2 = 9.80665;               ///< standard gravity, m/s^2
inline constexpr double g_mm_s2 = g_m_s2 * 1000.0;      ///< standard gravity, mm/s^2
inline constexpr double steel_density_kg_m3 = 8000.0;   ///< paper's stainless steel
inline constexpr double paper_diameter_mm = 6.35;       ///< paper's ball diameter
inline constexpr double paper_mm_per_px = 0.26;         ///< paper's camera scale
inline constexpr double paper_fps = 500.0;              ///< paper's frame rate

/// Mass in grams of a sphere of diameter d_mm and density rho_kg_m3.
constexpr double sphere_mass_g(double d_mm, double rho_kg_m3 = steel_density_kg_m3) {
  const double r_m = d_mm * 1e-3 / 2.0;
  return rho_kg_m3 * (4.0 / 3.0) * pi * r_m * r_m * r_m * 1000.0;
}

}  // namespace ptv::units
