// H5MD round trip, and the file layout checked with the HDF5 C API as an
// independent reader (names, shapes, units, fill values, slot reuse).
#include <hdf5.h>

#include <cstring>
#include <map>
#include <random>
#include <set>

#include "ptv/core/error.hpp"
#include "ptv/io/h5md.hpp"
#include "test_util.hpp"

using namespace ptv;
using namespace ptv::io;
using ptv::io::test::message_of;
using ptv::io::test::scratch;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Who is in view in each frame: particles enter and leave, so slots free up
// and get reused. At most 4 are in view at once; 8 ids (0..7) are seen in total.
const std::vector<std::vector<std::int64_t>> kInView = {
    {0, 1, 2}, {0, 1, 2, 3}, {1, 3}, {1, 3, 4, 5}, {5, 6}, {6}, {2, 6, 7}};
constexpr std::size_t kMaxInView = 4;

struct Fixture {
  Trajectories t;
  PixelTracks px;
  nlohmann::json parameters;
};

Fixture make_fixture() {
  Fixture f;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  f.t.frame_interval_s = 1.0 / 491.3;
  for (std::size_t k = 0; k < kInView.size(); ++k) {
    const std::int64_t frame = 10 + 2 * static_cast<std::int64_t>(k);  // not starting at 0, step 2
    const double time = static_cast<double>(frame) * f.t.frame_interval_s * (1 + 1e-12 * u(rng));
    for (auto id : kInView[k]) {
      f.t.points.push_back({frame, time, id, 105 * u(rng), -150 * (u(rng) + 1), 3.175 + 1e-3 * u(rng)});
      f.px.push_back({frame, id, 416 * (u(rng) + 1), 440 * (u(rng) + 1), 12.2 * (1 + 0.01 * u(rng)), (u(rng) + 1) / 2});
      f.t.vx_instantaneous_mm_s.push_back(250 * u(rng));
      f.t.vy_instantaneous_mm_s.push_back(250 * u(rng));
    }
  }
  f.t.info.source_kind = "dem";
  f.t.info.source = "scene.toml";
  f.t.info.obstacle_shape = "circle";
  f.t.info.exit_width_mm = 30;
  f.t.info.obstacle_height_mm = 25.4;
  f.t.info.seed = 12345;
  f.t.info.extra = {{"kn", 2e5}, {"dt", 4e-4}};
  f.parameters = {{"run", to_json(f.t.info)},
                  {"calibration", {{"mm_per_px", 0.26}, {"fps", 500}, {"exit_px", {416.0, 870.5}}}},
                  {"config", {{"names", {"a", "b"}}, {"mixed", {1, "x", nullptr}}, {"flag", true}, {"a/b", 1}}}};
  return f;
}

// --- a tiny independent reader on the HDF5 C API ---------------------------
struct H5File {
  hid_t id;
  explicit H5File(const std::filesystem::path& p) : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~H5File() {
    if (id >= 0) H5Fclose(id);
  }
};

std::vector<hsize_t> dims_of(hid_t file, const char* path) {
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  if (d < 0) return {999};
  hid_t s = H5Dget_space(d);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return dims;
}

/// A variable-length string memory type with the stored character set
/// (HDF5 does not convert between ASCII and UTF-8); closes `stored`.
hid_t string_memory_type(hid_t stored) {
  EXPECT_EQ(H5Tget_class(stored), H5T_STRING);
  EXPECT_GT(H5Tis_variable_str(stored), 0);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5Tget_cset(stored));
  H5Tclose(stored);
  return t;
}

/// A scalar string attribute, variable-length or fixed-length (H5MD's own
/// metadata is fixed-length).
std::string string_attribute(hid_t file, const char* object, const char* name) {
  hid_t a = H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return "<missing>";
  hid_t stored = H5Aget_type(a);
  std::string s;
  if (H5Tis_variable_str(stored) > 0) {
    hid_t t = string_memory_type(stored);
    char* p = nullptr;
    H5Aread(a, t, &p);
    s = p ? p : "";
    H5free_memory(p);
    H5Tclose(t);
  } else {
    EXPECT_EQ(H5Tget_class(stored), H5T_STRING);
    std::string buffer(H5Tget_size(stored), '\0');
    H5Aread(a, stored, buffer.data());
    s = buffer.substr(0, buffer.find('\0'));
    H5Tclose(stored);
  }
  H5Aclose(a);
  return s;
}

std::string unit_of(hid_t file, const char* path) { return string_attribute(file, path, "unit"); }

template <class T>
std::vector<T> read_all(hid_t file, const char* path, hid_t type) {
  const auto dims = dims_of(file, path);
  std::size_t n = 1;
  for (auto d : dims) n *= d;
  std::vector<T> v(n);
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

std::string string_dataset(hid_t file, const char* path) {
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  if (d < 0) return "<missing>";
  hid_t t = string_memory_type(H5Dget_type(d));
  char* p = nullptr;
  H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
  std::string s = p ? p : "";
  H5free_memory(p);
  H5Tclose(t);
  H5Dclose(d);
  return s;
}

}  // namespace

TEST(H5md, RoundTripIsExact) {
  const auto f = make_fixture();
  const auto dir = scratch("rt");
  H5mdOptions o;
  o.with_instantaneous_velocity = true;
  o.box_mm = {210, 300};
  write_trajectories_h5(dir / "t.h5", f.t, &f.px, f.parameters, o);
  const auto back = read_trajectories_h5(dir / "t.h5");
  const auto& t = back.trajectories;
  ASSERT_EQ(t.points.size(), f.t.points.size());
  ASSERT_EQ(back.pixels.size(), f.px.size());
  ASSERT_EQ(t.vx_instantaneous_mm_s.size(), f.t.points.size());
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const auto &a = t.points[i], &b = f.t.points[i];
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_EQ(a.id, b.id);
    EXPECT_TRUE(same_bits(a.time_s, b.time_s) && same_bits(a.x_mm, b.x_mm) && same_bits(a.y_mm, b.y_mm) &&
                same_bits(a.r_mm, b.r_mm))
        << "row " << i;
    const auto &p = back.pixels[i], &q = f.px[i];
    EXPECT_EQ(p.frame, q.frame);
    EXPECT_EQ(p.particle, q.particle);
    EXPECT_TRUE(same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.r, q.r) && same_bits(p.quality, q.quality))
        << "pixel row " << i;
    EXPECT_TRUE(same_bits(t.vx_instantaneous_mm_s[i], f.t.vx_instantaneous_mm_s[i]));
    EXPECT_TRUE(same_bits(t.vy_instantaneous_mm_s[i], f.t.vy_instantaneous_mm_s[i]));
  }
  EXPECT_EQ(t.frame_interval_s, f.t.frame_interval_s);
  EXPECT_EQ(back.parameters, f.parameters);
  EXPECT_EQ(t.info.obstacle_shape, "circle");
  EXPECT_EQ(t.info.exit_width_mm, 30.0);
  EXPECT_EQ(t.info.seed, 12345u);
  EXPECT_EQ(t.info.extra, f.t.info.extra);
  EXPECT_NO_THROW(validate(t, "read back"));
}

TEST(H5md, LayoutSeenByTheHdf5CApi) {
  const auto f = make_fixture();
  const auto dir = scratch("layout");
  H5mdOptions o;
  o.with_instantaneous_velocity = true;
  o.author = "Test Author";
  write_trajectories_h5(dir / "t.h5", f.t, &f.px, f.parameters, o);
  H5File file(dir / "t.h5");
  ASSERT_GE(file.id, 0);
  const hid_t h = file.id;
  const hsize_t frames = kInView.size();

  // /h5md metadata
  {
    hid_t g = H5Gopen2(h, "h5md", H5P_DEFAULT);
    hid_t a = H5Aopen(g, "version", H5P_DEFAULT);
    int v[2] = {0, 0};
    H5Aread(a, H5T_NATIVE_INT, v);
    EXPECT_EQ(v[0], 1);
    EXPECT_EQ(v[1], 1);
    H5Aclose(a);
    H5Gclose(g);
    EXPECT_EQ(string_attribute(h, "h5md/author", "name"), "Test Author");
    EXPECT_EQ(string_attribute(h, "h5md/creator", "name"), "libptv");
  }
  // shapes: slots = most particles in view at once, not ids ever seen
  using D = std::vector<hsize_t>;
  EXPECT_EQ(dims_of(h, "particles/grains/position/value"), (D{frames, kMaxInView, 2}));
  EXPECT_EQ(dims_of(h, "particles/grains/position/step"), (D{frames}));
  EXPECT_EQ(dims_of(h, "particles/grains/position/time"), (D{frames}));
  EXPECT_EQ(dims_of(h, "particles/grains/radius/value"), (D{frames, kMaxInView}));
  EXPECT_EQ(dims_of(h, "particles/grains/id/value"), (D{frames, kMaxInView}));
  EXPECT_EQ(dims_of(h, "particles/grains/position_px/value"), (D{frames, kMaxInView, 2}));
  EXPECT_EQ(dims_of(h, "particles/grains/velocity_instantaneous/value"), (D{frames, kMaxInView, 2}));
  EXPECT_EQ(dims_of(h, "particles/grains/id/step"), (D{frames}));  // every element has step/time
  EXPECT_EQ(dims_of(h, "particles/grains/box/edges"), (D{2}));
  // units
  EXPECT_EQ(unit_of(h, "particles/grains/position/value"), "mm");
  EXPECT_EQ(unit_of(h, "particles/grains/position/time"), "s");
  EXPECT_EQ(unit_of(h, "particles/grains/radius/value"), "mm");
  EXPECT_EQ(unit_of(h, "particles/grains/position_px/value"), "<missing>");  // px is not an H5MD unit
  EXPECT_NE(string_attribute(h, "particles/grains/position_px/value", "description").find("px"), std::string::npos);
  EXPECT_EQ(unit_of(h, "particles/grains/velocity_instantaneous/value"), "mm s-1");
  // step = frame numbers, time exact
  const auto steps = read_all<std::int64_t>(h, "particles/grains/position/step", H5T_NATIVE_INT64);
  const auto times = read_all<double>(h, "particles/grains/position/time", H5T_NATIVE_DOUBLE);
  for (std::size_t k = 0; k < frames; ++k) EXPECT_EQ(steps[k], 10 + 2 * static_cast<std::int64_t>(k));
  EXPECT_TRUE(same_bits(times[0], f.t.points[0].time_s));
  // id fill value is -1, both as a property and in the data
  {
    hid_t d = H5Dopen2(h, "particles/grains/id/value", H5P_DEFAULT);
    hid_t p = H5Dget_create_plist(d);
    std::int64_t fill = 0;
    H5Pget_fill_value(p, H5T_NATIVE_INT64, &fill);
    EXPECT_EQ(fill, -1);
    EXPECT_EQ(H5Pget_layout(p), H5D_CHUNKED);
    H5Pclose(p);
    H5Dclose(d);
  }
  const auto ids = read_all<std::int64_t>(h, "particles/grains/id/value", H5T_NATIVE_INT64);
  const auto pos = read_all<double>(h, "particles/grains/position/value", H5T_NATIVE_DOUBLE);
  std::map<std::int64_t, std::size_t> slot_of_id;
  std::map<std::pair<std::size_t, std::int64_t>, std::size_t> slot_at;  // (frame row, id) -> slot
  for (std::size_t k = 0; k < frames; ++k) {
    std::set<std::int64_t> seen;
    for (std::size_t s = 0; s < kMaxInView; ++s) {
      const auto id = ids[k * kMaxInView + s];
      if (id < 0) {
        EXPECT_EQ(id, -1);
        EXPECT_TRUE(std::isnan(pos[2 * (k * kMaxInView + s)])) << "empty slot holds a position";
        continue;
      }
      seen.insert(id);
      slot_at[{k, id}] = s;
      auto [it, fresh] = slot_of_id.emplace(id, s);
      // a particle keeps its slot while in view (id 2 leaves and comes back: may move)
      if (!fresh && id != 2) {
        EXPECT_EQ(it->second, s) << "id " << id << " moved slot";
      }
      it->second = s;
    }
    EXPECT_EQ(seen, std::set<std::int64_t>(kInView[k].begin(), kInView[k].end())) << "frame row " << k;
  }
  // ids 4 and 5 enter (row 3) after 0 and 2 left (row 2): they take exactly those slots.
  EXPECT_EQ((std::set<std::size_t>{slot_at[{3, 4}], slot_at[{3, 5}]}), (std::set<std::size_t>{slot_at[{0, 0}], slot_at[{0, 2}]}));
  // parameters: nested groups with typed datasets, and the exact JSON text
  EXPECT_EQ(string_dataset(h, "parameters/run/obstacle_shape"), "circle");
  EXPECT_EQ(dims_of(h, "parameters/calibration/mm_per_px"), D{});
  EXPECT_EQ(read_all<double>(h, "parameters/calibration/mm_per_px", H5T_NATIVE_DOUBLE).at(0), 0.26);
  EXPECT_EQ(dims_of(h, "parameters/calibration/exit_px"), (D{2}));
  EXPECT_EQ(dims_of(h, "parameters/config/names"), (D{2}));
  EXPECT_EQ(nlohmann::json::parse(string_dataset(h, "parameters/json")), f.parameters);
  EXPECT_EQ(H5Lexists(h, "parameters/config/a_b", H5P_DEFAULT), 1);  // '/' in a key becomes '_'
}

TEST(H5md, BoxBoundaryAttribute) {
  const auto f = make_fixture();
  const auto dir = scratch("box");
  write_trajectories_h5(dir / "t.h5", f.t, nullptr, f.parameters, {});
  H5File file(dir / "t.h5");
  hid_t a = H5Aopen_by_name(file.id, "particles/grains/box", "boundary", H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(a, 0);
  hid_t s = H5Aget_space(a);
  EXPECT_EQ(H5Sget_simple_extent_npoints(s), 2);
  H5Sclose(s);
  H5Aclose(a);
  EXPECT_EQ(H5Lexists(file.id, "particles/grains/position_px", H5P_DEFAULT), 0);
  EXPECT_EQ(read_trajectories_h5(dir / "t.h5").pixels.size(), 0u);
}

TEST(H5md, StreamingWriterObservablesAndTemporaryFile) {
  const auto dir = scratch("stream");
  const auto path = dir / "s.h5";
  {
    H5mdWriter w(path, {});
    w.append_frame(0, 0.0, {{0, 0.0, 5, 1, -2, 3}});
    // destroyed without close(): nothing left behind
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "temporary left behind";

  H5mdWriter w(path, {});
  w.set_parameters({{"run", {{"source_kind", "dem"}}}});
  w.append_frame(0, 0.0, {{0, 0.0, 5, 1, -2, 3}});
  EXPECT_FALSE(std::filesystem::exists(path)) << "visible before close()";
  const auto m = message_of<InputError>([&] { w.append_frame(0, 0.1, {}); });
  EXPECT_NE(m.find("frames must increase"), std::string::npos) << m;
  EXPECT_THROW(w.append_frame(1, 0.1, {{1, 0.1, 5, 1, -2, 3}, {1, 0.1, 5, 1, -2, 3}}), InputError);  // duplicate id
  w.append_frame(2, 0.2, {});  // an empty frame is a row of -1
  w.write_observable("exit/count", {1, 2, 3, 4, 5, 6}, {3, 2}, "1");
  w.write_observable("flow_rate", {12.5}, {}, "g s-1");
  w.write_observable_series("loadcell_mass", {0.0, 0.01, 0.02}, std::vector<double>{0.0, 1.5, 3.0}, "g");
  w.write_observable_series("exits", {0.1, 0.1, 0.3}, std::vector<std::int64_t>{1, 2, 3}, "");
  // step, time and value name the parts of a time-dependent element, not observables
  EXPECT_THROW(w.write_observable("loadcell/time", {1}, {1}, "s"), ConfigError);
  EXPECT_THROW(w.write_observable_series("bad", {0.2, 0.1}, std::vector<double>{1, 2}, ""), InputError);
  w.close();
  ASSERT_TRUE(std::filesystem::exists(path));
  H5File file(path);
  EXPECT_EQ(dims_of(file.id, "observables/exit/count"), (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(dims_of(file.id, "observables/flow_rate"), std::vector<hsize_t>{});
  EXPECT_EQ(unit_of(file.id, "observables/flow_rate"), "g s-1");
  EXPECT_EQ(read_all<std::int64_t>(file.id, "observables/loadcell_mass/step", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(read_all<double>(file.id, "observables/loadcell_mass/time", H5T_NATIVE_DOUBLE),
            (std::vector<double>{0.0, 0.01, 0.02}));
  EXPECT_EQ(read_all<double>(file.id, "observables/loadcell_mass/value", H5T_NATIVE_DOUBLE),
            (std::vector<double>{0.0, 1.5, 3.0}));
  EXPECT_EQ(unit_of(file.id, "observables/loadcell_mass/value"), "g");
  EXPECT_EQ(unit_of(file.id, "observables/loadcell_mass/time"), "s");
  EXPECT_EQ(read_all<std::int64_t>(file.id, "observables/exits/value", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(H5Lexists(file.id, "observables/bad", H5P_DEFAULT), 0);
  EXPECT_EQ(dims_of(file.id, "particles/grains/id/value"), (std::vector<hsize_t>{2, 1}));
  const auto back = read_trajectories_h5(path);
  ASSERT_EQ(back.trajectories.points.size(), 1u);
  EXPECT_EQ(back.trajectories.points[0].id, 5);
  EXPECT_EQ(back.trajectories.info.source_kind, "dem");
  EXPECT_EQ(back.trajectories.frame_interval_s, 0.002);  // the writer's nominal interval
}

TEST(H5md, ResultsFile) {
  const auto dir = scratch("results");
  const nlohmann::json params = {{"run", {{"source_kind", "footage"}}}, {"region_a", {{"h_mm", 30}}}};
  write_results_h5(dir / "stats.h5", params,
                   {{"observables/region_a/tgx", {1234.5}, {}, "mm+2 s-2"},
                    {"observables/region_a/pdf_vx", {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, {2, 3}, "s mm-1"}});
  {
    H5File file(dir / "stats.h5");
    EXPECT_EQ(dims_of(file.id, "observables/region_a/tgx"), std::vector<hsize_t>{});
    EXPECT_EQ(unit_of(file.id, "observables/region_a/tgx"), "mm+2 s-2");
    EXPECT_EQ(dims_of(file.id, "observables/region_a/pdf_vx"), (std::vector<hsize_t>{2, 3}));
    EXPECT_EQ(read_all<double>(file.id, "parameters/region_a/h_mm", H5T_NATIVE_DOUBLE).at(0), 30.0);
  }
  nlohmann::json back_params;
  const auto back = read_results_h5(dir / "stats.h5", &back_params);
  EXPECT_EQ(back_params, params);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].path, "observables/region_a/pdf_vx");
  EXPECT_EQ(back[0].values[4], 0.5);
  EXPECT_EQ(back[1].values, std::vector<double>{1234.5});
  EXPECT_TRUE(back[1].shape.empty());
}

TEST(H5md, ReadErrorsNameFileAndDataset) {
  const auto dir = scratch("errors");
  ptv::io::test::write_bytes(dir / "text.h5", "not hdf5");
  auto m = message_of<InputError>([&] { read_trajectories_h5(dir / "text.h5"); });
  EXPECT_NE(m.find("text.h5"), std::string::npos) << m;
  EXPECT_NE(m.find("not an HDF5 file"), std::string::npos) << m;
  write_results_h5(dir / "plain.h5", nlohmann::json::object(), {{"observables/x", {1}, {}, ""}});
  m = message_of<InputError>([&] { read_trajectories_h5(dir / "plain.h5"); });
  EXPECT_NE(m.find("plain.h5"), std::string::npos) << m;
  EXPECT_NE(m.find("particles/grains"), std::string::npos) << m;
  m = message_of<InputError>([&] { read_trajectories_h5(dir / "absent.h5"); });
  EXPECT_NE(m.find("absent.h5"), std::string::npos) << m;
}

// A file on which libhdf5 loops for good (found by fuzzing, issue 23): the
// reader's process is stopped at its CPU limit (10 s + 1 s per MB) and the
// file is refused, naming it, instead of the command waiting until Ctrl-C.
TEST(H5md, FileLibhdf5LoopsOnIsRefusedAtTheCpuLimit) {
  const std::filesystem::path file =
      std::filesystem::path(PTV_SOURCE_DIR) / "fuzz/regressions/h5md/libhdf5-loops-for-good-in-its-global-heap";
  const auto m = message_of<InputError>([&] { (void)h5_outline(file); });
  EXPECT_NE(m.find("libhdf5-loops-for-good-in-its-global-heap"), std::string::npos) << m;
  EXPECT_NE(m.find("did not finish reading this file within 10 s of CPU"), std::string::npos) << m;
}

TEST(H5md, NonFiniteTrajectoriesAreRefused) {
  auto f = make_fixture();
  f.t.points[3].x_mm = std::nan("");
  const auto dir = scratch("nan");
  EXPECT_THROW(write_trajectories_h5(dir / "t.h5", f.t, nullptr, {}, {}), InputError);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(H5md, ReadsForeignFixedStepFileWithoutIds) {
  // A file as another tool might write it: float32 positions, no id element
  // (slot = id, NaN = empty), H5MD fixed-step step/time scalars with offsets.
  const auto dir = scratch("foreign");
  const auto path = dir / "foreign.h5";
  {
    hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t g = H5Gcreate2(f, "particles/grains/position", lcpl, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[3] = {2, 3, 2};
    hid_t space = H5Screate_simple(3, dims, nullptr);
    hid_t d = H5Dcreate2(g, "value", H5T_IEEE_F32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const float nan = std::nanf("");
    const float v[12] = {1.5f, -2.5f, nan, nan, 3.25f, -4.0f,   // frame row 0: slots 0 and 2
                         nan, nan, 5.0f, -6.0f, 7.0f, -8.0f};  // frame row 1: slots 1 and 2
    H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    hid_t scalar = H5Screate(H5S_SCALAR);
    const std::int32_t step = 5;
    const double time = 0.01, step_offset = 100, time_offset = 0.2;
    hid_t ds = H5Dcreate2(g, "step", H5T_STD_I32LE, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, &step);
    hid_t a = H5Acreate2(ds, "offset", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, &step_offset);
    H5Aclose(a);
    hid_t dt = H5Dcreate2(g, "time", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(dt, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &time);
    a = H5Acreate2(dt, "offset", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, &time_offset);
    H5Aclose(a);
    H5Dclose(dt);
    H5Dclose(ds);
    H5Sclose(scalar);
    H5Dclose(d);
    H5Sclose(space);
    H5Gclose(g);
    H5Pclose(lcpl);
    H5Fclose(f);
  }
  const auto back = read_trajectories_h5(path);
  const auto& p = back.trajectories.points;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].frame, 100);
  EXPECT_EQ(p[0].id, 0);
  EXPECT_EQ(p[0].x_mm, 1.5);
  EXPECT_EQ(p[1].id, 2);
  EXPECT_EQ(p[1].y_mm, -4.0);
  EXPECT_EQ(p[2].frame, 105);
  EXPECT_EQ(p[2].id, 1);
  EXPECT_EQ(p[2].time_s, 0.2 + 0.01);
  EXPECT_EQ(p[3].x_mm, 7.0);
  EXPECT_DOUBLE_EQ(back.trajectories.frame_interval_s, 0.01 / 5);
  EXPECT_TRUE(back.pixels.empty());
  EXPECT_TRUE(back.parameters.is_object() && back.parameters.empty());
}

TEST(H5md, LongStreamAcrossChunksAndSlotGrowth) {
  // 150 frames (several 32-frame write blocks) with births and deaths, so the
  // slot count grows in the middle of blocks; read back exactly.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  Trajectories t;
  t.frame_interval_s = 0.002;
  std::vector<std::int64_t> alive;
  std::int64_t next_id = 0;
  std::size_t most_in_view = 0;
  for (std::int64_t f = 0; f < 150; ++f) {
    std::vector<std::int64_t> keep;
    for (auto id : alive)
      if (u(rng) > 0.08) keep.push_back(id);
    alive = keep;
    const int births = f < 60 ? 2 : f < 100 ? 0 : 3;  // grow, shrink, grow again
    for (int b = 0; b < births; ++b) alive.push_back(next_id++);
    most_in_view = std::max(most_in_view, alive.size());
    for (auto id : alive) t.points.push_back({f, 0.002 * static_cast<double>(f), id, u(rng), -u(rng), 3.0});
  }
  const auto dir = scratch("long");
  write_trajectories_h5(dir / "l.h5", t, nullptr, {}, {});
  const auto back = read_trajectories_h5(dir / "l.h5");
  ASSERT_EQ(back.trajectories.points.size(), t.points.size());
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const auto &a = back.trajectories.points[i], &b = t.points[i];
    ASSERT_TRUE(a.frame == b.frame && a.id == b.id && same_bits(a.x_mm, b.x_mm) && same_bits(a.y_mm, b.y_mm) &&
                same_bits(a.time_s, b.time_s))
        << "row " << i;
  }
  H5File file(dir / "l.h5");
  EXPECT_EQ(dims_of(file.id, "particles/grains/id/value"), (std::vector<hsize_t>{150, most_in_view}));
  EXPECT_LT(most_in_view, static_cast<std::size_t>(next_id));  // reuse happened
}
