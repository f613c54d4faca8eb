#pragma once
// A DEM scene: the silo, its grains and the effects a run asks for.
//
// Scene files are TOML with lengths in grain diameters d (mm where the key
// says so); every key, unit and default is listed in docs/dem.md. Deep checks
// happen once, in validate_scene(), with messages naming file, key and value.
//
// Scene's fields name their unit by a suffix (the file's keys stay as
// docs/dem.md lists them): _mm, _s, _px, _kg_m3 physical; the DEM's own units
// (docs/dem.md, "Units"): _d a length in grain diameters d, _sqrt_d_g a time
// in sqrt(d/g), _sqrt_g_d a speed in sqrt(g d), _mgd an energy in m g d.
// Counts, fractions, the frame rate (fps) and switches have none;
// kn_reference and gn_reference are in ContactParams' units (contact.hpp),
// which depend on the contact law.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/config.hpp"
#include "ptv/core/units.hpp"
#include "ptv/dem/contact.hpp"

namespace ptv::dem {

enum class ObstacleShape { none, circle, triangle, inverted_triangle, bar };
const char* to_string(ObstacleShape s);

/// How the grains start (fill.method): `pour`, the paper's (a loose lattice
/// above the obstacle, poured in under gravity); `lattice`, as LAMMPS's fill of
/// the reference runs (a square lattice from just above the floor, around and
/// below the obstacle). Both settle with the exit closed, then it opens.
enum class FillMethod { pour, lattice };
const char* to_string(FillMethod m);

struct Scene {
  std::string source = "(built in)";  ///< scene file path or name
  std::uint64_t seed = 1;

  // [box]
  double box_width_d = 34;   ///< between the flat side walls
  double box_height_d = 76;  ///< above the floor surface; the settled bed must fit

  // [grains]
  int n_grains = 1900;
  double diameter_mm = units::paper_diameter_mm;       ///< physical size of d (mm)
  double density_kg_m3 = 8000;     ///< for the load-cell mass (g)

  // [exit]
  double exit_width_mm = 25;       ///< W; round(W / d_mm) floor spheres removed
  int exit_spheres = 0;            ///< derived (or given as exit.spheres_removed)

  // [obstacle]
  ObstacleShape obstacle = ObstacleShape::none;
  double obstacle_height_mm = 45;  ///< L: floor surface -> obstacle's lowest point, mm
  double obstacle_size_d = 8;      ///< circle diameter, triangle side, bar length

  // [contact]
  ContactParams contact;           ///< law, kn, kt, gn, gt, friction, mu's
  double kn_reference = 2e8;       ///< the paper's stiff kn (softening reference)
  double gn_reference = 1850;      ///< the paper's stiff gn
  bool gn_from_softening = false;  ///< gn was derived from the softening rule

  // [time]
  double dt_sqrt_d_g = 0;          ///< 0 -> t_c / steps_per_collision
  double steps_per_collision = 50; ///< N in dt = t_c / N
  double reference_speed_sqrt_g_d = 3;  ///< impact speed at which the Hertz t_c is taken
  double t_c_sqrt_d_g = 0;         ///< derived: collision time at reference_speed, grain-grain

  // [fill]
  FillMethod fill_method = FillMethod::pour;
  double lattice_spacing_d = 1.05; ///< of the initial loose lattice (method lattice: 1.1 by default)
  double jitter_d = 0.02;          ///< uniform random offset of each lattice site
  double settle_ke_per_grain_mgd = 1e-4;  ///< settled when mean kinetic energy drops below
  double fill_min_time_sqrt_d_g = 10;
  double fill_max_time_sqrt_d_g = 400;  ///< open anyway after this (reported)

  // [discharge]
  double max_time_s = 120;         ///< physical seconds after opening
  double removal_depth_d = 1;      ///< below the floor spheres' bottom: grain removed and counted
  double skip_initial_s = 0.5;     ///< s after opening (and after a kick) excluded from flow windows
  double min_grains_fraction = 0.3;///< flow window closes when fewer grains than this fraction remain

  // [clog]
  double clog_no_outflow_s = 0.5;  ///< s without an exit ...
  double clog_ke_per_grain_mgd = 1e-4;  ///< ... and mean kinetic energy below this -> clog

  // [unclog]
  bool unclog = false;             ///< false: the run ends at the first clog (paper's protocol)
  double kick_radius_d = 5;        ///< around the exit centre
  double kick_speed_sqrt_g_d = 1.5;  ///< upward
  int max_kicks = 200;

  // [output]
  double fps = 500;                ///< camera frame rate; sampling every round(T_frame/dt) steps
  bool instantaneous_velocity = true;
  double view_height_mm = 0;       ///< record grains up to this height above the floor (0: all)
  std::int64_t checkpoint_every_steps = 1000000;

  // [stability]
  double skin_d = 0.3;             ///< Verlet skin
  double max_overlap_d = 0.2;
  double max_speed_sqrt_g_d = 50;

  // [camera] the nominal camera the DEM is seen through (`ptv render`, pixel exit position)
  double camera_mm_per_px = 0.26;  ///< mm per pixel (the paper's)
  int camera_width_px = 832;       ///< frame width, px (the paper's)
  int camera_height_px = 880;      ///< frame height, px (the paper's)

  nlohmann::json as_json;          ///< the effective scene: the file with its --set overrides (echoed in outputs)
  std::vector<std::string> overrides;  ///< the `--set KEY=VALUE` strings applied, in order

  // Derived helpers.
  double t_unit_s() const;         ///< sqrt(d/g) in s
  double v_unit_mm_s() const;      ///< sqrt(g d) in mm/s
  double grain_mass_g() const;
  double obstacle_height_d() const { return obstacle_height_mm / diameter_mm; }
};

/// Reads and validates a scene file, then applies `overrides` ("KEY=VALUE",
/// as `ptv simulate --set`) before the same checks. An empty file (no key) is
/// refused. ConfigError names the file (and "--set" when a key was set), the
/// key and the value.
Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
/// `config` with "KEY=VALUE" overrides applied (KEY dotted, e.g.
/// obstacle.height_mm; VALUE a TOML value such as 30, 2e5, true, "text", or a
/// bare word taken as a string: obstacle.shape=circle). The result is named
/// "<name> with --set"; keys are checked later by scene_from_config.
Config with_overrides(const Config& config, const std::vector<std::string>& overrides);
/// Same from a parsed config (tests use Config::parse).
Scene scene_from_config(const Config& config);
/// Every key a scene file may hold, for Config::reject_unknown_keys.
const KnownKeys& known_keys();
/// Derives exit_spheres, gn (softening), t_c and dt; checks ranges and that the
/// box can hold the grains. Throws ConfigError.
void finalize_scene(Scene& scene, const std::string& where);

/// "law hertz, friction on (mu 0.36, wall 0.5), rotation on, obstacle bar ..." lines.
std::string describe_effects(const Scene& scene);

}  // namespace ptv::dem
