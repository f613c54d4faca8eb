// Issue 14, end to end: the `ptv` command run as a careless or unlucky user
// would run it. Each test is one defect of the issue; it failed before its fix.
// Every refusal must be "ptv: error: ..." with exit status 1 (2 is an
// internal error: an exception that escaped) and must leave no output behind.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../common/ptv_cli.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = PTV_SOURCE_DIR;
const fs::path kClip = kSource / "sample_data" / "clip" / "frames";
const fs::path kClipConfig = kSource / "sample_data" / "clip" / "config.toml";

using ptv::test::has;
using ptv::test::Outcome;
using ptv::test::q;
using ptv::test::run_ptv;

fs::path fresh(const std::string& name) { return ptv::test::fresh_folder("cli", name); }

/// A refusal: exit status 1, the common prefix, and `part` in the message.
void expect_refused(const Outcome& r, const std::string& part) {
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(has(r.output, "ptv: error: ")) << r.output;
  EXPECT_TRUE(has(r.output, part)) << "expected '" << part << "' in: " << r.output;
}

/// Names in `dir`, hidden ones included (left-over staging folders are hidden).
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Three frames of the sample clip tracked into dir/run (tracks.csv, tracks.h5, run.json).
fs::path tracked(const fs::path& dir, const std::string& extra = "") {
  const Outcome r = run_ptv(dir, "track " + q(kClip) + " --frames 0:2 -q -o run " + extra);
  EXPECT_EQ(r.status, 0) << r.output;
  return dir / "run";
}

nlohmann::json json_of(const fs::path& p) { return nlohmann::json::parse(ptv::read_text(p)); }

}  // namespace

TEST(HostileCli, TrailingSlashOnOutputCommits) {  // 14.1
  const auto dir = fresh("slash");
  Outcome r = run_ptv(dir, "track " + q(kClip) + " --config " + q(kClipConfig) + " --frames 0:2 -q -o trail/");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "trail" / "tracks.h5"));
  r = run_ptv(dir, "track " + q(kClip) + " --config " + q(kClipConfig) + " --frames 0:2 -q -o trail/ --overwrite");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(entries(dir), std::vector<std::string>{"trail"});
}

TEST(HostileCli, OverwriteNeverDeletesTheInput) {  // 14.2
  const auto dir = fresh("own_input");
  const auto run = tracked(dir);
  expect_refused(run_ptv(dir, "stats run/tracks.h5 -o run --overwrite -q"), "input");
  EXPECT_TRUE(fs::exists(run / "tracks.h5"));
  // The footage folder as the output.
  fs::create_directories(dir / "fr");
  for (const char* f : {"frame_000000.png", "frame_000001.png"}) fs::copy_file(kClip / f, dir / "fr" / f);
  expect_refused(run_ptv(dir, "track fr -o fr --overwrite -q"), "input");
  EXPECT_TRUE(fs::exists(dir / "fr" / "frame_000001.png"));
  // A regular file as the output.
  std::ofstream(dir / "afile") << "precious";
  expect_refused(run_ptv(dir, "stats run/tracks.h5 -o afile --overwrite -q"), "not a folder");
  EXPECT_EQ(ptv::read_text(dir / "afile"), "precious");
}

TEST(HostileCli, ImpossibleRunMetadataIsRefused) {  // 14.4
  const auto dir = fresh("metadata");
  tracked(dir);
  for (const std::string flag : {"--obstacle-height-mm -5", "--obstacle-height-mm 0", "--obstacle-height-mm nan",
                                  "--exit-width-mm -25", "--shape hexagon"}) {
    const Outcome r = run_ptv(dir, "stats run/tracks.h5 -q -o st " + flag);
    expect_refused(r, flag.substr(0, flag.find(' ')));
    EXPECT_FALSE(fs::exists(dir / "st")) << flag;
  }
  expect_refused(run_ptv(dir, "render --scene dense --n-frames 1 --radius-px -5 -q -o r"), "--radius-px");
  expect_refused(run_ptv(dir, "detect " + q(kClip) + " --frames 0:0 --overlay --overlay-frames -5 -q -o d"),
                 "--overlay-frames");
}

TEST(HostileCli, MisspeltConfigKeyIsRefusedWithTheNearOne) {  // 14.5
  const auto dir = fresh("typo");
  std::ofstream(dir / "typo.toml") << "[camera]\nmm_per_pixel = 0.30\n";
  const Outcome r = run_ptv(dir, "track " + q(kClip) + " --frames 0:1 --config typo.toml -q -o out");
  expect_refused(r, "did you mean 'camera.mm_per_px'");
  EXPECT_TRUE(has(r.output, "typo.toml")) << r.output;
  tracked(dir);
  expect_refused(run_ptv(dir, "stats run/tracks.h5 --config typo.toml -q -o st"), "camera.mm_per_pixel");
  expect_refused(run_ptv(dir, "calib --config typo.toml"), "camera.mm_per_pixel");
  // A DEM scene is not a flow-rate config.
  const auto scene = kSource / "sample_data" / "scenes" / "demo_small.toml";
  const auto series = kSource / "sample_data" / "loadcell" / "series.csv";
  expect_refused(run_ptv(dir, "flowrate " + q(series) + " --config " + q(scene) + " -o fr"), "unknown section");
}

TEST(HostileCli, CorruptJpegIsNamedOrSkippedAndCounted) {  // 14.6
  const auto dir = fresh("jpeg");
  fs::create_directories(dir / "fr");
  for (int k = 0; k < 3; ++k) {
    const std::string n = std::to_string(k);
    const cv::Mat m = cv::imread((kClip / ("frame_00000" + n + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_TRUE(cv::imwrite((dir / "fr" / ("f" + n + ".jpg")).string(), m));
  }
  // Damage the middle of frame 1's entropy-coded data (no marker bytes).
  std::string bytes = ptv::read_text(dir / "fr" / "f1.jpg");
  for (std::size_t k = bytes.size() / 2; k < bytes.size() / 2 + 200; ++k) bytes[k] = 0x33;
  std::ofstream(dir / "fr" / "f1.jpg", std::ios::binary) << bytes;

  expect_refused(run_ptv(dir, "track fr -q -o out"), "f1.jpg");
  EXPECT_FALSE(fs::exists(dir / "out"));
  const Outcome r = run_ptv(dir, "track fr --on-bad-frame skip -o out");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(has(r.output, "skipped frame 1 (f1.jpg)")) << r.output;
  const auto j = json_of(dir / "out" / "run.json");
  EXPECT_EQ(j["tracking_summary"]["frames_skipped"], 1) << j["tracking_summary"].dump();
  EXPECT_EQ(j["tracking_summary"]["frames"], 2);
  expect_refused(run_ptv(dir, "track fr --on-bad-frame ignore -q -o out2"), "--on-bad-frame");
}

TEST(HostileCli, SizesAreValidatedUpFront) {  // 14.8, 14.9
  const auto dir = fresh("sizes");
  // Photron header overflow.
  std::ofstream(dir / "o.cih") << "Image Width : 2\nImage Height : 2\nColor Bit : 8\nTotal Frame : 4611686018427387905\n";
  std::ofstream(dir / "o.mraw") << "abcd";
  expect_refused(run_ptv(dir, "probe o.cih"), "Total Frame");
  // 1x1 and 3x3 frames.
  for (int side : {1, 3}) {
    const auto folder = dir / ("tiny" + std::to_string(side));
    fs::create_directories(folder);
    ASSERT_TRUE(cv::imwrite((folder / "a.png").string(), cv::Mat(side, side, CV_8U, cv::Scalar(100))));
    expect_refused(run_ptv(dir, "track " + q(folder) + " -q -o t" + std::to_string(side)), "bead");
  }
  expect_refused(run_ptv(dir, "track " + q(kClip) + " --frames 0:0 --diameter-mm 1e6 -q -o big"), "bead");
  // A LAMMPS dump that claims 1e15 atoms.
  std::ofstream(dir / "huge.dump") << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000000000\n"
                                      "ITEM: BOX BOUNDS ff ff pp\n-1 1\n-1 1\n-0.5 0.5\nITEM: ATOMS id x y radius\n"
                                      "1 0 0 0.5\n";
  expect_refused(run_ptv(dir, "import-lammps huge.dump --dt-lj 1e-4 -o lmp"), "huge.dump");
  // A render of a 100000 x 100000 frame.
  expect_refused(run_ptv(dir, "render --scene dense --n-frames 1 --frame-size-px 100000,100000 -q -o r"), "too large");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"huge.dump", "o.cih", "o.mraw", "tiny1", "tiny3"}));
}

TEST(HostileCli, ArgumentErrorsReadLikeEveryOtherError) {  // 14.11
  const auto dir = fresh("parser");
  expect_refused(run_ptv(dir, "calib --mm-per-px abc"), "--mm-per-px");
  expect_refused(run_ptv(dir, "simulate missing.toml -o x"), "missing.toml");
  expect_refused(run_ptv(dir, "calib --config " + q(dir)), "--config");
  expect_refused(run_ptv(dir, "compare only_one -o c"), "2 required");
  expect_refused(run_ptv(dir, "track"), "FOOTAGE");
  expect_refused(run_ptv(dir, ""), "subcommand");
  EXPECT_EQ(run_ptv(dir, "--help").status, 0);
  EXPECT_EQ(run_ptv(dir, "stats --help").status, 0);
  const Outcome v = run_ptv(dir, "--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_TRUE(has(v.output, "ptv 0.1.0")) << v.output;
}

TEST(HostileCli, StagingOfAKilledRunIsCleanedAtTheNextRun) {  // 14.12
  const auto dir = fresh("stale");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // a pid no process has now
  const std::string stale = ".run.partial-" + std::to_string(child) + "-c0ffee";
  fs::create_directories(dir / stale / "half");
  std::ofstream(dir / stale / "half" / "tracks.csv") << "frame,particle\n";
  tracked(dir);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"run"});
}

TEST(HostileCli, MessagesPointAtTheCause) {  // 14.13
  const auto dir = fresh("messages");
  const auto run = tracked(dir);  // no config: the exit is the bottom-centre default
  expect_refused(run_ptv(dir, "stats run/tracks.h5 --fps 1e308 -q -o st"), "--fps");
  // A 1e308 px value: refused naming the file, not as a non-finite velocity.
  std::ofstream(dir / "t.csv") << "frame,particle,x,y,r\n0,0,1e308,5,3\n1,0,1e308,6,3\n2,0,-1e308,7,3\n";
  const Outcome r = run_ptv(dir, "stats t.csv --exit-px 10,10 -q -o st");
  expect_refused(r, "t.csv");
  EXPECT_FALSE(has(r.output, "region_stats")) << r.output;
  // A symbolic link loop.
  fs::create_symlink(dir / "loop_b", dir / "loop_a");
  fs::create_symlink(dir / "loop_a", dir / "loop_b");
  expect_refused(run_ptv(dir, "track loop_a -q -o out"), "symbolic link loop");
  // The exit source said once, the same everywhere.
  EXPECT_EQ(json_of(run / "run.json")["calibration"]["exit_px_source"], "bottom-centre default");
  ASSERT_EQ(run_ptv(dir, "stats run/tracks.h5 -q -o st").status, 0);
  EXPECT_EQ(json_of(dir / "st" / "stats.json")["calibration"]["exit_px_source"], "bottom-centre default");
}
