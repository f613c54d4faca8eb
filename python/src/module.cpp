// ptv._ptv: the C++ side of the Python package `ptv` (python/ptv/__init__.py
// builds DataFrames and dicts from what these functions return).
//
// Each binding converts its Python arguments into C++ values with the GIL
// held (convert.hpp), releases the GIL for the library call, and builds new
// Python objects (copies) after it: nothing returned points into C++ memory.
// ptv::Error subclasses become ptv.Error subclasses with the same message the
// command prints after "ptv: error: ".
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <random>

#include "convert.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/core/thread_pool.hpp"
#include "ptv/core/units.hpp"
#include "ptv/dem/recorder.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem/summary.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/series.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/analysis/export.hpp"
#include "ptv/pipeline/stats.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/synth/render.hpp"

namespace py = pybind11;
using namespace ptvpy;

namespace {

// Debian's HDF5 is the serial, non-thread-safe build (docs/io.md): calls that
// may read or write HDF5 take this lock, after releasing the GIL.
std::mutex hdf5_mutex;

py::object error_type, input_error_type, config_error_type, numerical_error_type;

py::object new_exception(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string full = std::string("ptv.") + name;
  py::object t = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr));
  if (!t) throw py::error_already_set();
  m.attr(name) = t;
  return t;
}

void register_errors(py::module_& m) {
  error_type = new_exception(m, "Error", "Base of the errors libptv raises (ptv::Error).",
                             py::make_tuple(py::handle(PyExc_RuntimeError)));
  input_error_type =
      new_exception(m, "InputError", "Unreadable, corrupt or inconsistent input data (ptv::InputError).",
                    py::make_tuple(error_type, py::handle(PyExc_ValueError)));
  config_error_type = new_exception(m, "ConfigError", "Missing, malformed or impossible setting (ptv::ConfigError).",
                                    py::make_tuple(error_type, py::handle(PyExc_ValueError)));
  numerical_error_type =
      new_exception(m, "NumericalError", "A numerical instability at run time (ptv::NumericalError).",
                    py::make_tuple(error_type, py::handle(PyExc_ArithmeticError)));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ptv::InputError& e) {
      PyErr_SetString(input_error_type.ptr(), e.what());
    } catch (const ptv::ConfigError& e) {
      PyErr_SetString(config_error_type.ptr(), e.what());
    } catch (const ptv::NumericalError& e) {
      PyErr_SetString(numerical_error_type.ptr(), e.what());
    } catch (const ptv::Error& e) {
      PyErr_SetString(error_type.ptr(), e.what());
    }
  });
}

ptv::calib::CalibrationOverrides calibration_flags(Flags& f) {
  ptv::calib::CalibrationOverrides o;
  o.mm_per_px = f.number("mm_per_px");
  o.fps = f.number("fps");
  o.diameter_mm = f.number("diameter_mm");
  o.exit_px = f.pair("exit_px");
  return o;
}

ptv::pipeline::DetectOverrides detect_flags(Flags& f) {
  ptv::pipeline::DetectOverrides o;
  o.radius_px = f.pair("radius_px");
  o.mode = f.text("mode").value_or("");
  o.method = f.text("method").value_or("");
  o.polarity = f.text("polarity").value_or("");
  o.min_quality = f.number("min_quality");
  return o;
}

std::string config_path_of(py::handle config) {
  return config.is_none() || py::isinstance<py::dict>(config) ? std::string() : path_of(config);
}

// ---------------------------------------------------------------- detect

py::dict detect(py::handle image, py::handle config, py::dict detect_keys, py::dict flags) {
  const cv::Mat img = image_of(image);
  py::dict overlay;
  if (!detect_keys.empty()) overlay["detect"] = detect_keys;
  const ptv::Config cfg = make_config(config, overlay);
  Flags f(flags);
  const auto cal_flags = calibration_flags(f);
  const auto det_flags = detect_flags(f);
  const std::int64_t frame = f.integer("frame").value_or(0);
  f.done();
  ptv::FrameDetections dets;
  {
    py::gil_scoped_release release;
    cfg.reject_unknown_keys(ptv::pipeline::config_keys());
    const auto cal = ptv::calib::apply(ptv::calib::load_calibration(cfg), cal_flags);
    const auto params = ptv::pipeline::detection_params(cfg, cal, det_flags);
    dets = ptv::imaging::detect(img, frame, params, &cal.masks);
  }
  std::vector<double> x, y, r, q;
  for (const auto& d : dets.detections) x.push_back(d.x), y.push_back(d.y), r.push_back(d.r), q.push_back(d.quality);
  py::dict out;
  out["frame"] = array_of(std::vector<std::int64_t>(x.size(), frame));
  out["x"] = array_of(x), out["y"] = array_of(y), out["r"] = array_of(r), out["quality"] = array_of(q);
  return out;
}

// ---------------------------------------------------------------- track

py::dict track(py::handle input, py::handle config, py::dict overlay, py::dict flags) {
  ptv::pipeline::TrackOptions o;
  o.input = path_of(input);
  o.config = make_config(config, overlay);
  Flags f(flags);
  o.calibration = calibration_flags(f);
  o.detect = detect_flags(f);
  o.channel = f.text("channel").value_or("");
  o.frames = f.text("frames").value_or("");
  o.auto_scale = f.flag("auto_scale");
  const std::int64_t threads = f.integer("threads").value_or(1);
  ptv::check_thread_count(threads, "threads");
  o.threads = static_cast<int>(threads);
  o.quiet = f.flag("quiet");
  const auto output = f.text("output");
  const bool overwrite = f.flag("overwrite");
  f.done();
  ptv::pipeline::TrackResult r;
  {
    py::gil_scoped_release release;
    std::optional<ptv::OutputDir> out;
    if (output) out.emplace(*output, overwrite);  // refuses an existing folder before any work
    r = ptv::pipeline::track_footage(o);
    if (out) {
      std::lock_guard<std::mutex> lock(hdf5_mutex);
      ptv::pipeline::write_track_outputs(r, *out);
      out->commit();
    }
  }
  if (r.pixels.size() != r.trajectories.points.size())
    throw std::logic_error("ptv extension: pixel and physical tracks are not parallel");
  py::dict cols = columns_of(r.pixels);
  py::dict phys = columns_of(r.trajectories);
  for (const char* name : {"time_s", "x_mm", "y_mm", "r_mm"}) cols[name] = phys[name];
  py::dict out;
  out["columns"] = cols;
  out["parameters"] = to_python(r.parameters);
  out["summary"] = to_python(r.summary);
  out["frame_interval_s"] = r.trajectories.frame_interval_s;
  out["description"] = ptv::pipeline::describe_tracking(r);
  return out;
}

// ---------------------------------------------------------------- stats

ptv::pipeline::StatsOptions stats_options(Flags& f, ptv::Config config, std::string config_path, std::string source) {
  ptv::pipeline::StatsOptions o;
  o.tracks = std::move(source);
  o.config = std::move(config);
  o.config_path = std::move(config_path);
  o.calibration = calibration_flags(f);
  o.run.shape = f.text("shape").value_or("");
  o.run.exit_width_mm = f.number("exit_width_mm");
  o.run.obstacle_height_mm = f.number("obstacle_height_mm");
  if (auto s = f.pair("frame_size"))
    o.run.frame_size_px = std::array<int, 2>{static_cast<int>((*s)[0]), static_cast<int>((*s)[1])};
  o.run.t_min_s = f.number("t_min_s");
  o.run.t_max_s = f.number("t_max_s");
  o.run.background_png = f.text("background").value_or("");
  return o;
}

py::dict stats_result(const ptv::pipeline::StatsResult& r) {
  py::dict arrays;
  auto add = [&](const ptv::analysis::NamedArray& a) {
    std::vector<py::ssize_t> shape(a.shape.begin(), a.shape.end());
    py::array_t<double> v(shape);
    std::copy(a.values.begin(), a.values.end(), v.mutable_data());
    arrays[py::str(a.path)] = v;
  };
  for (const auto& a : ptv::analysis::region_arrays(r.stats)) add(a);
  for (const auto& a : ptv::analysis::field_arrays(r.field)) add(a);
  py::dict out;
  out["json"] = to_python(r.json);
  out["arrays"] = arrays;
  out["description"] = ptv::pipeline::describe_stats(r);
  return out;
}

// The compute step, outputs and the description, shared by the stats bindings
// (GIL released by the caller).
ptv::pipeline::StatsResult run_stats(ptv::pipeline::StatsInput in, const ptv::pipeline::StatsOptions& o,
                                     const std::optional<std::string>& output, bool overwrite) {
  std::optional<ptv::OutputDir> out;
  if (output) out.emplace(*output, overwrite);
  auto r = ptv::pipeline::compute_stats(std::move(in), o);
  if (out) {
    std::lock_guard<std::mutex> lock(hdf5_mutex);
    ptv::pipeline::write_stats_outputs(r, o, *out);
    out->commit();
  }
  return r;
}

py::dict stats_file(py::handle path, py::handle config, py::dict overlay, py::dict flags) {
  Flags f(flags);
  auto o = stats_options(f, make_config(config, overlay), config_path_of(config), path_of(path));
  const auto output = f.text("output");
  const bool overwrite = f.flag("overwrite");
  f.done();
  ptv::pipeline::StatsResult r;
  {
    py::gil_scoped_release release;
    ptv::pipeline::StatsInput in;
    {
      std::lock_guard<std::mutex> lock(hdf5_mutex);
      in = ptv::pipeline::load_stats_input(o);
    }
    r = run_stats(std::move(in), o, output, overwrite);
  }
  return stats_result(r);
}

py::dict stats_table(py::dict columns, bool pixels, py::handle calibration, py::handle run, py::handle parameters,
                     const std::string& source, py::handle config, py::dict overlay, py::dict flags) {
  Flags f(flags);
  auto o = stats_options(f, make_config(config, overlay), config_path_of(config), source);
  const auto output = f.text("output");
  const bool overwrite = f.flag("overwrite");
  const auto frame_interval_s = f.number("frame_interval_s");
  f.done();
  const Columns c(columns, source);
  const nlohmann::json stored = from_python(calibration, source + ": calibration");
  // A DEM run's flow windows (attrs["parameters"], as in its trajectories.h5): the default window.
  const auto windows = parameters.is_none()
                           ? std::nullopt
                           : ptv::pipeline::dem_flow_windows(from_python(parameters, source + ": parameters"), source);
  ptv::RunInfo info;
  if (!run.is_none()) info = ptv::run_info_from_json(from_python(run, source + ": run"), source + ": run");
  ptv::PixelTracks px;
  ptv::Trajectories t;
  if (pixels) px = pixel_tracks(c);
  else t.points = trajectory_points(c);
  if (frame_interval_s) t.frame_interval_s = ptv::require_positive(*frame_interval_s, "frame_interval_s");
  ptv::pipeline::StatsResult r;
  {
    py::gil_scoped_release release;
    const nlohmann::json* s = stored.is_null() ? nullptr : &stored;
    ptv::pipeline::StatsInput in;
    if (pixels) {
      in = ptv::pipeline::calibrate_pixel_tracks(px, s, info, o, source);
    } else {
      t.info = info;
      in = ptv::pipeline::physical_stats_input(std::move(t), s, o, source);
    }
    if (windows) in.default_window = windows;
    r = run_stats(std::move(in), o, output, overwrite);
  }
  return stats_result(r);
}

// ---------------------------------------------------------------- read_h5md

py::dict read_h5md(py::handle path) {
  const std::string p = path_of(path);
  ptv::io::H5Trajectories h;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(hdf5_mutex);
    h = ptv::io::read_trajectories_h5(p);
  }
  py::dict cols = columns_of(h.trajectories);
  if (!h.pixels.empty()) {
    if (h.pixels.size() != h.trajectories.points.size())
      throw std::logic_error("ptv extension: pixel and physical rows are not parallel");
    py::dict px = columns_of(h.pixels);
    for (const char* name : {"x", "y", "r", "quality"}) cols[name] = px[name];
  }
  py::dict out;
  out["columns"] = cols;
  out["parameters"] = to_python(h.parameters);
  out["run"] = to_python(ptv::to_json(h.trajectories.info));
  out["frame_interval_s"] = h.trajectories.frame_interval_s;
  return out;
}

// ---------------------------------------------------------------- flowrate

py::dict flowrate(py::handle series, py::handle time_s, py::handle mass_g, py::handle config, py::dict flags) {
  const ptv::Config cfg = make_config(config, py::dict());
  Flags f(flags);
  auto read = ptv::flow::series_options_from_config(cfg);
  if (auto v = f.text("time_column")) read.time_column = *v;
  if (auto v = f.text("mass_column")) read.mass_column = *v;
  if (auto v = f.text("signal_column")) read.signal_column = *v;
  if (auto v = f.number("offset")) read.offset = *v;
  if (auto v = f.number("gain")) read.gain = *v;
  if (auto v = f.number("saturation_g")) read.saturation_g = *v;
  auto flow = ptv::flow::flow_options_from_config(cfg);
  if (auto v = f.number("diameter_mm")) flow.diameter_mm = ptv::require_positive(*v, "diameter_mm");
  if (auto v = f.number("density_kg_m3")) flow.density_kg_m3 = ptv::require_positive(*v, "density_kg_m3");
  const auto total_mass = f.number("total_mass_g"), total_grains = f.number("total_grains");
  const std::string source = f.text("source").value_or("series");
  f.done();
  if (total_mass && total_grains) throw ptv::ConfigError("give total_mass_g or total_grains, not both");
  if (total_mass) flow.total_mass_g = ptv::require_positive(*total_mass, "total_mass_g");
  if (total_grains)
    flow.total_mass_g = ptv::require_positive(*total_grains, "total_grains") *
                        ptv::units::sphere_mass_g(flow.diameter_mm, flow.density_kg_m3);
  // Our own tables only; other modules' tables are theirs to check.
  cfg.reject_unknown_keys(ptv::flow::known_keys(), ptv::KeyScope::own_sections);
  std::optional<std::string> path;
  std::vector<double> t, m;
  if (!series.is_none()) {
    path = path_of(series);
  } else {
    if (!read.signal_column.empty())
      throw ptv::ConfigError(ptv::describe("signal_column", "a raw signal is read from a CSV file only; give mass_g"));
    py::dict d;
    d["time_s"] = time_s, d["mass_g"] = mass_g;
    const Columns c(d, source);
    t = c.numbers("time_s");
    m = c.numbers("mass_g");
  }
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    const auto s = path ? ptv::flow::read_mass_series(*path, read)
                        : ptv::flow::make_series(std::move(t), std::move(m), source, read.saturation_g);
    j = ptv::flow::to_json(ptv::flow::analyse_flow(s, flow));
  }
  j["config"] = cfg.to_json();
  j["diameter_mm"] = flow.diameter_mm;
  j["density_kg_m3"] = flow.density_kg_m3;
  return to_python(j).cast<py::dict>();
}

// ---------------------------------------------------------------- render

py::dict render(py::dict columns, bool pixels, const std::string& source, py::handle config, py::dict flags) {
  const ptv::Config cfg = make_config(config, py::dict());
  Flags f(flags);
  const auto cal_flags = calibration_flags(f);
  ptv::synth::RenderOptions o;
  o.width = static_cast<int>(f.integer("width").value_or(o.width));
  o.height = static_cast<int>(f.integer("height").value_or(o.height));
  o.seed = static_cast<std::uint64_t>(f.integer("seed").value_or(1));
  o.supersample = static_cast<int>(f.integer("supersample").value_or(0));
  auto& a = o.appearance;
  const std::string lighting = f.text("lighting").value_or("backlit");
  if (lighting == "frontlit") {
    a = ptv::synth::default_appearance(ptv::synth::Lighting::FrontLitSpecular);
  } else if (lighting == "pointlight") {
    // As `ptv render --lighting pointlight`: the light above this frame's centre.
    a = ptv::synth::default_appearance(ptv::synth::Lighting::FrontLitPointLight);
    a.light_px = {(o.width - 1) / 2.0, (o.height - 1) / 2.0, a.light_px[2]};
  } else if (lighting != "backlit") {
    throw ptv::ConfigError(ptv::describe("lighting", "expected backlit, frontlit or pointlight (" + lighting + ")"));
  }
  if (auto v = f.number("background")) a.background = *v;
  if (auto v = f.number("disk")) a.disk = *v;
  if (auto v = f.number("noise")) a.noise_sigma = *v;
  if (auto v = f.number("blur")) a.blur_sigma_px = *v;
  if (auto v = f.number("gradient")) a.gradient = *v;
  if (auto v = f.number("gradient_angle_rad")) a.gradient_angle_rad = *v;
  if (auto v = f.number("exposure")) a.exposure_frames = *v;
  if (auto v = f.integer("bit_depth")) a.bit_depth = static_cast<int>(*v);
  const bool quiet = f.flag("quiet");
  f.done();
  const Columns c(columns, source);
  ptv::PixelTracks truth;
  if (pixels) {
    truth = pixel_tracks(c);
  } else {
    // Physical trajectories (mm) through the camera of the config and flags, as `ptv render`.
    const auto cal = ptv::calib::apply(ptv::calib::load_calibration(cfg), cal_flags);
    ptv::Trajectories t;
    t.points = trajectory_points(c);
    t.frame_interval_s = 1.0 / cal.fps;
    truth = ptv::calib::to_pixels(t, cal, o.width, o.height);
  }
  if (truth.empty()) throw ptv::InputError(ptv::describe(source, "no particles to render"));
  std::vector<cv::Mat> images;
  std::vector<std::int64_t> frames;
  {
    py::gil_scoped_release release;
    ptv::synth::validate(o);
    const auto disks = ptv::synth::disks_by_frame(truth, &frames);
    ptv::Progress progress("render", static_cast<std::int64_t>(frames.size()), "frames", !quiet);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      images.push_back(ptv::synth::render_frame(disks[k], o, frames[k]));
      progress.update(static_cast<std::int64_t>(k + 1));
    }
    progress.finish();
  }
  py::dict out;
  out["images"] = images_array(images, o.width, o.height, a.bit_depth);
  out["frames"] = array_of(frames);
  return out;
}

// ---------------------------------------------------------------- simulate

// The run's state folder (frames.bin, checkpoint.bin), removed when the call ends.
struct WorkDir {
  std::filesystem::path path;
  WorkDir() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("ptv-simulate-" + std::to_string(rd()) + std::to_string(rd()));
  }
  ~WorkDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

py::dict simulate(py::handle scene_source, py::dict overlay, py::dict flags) {
  const bool from_file = !py::isinstance<py::dict>(scene_source) && overlay.empty();
  ptv::dem::Scene scene = from_file ? ptv::dem::load_scene(path_of(scene_source))
                                    : ptv::dem::scene_from_config(make_config(scene_source, overlay));
  Flags f(flags);
  if (auto v = f.integer("seed")) {
    if (*v < 0) throw ptv::ConfigError(ptv::describe("seed", "must be >= 0 (" + std::to_string(*v) + ")"));
    scene.seed = static_cast<std::uint64_t>(*v);
  }
  if (auto v = f.number("max_time_s")) scene.max_time_s = ptv::require_positive(*v, "max_time_s");
  const auto threads = f.integer("threads").value_or(1);
  if (threads < 1) throw ptv::ConfigError(ptv::describe("threads", "must be >= 1 (" + std::to_string(threads) + ")"));
  const bool quiet = f.flag("quiet");
  f.done();

  ptv::Trajectories t;
  ptv::dem::RunResult r;
  {
    py::gil_scoped_release release;
    WorkDir work;
    ptv::dem::RunControl control;
    control.work_dir = work.path;
    control.progress = !quiet;
    control.threads = static_cast<int>(threads);
    ptv::dem::SiloRun run(scene, control);
    run.run();
    r = run.result();
    t.frame_interval_s = r.frame_interval_s;
    ptv::dem::FrameLogReader log(run.frame_log_path());
    ptv::dem::PhysicalFrame frame;
    while (log.next(frame)) {
      t.points.insert(t.points.end(), frame.points.begin(), frame.points.end());
      t.vx_instantaneous_mm_s.insert(t.vx_instantaneous_mm_s.end(), frame.vx_mm_s.begin(), frame.vx_mm_s.end());
      t.vy_instantaneous_mm_s.insert(t.vy_instantaneous_mm_s.end(), frame.vy_mm_s.begin(), frame.vy_mm_s.end());
    }
  }
  // Run metadata and the nominal camera as `ptv simulate` stores them in
  // trajectories.h5 (from the library, ptv::dem_summary).
  const ptv::RunInfo info = ptv::dem::run_info(scene, static_cast<int>(threads));
  const ptv::dem::NominalCamera nc = ptv::dem::nominal_camera(scene, r.frame_interval_s);
  ptv::calib::Calibration camera;
  camera.fps = nc.fps;
  camera.mm_per_px = nc.mm_per_px;
  camera.diameter_mm = nc.diameter_mm;

  std::vector<double> lc_t, lc_m;
  for (const auto& s : r.loadcell) lc_t.push_back(s[0]), lc_m.push_back(s[1]);
  nlohmann::json clogs = nlohmann::json::array(), windows = nlohmann::json::array();
  for (const auto& c : r.clogs)
    clogs.push_back({{"time_s", c.time_s}, {"last_exit_s", c.last_exit_s}, {"type", c.type},
                     {"grains_left", c.grains_left}, {"kicked", c.kicked}});
  for (const auto& w : r.windows) windows.push_back({{"t0_s", w.t0_s}, {"t1_s", w.t1_s}, {"exits", w.exits}});
  py::dict result = to_python(nlohmann::json{{"clogs", clogs},
                                             {"flow_windows", windows},
                                             {"settled", r.settled},
                                             {"fill_time_sqrt_d_g", r.fill_time},
                                             {"settle_ke_per_grain_mgd", r.settle_ke_per_grain},
                                             {"frame_steps", r.frame_steps},
                                             {"frame_interval_s", r.frame_interval_s},
                                             {"frames", r.frames},
                                             {"steps", r.steps},
                                             {"grain_steps", r.grain_steps},
                                             {"wall_s", r.wall_s},
                                             {"end_reason", r.end_reason},
                                             {"n_grains", scene.n_grains},
                                             {"seed", scene.seed},
                                             {"threads", threads}})
                           .cast<py::dict>();
  result["exit_times_s"] = array_of(r.exit_times_s);
  result["exit_ids"] = array_of(r.exit_ids);
  result["loadcell_time_s"] = array_of(lc_t);
  result["loadcell_mass_g"] = array_of(lc_m);
  py::dict out;
  out["columns"] = columns_of(t);
  out["result"] = result;
  out["scene"] = to_python(scene.as_json);
  out["run"] = to_python(ptv::to_json(info));
  out["calibration"] = to_python(ptv::calib::to_json(camera, nc.width_px, nc.height_px));
  out["frame_interval_s"] = r.frame_interval_s;
  return out;
}

}  // namespace

PYBIND11_MODULE(_ptv, m) {
  m.doc() = "libptv extension module (use the package `ptv`, which wraps it)";
  m.attr("__version__") = PTV_VERSION;
  register_errors(m);
  m.def("detect", &detect, py::arg("image"), py::arg("config"), py::arg("detect_keys"), py::arg("flags"));
  m.def("track", &track, py::arg("input"), py::arg("config"), py::arg("overlay"), py::arg("flags"));
  m.def("stats_file", &stats_file, py::arg("path"), py::arg("config"), py::arg("overlay"), py::arg("flags"));
  m.def("stats_table", &stats_table, py::arg("columns"), py::arg("pixels"), py::arg("calibration"), py::arg("run"),
        py::arg("parameters"), py::arg("source"), py::arg("config"), py::arg("overlay"), py::arg("flags"));
  m.def("read_h5md", &read_h5md, py::arg("path"));
  m.def("flowrate", &flowrate, py::arg("series"), py::arg("time_s"), py::arg("mass_g"), py::arg("config"),
        py::arg("flags"));
  m.def("simulate", &simulate, py::arg("scene"), py::arg("overlay"), py::arg("flags"));
  m.def("render", &render, py::arg("columns"), py::arg("pixels"), py::arg("source"), py::arg("config"),
        py::arg("flags"));
}
