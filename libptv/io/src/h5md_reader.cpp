// Reads H5MD trajectory files written by H5mdWriter (or by h5py in the same
// layout) and plain results files.
#include <algorithm>
#include <cmath>

#include "h5_isolated.hpp"
#include "h5_util.hpp"
#include "ptv/core/error.hpp"
#include "ptv/io/h5md.hpp"

namespace ptv::io {

namespace {

constexpr hsize_t kRowsPerRead = 256;       // frames read at a time: memory stays bounded...
constexpr hsize_t kCellsPerRead = 1 << 20;  // ...however many slots a frame has
// Bounds on what a file may claim (real runs are far below: 1e5 frames, 2e3 slots).
constexpr hsize_t kMaxFrames = hsize_t{1} << 28, kMaxSlots = hsize_t{1} << 20;

struct ElementReader {
  h5::Handle value;
  std::string what;
  std::vector<hsize_t> dims;
};

std::optional<ElementReader> open_element(hid_t grains, const std::string& name, const std::string& file, bool required,
                                          std::size_t expected_rank) {
  const std::string what = "dataset 'particles/grains/" + name + "/value'";
  if (!h5::exists(grains, name + "/value")) {
    if (required) throw InputError(describe(file, "missing " + what));
    return std::nullopt;
  }
  ElementReader e;
  e.what = what;
  e.value = h5::Handle(h5::check(H5Dopen2(grains, (name + "/value").c_str(), H5P_DEFAULT), file, "cannot open " + what));
  e.dims = h5::shape_of(e.value.get(), file, what);
  if (e.dims.size() != expected_rank || (expected_rank == 3 && e.dims[2] != 2))
    throw InputError(describe(file, what + " has rank " + std::to_string(e.dims.size()) + ", expected " +
                                        (expected_rank == 3 ? "[frames, slots, 2]" : "[frames, slots]")));
  return e;
}

/// step or time of an element: explicit [n] or H5MD fixed-step scalar (+ offset attribute).
std::vector<double> read_step_or_time(hid_t grains, const std::string& name, hsize_t frames, const std::string& file) {
  const std::string what = "dataset 'particles/grains/position/" + name + "'";
  if (!h5::exists(grains, "position/" + name)) throw InputError(describe(file, "missing " + what));
  h5::Handle d(h5::check(H5Dopen2(grains, ("position/" + name).c_str(), H5P_DEFAULT), file, "cannot open " + what));
  const auto dims = h5::shape_of(d.get(), file, what);
  if (dims.empty()) {
    const double delta = h5::read_doubles(d.get(), 0, 0, file, what).at(0);
    const double offset = h5::has_attribute(d.get(), "offset") ? h5::read_double_attribute(d.get(), "offset", file) : 0.0;
    std::vector<double> v(frames);
    for (hsize_t i = 0; i < frames; ++i) v[i] = offset + static_cast<double>(i) * delta;
    return v;
  }
  if (dims.size() != 1 || dims[0] != frames)
    throw InputError(describe(file, what + " has " + std::to_string(dims.empty() ? 0 : dims[0]) +
                                        " entries but position/value has " + std::to_string(frames) + " frames"));
  return h5::read_doubles(d.get(), 0, frames, file, what);
}

std::vector<std::int64_t> read_steps(hid_t grains, hsize_t frames, const std::string& file) {
  const std::string what = "dataset 'particles/grains/position/step'";
  if (!h5::exists(grains, "position/step")) throw InputError(describe(file, "missing " + what));
  h5::Handle d(h5::check(H5Dopen2(grains, "position/step", H5P_DEFAULT), file, "cannot open " + what));
  const auto dims = h5::shape_of(d.get(), file, what);
  if (dims.empty()) {
    const auto delta = h5::read_int64s(d.get(), 0, 0, file, what).at(0);
    std::int64_t offset = 0;
    if (h5::has_attribute(d.get(), "offset")) offset = std::llround(h5::read_double_attribute(d.get(), "offset", file));
    std::vector<std::int64_t> v(frames);
    for (hsize_t i = 0; i < frames; ++i)  // wrapping arithmetic: a hostile delta must not be UB
      v[i] = static_cast<std::int64_t>(static_cast<std::uint64_t>(offset) +
                                       static_cast<std::uint64_t>(i) * static_cast<std::uint64_t>(delta));
    return v;
  }
  if (dims.size() != 1 || dims[0] != frames)
    throw InputError(describe(file, what + " does not have one entry per frame of position/value"));
  return h5::read_int64s(d.get(), 0, frames, file, what);
}

nlohmann::json read_parameters(hid_t file_id, const std::string& file) {
  if (!h5::exists(file_id, "parameters/json")) return nlohmann::json::object();
  const std::string text = h5::read_string(file_id, "parameters/json", file);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(describe(file, std::string("dataset 'parameters/json' is not valid JSON: ") + e.what()));
  }
}

h5::Handle open_file(const std::string& file) {
  h5::quiet_errors();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(describe(file, "no such file"));
  if (H5Fis_hdf5(file.c_str()) <= 0) throw InputError(describe(file, "not an HDF5 file"));
  return h5::Handle(h5::check(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), file, "cannot open HDF5 file"));
}

}  // namespace

namespace {

// particles/grains' elements: position (required) and those H5MD lets a file
// leave out, each of position's shape.
struct GrainElements {
  ElementReader position;
  std::optional<ElementReader> ids, radius, position_px, radius_px, quality, velocity;
  hsize_t frames = 0, slots = 0;
};

GrainElements open_grain_elements(hid_t grains, const std::string& file) {
  GrainElements g{*open_element(grains, "position", file, true, 3), {}, {}, {}, {}, {}, {}, 0, 0};
  const ElementReader& position = g.position;
  g.frames = position.dims[0];
  g.slots = position.dims[1];
  const hsize_t frames = g.frames, slots = g.slots;
  if (frames > kMaxFrames || slots > kMaxSlots)
    throw InputError(describe(file, position.what + " claims " + std::to_string(frames) + " frames x " +
                                        std::to_string(slots) + " slots (at most " + std::to_string(kMaxFrames) +
                                        " x " + std::to_string(kMaxSlots) + ")"));
  auto check_like_position = [&](std::optional<ElementReader>& e) {
    if (e && (e->dims[0] != frames || e->dims[1] != slots))
      throw InputError(describe(file, e->what + " does not have the shape of position/value"));
  };
  g.ids = open_element(grains, "id", file, false, 2);
  g.radius = open_element(grains, "radius", file, false, 2);
  g.position_px = open_element(grains, "position_px", file, false, 3);
  g.radius_px = open_element(grains, "radius_px", file, false, 2);
  g.quality = open_element(grains, "quality", file, false, 2);
  g.velocity = open_element(grains, "velocity_instantaneous", file, false, 3);
  for (auto* e : {&g.ids, &g.radius, &g.position_px, &g.radius_px, &g.quality, &g.velocity}) check_like_position(*e);
  return g;
}

// Every frame's grains, sorted by id, into out (points, pixels, instantaneous
// velocities), read a bounded block of frames at a time.
void read_grain_rows(GrainElements& g, const std::vector<std::int64_t>& steps, const std::vector<double>& times,
                     const std::string& file, H5Trajectories& out) {
  auto& t = out.trajectories;
  const ElementReader& position = g.position;
  auto& ids = g.ids;
  auto& radius = g.radius;
  auto& position_px = g.position_px;
  auto& radius_px = g.radius_px;
  auto& quality = g.quality;
  auto& velocity = g.velocity;
  const hsize_t frames = g.frames, slots = g.slots;
  const hsize_t rows_per_read = std::clamp<hsize_t>(kCellsPerRead / std::max<hsize_t>(slots, 1), 1, kRowsPerRead);
  struct Row {
    std::int64_t id;
    std::size_t slot;
  };
  std::vector<Row> rows;
  for (hsize_t r0 = 0; r0 < frames; r0 += rows_per_read) {
    const hsize_t nr = std::min(rows_per_read, frames - r0);
    const auto pos = h5::read_doubles(position.value.get(), r0, nr, file, position.what);
    std::vector<std::int64_t> id_block;
    if (ids) id_block = h5::read_int64s(ids->value.get(), r0, nr, file, ids->what);
    auto block = [&](std::optional<ElementReader>& e) {
      return e ? h5::read_doubles(e->value.get(), r0, nr, file, e->what) : std::vector<double>{};
    };
    const auto rad = block(radius), ppx = block(position_px), rpx = block(radius_px), q = block(quality), vel = block(velocity);
    for (hsize_t k = 0; k < nr; ++k) {
      const hsize_t frame_row = r0 + k;
      rows.clear();
      for (hsize_t s = 0; s < slots; ++s) {
        const std::size_t cell = static_cast<std::size_t>(k * slots + s);
        // Without an id element (allowed by H5MD) the slot is the id and a
        // NaN position marks an empty slot.
        const std::int64_t id = ids ? id_block[cell] : (std::isnan(pos[2 * cell]) ? -1 : static_cast<std::int64_t>(s));
        if (id < 0) continue;
        rows.push_back({id, cell});
      }
      std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
      for (const auto& r : rows) {
        TrajectoryPoint p;
        p.frame = steps[frame_row];
        p.time_s = times[frame_row];
        p.id = r.id;
        p.x_mm = pos[2 * r.slot];
        p.y_mm = pos[2 * r.slot + 1];
        p.r_mm = radius ? rad[r.slot] : 0.0;
        if (!std::isfinite(p.x_mm) || !std::isfinite(p.y_mm))
          throw InputError(describe(file, position.what + ": frame row " + std::to_string(frame_row) + ", id " +
                                              std::to_string(r.id) + " has no finite position"));
        t.points.push_back(p);
        if (position_px) {
          PixelTrackPoint px;
          px.frame = p.frame;
          px.particle = p.id;
          px.x = ppx[2 * r.slot];
          px.y = ppx[2 * r.slot + 1];
          px.r = radius_px ? rpx[r.slot] : 0.0;
          px.quality = quality ? q[r.slot] : 0.0;
          out.pixels.push_back(px);
        }
        if (velocity) {
          t.vx_instantaneous_mm_s.push_back(vel[2 * r.slot]);
          t.vy_instantaneous_mm_s.push_back(vel[2 * r.slot + 1]);
        }
      }
    }
  }
}

}  // namespace

H5Trajectories detail::read_trajectories_h5_in_process(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto f = open_file(file);
  if (!h5::exists(f.get(), "particles/grains")) throw InputError(describe(file, "missing group 'particles/grains'"));
  h5::Handle grains(h5::check(H5Gopen2(f.get(), "particles/grains", H5P_DEFAULT), file, "cannot open 'particles/grains'"));
  GrainElements g = open_grain_elements(grains.get(), file);
  const hsize_t frames = g.frames;
  const auto steps = read_steps(grains.get(), frames, file);
  const auto times = read_step_or_time(grains.get(), "time", frames, file);

  H5Trajectories out;
  out.parameters = read_parameters(f.get(), file);
  auto& t = out.trajectories;
  if (out.parameters.is_object() && out.parameters.contains("run"))
    t.info = run_info_from_json(out.parameters["run"], file + ": parameters/json \"run\"");
  if (h5::has_attribute(grains.get(), "frame_interval_s")) {
    t.frame_interval_s = h5::read_double_attribute(grains.get(), "frame_interval_s", file);
  } else if (frames >= 2 && steps.back() != steps.front()) {
    t.frame_interval_s = (times.back() - times.front()) /
                         (static_cast<double>(steps.back()) - static_cast<double>(steps.front()));
  }
  read_grain_rows(g, steps, times, file, out);
  // Same checks as any Trajectories (sorted, unique (frame, id), one time per
  // frame); the interval is checked only when the file could give one.
  if (!t.points.empty() && t.frame_interval_s > 0) validate(t, file);
  return out;
}

std::vector<H5Dataset> detail::read_results_h5_in_process(const std::filesystem::path& path, nlohmann::json* parameters) {
  const std::string file = path.string();
  auto f = open_file(file);
  if (parameters) *parameters = read_parameters(f.get(), file);
  struct Visit {
    std::vector<std::string> names;
  } visit;
  auto callback = [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type == H5O_TYPE_DATASET) static_cast<Visit*>(data)->names.emplace_back(name);
    return 0;
  };
  h5::check_status(H5Ovisit(f.get(), H5_INDEX_NAME, H5_ITER_INC, callback, &visit), file, "cannot list datasets");
  std::vector<H5Dataset> out;
  for (const auto& name : visit.names) {
    if (name == "parameters" || name.rfind("parameters/", 0) == 0) continue;
    const std::string what = "dataset '" + name + "'";
    h5::Handle d(h5::check(H5Dopen2(f.get(), name.c_str(), H5P_DEFAULT), file, "cannot open " + what));
    h5::Handle type(H5Dget_type(d.get()));
    const auto cls = H5Tget_class(type.get());
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) continue;
    H5Dataset ds;
    ds.path = name;
    const auto dims = h5::shape_of(d.get(), file, what);
    ds.shape.assign(dims.begin(), dims.end());
    ds.values = h5::read_doubles(d.get(), 0, dims.empty() ? 0 : dims[0], file, what);
    if (h5::has_attribute(d.get(), "unit")) ds.unit = h5::read_string_attribute(d.get(), "unit", file);
    out.push_back(std::move(ds));
  }
  return out;
}

}  // namespace ptv::io
