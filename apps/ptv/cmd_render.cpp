// ptv render: synthetic footage with ground truth, from a track table, a DEM
// trajectories.h5, or a generated scene (--scene dense|lattice|flow).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cli.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/core/units.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"

namespace {

struct Options {
  std::string input, scene, lighting = "backlit", frames, frame_size_px = "832,880";
  ptv::cli::CalibrationFlags cal;
  ptv::cli::OutputFlags out;
  int width = 832, height = 880, n_frames = 40, bit_depth = 8, supersample = 0;
  std::string seed_text = "1";
  std::uint64_t seed = 1;
  double noise = 0, blur = 0, gradient = 0, gradient_angle_deg = 0, exposure = 0;
  std::optional<double> background, disk;  // absent: the lighting's default
  double phi = 0.80, max_speed = 4.0;
  double gap_px = 0.1, jitter_px = 0.0, vacancy_frac = 0.0;
  int grains = 1, faults = 0;
  std::string light_px;  // X,Y,Z; empty: above the frame centre
  std::optional<double> ambient, diffuse, specular, shininess;
  std::optional<double> radius_px;
  std::vector<std::string> obstacle_circles;
} opt;

/// A frame of the truth table selected by --frames (FIRST[:LAST[:STEP]], as for ptv track).
bool selected_frame(const ptv::io::FrameSelection& r, std::int64_t f) {
  return f >= r.first && (!r.last || f <= *r.last) && (f - r.first) % r.step == 0;
}

std::array<double, 3> parse_circle(const std::string& text) {
  std::array<double, 3> c{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &c[0], &c[1], &c[2], &tail) != 3 || !(c[2] > 0))
    throw ptv::ConfigError(ptv::describe("--obstacle-circle", "expected X,Y,R in px with R > 0 (" + text + ")"));
  return c;
}

std::array<double, 3> parse_light(const std::string& text) {
  std::array<double, 3> c{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &c[0], &c[1], &c[2], &tail) != 3 || !(c[2] > 0))
    throw ptv::ConfigError(ptv::describe("--light-px", "expected X,Y,Z in px with Z > 0 (" + text + ")"));
  return c;
}

const char* lighting_name(ptv::synth::Lighting l) {
  switch (l) {
    case ptv::synth::Lighting::BackLit: return "backlit";
    case ptv::synth::Lighting::FrontLitSpecular: return "frontlit";
    case ptv::synth::Lighting::FrontLitPointLight: return "pointlight";
  }
  return "?";
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

constexpr double kMaxBlurPx = 100;            // optical blur sigma
constexpr int kMaxSceneFrames = 100000;       // --n-frames of a generated scene
constexpr double kMaxSceneRows = 5e7;         // disks x frames of a generated scene's truth (~2.4 GB)

/// An intensity flag in [0, 1]; NaN and values outside are refused by name (they silently became the default).
double unit_flag(double v, const char* flag) {
  if (!(v >= 0 && v <= 1))
    throw ptv::ConfigError(ptv::describe(flag, "must be an intensity in [0, 1] (" + ptv::format_exact(v) + ")"));
  return v;
}

/// --seed as an unsigned 64-bit integer; 2^64 and beyond are refused (not clamped).
std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty())
    throw ptv::ConfigError(ptv::describe("--seed", "expected an integer in [0, 2^64 - 1] (" + ptv::quoted_text(text) + ")"));
  return v;
}

/// A generated scene must fit: the disk radius in [1 px, half the frame], the
/// frames and the truth rows bounded (0.01 px disks were 1.9e9 disks a frame).
void check_scene_size(double r, double phi) {
  const double side = std::min(opt.width, opt.height);
  if (!(r >= 1 && r <= side / 2))
    throw ptv::ConfigError(ptv::describe("--radius-px", "a scene's disks need a radius in [1, " + ptv::format_exact(side / 2) +
                                                            "] px for this frame (" + ptv::format_exact(r) + ")"));
  if (opt.n_frames > kMaxSceneFrames)
    throw ptv::ConfigError(ptv::describe("--n-frames", "at most " + std::to_string(kMaxSceneFrames) +
                                                           " frames of a generated scene (" + std::to_string(opt.n_frames) + ")"));
  const double per_frame = std::max(0.0, phi) * opt.width * opt.height / (ptv::units::pi * r * r);
  if (per_frame * opt.n_frames > kMaxSceneRows)
    throw ptv::ConfigError(ptv::describe("--n-frames", std::to_string(opt.n_frames) + " frames of about " +
                                                           ptv::format_sig(per_frame, 3) + " disks is more than " +
                                                           ptv::format_sig(kMaxSceneRows, 2) + " truth rows"));
}

ptv::synth::RenderOptions render_options() {
  ptv::synth::RenderOptions o;
  o.width = opt.width, o.height = opt.height, o.seed = opt.seed, o.supersample = opt.supersample;
  auto& a = o.appearance;
  if (opt.lighting == "frontlit") {
    a = ptv::synth::default_appearance(ptv::synth::Lighting::FrontLitSpecular);
  } else if (opt.lighting == "pointlight") {
    a = ptv::synth::default_appearance(ptv::synth::Lighting::FrontLitPointLight);
    // Above the middle of this frame (the library's default is the 832 x 880 camera's).
    a.light_px = {(opt.width - 1) / 2.0, (opt.height - 1) / 2.0, a.light_px[2]};
    if (!opt.light_px.empty()) a.light_px = parse_light(opt.light_px);
    if (opt.ambient) a.ambient = *opt.ambient;
    if (opt.diffuse) a.diffuse = *opt.diffuse;
    if (opt.specular) a.specular = *opt.specular;
    if (opt.shininess) a.shininess = *opt.shininess;
  } else if (opt.lighting != "backlit") {
    throw ptv::ConfigError(ptv::describe("--lighting", "expected backlit, frontlit or pointlight (" + opt.lighting + ")"));
  }
  if (opt.lighting != "pointlight" && (!opt.light_px.empty() || opt.ambient || opt.diffuse || opt.specular || opt.shininess))
    throw ptv::ConfigError(ptv::describe("--light-px, --ambient, --diffuse, --specular, --shininess",
                                         "apply to --lighting pointlight only (" + opt.lighting + ")"));
  if (opt.lighting == "pointlight" && opt.disk)
    throw ptv::ConfigError(ptv::describe("--disk", "the point light shades the spheres itself: set --ambient, --diffuse, "
                                                   "--specular, --shininess instead"));
  if (opt.background) a.background = unit_flag(*opt.background, "--background");
  if (opt.disk) a.disk = unit_flag(*opt.disk, "--disk");
  if (!(opt.blur <= kMaxBlurPx))  // also NaN; a PSF of 1e5 px ran past a minute, 1e308 px overflowed the kernel
    throw ptv::ConfigError(ptv::describe("--blur-px", "must be in [0, " + ptv::format_exact(kMaxBlurPx) + "] px (" +
                                                          ptv::format_exact(opt.blur) + ")"));
  a.noise_sigma = opt.noise, a.blur_sigma_px = opt.blur, a.gradient = opt.gradient;
  a.gradient_angle_rad = opt.gradient_angle_deg * ptv::units::pi / 180.0;
  a.exposure_frames = opt.exposure, a.bit_depth = opt.bit_depth;
  for (const auto& text : opt.obstacle_circles) {
    ptv::synth::Obstacle ob;
    ob.circle_px = parse_circle(text);
    ob.intensity = a.lighting == ptv::synth::Lighting::BackLit ? 0.3 : 0.1;
    o.obstacles.push_back(ob);
  }
  ptv::synth::validate(o);
  return o;
}

nlohmann::json appearance_json(const ptv::synth::RenderOptions& o) {
  const auto& a = o.appearance;
  nlohmann::json j = {{"lighting", lighting_name(a.lighting)},
                      {"background", a.background},
                      {"disk", a.disk},
                      {"noise_sigma", a.noise_sigma},
                      {"blur_sigma_px", a.blur_sigma_px},
                      {"gradient", a.gradient},
                      {"gradient_angle_rad", a.gradient_angle_rad},
                      {"exposure_frames", a.exposure_frames},
                      {"bit_depth", a.bit_depth}};
  if (a.lighting == ptv::synth::Lighting::FrontLitSpecular) {
    j["rim"] = a.rim, j["rim_width_px"] = a.rim_width_px, j["highlight"] = a.highlight;
    j["highlight_radius_frac"] = a.highlight_radius_frac;
    j["highlight_offset_frac"] = {a.highlight_offset_frac[0], a.highlight_offset_frac[1]};
  }
  if (a.lighting == ptv::synth::Lighting::FrontLitPointLight) {
    j.erase("disk");  // not used: the shading gives the spheres' grey levels
    j["light_px"] = {a.light_px[0], a.light_px[1], a.light_px[2]};
    j["ambient"] = a.ambient, j["diffuse"] = a.diffuse, j["specular"] = a.specular, j["shininess"] = a.shininess;
  }
  return j;
}

// The truth to render and where it came from (render.json "source").
struct Truth {
  ptv::PixelTracks tracks;
  nlohmann::json source;
};

// Disks of a generated packing, frame f's particle i numbered f * 1e6 + i.
void add_packing(ptv::PixelTracks& truth, int f, const std::vector<ptv::synth::Disk>& disks) {
  for (std::size_t i = 0; i < disks.size(); ++i)
    truth.push_back({f, static_cast<std::int64_t>(f) * 1000000 + static_cast<std::int64_t>(i), disks[i].x, disks[i].y, disks[i].r, 1});
}

// --scene: dense or lattice packings (independent, one per frame, no motion:
// detection tests) or a silo-like flow, of disks of radius r px.
Truth scene_truth(double r) {
  check_scene_size(r, opt.phi);
  Truth t;
  if (opt.scene == "dense") {
    for (int f = 0; f < opt.n_frames; ++f)
      add_packing(t.tracks, f, ptv::synth::dense_packing(opt.width, opt.height, r, opt.phi, opt.seed + f));
  } else if (opt.scene == "lattice") {
    for (int f = 0; f < opt.n_frames; ++f) {
      ptv::synth::LatticeOptions lo;
      lo.r_px = r, lo.gap_px = opt.gap_px, lo.jitter_px = opt.jitter_px, lo.grains = opt.grains;
      lo.vacancy_frac = opt.vacancy_frac, lo.faults = opt.faults, lo.seed = opt.seed + f;
      add_packing(t.tracks, f, ptv::synth::lattice_packing(opt.width, opt.height, lo));
    }
  } else if (opt.scene == "flow") {
    t.tracks = ptv::synth::flow_tracks(opt.width, opt.height, r, opt.phi, opt.n_frames, opt.max_speed, opt.seed);
  } else {
    throw ptv::ConfigError(ptv::describe("--scene", "expected dense, lattice or flow (" + opt.scene + ")"));
  }
  t.source = {{"kind", "scene"}, {"scene", opt.scene}, {"n_frames", opt.n_frames}, {"seed", opt.seed},
              {"phi", opt.phi},  {"radius_px", r},     {"max_speed_px_per_frame", opt.max_speed}};
  if (opt.scene == "lattice") {
    t.source.erase("phi"), t.source.erase("max_speed_px_per_frame");
    t.source["gap_px"] = opt.gap_px, t.source["jitter_px"] = opt.jitter_px, t.source["grains"] = opt.grains;
    t.source["vacancy_frac"] = opt.vacancy_frac, t.source["faults"] = opt.faults;
  }
  return t;
}

// TRAJECTORIES: DEM trajectories (.h5, mm, seen through `cal`) or a tracks CSV (px).
Truth file_truth(const ptv::calib::Calibration& cal) {
  Truth t;
  if (ends_with(opt.input, ".h5") || ends_with(opt.input, ".hdf5")) {
    const auto h5 = ptv::io::read_trajectories_h5(opt.input);
    t.tracks = ptv::calib::to_pixels(h5.trajectories, cal, opt.width, opt.height);
    t.source = {{"kind", "trajectories_h5"}, {"path", opt.input}, {"run", ptv::to_json(h5.trajectories.info)}};
  } else {
    t.tracks = ptv::io::read_tracks_csv(opt.input).pixels;
    t.source = {{"kind", "tracks_csv"}, {"path", opt.input}};
  }
  return t;
}

nlohmann::json render_json(const nlohmann::json& source, const ptv::io::FrameSelection& range, std::int64_t first,
                           std::int64_t last, std::size_t count, std::size_t n_truth_rows,
                           const ptv::synth::RenderOptions& options, const ptv::calib::Calibration& cal) {
  return {{"command", "render"},
          {"source", source},
          {"width", opt.width},
          {"height", opt.height},
          {"frames", {{"first", first}, {"last", last}, {"count", count}, {"step", range.step}}},
          {"n_truth_rows", n_truth_rows},
          {"noise_seed", opt.seed},
          {"coverage", options.supersample == 0 ? "exact" : std::to_string(options.supersample) + "x" +
                                                                  std::to_string(options.supersample) + " subpixels"},
          {"appearance", appearance_json(options)},
          {"obstacle_circles_px", opt.obstacle_circles},
          {"truth_position", "frame time = mid-exposure"},
          {"calibration", ptv::calib::to_json(cal, opt.width, opt.height)}};
}

void run() {
  opt.seed = parse_seed(opt.seed_text);
  const auto size = ptv::cli::parse_frame_size(opt.frame_size_px).value_or(std::array<int, 2>{832, 880});
  opt.width = size[0], opt.height = size[1];
  if (opt.input.empty() == opt.scene.empty())
    throw ptv::ConfigError(ptv::describe("ptv render", "give either TRAJECTORIES or --scene dense|lattice|flow"));
  ptv::Config config;
  const auto cal = opt.cal.calibration(config);
  const auto options = render_options();
  const ptv::io::FrameSelection range = ptv::io::parse_frame_selection(opt.frames, "--frames");

  const Truth truth = opt.scene.empty() ? file_truth(cal)
                      : scene_truth(opt.radius_px ? ptv::require_positive(*opt.radius_px, "--radius-px")
                                                  : cal.diameter_mm / 2.0 / cal.mm_per_px);
  if (truth.tracks.empty())
    throw ptv::InputError(ptv::describe(opt.input.empty() ? "scene" : opt.input, "no particles to render"));

  // Velocities (for motion blur) come from all frames, before the frame selection.
  std::vector<std::int64_t> frames;
  const auto disks = ptv::synth::disks_by_frame(truth.tracks, &frames);
  std::vector<std::size_t> selected;
  for (std::size_t k = 0; k < frames.size(); ++k)
    if (selected_frame(range, frames[k])) selected.push_back(k);
  if (selected.empty()) throw ptv::ConfigError(ptv::describe("--frames", "selects no frame of the input (" + opt.frames + ")"));
  std::set<std::int64_t> chosen;
  for (auto k : selected) chosen.insert(frames[k]);
  ptv::PixelTracks kept;
  for (const auto& p : truth.tracks)
    if (chosen.count(p.frame)) kept.push_back(p);

  std::printf("%s\n", ptv::calib::summary(cal, opt.width, opt.height).c_str());
  ptv::OutputDir out(opt.out.outdir, opt.out.overwrite, {opt.input, opt.cal.config_path});
  std::filesystem::create_directories(out.file("frames"));
  ptv::Progress progress("render", static_cast<std::int64_t>(selected.size()), "frames", !opt.out.quiet);
  for (std::size_t n = 0; n < selected.size(); ++n) {
    const auto k = selected[n];
    const auto img = ptv::synth::render_frame(disks[k], options, frames[k]);
    ptv::synth::write_png(img, out.file("frames") / ptv::synth::frame_file_name(frames[k]));
    progress.update(static_cast<std::int64_t>(n + 1));
  }
  progress.finish();
  ptv::synth::write_truth_csv(kept, out.file("truth.csv"));
  const nlohmann::json meta = render_json(truth.source, range, frames[selected.front()], frames[selected.back()],
                                          selected.size(), kept.size(), options, cal);
  ptv::write_text_atomic(out.file("render.json"), ptv::json_text(meta, 2) + "\n");
  out.commit();
  std::printf("rendered %zu frames (%zu particles-frames) into %s\n", selected.size(), kept.size(),
              opt.out.outdir.c_str());
}

ptv::cli::Registrar reg{{"render", "Render synthetic frames with ground truth (tracks CSV, DEM .h5, or --scene)", [](CLI::App& sub) {
  sub.add_option("TRAJECTORIES", opt.input, "tracks CSV (frame,particle,x,y,r px) or DEM trajectories .h5 (mm)");
  sub.add_option("--scene", opt.scene, "generate the truth instead: dense (static packings), lattice (crystals of touching disks) or flow (silo-like sink flow)");
  sub.add_option("--n-frames", opt.n_frames, "frames of a generated scene")->default_val(40)->check(CLI::PositiveNumber);
  sub.add_option("--seed", opt.seed_text, "seed of the scene and of the noise, 0..2^64-1")->default_val("1");
  sub.add_option("--phi", opt.phi, "packing fraction of a generated scene")->default_val(0.80);
  sub.add_option("--max-speed-px-per-frame", opt.max_speed, "flow scene: largest speed, px/frame")->default_val(4.0);
  sub.add_option("--gap-px", opt.gap_px, "lattice scene: surface gap between neighbours, px (0 = tangent)")->default_val(0.1);
  sub.add_option("--jitter-px", opt.jitter_px, "lattice scene: random centre displacement, px (at most gap/2)")->default_val(0.0);
  sub.add_option("--grains", opt.grains, "lattice scene: crystalline domains of random orientation")->default_val(1);
  sub.add_option("--vacancy-frac", opt.vacancy_frac, "lattice scene: share of empty lattice sites, [0, 0.5]")->default_val(0.0);
  sub.add_option("--faults", opt.faults, "lattice scene: stacking faults (slip lines)")->default_val(0);
  sub.add_option("--radius-px", opt.radius_px, "scene disk radius, px (default diameter_mm / 2 / mm_per_px)");
  sub.add_option("--lighting", opt.lighting,
                 "backlit (dark disks on bright), frontlit (steel disks with rim and highlight) or pointlight "
                 "(spheres shaded by a point light: Lambert + Blinn-Phong)")
      ->default_val("backlit");
  sub.add_option("--background", opt.background, "background intensity in [0,1] (default 0.85 backlit, 0.25 frontlit)");
  sub.add_option("--disk", opt.disk, "disk intensity in [0,1] (default 0.15 backlit, 0.55 frontlit)");
  sub.add_option("--light-px", opt.light_px, "pointlight: light position X,Y,Z px (Z above the sphere centres; default above the frame centre, Z 1500)");
  sub.add_option("--ambient", opt.ambient, "pointlight: ambient intensity [0,1] (default 0.05)");
  sub.add_option("--diffuse", opt.diffuse, "pointlight: Lambert weight (default 0.3)");
  sub.add_option("--specular", opt.specular, "pointlight: Blinn-Phong weight (default 0.6)");
  sub.add_option("--shininess", opt.shininess, "pointlight: Blinn-Phong exponent (default 40)");
  sub.add_option("--noise", opt.noise, "Gaussian noise sigma, intensity units [0,1]")->default_val(0.0);
  sub.add_option("--blur-px", opt.blur, "optical blur (Gaussian PSF) sigma, px")->default_val(0.0);
  sub.add_option("--gradient", opt.gradient, "illumination change across the frame (0.2 = 20%)")->default_val(0.0);
  sub.add_option("--gradient-angle-deg", opt.gradient_angle_deg, "direction of increasing illumination, degrees (0 = +x, 90 = down)")
      ->default_val(0.0);
  sub.add_option("--exposure", opt.exposure, "motion blur: shutter open fraction of a frame interval, centred on the frame time")
      ->default_val(0.0);
  sub.add_option("--bit-depth", opt.bit_depth, "8 or 16")->default_val(8);
  sub.add_option("--supersample", opt.supersample, "0 = exact area coverage; n = n x n subpixels")->default_val(0);
  sub.add_option("--frames", opt.frames, "frames to render FIRST[:LAST[:STEP]] (inclusive, default all)");
  ptv::cli::add_frame_size_flag(sub, opt.frame_size_px, "832,880");
  sub.add_option("--obstacle-circle", opt.obstacle_circles, "draw a circular obstacle X,Y,R (px); repeatable");
  ptv::cli::add_calibration_flags(sub, opt.cal);
  ptv::cli::add_output_flags(sub, opt.out);
  sub.callback(run);
}}};

}  // namespace
