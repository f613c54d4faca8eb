// Issue 23 (hostile input, round two), end to end: the `ptv` command run as a
// careless user or an attacker would run it. Each test names the item of the
// issue it keeps. A refusal is "ptv: error: ..." with exit status 1.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../common/ptv_cli.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = PTV_SOURCE_DIR;
const fs::path kClip = kSource / "sample_data" / "clip" / "frames";
const fs::path kClipConfig = kSource / "sample_data" / "clip" / "config.toml";
const fs::path kScene = kSource / "sample_data" / "scenes" / "demo_small.toml";

using ptv::test::has;
using ptv::test::Outcome;
using ptv::test::q;
using ptv::test::run_ptv;

fs::path fresh(const std::string& name) { return ptv::test::fresh_folder("round2", name); }

void expect_refused(const Outcome& r, const std::string& part) {
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(has(r.output, "ptv: error: ")) << r.output;
  EXPECT_TRUE(has(r.output, part)) << "expected '" << part << "' in: " << r.output;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// Three frames of the sample clip tracked into dir/NAME.
fs::path tracked(const fs::path& dir, const std::string& name = "run") {
  const Outcome r = run_ptv(dir, "track " + q(kClip) + " --frames 0:2 -q -o " + name);
  EXPECT_EQ(r.status, 0) << r.output;
  return dir / name;
}

/// The subcommands `ptv --help` lists that take -o.
std::set<std::string> commands_with_output(const fs::path& dir) {
  const Outcome help = run_ptv(dir, "--help");
  std::set<std::string> names;
  std::istringstream lines(help.output);
  bool in_list = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Subcommands:", 0) == 0) in_list = true;
    else if (in_list && line.size() > 2 && line[0] == ' ') {
      const auto b = line.find_first_not_of(' ');
      const std::string name = line.substr(b, line.find(' ', b) - b);
      if (has(run_ptv(dir, name + " --help").output, "--output")) names.insert(name);
    }
  }
  return names;
}

// One row per input a command reads: the arguments with {IN} where the input
// goes, and the input's name inside the output folder. The inputs are stand-ins
// (the rule refuses before anything is read); ones that must exist elsewhere
// are in dir/other.
struct InputRow {
  std::string command, args, input;
  bool folder = false;
};

const std::vector<InputRow>& input_table() {
  static const std::vector<InputRow> rows = {
      {"analyze", "analyze {IN}", "frames", true},
      {"analyze", "analyze other/frames --config {IN}", "config.toml"},
      {"beverloo", "beverloo {IN}", "runs.csv"},
      {"beverloo", "beverloo other/runs.csv --config {IN}", "beverloo.toml"},
      {"clogmap", "clogmap {IN}", "runs.csv"},
      {"compare", "compare {IN} other/stats.json", "stats.json"},
      {"compare", "compare other/stats.json {IN}", "stats2.json"},
      {"detect", "detect {IN}", "frames", true},
      {"detect", "detect other/frames --config {IN}", "config.toml"},
      {"export", "export {IN} --to csv", "tracks.h5"},
      {"flowrate", "flowrate {IN}", "series.csv"},
      {"flowrate", "flowrate other/series.csv --config {IN}", "flow.toml"},
      {"import-lammps", "import-lammps {IN} --dt-lj 1e-4", "run.dump"},
      {"render", "render {IN}", "truth.csv"},
      {"report", "report {IN}", "stats", true},
      {"report", "report other/stats --figures {IN}", "figures", true},
      {"render", "render --scene dense --config {IN}", "config.toml"},
      {"series", "series {IN}", "stats", true},
      {"simulate", "simulate {IN}", "scene.toml"},
      {"stats", "stats {IN}", "tracks.h5"},
      {"stats", "stats other/tracks.h5 --config {IN}", "config.toml"},
      {"stats", "stats other/tracks.h5 --background {IN}", "bg.png"},
      {"track", "track {IN}", "frames", true},
      {"track", "track other/frames --config {IN}", "config.toml"},
      {"tradeoff", "tradeoff --footage {IN} --truth other/truth.csv --stages detection", "frames", true},
      {"tradeoff", "tradeoff --footage other/frames --truth {IN} --stages detection", "truth.csv"},
      {"tune", "tune {IN}", "frames", true},
      {"tune", "tune other/frames --config {IN}", "config.toml"},
  };
  return rows;
}

void make_input(const fs::path& p, bool folder) {
  if (folder) {
    fs::create_directories(p);
    write(p / "frame_0.png", "stand-in");
  } else {
    write(p, "stand-in");
  }
}

std::string with_input(std::string args, const std::string& input) {
  return args.replace(args.find("{IN}"), 4, q(input));
}

}  // namespace

// 23.1-23.5: one rule for every command and every input, whatever flag names
// it, directly, through a symbolic link, and through a folder of links.
TEST(RoundTwo, OverwriteRefusesAnOutputHoldingAnyInputOfAnyCommand) {
  const auto dir = fresh("table");
  fs::create_directories(dir / "other");
  for (const char* f : {"runs.csv", "stats.json", "tracks.h5", "series.csv", "truth.csv"}) write(dir / "other" / f, "x");
  make_input(dir / "other" / "frames", true);
  make_input(dir / "other" / "stats", true);

  std::set<std::string> covered;
  for (const auto& row : input_table()) covered.insert(row.command);
  EXPECT_EQ(covered, commands_with_output(dir)) << "every command with -o needs its inputs in the table";

  for (const auto& row : input_table()) {
    for (const std::string how : {"direct", "link", "folder of links"}) {
      if (how == "folder of links" && !row.folder) continue;
      const fs::path out = dir / "O";
      fs::remove_all(out);
      fs::remove_all(dir / "sel");
      fs::remove(dir / "link");
      fs::create_directories(out);
      make_input(out / row.input, row.folder);
      std::string given = (out / row.input).string();
      if (how == "link") {
        fs::create_symlink(out / row.input, dir / "link");
        given = "link";
      } else if (how == "folder of links") {
        fs::create_directories(dir / "sel");
        fs::create_symlink(out / row.input / "frame_0.png", dir / "sel" / "frame_0.png");
        given = "sel";
      }
      const Outcome r = run_ptv(dir, with_input(row.args, given) + " -o O --overwrite -q");
      SCOPED_TRACE(row.args + " (" + how + ")");
      expect_refused(r, "holds this run's input");
      EXPECT_TRUE(fs::exists(out / row.input)) << r.output;
    }
  }
}

// 23.1, 23.2, 23.4, 23.5 with real inputs, as the issue reproduced them.
TEST(RoundTwo, IssueReproductionsKeepTheirInputs) {
  const auto dir = fresh("repro");
  const auto b = tracked(dir, "B");
  expect_refused(run_ptv(dir, "export B/tracks.h5 --to csv -o B --overwrite -q"), "holds this run's input");
  EXPECT_TRUE(fs::exists(b / "tracks.h5"));

  fs::create_directories(dir / "O");
  fs::copy_file(kClip / "frame_000000.png", dir / "O" / "bg.png");
  expect_refused(run_ptv(dir, "stats B/tracks.h5 --background O/bg.png -o O --overwrite -q"), "bg.png");
  EXPECT_TRUE(fs::exists(dir / "O" / "bg.png"));

  // A frame folder of links into the output.
  fs::create_directories(dir / "O" / "raw");
  fs::create_directories(dir / "sel");
  for (const char* f : {"frame_000000.png", "frame_000001.png"}) {
    fs::copy_file(kClip / f, dir / "O" / "raw" / f);
    fs::create_symlink(dir / "O" / "raw" / f, dir / "sel" / f);
  }
  expect_refused(run_ptv(dir, "track sel -o O --overwrite -q"), "holds this run's input");
  EXPECT_TRUE(fs::exists(dir / "O" / "raw" / "frame_000001.png"));

  // A .cih beside a .mraw that is a link into the output.
  std::string mraw(2 * 16 * 16, '\x40');
  write(dir / "O" / "rec.mraw", mraw);
  write(dir / "rec.cih", "Record Rate(fps) : 500\r\nImage Width : 16\r\nImage Height : 16\r\nColor Bit : 8\r\n"
                         "Total Frame : 2\r\nFile Format : MRaw\r\n");
  fs::create_symlink(dir / "O" / "rec.mraw", dir / "rec.mraw");
  expect_refused(run_ptv(dir, "track rec.cih -o O --overwrite -q"), "holds this run's input");
  EXPECT_TRUE(fs::exists(dir / "O" / "rec.mraw"));
}

namespace {

/// A tmpfs of `kib` KiB mounted at `dir` while it lives (root only).
struct SmallDisk {
  fs::path dir;
  bool mounted = false;
  SmallDisk(const fs::path& d, int kib) : dir(d) {
    fs::create_directories(dir);
    const std::string size = "size=" + std::to_string(kib) + "k";
    mounted = ::geteuid() == 0 && ::mount("tmpfs", dir.c_str(), "tmpfs", 0, size.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
};

/// A write failure: status 1 (not a signal, not 2), the final path, the system's reason.
void expect_full_disk(const Outcome& r, const std::string& path_part) {
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(has(r.output, "ptv: error: ")) << r.output;
  EXPECT_TRUE(has(r.output, "No space left on device")) << r.output;
  EXPECT_TRUE(has(r.output, path_part)) << r.output;
  EXPECT_FALSE(has(r.output, ".partial-")) << "names the staging folder: " << r.output;
}

}  // namespace

/// Fills the mounted disk but for about `leave_kib` KiB (a file "filler").
void fill_disk_but(const fs::path& disk, int leave_kib) {
  const std::string chunk(4096, 'f');
  {
    std::ofstream f(disk / "filler", std::ios::binary);
    while (f.write(chunk.data(), static_cast<std::streamsize>(chunk.size())) && f.flush()) {
    }
  }
  const auto size = fs::file_size(disk / "filler");
  fs::resize_file(disk / "filler", size > std::uintmax_t(leave_kib) * 1024 ? size - std::uintmax_t(leave_kib) * 1024 : 0);
}

// 23.6, 23.25: a full disk is exit 1 with the final path and the reason, no crash at exit.
TEST(RoundTwo, FullDiskIsAnErrorNotACrash) {
  const auto dir = fresh("full");
  tracked(dir, "B");
  SmallDisk disk(dir / "disk", 256);
  if (!disk.mounted) GTEST_SKIP() << "needs root to mount a small tmpfs (running as uid " << ::geteuid() << ")";
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"track " + q(kClip) + " --frames 0:20 -q -o disk/t", "disk/t"},
      {"stats B/tracks.h5 -q -o disk/s", "disk/s"},
      {"analyze " + q(kClip) + " --frames 0:20 -q -o disk/a", "disk/a"},
      {"export B/tracks.h5 --to vtk -q -o disk/e", "disk/e"},
      {"render --scene dense --n-frames 3 -q -o disk/r", "disk/r"},
      {"tune " + q(kClip) + " --config " + q(kClipConfig) + " --frames 0:4 --methods outline -q -o disk/u", "disk/u"}};
  for (const auto& [args, shown] : runs) {
    fill_disk_but(dir / "disk", 8);
    SCOPED_TRACE(args);
    expect_full_disk(run_ptv(dir, args), shown);
    fs::remove(dir / "disk" / "filler");
    EXPECT_TRUE(fs::is_empty(dir / "disk")) << "no staging folder left";
  }
  // simulate keeps its state folder (OUT.partial) for --resume; the error names it, no crash.
  fill_disk_but(dir / "disk", 8);
  const Outcome r = run_ptv(dir, "simulate " + q(kScene) + " --max-time-s 2 -q -o disk/sim");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_TRUE(has(r.output, "ptv: error: disk/sim")) << r.output;
}

// 23.7: paths are bytes: a frame, a folder and a config with a byte that is
// not UTF-8 are carried through, and written to run.json escaped.
TEST(RoundTwo, NonUtf8PathsAreCarriedThroughAndEscapedInJson) {
  const auto dir = fresh("bytes");
  const std::string folder = "fr\xff";
  fs::create_directories(dir / folder);
  for (int k = 0; k < 3; ++k)
    fs::copy_file(kClip / ("frame_00000" + std::to_string(k) + ".png"),
                  dir / folder / ("f\xfe" + std::to_string(k) + ".png"));
  fs::copy_file(kClipConfig, dir / "c\xfd.toml");
  for (const std::string cmd : {"track", "detect", "analyze"}) {
    const Outcome r = run_ptv(dir, cmd + " " + q(folder) + " --config " + q("c\xfd.toml") + " -q -o " + cmd);
    ASSERT_EQ(r.status, 0) << cmd << ": " << r.output;
  }
  const std::string text = ptv::read_text(dir / "track" / "run.json");
  const auto j = nlohmann::json::parse(text);  // valid JSON, hence valid UTF-8
  EXPECT_TRUE(has(text, "fr\\\\xFF")) << "the folder's byte, escaped";
  EXPECT_TRUE(has(text, "c\\\\xFD.toml")) << "the config's byte, escaped";
  EXPECT_TRUE(fs::exists(dir / "analyze" / "stats" / "stats.json"));
}

// 23.8, 23.17, 23.18: sizes without bounds are refused by the flag or key, before any work.
TEST(RoundTwo, SizesAreBounded) {
  const auto dir = fresh("sizes");
  const std::string clip = q(kClip) + " --frames 0:0 -q ";
  expect_refused(run_ptv(dir, "detect " + clip + "--radius-px 1,1e9 -o d"), "radius");
  expect_refused(run_ptv(dir, "detect " + clip + "--radius-px 1,100000 -o d"), "at most 1000 px");
  write(dir / "big.toml", "[particles]\ndiameter_range_mm = [1, 1e6]\n");
  expect_refused(run_ptv(dir, "detect " + clip + "--config big.toml -o d"), "at most 1000 px");
  for (const std::string key : {"hough_smooth_sigma_px", "edge_smooth_sigma_px"})
    for (const std::string v : {"1e308", "1e5"}) {
      write(dir / "s.toml", "[detect]\n" + key + " = " + v + "\n");
      expect_refused(run_ptv(dir, "detect " + clip + "--config s.toml -o d"), key);
    }
  const std::string scene = "render --scene dense --n-frames 1 -q -o r ";
  expect_refused(run_ptv(dir, scene + "--blur-px 1e308"), "--blur-px");
  expect_refused(run_ptv(dir, scene + "--blur-px 1e5"), "--blur-px");
  expect_refused(run_ptv(dir, "render --scene dense --n-frames 2000000000 -q -o r"), "--n-frames");
  expect_refused(run_ptv(dir, "render --scene flow --radius-px 0.01 -q -o r"), "--radius-px");
  expect_refused(run_ptv(dir, scene + "--background nan"), "--background");
  expect_refused(run_ptv(dir, scene + "--disk -1"), "--disk");
  expect_refused(run_ptv(dir, scene + "--seed 18446744073709551616"), "--seed");
  // simulate: the flag checked as the scene key is, the fill bounded.
  expect_refused(run_ptv(dir, "simulate " + q(kScene) + " --max-time-s 1e308 -q -o sim"), "--max-time-s");
  for (const std::string set : {"fill.settle_ke_per_grain=1e-300", "fill.max_time=1e9", "fill.min_time=50"})
    expect_refused(run_ptv(dir, "simulate " + q(kScene) + " --set " + set + " -q -o sim"), set.substr(0, set.find('=')));
  EXPECT_FALSE(fs::exists(dir / "d"));
  EXPECT_FALSE(fs::exists(dir / "r"));
  EXPECT_FALSE(fs::exists(dir / "sim"));
}

// 23.9: reads are bounded: a header that is /dev/zero, a 2 GB sparse file, a
// tracks.csv of 2 GB of NUL bytes, a LAMMPS dump followed by zeros, run.json -> /dev/zero.
TEST(RoundTwo, ReadsAreBounded) {
  const auto dir = fresh("reads");
  fs::create_symlink("/dev/zero", dir / "zero.cih");
  write(dir / "zero.mraw", "");
  expect_refused(run_ptv(dir, "probe zero.cih"), "not a regular file");
  write(dir / "sparse.cih", "");
  fs::resize_file(dir / "sparse.cih", std::uintmax_t{2} << 30);
  write(dir / "sparse.mraw", "");
  const auto t0 = std::chrono::steady_clock::now();
  expect_refused(run_ptv(dir, "probe sparse.cih"), "larger than");
  write(dir / "tracks.csv", "");
  fs::resize_file(dir / "tracks.csv", std::uintmax_t{2} << 30);
  expect_refused(run_ptv(dir, "stats tracks.csv --exit-px 400,800 -q -o st"), "line longer than");
  write(dir / "z.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff pp\n-1 1\n-1 1\n-0.5 0.5\n"
                        "ITEM: ATOMS id x y radius\n1 0 0 0.5\n");
  std::filesystem::resize_file(dir / "z.dump", fs::file_size(dir / "z.dump") + (std::uintmax_t{1} << 30));
  expect_refused(run_ptv(dir, "import-lammps z.dump --dt-lj 1e-4 -q -o lmp"), "line longer than");
  const auto seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 20) << "bounded reads stop early";
  // run.json beside a tracks.csv, as a link to /dev/zero.
  fs::create_directories(dir / "run");
  write(dir / "run" / "tracks.csv", "frame,particle,x,y,r\n0,0,5,5,3\n");
  fs::create_symlink("/dev/zero", dir / "run" / "run.json");
  expect_refused(run_ptv(dir, "stats run/tracks.csv -q -o st2"), "run.json");
  EXPECT_FALSE(fs::exists(dir / "st"));
  EXPECT_FALSE(fs::exists(dir / "lmp"));
}

// 23.10: a message quotes at most a few hundred characters and says how much was left out.
TEST(RoundTwo, MessagesQuoteABoundedPart) {
  const auto dir = fresh("quote");
  write(dir / "key.toml", "[detect]\n" + std::string(10'000'000, 'k') + " = 1\n");
  const auto t0 = std::chrono::steady_clock::now();
  Outcome r = run_ptv(dir, "track " + q(kClip) + " --frames 0:0 --config key.toml -q -o t");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10);
  expect_refused(r, "more bytes");
  EXPECT_LT(r.output.size(), 2000u);
  write(dir / "cell.csv", "frame,particle,x,y,r\n0,0," + std::string(50'000'000, '7') + "x,5,3\n");
  r = run_ptv(dir, "stats cell.csv --exit-px 10,10 -q -o st");
  expect_refused(r, "cell.csv");
  EXPECT_LT(r.output.size(), 2000u);
  std::string sections;
  for (int k = 0; k < 100000; ++k) sections += "[s" + std::to_string(k) + "]\na = 1\n";
  write(dir / "sections.toml", sections);
  r = run_ptv(dir, "track " + q(kClip) + " --frames 0:0 --config sections.toml -q -o t");
  expect_refused(r, "more unknown keys or sections");
  EXPECT_LT(r.output.size(), 4000u);
}

// 23.11: a symbolic link loop reads the same for every reader.
TEST(RoundTwo, SymbolicLinkLoopIsNamedEverywhere) {
  const auto dir = fresh("loop");
  for (const std::string n : {"a.h5", "b.csv", "c.toml", "d.cih"}) {
    fs::create_symlink(dir / (n + ".x"), dir / n);
    fs::create_symlink(dir / n, dir / (n + ".x"));
  }
  expect_refused(run_ptv(dir, "stats a.h5 -q -o st"), "a symbolic link loop");
  expect_refused(run_ptv(dir, "stats b.csv -q -o st"), "a symbolic link loop");
  expect_refused(run_ptv(dir, "calib --config c.toml"), "a symbolic link loop");
  expect_refused(run_ptv(dir, "probe d.cih"), "a symbolic link loop");
  tracked(dir);
  fs::remove(dir / "run" / "run.json");
  fs::create_symlink(dir / "run" / "loop2", dir / "run" / "run.json");
  fs::create_symlink(dir / "run" / "run.json", dir / "run" / "loop2");
  expect_refused(run_ptv(dir, "stats run/tracks.csv -q -o st"), "a symbolic link loop");
}

// 23.12: decoded by content: a damaged JPEG named .png is refused as a JPEG
// would be (it went through imread and came out half grey); a sound one is read.
TEST(RoundTwo, ImagesAreDecodedByContentNotByName) {
  const auto dir = fresh("content");
  fs::create_directories(dir / "fr");
  for (int k = 0; k < 3; ++k) {
    const std::string n = std::to_string(k);
    const cv::Mat m = cv::imread((kClip / ("frame_00000" + n + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_TRUE(cv::imwrite((dir / ("f" + n + ".jpg")).string(), m));
    fs::rename(dir / ("f" + n + ".jpg"), dir / "fr" / ("f" + n + (k == 2 ? ".tif" : ".png")));
  }
  ASSERT_EQ(run_ptv(dir, "track fr -q -o good").status, 0);
  std::string bytes = ptv::read_text(dir / "fr" / "f1.png");
  for (std::size_t k = bytes.size() / 2; k < bytes.size() / 2 + 200; ++k) bytes[k] = 0x33;  // no marker bytes
  write(dir / "fr" / "f1.png", bytes);
  expect_refused(run_ptv(dir, "track fr -q -o bad"), "f1.png");
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

// 23.14: integers that do not fit are refused, never wrapped.
TEST(RoundTwo, IntegerKeysAreCheckedNotWrapped) {
  const auto dir = fresh("ints");
  tracked(dir);
  const std::vector<std::pair<std::string, std::string>> ptv_keys = {
      {"detect", "n_rays = 4294967304"}, {"detect", "model_tiles = 4294967297"},
      {"detect", "model_relearn_frames = -4294967296"}, {"stats", "n_blocks = 4294967297"},
      {"stats", "block_frames = -4294967296"}};
  for (const auto& [section, line] : ptv_keys) {
    write(dir / "i.toml", "[" + section + "]\n" + line + "\n");
    const std::string cmd = section == "stats" ? "stats run/tracks.h5" : "detect " + q(kClip) + " --frames 0:0";
    const Outcome r = run_ptv(dir, cmd + " --config i.toml -q -o d");
    expect_refused(r, line.substr(0, line.find(' ')));
    EXPECT_TRUE(has(r.output, line.substr(line.find('=') + 2))) << "the value as written: " << r.output;
  }
  for (const std::string set : {"exit.spheres_removed=4294967297", "unclog.max_kicks=4294967296",
                                "obstacle.size=4294967297", "obstacle.size=1e308"}) {
    const Outcome r = run_ptv(dir, "simulate " + q(kScene) + " --set obstacle.shape=circle --set " + set + " -q -o sim");
    expect_refused(r, set.substr(0, set.find('=')));
  }
  EXPECT_FALSE(fs::exists(dir / "d"));
  EXPECT_FALSE(fs::exists(dir / "sim"));
}

// 23.15: ptv stats reads and checks [run] of its --config, and [stats] sg_* whatever the smoothing.
TEST(RoundTwo, StatsReadsTheConfigsRunSection) {
  const auto dir = fresh("run_section");
  tracked(dir);
  for (const std::string bad : {"exit_width_mm = \"abc\"", "obstacle_height_mm = -5", "obstacle_shape = \"hexagon\""}) {
    write(dir / "r.toml", "[run]\n" + bad + "\n");
    expect_refused(run_ptv(dir, "stats run/tracks.h5 --config r.toml -q -o st"), bad.substr(0, bad.find(' ')));
  }
  write(dir / "sg.toml", "[stats]\nsg_window = 4294967297\n");
  expect_refused(run_ptv(dir, "stats run/tracks.h5 --config sg.toml -q -o st"), "sg_window");
  write(dir / "good.toml", "[run]\nexit_width_mm = 30\nobstacle_shape = \"circle\"\nobstacle_height_mm = 40\n");
  ASSERT_EQ(run_ptv(dir, "stats run/tracks.h5 --config good.toml -q -o st").status, 0);
  const auto j = nlohmann::json::parse(ptv::read_text(dir / "st" / "stats.json"));
  EXPECT_TRUE(has(j.dump(), "\"exit_width_mm\":30")) << j.dump().substr(0, 2000);
  EXPECT_TRUE(has(j.dump(), "\"obstacle_shape\":\"circle\"")) << j.dump().substr(0, 2000);
}

// 23.16: frames and configs that are not regular files are named, not dropped or read as empty.
TEST(RoundTwo, NotRegularFilesAreNamed) {
  const auto dir = fresh("special");
  fs::create_directories(dir / "fr");
  fs::copy_file(kClip / "frame_000000.png", dir / "fr" / "frame_000000.png");
  fs::create_symlink("/dev/zero", dir / "fr" / "frame_000001.png");
  expect_refused(run_ptv(dir, "track fr -q -o t"), "frame_000001.png: not a regular file");
  fs::remove(dir / "fr" / "frame_000001.png");
  ASSERT_EQ(::mkfifo((dir / "fr" / "frame_000002.png").c_str(), 0600), 0);
  expect_refused(run_ptv(dir, "track fr -q -o t"), "a FIFO");
  fs::create_symlink("/dev/zero", dir / "zero.toml");
  expect_refused(run_ptv(dir, "track " + q(kClip) + " --frames 0:0 --config zero.toml -q -o t"), "not a regular file");
  EXPECT_FALSE(fs::exists(dir / "t"));
}

// 23.19: Photron fields that cannot be true are refused by name.
TEST(RoundTwo, PhotronBitDepthAndRateAreChecked) {
  const auto dir = fresh("photron");
  const std::string base = "Image Width : 16\r\nImage Height : 16\r\nColor Bit : 16\r\nTotal Frame : 1\r\n";
  write(dir / "x.mraw", std::string(2 * 16 * 16, '\0'));
  for (const std::string line : {"EffectiveBit Depth : 0", "EffectiveBit Depth : -5", "Record Rate(fps) : 1e-300",
                                 "Record Rate(fps) : 0"}) {
    write(dir / "x.cih", base + line + "\r\n");
    expect_refused(run_ptv(dir, "probe x.cih"), line.substr(0, line.find(" : ")));
  }
}

// 23.20: an empty or oversized --background is refused before any figure is drawn.
TEST(RoundTwo, BackgroundIsCheckedByItsHeader) {
  const auto dir = fresh("background");
  tracked(dir);
  write(dir / "empty.png", "");
  expect_refused(run_ptv(dir, "stats run/tracks.h5 --background empty.png -q -o st"), "empty file");
  // A PNG header claiming 20000 x 20000 px (the decoder is never reached).
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  png += std::string("\x00\x00\x4e\x20\x00\x00\x4e\x20\x08\x00\x00\x00\x00", 13);
  write(dir / "huge.png", png);
  expect_refused(run_ptv(dir, "stats run/tracks.h5 --background huge.png -q -o st"), "20000x20000");
  EXPECT_FALSE(fs::exists(dir / "st"));
}

namespace {

/// Starts `ptv ARGS` in `dir`, waits until its staging folder exists, sends
/// `sig`, and returns the exit status (-1 if it did not exit).
int interrupted_status(const fs::path& dir, const std::string& args, int sig) {
  const pid_t child = ::fork();
  if (child == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(99);
    ::execl("/bin/sh", "sh", "-c", ("exec '" PTV_BIN "' " + args + " >/dev/null 2>&1").c_str(), nullptr);
    ::_exit(98);
  }
  bool staging = false;
  for (int k = 0; k < 1500 && !staging; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().find(".partial-") != std::string::npos) staging = true;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well into the run
  ::kill(child, sig);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(staging) << "the run never opened its output";
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
  std::sort(n.begin(), n.end());
  return n;
}

}  // namespace

// 23.21: Ctrl-C, SIGTERM, SIGHUP remove the staging folder, keep an old output, exit 128 + signal.
TEST(RoundTwo, SignalsCleanUpAndExitWithTheirStatus) {
  const auto dir = fresh("signals");
  fs::create_directories(dir / "r");
  write(dir / "r" / "old.txt", "the previous output");
  const std::string render = "render --scene dense --n-frames 300 -q -o r --overwrite";
  for (const auto& [sig, status] : {std::pair{SIGINT, 130}, std::pair{SIGTERM, 143}, std::pair{SIGHUP, 129}}) {
    EXPECT_EQ(interrupted_status(dir, render, sig), status) << strsignal(sig);
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"r"}) << strsignal(sig);
    EXPECT_EQ(ptv::read_text(dir / "r" / "old.txt"), "the previous output");
  }
  EXPECT_EQ(interrupted_status(dir, "track " + q(kClip) + " -q -o t", SIGTERM), 143);
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"r"});
}

// 23.25: the flag, not a symptom downstream; a header fps of 0 by its field.
TEST(RoundTwo, MessagesNameTheFlag) {
  const auto dir = fresh("flags");
  tracked(dir);
  Outcome r = run_ptv(dir, "track " + q(kClip) + " --frames 0:1 --fps 1e-308 -q -o t");
  expect_refused(r, "--fps");
  EXPECT_FALSE(has(r.output, ".partial-")) << r.output;
  r = run_ptv(dir, "track " + q(kClip) + " --frames 0:1 --exit-px 1e308,0 -q -o t");
  expect_refused(r, "--exit-px");
  EXPECT_FALSE(has(r.output, ".partial-")) << r.output;
  write(dir / "z.cih", "Image Width : 16\r\nImage Height : 16\r\nColor Bit : 8\r\nTotal Frame : 1\r\nRecord Rate(fps) : 0\r\n");
  write(dir / "z.mraw", std::string(256, '\0'));
  expect_refused(run_ptv(dir, "probe z.cih"), "Record Rate(fps)");
}

namespace {

/// A load-cell series of `n` rows at 10 kHz: 5 s at rest, then 50 g/s until 60 s, then a
/// plateau (a clog), with noise of 0.5 g; written as text the test reads back exactly.
struct Series {
  std::vector<double> t, m;
};

Series write_series(const fs::path& csv, int n) {
  Series s;
  std::mt19937_64 rng(23);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::ofstream out(csv);
  out << "time_s,mass_g\n";
  char line[64];
  for (int i = 0; i < n; ++i) {
    const double t = i / 10000.0, m = (t < 5 ? 0.0 : 50.0 * (std::min(t, 60.0) - 5.0)) + noise(rng);
    std::snprintf(line, sizeof line, "%.4f,%.6f\n", t, m);
    out << line;
    double tt = 0, mm = 0;
    std::sscanf(line, "%lf,%lf", &tt, &mm);  // what ptv reads
    s.t.push_back(tt);
    s.m.push_back(mm);
  }
  return s;
}

/// The rows "x y" of a figure data file (comments and blank lines skipped).
Series read_rows(const fs::path& dat) {
  Series s;
  std::istringstream in(ptv::read_text(dat));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    double x = 0, y = 0;
    if (std::sscanf(line.c_str(), "%lf %lf", &x, &y) == 2) {
      s.t.push_back(x);
      s.m.push_back(y);
    }
  }
  return s;
}

/// The figure's width in px, from the terminal line of its script.
int figure_width(const fs::path& gp) {
  const std::string text = ptv::read_text(gp);
  const auto at = text.find("pngcairo size ");
  return at == std::string::npos ? -1 : std::atoi(text.c_str() + at + 14);
}

/// Per pixel column of [t0, t1] in n columns: the lowest and highest value.
std::vector<std::pair<double, double>> column_extremes(const Series& s, double t0, double t1, int n) {
  std::vector<std::pair<double, double>> e(n, {INFINITY, -INFINITY});
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    const int c = std::clamp(static_cast<int>(std::floor((s.t[i] - t0) / (t1 - t0) * n)), 0, n - 1);
    e[c] = {std::min(e[c].first, s.m[i]), std::max(e[c].second, s.m[i])};
  }
  return e;
}

}  // namespace

// 23.22: a 1M-row series (100 s at 10 kHz) in seconds; the figure's data O(width) rows with
// each pixel column's extremes as in the series; every row only with --full-figure-data.
TEST(RoundTwo, FlowrateFigureOfAMillionSamplesIsDecimatedToItsPixels) {
  const auto dir = fresh("flowrate_1m");
  const Series s = write_series(dir / "series.csv", 1000000);
  const auto start = std::chrono::steady_clock::now();
  const Outcome r = run_ptv(dir, "flowrate series.csv -q -o f");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_LT(took, 30.0) << "ptv flowrate of 1M rows took " << took << " s (was 247 s)";
  ASSERT_TRUE(fs::exists(dir / "f" / "flowrate.png"));
  const int width = figure_width(dir / "f" / "flowrate.gp");
  ASSERT_GT(width, 0);
  const Series shown = read_rows(dir / "f" / "flowrate_series.dat");
  EXPECT_LE(shown.t.size(), 4u * width) << "the figure data holds " << shown.t.size() << " rows";
  EXPECT_GT(shown.t.size(), 2u * width);
  const auto want = column_extremes(s, s.t.front(), s.t.back(), width);
  const auto got = column_extremes(shown, s.t.front(), s.t.back(), width);
  for (int c = 0; c < width; ++c) {
    EXPECT_EQ(got[c].first, want[c].first) << "column " << c;
    EXPECT_EQ(got[c].second, want[c].second) << "column " << c;
  }
  EXPECT_EQ(shown.t.front(), s.t.front());
  EXPECT_EQ(shown.t.back(), s.t.back());
  EXPECT_LE(read_rows(dir / "f" / "flowrate_residuals.dat").t.size(), 4u * width * 3);  // <= 3 episodes
  EXPECT_TRUE(has(ptv::read_text(dir / "f" / "flowrate_series.dat"), "--full-figure-data")) << "the file says so";

  // A shorter series with --full-figure-data: every row, as read.
  const Series small = write_series(dir / "small.csv", 20000);
  ASSERT_EQ(run_ptv(dir, "flowrate small.csv -q -o full --full-figure-data").status, 0);
  const Series all = read_rows(dir / "full" / "flowrate_series.dat");
  EXPECT_EQ(all.t, small.t);
  EXPECT_EQ(all.m, small.m);
  ASSERT_EQ(run_ptv(dir, "flowrate small.csv -q -o part").status, 0);
  EXPECT_LE(read_rows(dir / "part" / "flowrate_series.dat").t.size(), 4u * width);
}

namespace {

/// The pid of a child of `parent` named `name` (from /proc), or -1.
pid_t child_named(pid_t parent, const std::string& name) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string stat = [&] {
      std::ifstream in(e.path() / "stat");
      std::string s;
      std::getline(in, s);
      return s;
    }();
    const auto open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    int ppid = -1;
    char state = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) != 2) continue;
    if (ppid == parent && state != 'Z' && stat.substr(open + 1, close - open - 1) == name)
      return static_cast<pid_t>(std::stol(e.path().filename().string()));
  }
  return -1;
}

bool running(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s;
  std::getline(in, s);
  const auto close = s.rfind(')');
  return close != std::string::npos && s.size() > close + 2 && s[close + 2] != 'Z';
}

/// Starts `ptv ARGS` in `dir` in a process group of its own (as a shell starts a job),
/// waits until it runs gnuplot, then sends `sig` to the whole group (Ctrl-C) or to ptv
/// alone; returns ptv's exit status (-1 if it did not exit) and whether gnuplot is gone.
std::pair<int, bool> interrupted_while_drawing(const fs::path& dir, const std::string& args, int sig, bool group) {
  const pid_t child = ::fork();
  if (child == 0) {
    ::setpgid(0, 0);
    if (::chdir(dir.c_str()) != 0) ::_exit(99);
    ::execl("/bin/sh", "sh", "-c", ("exec '" PTV_BIN "' " + args + " >/dev/null 2>&1").c_str(), nullptr);
    ::_exit(98);
  }
  ::setpgid(child, child);
  pid_t gnuplot = -1;
  for (int k = 0; k < 3000 && gnuplot < 0; ++k) {  // up to 60 s
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    gnuplot = child_named(child, "gnuplot");
  }
  EXPECT_GT(gnuplot, 0) << "ptv never started gnuplot";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well into the drawing
  ::kill(group ? -child : child, sig);
  int status = 0;
  ::waitpid(child, &status, 0);
  bool gone = gnuplot < 0;
  for (int k = 0; k < 250 && !gone; ++k) {
    gone = !running(gnuplot);
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!gone) ::kill(gnuplot, SIGKILL);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, gone};
}

}  // namespace

// 23.21: Ctrl-C while gnuplot draws a figure is 130 (it was 1: std::system ignored SIGINT in
// ptv, gnuplot died and the run failed), SIGTERM to ptv alone 143; no staging folder stays,
// and gnuplot does not draw on alone.
TEST(RoundTwo, InterruptedWhileGnuplotDrawsExitsWithTheSignalsStatus) {
  const auto dir = fresh("signals_gnuplot");
  write_series(dir / "series.csv", 300000);
  const std::string args = "flowrate series.csv --full-figure-data -q -o f";  // gnuplot draws for tens of seconds
  for (const auto& [sig, group, status] : {std::tuple{SIGINT, true, 130}, std::tuple{SIGTERM, false, 143}}) {
    const auto [exit_status, gnuplot_gone] = interrupted_while_drawing(dir, args, sig, group);
    EXPECT_EQ(exit_status, status) << strsignal(sig);
    EXPECT_TRUE(gnuplot_gone) << strsignal(sig) << ": gnuplot still drawing";
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"series.csv"}) << strsignal(sig);
  }
}
