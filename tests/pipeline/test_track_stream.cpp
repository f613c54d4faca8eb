// ptv track streams its tracks (pipeline::track_footage_to): on rendered
// footage with gaps, the streamed tracks.csv is byte for byte the in-memory
// path's (track_footage + write_track_outputs), tracks.h5 holds the same
// tables and parameters, run.json the same summary (but for timing); what
// streaming holds stays within its bound; a run that fails leaves no output.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include <unistd.h>

#include "ptv/core/error.hpp"
#include "ptv/core/order_stats.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/pipeline/track.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"
#include "ptv/tracking/final_frames.hpp"

namespace fs = std::filesystem;
using namespace ptv;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::path(PTV_TEST_TMP) / ("track-stream-" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A flowing packing (240 x 240 px, r 12.2 px, ~70 disks, up to 3 px/frame,
// 30 frames) with 8 % of its disks left out of the frames they are in: gaps
// that memory 2 closes (a track then skips frames) or that end a track.
const fs::path& footage() {
  static const fs::path dir = [] {
    const auto d = fresh_dir("footage");
    const auto truth = synth::flow_tracks(240, 240, 12.2, 0.7, 30, 3.0, 21);
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(0, 1);
    PixelTracks shown;
    for (const auto& p : truth)
      if (u(rng) >= 0.08) shown.push_back(p);
    synth::RenderOptions ro;
    ro.width = ro.height = 240;
    ro.appearance.noise_sigma = 0.01;
    synth::render_sequence(shown, ro, d);
    fs::remove(d / "truth.csv");
    return d;
  }();
  return dir;
}

pipeline::TrackOptions options(const fs::path& input, int memory, int min_track_length) {
  pipeline::TrackOptions o;
  o.input = input;
  o.quiet = true;
  o.config = Config::parse("[link]\nmemory = " + std::to_string(memory) +
                               "\nmin_track_length = " + std::to_string(min_track_length) + "\n",
                           "test.toml");
  return o;
}

// Measured times differ from run to run: the stage timing and the guided
// frames' seconds (mode auto's track-guided frames).
nlohmann::json without_timing(nlohmann::json j) {
  for (nlohmann::json* s : {&j, j.contains("tracking_summary") ? &j["tracking_summary"] : nullptr}) {
    if (!s) continue;
    s->erase("timing");
    if (s->contains("guided")) (*s)["guided"].erase("seconds");
  }
  return j;
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

class TrackStream : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(TrackStream, StreamedFilesAreTheInMemoryPathsFiles) {
  const auto [memory, min_length] = GetParam();
  const auto dir = fresh_dir("m" + std::to_string(memory) + "-l" + std::to_string(min_length));
  const auto o = options(footage(), memory, min_length);

  const auto in_memory = pipeline::track_footage(o);
  {
    OutputDir out(dir / "memory", false);
    pipeline::write_track_outputs(in_memory, out);
    out.commit();
  }
  std::size_t max_detections = 0;
  pipeline::TrackResult streamed;
  {
    OutputDir out(dir / "streamed", false);
    streamed = pipeline::track_footage_to(o, out, [&](const io::Frame&, const FrameDetections& d) {
      max_detections = std::max(max_detections, d.detections.size());
    });
    out.commit();
  }
  ASSERT_FALSE(in_memory.pixels.empty());
  EXPECT_TRUE(streamed.pixels.empty());
  EXPECT_TRUE(streamed.trajectories.points.empty());

  // The case is the one meant: gaps closed by memory are in the table, and
  // min_track_length dropped rows.
  if (memory > 0) {
    bool gap = false;
    std::map<std::int64_t, std::int64_t> last;
    for (const auto& p : in_memory.pixels) {
      if (last.count(p.particle) && p.frame - last[p.particle] > 1) gap = true;
      last[p.particle] = p.frame;
    }
    EXPECT_TRUE(gap) << "no track skips a frame";
  }
  if (min_length > 1) {
    const auto all = pipeline::track_footage(options(footage(), memory, 1));
    EXPECT_LT(in_memory.pixels.size(), all.pixels.size()) << "min_track_length dropped nothing";
  }

  EXPECT_EQ(text_of(dir / "streamed" / "tracks.csv"), text_of(dir / "memory" / "tracks.csv"));
  const auto a = io::read_trajectories_h5(dir / "memory" / "tracks.h5");
  const auto b = io::read_trajectories_h5(dir / "streamed" / "tracks.h5");
  EXPECT_TRUE(a.pixels == in_memory.pixels);  // the reference is the table itself
  EXPECT_TRUE(b.pixels == a.pixels);
  EXPECT_TRUE(b.trajectories.points == a.trajectories.points);
  EXPECT_EQ(b.trajectories.frame_interval_s, a.trajectories.frame_interval_s);
  EXPECT_EQ(without_timing(b.parameters), without_timing(a.parameters));
  EXPECT_EQ(without_timing(nlohmann::json::parse(text_of(dir / "streamed" / "run.json"))),
            without_timing(nlohmann::json::parse(text_of(dir / "memory" / "run.json"))));
  EXPECT_EQ(to_json(streamed.trajectories.info), to_json(in_memory.trajectories.info));

  // The summary, counted without the table, against the table.
  std::map<std::int64_t, double> length;
  for (const auto& p : in_memory.pixels) ++length[p.particle];
  std::vector<double> lengths;
  for (const auto& [id, n] : length) lengths.push_back(n);
  const auto& s = streamed.summary;
  EXPECT_EQ(s.at("tracks").get<std::size_t>(), length.size());
  EXPECT_EQ(s.at("track_points").get<std::size_t>(), in_memory.pixels.size());
  EXPECT_EQ(s.at("median_track_length_frames").get<double>(), median(lengths));
  EXPECT_EQ(without_timing(s), without_timing(in_memory.summary));

  // What streaming held (final_frames.hpp, link.hpp): frames waiting for a
  // decision, their rows, and the linker's two rows per active track (active:
  // matched within the last memory + 1 frames).
  const auto bound = tracking::FinalFrames::frames_waiting_bound(min_length, memory);
  EXPECT_LE(static_cast<std::int64_t>(streamed.streaming.max_frames_waiting), bound);
  EXPECT_LE(streamed.streaming.max_rows_waiting, static_cast<std::size_t>(bound) * max_detections);
  EXPECT_LE(streamed.streaming.max_linker_rows, 2 * static_cast<std::size_t>(memory + 1) * max_detections);
  if (min_length > 1) EXPECT_GT(streamed.streaming.max_frames_waiting, 0u);
  else EXPECT_EQ(streamed.streaming.max_rows_waiting, 0u);
}

INSTANTIATE_TEST_SUITE_P(MemoryAndMinLength, TrackStream,
                         ::testing::Values(std::tuple{2, 1}, std::tuple{2, 5}, std::tuple{0, 3}, std::tuple{1, 12}));

// A frame that does not decode (on_bad_frame error) stops the run: no output
// folder appears, no staging folder is left; while the run went on, the
// staging folder held no tracks.csv, tracks.h5 or run.json under its final
// name (a run killed then leaves nothing that looks complete).
TEST(TrackStreamFailure, AFailedRunLeavesNoOutputThatLooksWhole) {
  const auto dir = fresh_dir("failed");
  const auto input = dir / "frames";
  fs::create_directories(input);
  for (const auto& e : fs::directory_iterator(footage())) fs::copy_file(e.path(), input / e.path().filename());
  {
    std::ofstream bad(input / synth::frame_file_name(20), std::ios::binary | std::ios::trunc);
    bad << "\x89PNG\r\n\x1a\n not a png";
  }
  const auto o = options(input, 2, 3);
  int frames_seen = 0;
  std::vector<std::string> complete_names;
  std::size_t temporaries = 0;
  const auto target = dir / "out";
  try {
    OutputDir out(target, false);
    pipeline::track_footage_to(o, out, [&](const io::Frame&, const FrameDetections&) {
      ++frames_seen;
      for (const auto& e : fs::directory_iterator(out.staging())) {
        const auto name = e.path().filename().string();
        if (name == "tracks.csv" || name == "tracks.h5" || name == "run.json") complete_names.push_back(name);
        else ++temporaries;
      }
    });
    out.commit();
    FAIL() << "the damaged frame was not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(synth::frame_file_name(20)), std::string::npos) << e.what();
  }
  EXPECT_EQ(frames_seen, 20);
  EXPECT_TRUE(complete_names.empty());
  EXPECT_GT(temporaries, 0u) << "the rows were being written to temporaries";
  EXPECT_FALSE(fs::exists(target));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename(), "frames") << "left behind: " << e.path();
}
