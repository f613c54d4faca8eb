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
#include <cmath>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <random>
#include <tuple>

#include "convert.hpp"
#include "interop.hpp"
#include "motion.hpp"
#include "ptv/calib/calibration.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/progress.hpp"
#include "ptv/core/thread_pool.hpp"
#include "ptv/core/units.hpp"
#include "ptv/dem/recorder.hpp"
#include "ptv/dem/run.hpp"
#include "ptv/dem_summary/summary.hpp"
#include "ptv/dem/scene.hpp"
#include "ptv/flow/flowrate.hpp"
#include "ptv/flow/mass_series.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/analysis/named_arrays.hpp"
#include "ptv/pipeline/stats.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/tracking/filter.hpp"
#include "ptv/tracking/link.hpp"

namespace py = pybind11;
using namespace ptvpy;

namespace {

// Debian's HDF5 is the serial, non-thread-safe build (docs/io.md): calls that
// may read or write HDF5 take this lock, after releasing the GIL.
std::mutex hdf5_mutex;

py::object error_type, input_error_type, config_error_type, numerical_error_type;

// The command's message, with its flags spelt as this module's keywords; a
// missing file is a MissingFileError whatever the library called it.
void raise(const py::object& type, const std::exception& e) {
  const std::string text = keyword_message(e.what());
  const bool missing = text.find("no such file") != std::string::npos;
  PyErr_SetString((missing ? missing_file_error_type : type).ptr(), text.c_str());
}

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
  missing_file_error_type =
      new_exception(m, "MissingFileError", "An input file or folder that does not exist (also a FileNotFoundError).",
                    py::make_tuple(input_error_type, py::handle(PyExc_FileNotFoundError)));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ptv::InputError& e) {
      raise(input_error_type, e);
    } catch (const ptv::ConfigError& e) {
      raise(config_error_type, e);
    } catch (const ptv::NumericalError& e) {
      raise(numerical_error_type, e);
    } catch (const ptv::Error& e) {
      raise(error_type, e);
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

// `input` is a path, or with `images` (2-D uint8/uint16 arrays, one frame
// number each in `frame_numbers`) the name of those frames in messages.
py::dict track(py::handle input, py::handle config, py::dict overlay, py::dict flags, py::handle images,
               py::handle frame_numbers) {
  ptv::pipeline::TrackOptions o;
  if (images.is_none()) {
    o.input = path_of(input);  // a missing one: the library's "no such file or folder" (MissingFileError)
  } else {
    o.input = py::str(input).cast<std::string>();
    auto frames = std::make_shared<std::vector<cv::Mat>>();
    for (auto image : images) frames->push_back(image_of(image));
    auto numbers = frame_numbers.cast<std::vector<std::int64_t>>();
    const std::string name = o.input.string();
    o.open_source = [frames, numbers, name](const ptv::io::FrameSourceOptions& fo) {
      return std::make_unique<ArraySource>(*frames, numbers, name, fo);
    };
  }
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
  PythonProgress progress(o.quiet);
  {
    py::gil_scoped_release release;
    ptv::ScopedProgressObserver observe(progress.observer());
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
  out["description"] = keyword_message(ptv::pipeline::describe_tracking(r));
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
  // Where region A lies in the frame (px), for the message of an empty region.
  const auto [w, h] = r.frame_size_px;
  out["frame_size_px"] = w > 0 ? py::object(py::make_tuple(w, h)) : py::object(py::none());
  if (r.calibration.exit_px || w > 0) {
    const auto e = ptv::calib::resolve_exit_px(r.calibration, w, h);
    const auto& a = r.stats.region_mm;
    const double k = 1.0 / r.calibration.mm_per_px;
    out["region_px"] = py::make_tuple(e[0] + a.x0 * k, e[0] + a.x1 * k, e[1] + a.y0 * k, e[1] + a.y1 * k);
  } else {
    out["region_px"] = py::none();
  }
  out["description"] = keyword_message(ptv::pipeline::describe_stats(r));
  return out;
}

// The mm columns of a table against its pixel columns through the calibration:
// InputError at the first row where they disagree (beyond rounding).
void require_agreement(const std::vector<ptv::TrajectoryPoint>& mm, const std::vector<ptv::TrajectoryPoint>& from_px,
                       const std::string& source) {
  if (mm.size() != from_px.size()) throw std::logic_error("ptv extension: mm and pixel rows are not parallel");
  const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-6 + 1e-9 * std::abs(b); };
  for (std::size_t k = 0; k < mm.size(); ++k) {
    const auto &a = mm[k], &b = from_px[k];
    const char* column = !close(a.x_mm, b.x_mm) ? "x_mm" : !close(a.y_mm, b.y_mm) ? "y_mm"
                         : !close(a.time_s, b.time_s) ? "time_s" : nullptr;
    if (!column) continue;
    const double mine = column[0] == 'x' ? a.x_mm : column[0] == 'y' ? a.y_mm : a.time_s;
    const double theirs = column[0] == 'x' ? b.x_mm : column[0] == 'y' ? b.y_mm : b.time_s;
    throw ptv::InputError(ptv::describe(
        source, std::string(column) + " contradicts the pixel columns through the calibration at frame " +
                    std::to_string(a.frame) + ", particle " + std::to_string(a.id) + ": " + column + " = " +
                    ptv::format_sig(mine, 10) + ", the pixels give " + ptv::format_sig(theirs, 10) +
                    "; drop the pixel or the mm columns, or give the calibration they were made with"));
  }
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
  PythonProgress progress(true);  // interrupts only: stats prints no progress lines
  {
    py::gil_scoped_release release;
    ptv::ScopedProgressObserver observe(progress.observer());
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
  const bool check_mm = pixels && f.flag("check_mm");  // pixel columns used, mm columns beside them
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
  if (!pixels || check_mm) t.points = trajectory_points(c);
  if (frame_interval_s) t.frame_interval_s = ptv::require_positive(*frame_interval_s, "frame_interval_s");
  ptv::pipeline::StatsResult r;
  PythonProgress progress(true);
  {
    py::gil_scoped_release release;
    ptv::ScopedProgressObserver observe(progress.observer());
    const nlohmann::json* s = stored.is_null() ? nullptr : &stored;
    ptv::pipeline::StatsInput in;
    if (pixels) {
      in = ptv::pipeline::calibrate_pixel_tracks(px, s, info, o, source);
      if (check_mm) require_agreement(t.points, in.trajectories.points, source);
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
    require_exists(*path);  // the library says only "cannot open file"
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
  PythonProgress python_progress(quiet);
  {
    py::gil_scoped_release release;
    ptv::ScopedProgressObserver observe(python_progress.observer());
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

// ---------------------------------------------------------------- link

// Links detections of a table (frame, x, y px) with the library's linker; the
// track id of each row, in row order. Frame numbers missing from the table
// count as frames with no detection (memory counts frame numbers, as trackpy's).
py::array_t<std::int64_t> link_table(py::dict columns, const std::string& source, py::dict flags) {
  Flags f(flags);
  ptv::tracking::LinkParams p;
  p.search_radius_px = f.number("search_range_px").value_or(p.search_radius_px);
  p.memory = static_cast<int>(f.integer("memory").value_or(0));
  p.predict = f.flag("predict", true);
  f.done();
  p.validate("ptv.link");
  const Columns c(columns, source);
  const auto frame = c.integers("frame", 0);
  const auto x = c.numbers("x"), y = c.numbers("y");
  const auto r = c.numbers("r", 0.0), quality = c.numbers("quality", 0.0);
  std::vector<std::size_t> order(frame.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return frame[a] < frame[b]; });
  std::vector<std::int64_t> ids(frame.size(), -1);
  {
    py::gil_scoped_release release;
    ptv::tracking::Linker linker(p, ptv::tracking::TrackRows::streamed);
    std::optional<std::int64_t> previous;
    for (std::size_t k = 0; k < order.size();) {
      ptv::FrameDetections fd;
      fd.frame = frame[order[k]];
      // Empty frames in a gap: after memory + 1 of them every track has ended.
      for (std::int64_t g = previous ? *previous + 1 : fd.frame, n = 0; g < fd.frame && n <= p.memory; ++g, ++n)
        linker.add_frame(ptv::FrameDetections{g, {}});
      const std::size_t begin = k;
      for (; k < order.size() && frame[order[k]] == fd.frame; ++k)
        fd.detections.push_back({x[order[k]], y[order[k]], r[order[k]], quality[order[k]]});
      const auto rows = linker.add_frame(fd);
      if (rows.size() != fd.detections.size()) throw std::logic_error("ptv.link: one linker row per detection");
      for (std::size_t j = 0; j < rows.size(); ++j) ids[order[begin + j]] = rows[j].particle;
      previous = fd.frame;
    }
  }
  return array_of(ids);
}

// Which rows of a table (frame, particle) belong to tracks of at least
// `threshold` points (tracking::filter_min_length), in row order.
py::array_t<bool> filter_stubs(py::dict columns, const std::string& source, std::int64_t threshold) {
  if (threshold < 1) throw ptv::ConfigError(ptv::describe("threshold", "must be >= 1 (" + std::to_string(threshold) + ")"));
  const Columns c(columns, source);
  const auto frame = c.integers("frame", 0), particle = c.integers("particle", 0);
  ptv::PixelTracks rows(frame.size());
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = {frame[k], particle[k], static_cast<double>(k), 0, 0, 0};
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return std::tie(a.frame, a.particle) < std::tie(b.frame, b.particle);
  });
  py::array_t<bool> keep(static_cast<py::ssize_t>(rows.size()));
  std::fill(keep.mutable_data(), keep.mutable_data() + keep.size(), false);
  for (const auto& r : ptv::tracking::filter_min_length(rows, threshold)) keep.mutable_data()[static_cast<std::size_t>(r.x)] = true;
  return keep;
}

// ---------------------------------------------------------------- read_frames

// The frames of footage as one (n, height, width) array and their frame numbers.
py::dict read_frames(py::handle input, py::dict flags) {
  const std::string path = path_of(input);
  Flags f(flags);
  ptv::io::FrameSourceOptions o;
  o.channel = f.text("channel").value_or("grey");
  o.selection = ptv::io::parse_frame_selection(f.text("frames").value_or(""), "frames");
  f.done();
  std::vector<cv::Mat> images;
  std::vector<std::int64_t> numbers;
  int width = 0, height = 0, depth = 8;
  {
    py::gil_scoped_release release;
    auto source = ptv::io::open_frames(path, o);
    width = source->info().width, height = source->info().height;
    ptv::io::Frame frame;
    while (source->next(frame)) {
      depth = frame.image.depth() == CV_8U ? 8 : 16;
      images.push_back(frame.image.clone());
      numbers.push_back(frame.index);
    }
  }
  if (images.empty()) throw ptv::InputError(ptv::describe(path, "no frames in the selected range"));
  py::dict out;
  out["images"] = images_array(images, width, height, depth);
  out["frames"] = array_of(numbers);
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
  if (!py::isinstance<py::dict>(scene_source)) require_exists(path_of(scene_source));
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
  PythonProgress progress(quiet);
  {
    py::gil_scoped_release release;
    ptv::ScopedProgressObserver observe(progress.observer());
    WorkDir work;
    ptv::dem::RunControl control;
    control.work_dir = work.path;
    control.progress = true;  // the observer shows it, or only checks for Ctrl-C when quiet
    control.threads = static_cast<int>(threads);
    ptv::dem::SiloRun run(scene, control);
    run.run();
    r = run.result();
    t = ptv::dem::recorded_trajectories(run);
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
  py::dict result = to_python(nlohmann::json{{"clogs", ptv::dem::clogs_json(r)},
                                             {"flow_windows", ptv::dem::flow_windows_json(r)},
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
  register_motion(m);
  m.def("detect", &detect, py::arg("image"), py::arg("config"), py::arg("detect_keys"), py::arg("flags"));
  m.def("track", &track, py::arg("input"), py::arg("config"), py::arg("overlay"), py::arg("flags"),
        py::arg("images") = py::none(), py::arg("frame_numbers") = py::none());
  m.def("link", &link_table, py::arg("columns"), py::arg("source"), py::arg("flags"));
  m.def("filter_stubs", &filter_stubs, py::arg("columns"), py::arg("source"), py::arg("threshold"));
  m.def("read_frames", &read_frames, py::arg("input"), py::arg("flags"));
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
