#include "ptv/dem/scene.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/units.hpp"
#include "ptv/dem/collision.hpp"
#include "ptv/dem/integrator.hpp"
#include "ptv/dem/silo.hpp"

namespace ptv::dem {

const char* to_string(ObstacleShape s) {
  switch (s) {
    case ObstacleShape::none: return "none";
    case ObstacleShape::circle: return "circle";
    case ObstacleShape::triangle: return "triangle";
    case ObstacleShape::inverted_triangle: return "inverted_triangle";
    case ObstacleShape::bar: return "bar";
  }
  return "none";
}

const char* to_string(FillMethod m) { return m == FillMethod::lattice ? "lattice" : "pour"; }

double Scene::t_unit_s() const { return std::sqrt(diameter_mm / units::g_mm_s2); }
double Scene::v_unit_mm_s() const { return std::sqrt(diameter_mm * units::g_mm_s2); }
double Scene::grain_mass_g() const { return units::sphere_mass_g(diameter_mm, density_kg_m3); }

namespace {

const KnownKeys kKnownKeys = {
    "seed", "box.width", "box.height", "grains.count", "grains.diameter_mm", "grains.density_kg_m3",
    "exit.width_mm", "exit.spheres_removed", "obstacle.shape", "obstacle.height_mm", "obstacle.size",
    "contact.law", "contact.kn", "contact.kt", "contact.gn", "contact.gt", "contact.friction", "contact.mu",
    "contact.mu_wall", "contact.mu_fixed", "contact.kn_reference", "contact.gn_reference", "contact.limit_damping",
    "time.dt", "time.steps_per_collision", "time.reference_speed", "fill.method", "fill.lattice_spacing", "fill.jitter",
    "fill.settle_ke_per_grain", "fill.min_time", "fill.max_time", "discharge.max_time_s", "discharge.removal_depth",
    "discharge.skip_initial_s", "discharge.min_grains_fraction", "clog.no_outflow_s", "clog.ke_per_grain",
    "unclog.enabled", "unclog.radius", "unclog.speed", "unclog.max_kicks", "output.fps",
    "output.instantaneous_velocity", "output.view_height_mm", "output.checkpoint_every_steps", "stability.skin",
    "stability.max_overlap", "stability.max_speed", "camera.mm_per_px", "camera.width_px", "camera.height_px"};

// Bounds of the sizes a scene derives (docs/dem.md, "Bounds"): beyond them a
// run would not end in any sensible time or would not fit in memory.
constexpr double kMinDiameter_mm = 1e-3, kMaxDiameter_mm = 1e4;  // 1 um .. 10 m
constexpr double kMaxBox_d = 1e4;                                 // box sides, d
constexpr double kMaxDischargeSteps = 1e10;                       // discharge.max_time_s / dt
constexpr double kMaxFillTime = 1e5;                              // fill.max_time, sqrt(d/g)
constexpr double kMinSettleKe = 1e-12;                            // fill.settle_ke_per_grain, m g d

ObstacleShape parse_shape(const std::string& s, const std::string& where) {
  if (s == "none") return ObstacleShape::none;
  if (s == "circle") return ObstacleShape::circle;
  if (s == "triangle") return ObstacleShape::triangle;
  if (s == "inverted_triangle") return ObstacleShape::inverted_triangle;
  if (s == "bar" || s == "horizontal_bar") return ObstacleShape::bar;
  throw ConfigError(where + " = \"" + s + "\": expected none, circle, triangle, inverted_triangle or bar");
}

void check(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw ConfigError(describe(where, what));
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

const KnownKeys& known_keys() { return kKnownKeys; }

namespace {

// The seed, box, grains, exit and obstacle.
void read_geometry(const Config& c, Scene& s) {
  if (auto v = c.get_int("seed")) {
    check(*v >= 0, c.where("seed"), "must be >= 0 (" + std::to_string(*v) + ")");
    s.seed = static_cast<std::uint64_t>(*v);
  }
  s.box_width_d = c.get_positive("box.width", s.box_width_d);
  s.box_height_d = c.get_positive("box.height", s.box_height_d);
  for (const char* k : {"box.width", "box.height"})
    if (c.has(k))
      check(*c.get_double(k) <= kMaxBox_d, c.where(k), "must be at most 1e4 d (" + num(*c.get_double(k)) + ")");
  if (auto v = c.get_int("grains.count")) {
    check(*v > 0 && *v < 10000000, c.where("grains.count"), "must be in 1..1e7 (" + std::to_string(*v) + ")");
    s.n_grains = static_cast<int>(*v);
  }
  s.diameter_mm = c.get_positive("grains.diameter_mm", s.diameter_mm);
  check(s.diameter_mm >= kMinDiameter_mm && s.diameter_mm <= kMaxDiameter_mm, c.where("grains.diameter_mm"),
        "must be in [0.001, 10000] mm (" + num(s.diameter_mm) + ")");
  s.density_kg_m3 = c.get_positive("grains.density_kg_m3", s.density_kg_m3);
  s.exit_width_mm = c.get_positive("exit.width_mm", s.exit_width_mm);
  s.exit_spheres = static_cast<int>(std::lround(s.exit_width_mm / s.diameter_mm));
  if (auto v = c.get_int_in("exit.spheres_removed", 1, 100000)) {
    s.exit_spheres = static_cast<int>(*v);
    if (!c.has("exit.width_mm")) s.exit_width_mm = s.exit_spheres * s.diameter_mm;
  }
  check(s.exit_spheres > 0, c.where("exit.width_mm"), "rounds to 0 removed spheres (" + std::to_string(s.exit_width_mm) + " mm)");
  s.obstacle = parse_shape(c.get_string("obstacle.shape", "none"), c.where("obstacle.shape"));
  s.obstacle_height_mm = c.get_positive("obstacle.height_mm", s.obstacle_height_mm);
  s.obstacle_size_d = c.get_positive("obstacle.size", s.obstacle_size_d);
  // In sphere diameters, rounded to a count of outline spheres: 4294967297 wrapped to one, 1e308 to none.
  check(s.obstacle_size_d >= 1 && s.obstacle_size_d <= kMaxBox_d, c.where("obstacle.size"),
        "must be in [1, 1e4] d (" + num(s.obstacle_size_d) + ")");
}

// The contact law and its constants.
void read_contact(const Config& c, Scene& s) {
  const std::string law = c.get_string("contact.law", "hertz");
  if (law == "hertz") s.contact.law = Law::hertz;
  else if (law == "hooke") s.contact.law = Law::hooke;
  else throw ConfigError(c.where("contact.law") + " = \"" + law + "\": expected hertz or hooke");
  s.kn_reference = c.get_positive("contact.kn_reference", s.kn_reference);
  s.gn_reference = c.get_double("contact.gn_reference", s.gn_reference);
  require_non_negative(s.gn_reference, c.where("contact.gn_reference"));
  s.contact.kn = c.get_positive("contact.kn", s.kn_reference);
  s.contact.kt = c.get_positive("contact.kt", 2.0 / 7.0 * s.contact.kn);
  if (auto gn = c.get_double("contact.gn")) {
    s.contact.gn = require_non_negative(*gn, c.where("contact.gn"));
  } else {
    s.contact.gn = softened_gn(s.contact.law, s.contact.kn, s.kn_reference, s.gn_reference);
    s.gn_from_softening = true;
  }
  s.contact.gt = c.get_double("contact.gt", 0.5 * s.contact.gn);
  require_non_negative(s.contact.gt, c.where("contact.gt"));
  // Absent keys keep ContactParams' defaults (contact.hpp: the one place they are stated).
  s.contact.friction = c.get_bool("contact.friction", s.contact.friction);
  s.contact.mu_grain = c.get_double("contact.mu", s.contact.mu_grain);
  s.contact.mu_wall = c.get_double("contact.mu_wall", s.contact.mu_wall);
  s.contact.mu_fixed = c.get_double("contact.mu_fixed", s.contact.mu_grain);
  for (const char* k : {"contact.mu", "contact.mu_wall", "contact.mu_fixed"})
    if (c.has(k)) require_non_negative(*c.get_double(k), c.where(k));
  s.contact.limit_damping = c.get_bool("contact.limit_damping", s.contact.limit_damping);
}

// Time step, fill, discharge, clogs and unclog kicks.
void read_time_fill_discharge(const Config& c, Scene& s) {
  if (c.has("time.dt")) s.dt_sqrt_d_g = c.get_positive("time.dt", 0.0);
  s.steps_per_collision = c.get_positive("time.steps_per_collision", s.steps_per_collision);
  s.reference_speed_sqrt_g_d = c.get_positive("time.reference_speed", s.reference_speed_sqrt_g_d);

  const std::string fill = c.get_string("fill.method", "pour");
  if (fill == "lattice") s.fill_method = FillMethod::lattice;
  else if (fill != "pour")
    throw ConfigError(c.where("fill.method") + ": must be \"pour\" or \"lattice\", got \"" + fill + "\"");
  // LAMMPS's fill of the reference runs: a 1.1 d square lattice.
  s.lattice_spacing_d =
      c.get_positive("fill.lattice_spacing", s.fill_method == FillMethod::lattice ? 1.1 : s.lattice_spacing_d);
  s.jitter_d = c.get_double("fill.jitter", s.jitter_d);
  require_non_negative(s.jitter_d, c.where("fill.jitter"));
  s.settle_ke_per_grain_mgd = c.get_positive("fill.settle_ke_per_grain", s.settle_ke_per_grain_mgd);
  s.fill_min_time_sqrt_d_g = c.get_double("fill.min_time", s.fill_min_time_sqrt_d_g);
  require_non_negative(s.fill_min_time_sqrt_d_g, c.where("fill.min_time"));
  s.fill_max_time_sqrt_d_g = c.get_positive("fill.max_time", s.fill_max_time_sqrt_d_g);
  // The fill runs until settled or fill.max_time: bound both (1e9 sqrt(d/g) was an ETA of 1.9e7 s).
  check(s.fill_max_time_sqrt_d_g <= kMaxFillTime, c.where("fill.max_time"),
        "must be at most 1e5 sqrt(d/g) (" + num(s.fill_max_time_sqrt_d_g) + ")");
  check(s.fill_min_time_sqrt_d_g <= s.fill_max_time_sqrt_d_g, c.where("fill.min_time"),
        num(s.fill_min_time_sqrt_d_g) + " is above fill.max_time = " + num(s.fill_max_time_sqrt_d_g));
  check(s.settle_ke_per_grain_mgd >= kMinSettleKe, c.where("fill.settle_ke_per_grain"),
        "must be at least 1e-12 m g d (" + num(s.settle_ke_per_grain_mgd) + "): below round-off, the fill never settles");
  s.max_time_s = c.get_positive("discharge.max_time_s", s.max_time_s);
  s.removal_depth_d = c.get_positive("discharge.removal_depth", s.removal_depth_d);
  s.skip_initial_s = c.get_double("discharge.skip_initial_s", s.skip_initial_s);
  require_non_negative(s.skip_initial_s, c.where("discharge.skip_initial_s"));
  s.min_grains_fraction = c.get_double("discharge.min_grains_fraction", s.min_grains_fraction);
  check(s.min_grains_fraction >= 0 && s.min_grains_fraction < 1, c.where("discharge.min_grains_fraction"),
        "must be in [0, 1)");
  s.clog_no_outflow_s = c.get_positive("clog.no_outflow_s", s.clog_no_outflow_s);
  s.clog_ke_per_grain_mgd = c.get_positive("clog.ke_per_grain", s.clog_ke_per_grain_mgd);
  s.unclog = c.get_bool("unclog.enabled", s.unclog);
  s.kick_radius_d = c.get_positive("unclog.radius", s.kick_radius_d);
  s.kick_speed_sqrt_g_d = c.get_positive("unclog.speed", s.kick_speed_sqrt_g_d);
  if (auto v = c.get_int_in("unclog.max_kicks", 0, 1000000000)) s.max_kicks = static_cast<int>(*v);
}

// Recording, the nominal camera and the stability bounds.
void read_output(const Config& c, Scene& s) {
  s.fps = c.get_positive("output.fps", s.fps);
  s.instantaneous_velocity = c.get_bool("output.instantaneous_velocity", s.instantaneous_velocity);
  s.view_height_mm = c.get_double("output.view_height_mm", s.view_height_mm);
  require_non_negative(s.view_height_mm, c.where("output.view_height_mm"));
  if (auto v = c.get_int("output.checkpoint_every_steps")) {
    check(*v >= 0, c.where("output.checkpoint_every_steps"), "must be >= 0 (0: never)");
    s.checkpoint_every_steps = *v;
  }
  s.camera_mm_per_px = c.get_positive("camera.mm_per_px", s.camera_mm_per_px);
  for (auto [k, v] : {std::pair{"camera.width_px", &s.camera_width_px}, std::pair{"camera.height_px", &s.camera_height_px}})
    if (auto n = c.get_int(k)) {
      check(*n > 0 && *n <= 100000, c.where(k), "must be in 1..100000 px (" + std::to_string(*n) + ")");
      *v = static_cast<int>(*n);
    }
  s.skin_d = c.get_positive("stability.skin", s.skin_d);
  s.max_overlap_d = c.get_positive("stability.max_overlap", s.max_overlap_d);
  s.max_speed_sqrt_g_d = c.get_positive("stability.max_speed", s.max_speed_sqrt_g_d);
}

}  // namespace

Scene scene_from_config(const Config& c) {
  c.reject_unknown_keys(kKnownKeys);
  Scene s;
  s.source = c.name();
  read_geometry(c, s);
  read_contact(c, s);
  read_time_fill_discharge(c, s);
  read_output(c, s);
  s.as_json = c.to_json();
  finalize_scene(s, c.name());
  return s;
}

Config with_overrides(const Config& config, const std::vector<std::string>& overrides) {
  if (overrides.empty()) return config;
  toml::table t = config.table();
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    auto trim = [](std::string x) {
      while (!x.empty() && std::isspace(static_cast<unsigned char>(x.back()))) x.pop_back();
      while (!x.empty() && std::isspace(static_cast<unsigned char>(x.front()))) x.erase(0, 1);
      return x;
    };
    const std::string key = eq == std::string::npos ? "" : trim(o.substr(0, eq));
    const std::string value = eq == std::string::npos ? "" : trim(o.substr(eq + 1));
    bool key_ok = !key.empty() && key.front() != '.' && key.back() != '.' && key.find("..") == std::string::npos;
    for (char ch : key) key_ok = key_ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.');
    if (!key_ok || value.empty())
      throw ConfigError(describe(option("set") + " '" + o + "'", "expected KEY=VALUE with a dotted key, e.g. obstacle.height_mm=30"));
    // VALUE as TOML (30, 2e5, true, "text", [1, 2]); anything else is a bare string.
    toml::table holder;
    try {
      holder = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      holder = toml::table{};
      holder.insert("v", value);
    }
    // Walk the dotted key, making tables on the way; a non-table on the way is an error.
    toml::table* at = &t;
    std::string done;
    std::size_t start = 0;
    for (;;) {
      const auto dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (dot == std::string::npos) {
        at->insert_or_assign(part, *holder.get("v"));
        break;
      }
      done += (done.empty() ? "" : ".") + part;
      toml::node* n = at->get(part);
      if (!n) n = &at->insert_or_assign(part, toml::table{}).first->second;
      if (!n->is_table())
        throw ConfigError(describe(option("set") + " '" + o + "'", "'" + done + "' is a value in " + config.name() + ", not a table"));
      at = n->as_table();
      start = dot + 1;
    }
  }
  std::ostringstream text;
  text << t;
  return Config::parse(text.str(), config.name() + " with " + option("set"));
}

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const Config file = Config::load(path);
  if (file.table().empty())
    throw ConfigError(describe(path.string(), "empty scene (no keys): write at least the keys that differ from the "
                                              "defaults, e.g. grains.count (docs/dem.md lists every key)"));
  Scene s = scene_from_config(with_overrides(file, overrides));
  s.source = path.string();
  s.overrides = overrides;
  return s;
}

void finalize_scene(Scene& s, const std::string& where) {
  auto key = [&](const char* k) { return where + ": key '" + k + "'"; };
  check(s.box_width_d >= s.exit_spheres + 2, key("box.width"),
        "box of " + std::to_string(s.box_width_d) + " d cannot hold an exit of " + std::to_string(s.exit_spheres) + " spheres");
  check(s.lattice_spacing_d - 2 * s.jitter_d > 1.0, key("fill.lattice_spacing"),
        "spacing - 2 jitter must exceed 1 d so that the initial grains do not overlap");
  const SiloGeometry g = silo_geometry(s);
  if (s.obstacle != ObstacleShape::none) {
    check(g.obstacle_half_width <= 0.5 * s.box_width_d - 1, key("obstacle.size"),
          "obstacle of " + std::to_string(s.obstacle_size_d) + " d does not fit in the box");
    check(g.obstacle_top + 2 < g.y_floor_surface + s.box_height_d, key("obstacle.height_mm"),
          "obstacle above the box top (L = " + std::to_string(s.obstacle_height_mm) + " mm)");
  }
  const std::int64_t cap = hexagonal_capacity(s);
  if (s.n_grains > cap) {
    // Height needed: rows of ~box_width grains at sqrt(3)/2 pitch.
    const double need = (static_cast<double>(s.n_grains) / (s.box_width_d - 0.5) + 1) * 0.8660254 + 1;
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "%d grains do not fit: a %.4g d x %.4g d box holds at most %lld in hexagonal packing; raise "
                  "box.height to at least ~%.0f d (the paper's 48 d holds ~1840, the settled bed of 1900 is ~53 d)",
                  s.n_grains, s.box_width_d, s.box_height_d, static_cast<long long>(cap), std::ceil(need));
    throw ConfigError(where + ": key 'grains.count': " + buf);
  }
  // Collision time at the reference speed (grain-grain, m_eff = 1/2, R_eff = 1/4).
  s.t_c_sqrt_d_g =
      two_body_collision(s.contact.law, s.contact.kn, s.contact.gn, 0.5, 0.25, s.reference_speed_sqrt_g_d).t_c;
  if (s.dt_sqrt_d_g <= 0) s.dt_sqrt_d_g = s.t_c_sqrt_d_g / s.steps_per_collision;
  check(s.t_c_sqrt_d_g / s.dt_sqrt_d_g >= kMinStepsPerCollision * (1 - 1e-12), key("time.dt"),
        "dt = " + std::to_string(s.dt_sqrt_d_g) + " is more than t_c/5 (t_c = " + std::to_string(s.t_c_sqrt_d_g) +
            " at v = " + std::to_string(s.reference_speed_sqrt_g_d) + "): the contacts cannot be resolved; reduce dt");
  // Derived sizes: the discharge's step count and the frame interval.
  char buf[400];
  const double step_s = s.dt_sqrt_d_g * s.t_unit_s();
  const double steps = s.max_time_s / step_s;
  std::snprintf(buf, sizeof buf,
                "%.4g s of discharge at dt = %.4g sqrt(d/g) = %.4g s (d = %.4g mm) is %.3g steps, more than 1e10: "
                "shorten the discharge or check grains.diameter_mm and time.dt",
                s.max_time_s, s.dt_sqrt_d_g, step_s, s.diameter_mm, steps);
  check(steps <= kMaxDischargeSteps, key("discharge.max_time_s"), buf);
  std::snprintf(buf, sizeof buf,
                "one frame every %.4g s is longer than clog.no_outflow_s = %.4g s: the discharge is checked once per "
                "frame, so output.fps must be at least %.4g (%.4g)",
                1.0 / s.fps, s.clog_no_outflow_s, 1.0 / s.clog_no_outflow_s, s.fps);
  check(1.0 / s.fps <= s.clog_no_outflow_s, key("output.fps"), buf);
  std::snprintf(buf, sizeof buf, "%.4g fps is more than one frame per step (%.4g fps at dt = %.4g s)", s.fps,
                1.0 / step_s, step_s);
  check(s.fps <= 1.0 / step_s * (1 + 1e-9), key("output.fps"), buf);
}

std::string describe_effects(const Scene& s) {
  std::ostringstream o;
  const double tc_ref =
      two_body_collision(s.contact.law, s.kn_reference, s.gn_reference, 0.5, 0.25, s.reference_speed_sqrt_g_d).t_c;
  const double e = two_body_collision(s.contact.law, s.contact.kn, s.contact.gn, 0.5, 0.25, s.reference_speed_sqrt_g_d).e;
  char buf[512];
  std::snprintf(buf, sizeof buf, "law: %s (LAMMPS gran/%s/history), kn = %.4g, kt = %.4g, gn = %.4g%s, gt = %.4g\n",
                s.contact.law == Law::hertz ? "hertz" : "hooke", s.contact.law == Law::hertz ? "hertz" : "hooke",
                s.contact.kn, s.contact.kt, s.contact.gn, s.gn_from_softening ? " (softened)" : "", s.contact.gt);
  o << buf;
  std::snprintf(buf, sizeof buf, "  paper's stiff values: kn = %.4g, gn = %.4g (t_c = %.4g), restitution here e = %.4f at v = %g\n",
                s.kn_reference, s.gn_reference, tc_ref, e, s.reference_speed_sqrt_g_d);
  o << buf;
  if (s.contact.friction)
    std::snprintf(buf, sizeof buf, "friction: on (mu grain %.3g, wall %.3g, fixed spheres %.3g), tangential history on, rotation on\n",
                  s.contact.mu_grain, s.contact.mu_wall, s.contact.mu_fixed);
  else
    std::snprintf(buf, sizeof buf, "friction: off (no tangential history, no rotation)\n");
  o << buf;
  const SiloGeometry g = silo_geometry(s);
  std::snprintf(buf, sizeof buf, "walls: flat side walls at x = 0 and %.4g d (%.1f mm); floor of fixed spheres, exit %d spheres = %.4g mm\n",
                s.box_width_d, s.box_width_d * s.diameter_mm, s.exit_spheres, s.exit_spheres * s.diameter_mm);
  o << buf;
  if (s.obstacle == ObstacleShape::none) {
    o << "obstacle: none (no obstacle contacts)\n";
  } else {
    std::snprintf(buf, sizeof buf, "obstacle: %s, size %.3g d (%.1f mm), L = %.4g mm = %.4g d (spheres from y = %.4g to %.4g d)\n",
                  to_string(s.obstacle), s.obstacle_size_d, s.obstacle_size_d * s.diameter_mm, s.obstacle_height_mm,
                  s.obstacle_height_d(), g.obstacle_bottom, g.obstacle_top);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "time step: dt = %.4g sqrt(d/g) = %.4g s, t_c = %.4g at v = %g, t_c/dt = %.1f\n",
                s.dt_sqrt_d_g, s.dt_sqrt_d_g * s.t_unit_s(), s.t_c_sqrt_d_g, s.reference_speed_sqrt_g_d,
                s.t_c_sqrt_d_g / s.dt_sqrt_d_g);
  o << buf;
  std::snprintf(buf, sizeof buf, "grains: %d, d = %.4g mm, m = %.4g g; box %.4g x %.4g d; unclog kicks %s\n", s.n_grains,
                s.diameter_mm, s.grain_mass_g(), s.box_width_d, s.box_height_d, s.unclog ? "on" : "off (run ends at the first clog)");
  o << buf;
  std::snprintf(buf, sizeof buf, "fill: %s (%.3g d square lattice %s), settled with the exit closed\n",
                to_string(s.fill_method), s.lattice_spacing_d,
                s.fill_method == FillMethod::lattice ? "from the floor, around and below the obstacle"
                                                     : "above the obstacle, poured in");
  o << buf;
  return o.str();
}

}  // namespace ptv::dem
