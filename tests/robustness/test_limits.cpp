// Issue 14: sizes validated up front, metadata and calibrations that cannot be
// true refused, messages that point at the right thing. Library level.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/core/tables.hpp"
#include "ptv/flow/mass_series.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "ptv/lammps/dump.hpp"
#include "ptv/synth/render.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(PTV_TEST_TMP) / "limits" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// The message of the ptv::Error that f throws ("(no error)" if none; other
/// exceptions propagate and fail the test, as they would reach a user as "internal error").
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ptv::Error& e) {
    return e.what();
  }
  return "(no error)";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Limits, LammpsAtomCountIsAClaimNotAnAllocation) {
  // Issue 14.9: "ITEM: NUMBER OF ATOMS 1e15" was reserved up front: std::bad_alloc.
  const auto dir = scratch("lammps");
  const auto p = write(dir / "huge.dump",
                       "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000000000\nITEM: BOX BOUNDS ff ff pp\n"
                       "-1 1\n-1 1\n-0.5 0.5\nITEM: ATOMS id x y radius\n1 0 0 0.5\n2 0.5 0.5 0.5\n");
  ptv::lammps::DumpOptions o;
  o.dt = 1e-4;
  const std::string m = error_of([&] { ptv::lammps::read_dump(p, o); });
  EXPECT_TRUE(has(m, "huge.dump")) << m;
  EXPECT_TRUE(has(m, "2 of 1000000000000000 atoms")) << m;
}

TEST(Limits, FrameSmallerThanABeadIsNamed) {
  // Issue 14.9: 1x1 and 3x3 frames hit an OpenCV resize assertion; a 1e6 mm
  // bead asked OpenCV for 83 GB. Both are a frame that cannot hold one bead.
  ptv::calib::Calibration cal;  // 0.26 mm/px, 6.35 mm beads: radius 12.2 px
  const auto params = ptv::imaging::detect_params(ptv::Config(), cal);
  for (int side : {1, 3}) {
    const cv::Mat tiny(side, side, CV_8U, cv::Scalar(128));
    const std::string m = error_of([&] { ptv::imaging::detect(tiny, 0, params); });
    EXPECT_TRUE(has(m, std::to_string(side) + "x" + std::to_string(side) + " px")) << m;
    EXPECT_TRUE(has(m, "bead")) << m;
  }
  ptv::calib::Calibration huge = cal;
  huge.diameter_mm = 1e6;
  const auto huge_params = ptv::imaging::detect_params(ptv::Config(), huge);
  const cv::Mat frame(880, 832, CV_8U, cv::Scalar(128));
  EXPECT_TRUE(has(error_of([&] { ptv::imaging::detect(frame, 0, huge_params); }), "832x880 px")) ;
  // A frame that holds a bead still works (no detections on a flat frame).
  EXPECT_TRUE(ptv::imaging::detect(frame, 0, params).detections.empty());
}

TEST(Limits, RenderFrameSizeIsBoundedBeforeAllocating) {
  // Issue 14.9: a 100000 x 100000 render escaped as std::bad_alloc.
  ptv::synth::RenderOptions o;
  o.width = 100000;
  o.height = 100000;
  const std::string m = error_of([&] { ptv::synth::validate(o); });
  EXPECT_TRUE(has(m, "100000 x 100000")) << m;
  EXPECT_TRUE(has(m, "too large")) << m;
}

TEST(Limits, ImpossibleRunMetadataIsRefused) {
  // Issue 14.4: L = -5, 0 or NaN, W = -25 and shape "hexagon" were accepted.
  for (double L : {-5.0, 0.0, std::nan("")}) {
    ptv::RunInfo r;
    r.obstacle_shape = "bar";
    r.obstacle_height_mm = L;
    EXPECT_TRUE(has(error_of([&] { ptv::validate(r, "run.json"); }), "obstacle height L")) << L;
  }
  ptv::RunInfo w;
  w.exit_width_mm = -25;
  EXPECT_TRUE(has(error_of([&] { ptv::validate(w, "run.json"); }), "exit width W"));
  ptv::RunInfo s;
  s.obstacle_shape = "hexagon";
  EXPECT_TRUE(has(error_of([&] { ptv::validate(s, "run.json"); }), "'hexagon'"));
  // From a file (run.json, /parameters): InputError naming it.
  const std::string m = error_of([] {
    ptv::run_info_from_json({{"obstacle_shape", "bar"}, {"obstacle_height_mm", -5}}, "runA/run.json");
  });
  EXPECT_TRUE(has(m, "runA/run.json")) << m;
  // From a config's [run].
  EXPECT_TRUE(has(error_of([] { ptv::run_info_from_config(ptv::Config::parse("[run]\nexit_width_mm = 0\n", "c.toml")); }),
                  "c.toml"));
  ptv::RunInfo fine;
  fine.obstacle_shape = "inverted_triangle";
  fine.exit_width_mm = 25;
  fine.obstacle_height_mm = 45;
  EXPECT_EQ(error_of([&] { ptv::validate(fine, "x"); }), "(no error)");
}

TEST(Limits, AbsurdFrameRateIsNamedWhereItIsGiven) {
  // Issue 14.13: "--fps 1e308" surfaced as a complaint about stats.pdf_bin_mm_s.
  const std::string m = error_of([] {
    ptv::calib::CalibrationOverrides o;
    o.fps = 1e308;
    ptv::calib::apply(ptv::calib::Calibration{}, o);
  });
  EXPECT_TRUE(has(m, "`fps`")) << m;  // the option by key; the command spells it --fps
  EXPECT_TRUE(has(error_of([] { ptv::calib::load_calibration(ptv::Config::parse("[camera]\nfps = 1e300\n", "c.toml")); }),
                  "camera.fps"));
}

TEST(Limits, AbsurdPositionIsRefusedWithTheFileName) {
  // Issue 14.13: a 1e308 px value gave "region_stats: non-finite velocity" without the file.
  ptv::Trajectories t;
  t.frame_interval_s = 0.002;
  t.points = {{0, 0.0, 1, 2.6e307, -10, 3}, {1, 0.002, 1, -2.6e307, -10, 3}};
  const std::string m = error_of([&] { ptv::validate(t, "tracks.csv"); });
  EXPECT_TRUE(has(m, "tracks.csv")) << m;
  EXPECT_TRUE(has(m, "beyond")) << m;
}

TEST(Limits, StoredDefaultExitStaysADefault) {
  // Issue 14.13: stats.json said exit_px_source "config" for the bottom-centre default.
  const auto stored = ptv::calib::to_json(ptv::calib::Calibration{}, 832, 880);
  ASSERT_EQ(stored["exit_px_source"], "bottom-centre default");
  const auto back = ptv::calib::calibration_from_json(stored, "tracks.h5");
  EXPECT_FALSE(back.exit_px.has_value());
  const auto again = ptv::calib::to_json(back, 832, 880);
  EXPECT_EQ(again["exit_px_source"], "bottom-centre default");
  EXPECT_EQ(again["exit_px"], stored["exit_px"]);
  // A calibration with a given exit keeps it.
  ptv::calib::Calibration given;
  given.exit_px = std::array<double, 2>{400, 870};
  EXPECT_TRUE(ptv::calib::calibration_from_json(ptv::calib::to_json(given, 832, 880), "x").exit_px.has_value());
  // Hostile JSON: named, not a nlohmann type_error.
  EXPECT_TRUE(has(error_of([] { ptv::calib::calibration_from_json({{"exit_px", "here"}}, "t.h5"); }), "exit_px"));
}

TEST(Limits, SymlinkLoopIsCalledOne) {
  // Issue 14.13: a symlink loop was "no such file or folder".
  const auto dir = scratch("loop");
  fs::create_symlink(dir / "b", dir / "a");
  fs::create_symlink(dir / "a", dir / "b");
  EXPECT_TRUE(has(ptv::unreadable_reason(dir / "a"), "symbolic link loop")) << ptv::unreadable_reason(dir / "a");
  fs::create_symlink(dir / "nowhere", dir / "dangling");
  EXPECT_TRUE(has(ptv::unreadable_reason(dir / "dangling"), "broken symbolic link"));
  EXPECT_EQ(ptv::unreadable_reason(dir / "missing"), "no such file or folder");
  EXPECT_EQ(ptv::unreadable_reason(dir), "");
}

TEST(Limits, LoadCellReaderKeepsOnlyItsColumns) {
  // Issue 14.14: the reader loaded every cell of every column as a string
  // first; it streams now. Same values as before, wide DAQ files included.
  const auto dir = scratch("series");
  std::string text = "time_s,ch1,mass_g,ch3,ch4\n";
  for (int i = 0; i < 50; ++i) text += std::to_string(0.01 * i) + ",7," + std::to_string(1.5 * i) + ",x,\n";
  const auto s = ptv::flow::read_mass_series(write(dir / "wide.csv", text));
  ASSERT_EQ(s.size(), 50u);
  EXPECT_DOUBLE_EQ(s.mass_g[3], 4.5);
  EXPECT_EQ(s.lines[3], 5u);
  const std::string m = error_of([&] {
    ptv::flow::read_mass_series(write(dir / "bad.csv", "time_s,mass_g\n0,1\n0.1,abc\n"));
  });
  EXPECT_TRUE(has(m, "bad.csv:3")) << m;
  EXPECT_TRUE(has(m, "'abc'")) << m;
}

TEST(Limits, TracksCsvWithExtremeFramesHasAFiniteInterval) {
  // The mean frame interval divided by (last - first frame), an int64
  // difference that overflowed (UB) for frames near the int64 range.
  const auto dir = scratch("tracks");
  const auto p = write(dir / "t.csv",
                       "frame,particle,x,y,r,time_s,x_mm,y_mm\n-9000000000000000000,0,1,1,1,0,0,0\n"
                       "9000000000000000000,0,1,1,1,1,0,0\n");
  const auto t = ptv::io::read_tracks_csv(p);
  ASSERT_TRUE(t.physical.has_value());
  EXPECT_TRUE(std::isfinite(t.physical->frame_interval_s));
  EXPECT_GT(t.physical->frame_interval_s, 0);
}
