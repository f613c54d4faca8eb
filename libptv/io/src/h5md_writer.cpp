// Streaming H5MD 1.1 writer with slot reuse (see h5md.hpp and docs/io.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <type_traits>
#include <unordered_map>

#include "h5_util.hpp"
#include "ptv/core/error.hpp"
#include "ptv/io/h5md.hpp"

namespace ptv::io {

namespace {

constexpr hsize_t kChunkFrames = 32;   // rows per chunk: one chunk holds 32 frames
constexpr hsize_t kChunkSlots = 128;   // slots per chunk
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One time-dependent element value dataset [frames, slots(, 2)], extensible
/// in frames and slots, chunked, with a fill value for absent slots.
struct Element {
  h5::Handle group, value;
  int components = 1;  // 1 or 2 (x, y)
  bool integer = false;
  std::vector<double> rows;            // buffered rows (float elements)
  std::vector<std::int64_t> id_rows;   // buffered rows (id)
};

}  // namespace

struct H5mdWriter::Impl {
  std::string final_path, temp_path;
  H5mdOptions options;
  h5::Handle file;
  h5::Handle step, time;  // shared by all elements (hard links)
  std::map<std::string, Element> elements;  // name under /particles/grains
  hsize_t frames = 0, slots = 0;  // frames in the file; slots in use so far
  // Rows are buffered and written a chunk (32 frames) at a time, or earlier
  // when the slot count grows: one HDF5 write per chunk instead of per frame.
  hsize_t buffered = 0, buffered_slots = 0;
  std::vector<std::int64_t> step_rows;
  std::vector<double> time_rows;
  std::int64_t last_frame = std::numeric_limits<std::int64_t>::min();
  std::unordered_map<std::int64_t, hsize_t> slot_of;  // id in view -> slot
  std::set<hsize_t> free_slots;
  bool parameters_written = false, closed = false;

  const std::string& where() const { return final_path; }

  h5::Handle chunked(hid_t loc, const char* name, int rank, const hsize_t* chunk, hid_t type, const void* fill) {
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank), 0), max(static_cast<std::size_t>(rank), H5S_UNLIMITED);
    for (int k = 2; k < rank; ++k) dims[static_cast<std::size_t>(k)] = max[static_cast<std::size_t>(k)] = 2;
    h5::Handle space(H5Screate_simple(rank, dims.data(), max.data()));
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), rank, chunk);
    if (fill) H5Pset_fill_value(dcpl.get(), type, fill);
    H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_ALLOC);
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
      H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), 4);
    }
    return h5::Handle(h5::check(H5Dcreate2(loc, name, type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), where(),
                                std::string("cannot create dataset '") + name + "'"));
  }

  void add_element(const std::string& name, int components, bool integer, const std::string& unit) {
    Element e;
    e.components = components;
    e.integer = integer;
    e.group = h5::create_groups(file.get(), "particles/grains/" + name, where());
    const hsize_t chunk[3] = {kChunkFrames, kChunkSlots, 2};
    const std::int64_t fill_id = -1;
    e.value = integer ? chunked(e.group.get(), "value", 2, chunk, H5T_NATIVE_INT64, &fill_id)
                      : chunked(e.group.get(), "value", components == 2 ? 3 : 2, chunk, H5T_NATIVE_DOUBLE, &kNaN);
    if (!unit.empty()) h5::write_unit_attribute(e.value.get(), unit, where());
    if (!step) {  // the first element owns step and time; the others link to them
      const hsize_t c1[1] = {1024};
      step = chunked(e.group.get(), "step", 1, c1, H5T_NATIVE_INT64, nullptr);
      time = chunked(e.group.get(), "time", 1, c1, H5T_NATIVE_DOUBLE, nullptr);
      h5::write_unit_attribute(time.get(), "s", where());
    } else {
      const std::string owner = "/particles/grains/position/";
      h5::check_status(H5Lcreate_hard(file.get(), (owner + "step").c_str(), e.group.get(), "step", H5P_DEFAULT, H5P_DEFAULT),
                       where(), "cannot link step into " + name);
      h5::check_status(H5Lcreate_hard(file.get(), (owner + "time").c_str(), e.group.get(), "time", H5P_DEFAULT, H5P_DEFAULT),
                       where(), "cannot link time into " + name);
    }
    elements.emplace(name, std::move(e));
  }

  void write_block(Element& e) {
    const int rank = e.components == 2 ? 3 : 2;
    hsize_t dims[3] = {frames + buffered, buffered_slots, 2};
    h5::check_status(H5Dset_extent(e.value.get(), dims), where(), "cannot extend a value dataset");
    if (buffered_slots > 0) {
      h5::Handle space(H5Dget_space(e.value.get()));
      hsize_t start[3] = {frames, 0, 0}, count[3] = {buffered, buffered_slots, 2};
      H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
      h5::Handle mem(H5Screate_simple(rank, count, nullptr));
      const void* data = e.integer ? static_cast<const void*>(e.id_rows.data()) : static_cast<const void*>(e.rows.data());
      h5::check_status(H5Dwrite(e.value.get(), e.integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, mem.get(), space.get(),
                                H5P_DEFAULT, data),
                       where(), "cannot write value rows");
    }
    e.rows.clear();
    e.id_rows.clear();
  }

  void write_scalars(h5::Handle& d, hid_t type, const void* v) {
    hsize_t dims[1] = {frames + buffered};
    h5::check_status(H5Dset_extent(d.get(), dims), where(), "cannot extend step/time");
    h5::Handle space(H5Dget_space(d.get()));
    hsize_t start[1] = {frames}, count[1] = {buffered};
    H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    h5::Handle mem(H5Screate_simple(1, count, nullptr));
    h5::check_status(H5Dwrite(d.get(), type, mem.get(), space.get(), H5P_DEFAULT, v), where(), "cannot write step/time");
  }

  void flush() {
    if (buffered == 0) return;
    for (auto& [name, e] : elements) write_block(e);
    write_scalars(step, H5T_NATIVE_INT64, step_rows.data());
    write_scalars(time, H5T_NATIVE_DOUBLE, time_rows.data());
    step_rows.clear();
    time_rows.clear();
    frames += buffered;
    buffered = 0;
  }

  // append_frame's checks of the frame as a whole: the writer open, frames
  // increasing, a finite time, the optional rows given and parallel to the points.
  void check_frame(const std::string& where, std::int64_t frame, double time_s, std::size_t n,
                   const std::vector<PixelTrackPoint>* px, const std::vector<double>* vx,
                   const std::vector<double>* vy) const {
    if (closed) throw Error(describe(final_path, "append_frame after close()"));
    if (frame <= last_frame)
      throw InputError(describe(where, "frames must increase (previous frame " + std::to_string(last_frame) + ")"));
    if (!std::isfinite(time_s)) throw InputError(describe(where, "time_s is not finite"));
    if (px && px->size() != n) throw InputError(describe(where, "pixel rows are not parallel to the points"));
    if (options.with_instantaneous_velocity && (!vx || !vy || vx->size() != n || vy->size() != n))
      throw InputError(describe(where, "instantaneous velocities missing or not parallel to the points"));
    if (options.with_pixels && !px) throw InputError(describe(where, "the writer was opened with pixels but none were given"));
  }

  // Each point's row by id, once each point is checked to belong to the frame
  // (and its pixel row to the point).
  static std::unordered_map<std::int64_t, std::size_t> rows_by_id(const std::string& where, std::int64_t frame,
                                                                 double time_s, const std::vector<TrajectoryPoint>& points,
                                                                 const std::vector<PixelTrackPoint>* px) {
    std::unordered_map<std::int64_t, std::size_t> row_of;
    row_of.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      if (p.frame != frame || p.time_s != time_s)
        throw InputError(describe(where, "point " + std::to_string(i) + " has frame " + std::to_string(p.frame) +
                                             " / time_s differing from the frame's"));
      if (p.id < 0) throw InputError(describe(where, "negative id " + std::to_string(p.id)));
      if (px && ((*px)[i].frame != frame || (*px)[i].particle != p.id))
        throw InputError(describe(where, "pixel row " + std::to_string(i) + " does not match point (id " + std::to_string(p.id) + ")"));
      if (!row_of.emplace(p.id, i).second) throw InputError(describe(where, "duplicate id " + std::to_string(p.id)));
    }
    return row_of;
  }

  // Slots: ids still in view keep theirs; ids gone free theirs; new ids take
  // the lowest free slot, or a new one.
  void assign_slots(const std::unordered_map<std::int64_t, std::size_t>& row_of, const std::vector<TrajectoryPoint>& points) {
    for (auto it = slot_of.begin(); it != slot_of.end();) {
      if (!row_of.count(it->first)) {
        free_slots.insert(it->second);
        it = slot_of.erase(it);
      } else {
        ++it;
      }
    }
    // New ids in increasing id order, so the slot layout does not depend on row order.
    std::vector<std::int64_t> arrivals;
    for (const auto& p : points)
      if (!slot_of.count(p.id)) arrivals.push_back(p.id);
    std::sort(arrivals.begin(), arrivals.end());
    for (auto id : arrivals) {
      if (!free_slots.empty()) {
        slot_of[id] = *free_slots.begin();
        free_slots.erase(free_slots.begin());
      } else {
        slot_of[id] = slots++;
      }
    }
  }

  // The frame's rows, one entry per slot (NaN, id -1 where no point has it),
  // added to the buffer; written out a chunk at a time.
  void buffer_frame(std::int64_t frame, double time_s, const std::vector<TrajectoryPoint>& points,
                    const std::vector<PixelTrackPoint>* px, const std::vector<double>* vx,
                    const std::vector<double>* vy) {
    const bool with_v = options.with_instantaneous_velocity;
    const std::size_t S = slots;
    std::vector<double> pos(2 * S, kNaN), rad(S, kNaN);
    std::vector<std::int64_t> ids(S, -1);
    std::vector<double> pos_px, rad_px, quality, vel;
    if (options.with_pixels) pos_px.assign(2 * S, kNaN), rad_px.assign(S, kNaN), quality.assign(S, kNaN);
    if (with_v) vel.assign(2 * S, kNaN);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      const auto s = slot_of.at(p.id);
      ids[s] = p.id;
      pos[2 * s] = p.x_mm;
      pos[2 * s + 1] = p.y_mm;
      rad[s] = p.r_mm;
      if (options.with_pixels) {
        pos_px[2 * s] = (*px)[i].x;
        pos_px[2 * s + 1] = (*px)[i].y;
        rad_px[s] = (*px)[i].r;
        quality[s] = (*px)[i].quality;
      }
      if (with_v) {
        vel[2 * s] = (*vx)[i];
        vel[2 * s + 1] = (*vy)[i];
      }
    }
    // Buffered rows of one block share a width: write them out before it grows.
    if (buffered > 0 && S != buffered_slots) flush();
    buffered_slots = S;
    auto add = [&](const char* name, const std::vector<double>& row) {
      auto& rows = elements.at(name).rows;
      rows.insert(rows.end(), row.begin(), row.end());
    };
    add("position", pos);
    add("radius", rad);
    auto& id_rows = elements.at("id").id_rows;
    id_rows.insert(id_rows.end(), ids.begin(), ids.end());
    if (options.with_pixels) {
      add("position_px", pos_px);
      add("radius_px", rad_px);
      add("quality", quality);
    }
    if (with_v) add("velocity_instantaneous", vel);
    step_rows.push_back(frame);
    time_rows.push_back(time_s);
    ++buffered;
    last_frame = frame;
    if (buffered == kChunkFrames) flush();
  }

  void abandon() noexcept {
    elements.clear();
    step.reset();
    time.reset();
    file.reset();
    std::error_code ec;
    std::filesystem::remove(temp_path, ec);
  }
};

H5mdWriter::H5mdWriter(const std::filesystem::path& path, const H5mdOptions& options) : impl_(std::make_unique<Impl>()) {
  h5::quiet_errors();
  auto& m = *impl_;
  m.final_path = path.string();
  m.options = options;
  require_positive(options.frame_interval_s, m.final_path + ": H5MD frame_interval_s");
  m.temp_path = h5::temporary_name(m.final_path);
  m.file = h5::Handle(h5::check(H5Fcreate(m.temp_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), m.final_path,
                                "cannot create file"));
  try {
    h5::write_h5md_metadata(m.file.get(), options.author, options.creator, options.creator_version, m.final_path);

    auto grains = h5::create_groups(m.file.get(), "particles/grains", m.final_path);
    h5::write_double_attribute(grains.get(), "frame_interval_s", options.frame_interval_s, m.final_path);
    auto box = h5::create_groups(grains.get(), "box", m.final_path);
    h5::write_int_attribute(box.get(), "dimension", 2, m.final_path);
    h5::write_fixed_string_array_attribute(box.get(), "boundary", {"none", "none"}, m.final_path);
    auto edges = h5::write_doubles(box.get(), "edges", {options.box_mm[0], options.box_mm[1]}, {2}, m.final_path);
    h5::write_unit_attribute(edges.get(), "mm", m.final_path);

    m.add_element("position", 2, false, "mm");
    m.add_element("radius", 1, false, "mm");
    m.add_element("id", 1, true, "");
    if (options.with_pixels) {
      // Pixels are not a unit of the H5MD units module ("SI"): no `unit`
      // attribute, the description says px.
      m.add_element("position_px", 2, false, "");
      m.add_element("radius_px", 1, false, "");
      m.add_element("quality", 1, false, "");
      h5::write_string_attribute(m.elements.at("position_px").value.get(), "description",
                                 "image position (x = column, y = row), px; pixel (row i, column j) has its centre "
                                 "at x = j, y = i",
                                 m.final_path);
      h5::write_string_attribute(m.elements.at("radius_px").value.get(), "description", "radius, px", m.final_path);
      h5::write_string_attribute(m.elements.at("quality").value.get(), "description",
                                 "detection quality score in [0, 1]", m.final_path);
    }
    if (options.with_instantaneous_velocity) {
      m.add_element("velocity_instantaneous", 2, false, "mm s-1");
      h5::write_string_attribute(m.elements.at("velocity_instantaneous").value.get(), "description",
                                 "instantaneous simulation velocity; not comparable with camera (displacement) velocities",
                                 m.final_path);
    }
  } catch (...) {
    m.abandon();
    throw;
  }
}

H5mdWriter::~H5mdWriter() {
  if (impl_ && !impl_->closed) impl_->abandon();
}

void H5mdWriter::set_parameters(const nlohmann::json& parameters) {
  auto& m = *impl_;
  if (m.closed) throw Error(describe(m.final_path, "set_parameters after close()"));
  if (m.parameters_written) throw Error(describe(m.final_path, "set_parameters called twice"));
  h5::write_parameters(m.file.get(), parameters, m.final_path);
  m.parameters_written = true;
}

void H5mdWriter::append_frame(std::int64_t frame, double time_s, const std::vector<TrajectoryPoint>& points,
                              const std::vector<PixelTrackPoint>* px, const std::vector<double>* vx,
                              const std::vector<double>* vy) {
  auto& m = *impl_;
  const std::string where = m.final_path + ": frame " + std::to_string(frame);
  m.check_frame(where, frame, time_s, points.size(), px, vx, vy);
  m.assign_slots(m.rows_by_id(where, frame, time_s, points, px), points);
  m.buffer_frame(frame, time_s, points, px, vx, vy);
}

namespace {

// Observables are H5MD elements: NAME may hold subgroups ("region/count"),
// and the names step, time and value are those of a time-dependent element's
// parts, never an observable's.
void check_observable_name(const std::string& name, const std::string& file) {
  if (name.empty() || name.front() == '/' || name.back() == '/')
    throw ConfigError(describe(file, "observable name '" + name + "' must be a relative path like 'exit/count'"));
  std::size_t start = 0;
  while (true) {
    const auto slash = name.find('/', start);
    const std::string part = name.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part == "step" || part == "time" || part == "value")
      throw ConfigError(describe(file, "observable name '" + name + "': '" + part +
                                           "' is not a name for an observable (step, time and value are the parts of "
                                           "a time-dependent H5MD element: use write_observable_series)"));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
}

template <class T>
void write_series(hid_t file_id, const std::string& name, const std::vector<double>& time_s,
                  const std::vector<T>& values, const std::string& unit, std::vector<std::int64_t> step,
                  const std::string& where) {
  check_observable_name(name, where);
  const std::string w = where + ": observable '" + name + "'";
  if (values.size() != time_s.size())
    throw Error(describe(w, std::to_string(values.size()) + " values for " + std::to_string(time_s.size()) + " times"));
  if (step.empty()) {
    step.resize(time_s.size());
    for (std::size_t k = 0; k < step.size(); ++k) step[k] = static_cast<std::int64_t>(k);
  }
  if (step.size() != time_s.size())
    throw Error(describe(w, std::to_string(step.size()) + " steps for " + std::to_string(time_s.size()) + " times"));
  for (std::size_t k = 0; k < time_s.size(); ++k) {
    if (!std::isfinite(time_s[k])) throw InputError(describe(w, "time " + std::to_string(k) + " is not finite"));
    if (k > 0 && (time_s[k] < time_s[k - 1] || step[k] <= step[k - 1]))
      throw InputError(describe(w, "time and step must increase (sample " + std::to_string(k) + ")"));
  }
  auto g = h5::create_groups(file_id, "observables/" + name, where);
  h5::write_int64s(g.get(), "step", step, {step.size()}, where);
  auto t = h5::write_doubles(g.get(), "time", time_s, {time_s.size()}, where);
  h5::write_unit_attribute(t.get(), "s", where);
  h5::Handle v;
  if constexpr (std::is_same_v<T, double>) v = h5::write_doubles(g.get(), "value", values, {values.size()}, where);
  else v = h5::write_int64s(g.get(), "value", values, {values.size()}, where);
  if (!unit.empty()) h5::write_unit_attribute(v.get(), unit, where);
}

}  // namespace

void H5mdWriter::write_observable(const std::string& name, const std::vector<double>& values,
                                  const std::vector<std::size_t>& shape, const std::string& unit) {
  auto& m = *impl_;
  if (m.closed) throw Error(describe(m.final_path, "write_observable after close()"));
  check_observable_name(name, m.final_path);
  auto d = h5::write_doubles(m.file.get(), "observables/" + name, values, shape, m.final_path);
  if (!unit.empty()) h5::write_unit_attribute(d.get(), unit, m.final_path);
}

void H5mdWriter::write_observable_series(const std::string& name, const std::vector<double>& time_s,
                                         const std::vector<double>& values, const std::string& unit,
                                         const std::vector<std::int64_t>& step) {
  auto& m = *impl_;
  if (m.closed) throw Error(describe(m.final_path, "write_observable_series after close()"));
  write_series(m.file.get(), name, time_s, values, unit, step, m.final_path);
}

void H5mdWriter::write_observable_series(const std::string& name, const std::vector<double>& time_s,
                                         const std::vector<std::int64_t>& values, const std::string& unit,
                                         const std::vector<std::int64_t>& step) {
  auto& m = *impl_;
  if (m.closed) throw Error(describe(m.final_path, "write_observable_series after close()"));
  write_series(m.file.get(), name, time_s, values, unit, step, m.final_path);
}

void H5mdWriter::close() {
  auto& m = *impl_;
  if (m.closed) return;
  try {
    if (!m.parameters_written) set_parameters(nlohmann::json::object());
    m.flush();
    m.elements.clear();
    m.step.reset();
    m.time.reset();
    h5::check_status(H5Fflush(m.file.get(), H5F_SCOPE_GLOBAL), m.final_path, "cannot flush");
    // Close explicitly so a failure is seen (Handle::reset ignores it).
    // Released only once closed: a close that fails (a full disk) leaves the
    // id to abandon(), so no file stays open in the library after the error.
    h5::check_status(H5Fclose(m.file.get()), m.final_path, "cannot close");
    (void)m.file.release();
  } catch (...) {
    m.abandon();
    m.closed = true;
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(m.temp_path, m.final_path, ec);
  m.closed = true;
  if (ec) {
    std::filesystem::remove(m.temp_path, ec);
    throw InputError(describe(m.final_path, "cannot move the finished file into place: " + ec.message()));
  }
}

void write_trajectories_h5(const std::filesystem::path& path, const Trajectories& t, const PixelTracks* pixels,
                           const nlohmann::json& parameters, const H5mdOptions& options) {
  validate(t, path.string());
  if (pixels && pixels->size() != t.points.size())
    throw InputError(describe(path.string(), "pixel table has " + std::to_string(pixels->size()) +
                                                 " rows but the trajectories have " + std::to_string(t.points.size())));
  H5mdOptions o = options;
  o.frame_interval_s = t.frame_interval_s;  // the table's own interval is the truth
  o.with_pixels = pixels != nullptr;
  o.with_instantaneous_velocity = options.with_instantaneous_velocity && !t.vx_instantaneous_mm_s.empty();
  H5mdWriter w(path, o);
  w.set_parameters(parameters);
  std::vector<TrajectoryPoint> frame_points;
  std::vector<PixelTrackPoint> frame_px;
  std::vector<double> vx, vy;
  for (std::size_t i = 0; i < t.points.size();) {
    std::size_t j = i;
    while (j < t.points.size() && t.points[j].frame == t.points[i].frame) ++j;
    frame_points.assign(t.points.begin() + static_cast<std::ptrdiff_t>(i), t.points.begin() + static_cast<std::ptrdiff_t>(j));
    if (pixels) frame_px.assign(pixels->begin() + static_cast<std::ptrdiff_t>(i), pixels->begin() + static_cast<std::ptrdiff_t>(j));
    if (o.with_instantaneous_velocity) {
      vx.assign(t.vx_instantaneous_mm_s.begin() + static_cast<std::ptrdiff_t>(i), t.vx_instantaneous_mm_s.begin() + static_cast<std::ptrdiff_t>(j));
      vy.assign(t.vy_instantaneous_mm_s.begin() + static_cast<std::ptrdiff_t>(i), t.vy_instantaneous_mm_s.begin() + static_cast<std::ptrdiff_t>(j));
    }
    w.append_frame(t.points[i].frame, t.points[i].time_s, frame_points, pixels ? &frame_px : nullptr,
                   o.with_instantaneous_velocity ? &vx : nullptr, o.with_instantaneous_velocity ? &vy : nullptr);
    i = j;
  }
  w.close();
}

void write_results_h5(const std::filesystem::path& path, const nlohmann::json& parameters,
                      const std::vector<H5Dataset>& datasets, const H5mdOptions& options) {
  h5::quiet_errors();
  const std::string where = path.string();
  const std::string temp = h5::temporary_name(where);
  try {
    {
      h5::Handle file(h5::check(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), where,
                                "cannot create file"));
      h5::write_h5md_metadata(file.get(), options.author, options.creator, options.creator_version, where);
      h5::write_parameters(file.get(), parameters, where);
      for (const auto& d : datasets) {
        // Time-independent H5MD elements under /observables.
        if (d.path.rfind("observables/", 0) != 0)
          throw ConfigError(describe(where, "dataset path '" + d.path + "' must start with 'observables/'"));
        check_observable_name(d.path.substr(std::string("observables/").size()), where);
        auto ds = h5::write_doubles(file.get(), d.path, d.values, d.shape, where);
        if (!d.unit.empty()) h5::write_unit_attribute(ds.get(), d.unit, where);
      }
      h5::check_status(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), where, "cannot flush");
    }
    std::filesystem::rename(temp, path);
  } catch (const std::filesystem::filesystem_error& e) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw InputError(describe(where, std::string("cannot move the finished file into place: ") + e.what()));
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
}

}  // namespace ptv::io
