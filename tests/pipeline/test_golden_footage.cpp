// Golden outputs of the real footage (label regression; tests/data/golden/README.md):
// the PeGS photo's disks and discs.mp4's tracks as the library gives them
// today, stored with tolerances and compared on every run. They were produced
// by this code, so they catch unintended change; they are no accuracy claim
// (the by-eye counts are in test_detect_regression and test_discs_footage).
// Rewritten by scripts/regenerate-golden.sh (PTV_REGENERATE_GOLDEN set).
//
// Also here: DocFigures, every figure README.md and docs/*.md mark with
// <!-- fig:KEY --> equal to the one its test stored in figures.json.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "ptv/core/csv.hpp"
#include "ptv/core/output_dir.hpp"
#include "../common/figures.hpp"
#include "real_footage.hpp"

namespace fs = std::filesystem;

namespace ptv::test {
namespace {

// A stored position is reproduced when a detection of the same frame lies
// within 0.05 px of it with a radius within 0.05 px.
constexpr double kTolerancePx = 0.05;

std::string to_csv(const PixelTracks& t) {
  std::string s = "frame,particle,x_px,y_px,r_px\n";
  char line[160];
  for (const auto& p : t) {
    std::snprintf(line, sizeof line, "%lld,%lld,%.4f,%.4f,%.4f\n", static_cast<long long>(p.frame),
                  static_cast<long long>(p.particle), p.x, p.y, p.r);
    s += line;
  }
  return s;
}

PixelTracks read_golden(const fs::path& file) {
  csv::Reader in(file);
  const std::size_t f = in.require("frame"), id = in.require("particle"), x = in.require("x_px"),
                    y = in.require("y_px"), r = in.require("r_px");
  PixelTracks t;
  while (in.next())
    t.push_back({static_cast<std::int64_t>(in.number(f)), static_cast<std::int64_t>(in.number(id)), in.number(x),
                 in.number(y), in.number(r), 0.0});
  return t;
}

struct Agreement {
  std::size_t stored = 0, matched = 0;
  std::int64_t max_count_diff = 0;  ///< largest |detections now - stored| of a frame
  std::size_t stored_links = 0, kept_links = 0;  ///< stored consecutive points of a track, still one track now
  double fraction() const { return stored ? static_cast<double>(matched) / static_cast<double>(stored) : 0.0; }
  double link_fraction() const {
    return stored_links ? static_cast<double>(kept_links) / static_cast<double>(stored_links) : 1.0;
  }
};

/// Each stored point against its nearest neighbour in the same frame now.
Agreement agree(const PixelTracks& stored, const PixelTracks& now) {
  std::map<std::int64_t, std::vector<const PixelTrackPoint*>> now_by_frame;
  std::map<std::int64_t, std::int64_t> count_diff;
  for (const auto& p : now) now_by_frame[p.frame].push_back(&p), ++count_diff[p.frame];
  Agreement a;
  std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> now_id;  // (frame, stored id) -> id now
  for (const auto& s : stored) {
    ++a.stored;
    --count_diff[s.frame];
    const PixelTrackPoint* best = nullptr;
    double best_d = INFINITY;
    for (const auto* p : now_by_frame[s.frame]) {
      const double d = std::hypot(p->x - s.x, p->y - s.y);
      if (d < best_d) best_d = d, best = p;
    }
    if (!best || best_d > kTolerancePx || std::abs(best->r - s.r) > kTolerancePx) continue;
    ++a.matched;
    now_id[{s.frame, s.particle}] = best->particle;
  }
  for (const auto& [frame, diff] : count_diff) a.max_count_diff = std::max(a.max_count_diff, std::abs(diff));
  std::set<std::pair<std::int64_t, std::int64_t>> stored_points;  // (frame, id)
  for (const auto& s : stored) stored_points.insert({s.frame, s.particle});
  for (const auto& s : stored) {  // a stored link: the same track in frames k and k + 1
    if (!stored_points.count({s.frame + 1, s.particle})) continue;
    const auto next = now_id.find({s.frame + 1, s.particle});
    ++a.stored_links;
    const auto here = now_id.find({s.frame, s.particle});
    a.kept_links += here != now_id.end() && next != now_id.end() && here->second == next->second;
  }
  return a;
}

/// Writes `now` (regenerating) or compares it with the stored file.
std::optional<Agreement> golden(const std::string& name, const PixelTracks& now) {
  const fs::path file = golden_dir() / name;
  if (regenerating_golden()) {
    write_text_atomic(file, to_csv(now));
    std::printf("wrote %s (%zu rows)\n", file.c_str(), now.size());
    return std::nullopt;
  }
  const auto a = agree(read_golden(file), now);
  std::printf("[%s] %zu of %zu stored positions within %.2f px, largest count difference in a frame %lld, "
              "links kept %zu of %zu\n",
              name.c_str(), a.matched, a.stored, kTolerancePx, static_cast<long long>(a.max_count_diff), a.kept_links,
              a.stored_links);
  return a;
}

// The comparison itself: a disk moved past the tolerance, a lost one and a
// track split in two are each seen.
TEST(GoldenFootage, TheComparisonSeesMovedLostAndSplitDisks) {
  const PixelTracks stored{{0, 1, 10, 10, 5, 0}, {1, 1, 11, 10, 5, 0}, {0, 2, 50, 50, 5, 0}, {1, 2, 50, 51, 5, 0}};
  auto a = agree(stored, stored);
  EXPECT_EQ(a.matched, 4u);
  EXPECT_EQ(a.kept_links, 2u);
  PixelTracks now = stored;
  now[1].x += 0.06;  // moved past 0.05 px
  now[3].particle = 7;  // track 2 split
  a = agree(stored, now);
  EXPECT_EQ(a.matched, 3u);
  EXPECT_EQ(a.stored_links, 2u);
  EXPECT_EQ(a.kept_links, 0u);
  now.erase(now.begin() + 2);  // lost in frame 0
  a = agree(stored, now);
  EXPECT_EQ(a.matched, 2u);
  EXPECT_EQ(a.max_count_diff, 1);
  now[0].r += 0.06;  // radius past the tolerance
  EXPECT_EQ(agree(stored, now).matched, 1u);
}

TEST(GoldenFootage, PegsDisksAsStored) {
  const auto fd = detect_pegs_disks();
  PixelTracks now;
  for (std::size_t i = 0; i < fd.detections.size(); ++i) {
    const auto& d = fd.detections[i];
    now.push_back({0, static_cast<std::int64_t>(i), d.x, d.y, d.r, d.quality});
  }
  const auto a = golden("pegs_disks.csv", now);
  if (!a) return;
  ASSERT_GT(a->stored, 0u);
  EXPECT_EQ(a->matched, a->stored);  // one photo, 29 disks: every one in place
  EXPECT_EQ(a->max_count_diff, 0);
}

TEST(GoldenFootage, DiscsTracksAsStored) {
  const auto run = track_discs();
  const auto a = golden("discs_tracks.csv", run.tracks);
  if (!a) return;
  ASSERT_GT(a->stored, 4000u);  // 60 frames of ~71 discs
  EXPECT_GE(a->fraction(), 0.995);  // lossy video decoded by another FFmpeg may move a few
  EXPECT_LE(a->max_count_diff, 1);
  EXPECT_GE(a->link_fraction(), 0.995);
}

struct Quoted {
  std::size_t tags = 0;
  std::vector<std::string> mismatches;  ///< "where: fig:KEY quotes V, stored S" (or missing)
};

/// Every <!-- fig:KEY -->VALUE in `text` against `figures`.
Quoted check_quoted(const std::string& text, const std::string& where, const nlohmann::json& figures) {
  static const std::regex tag(R"(<!-- fig:([a-z0-9_]+) -->([-+]?[0-9][-+0-9.%]*[0-9%]|[0-9]))");
  Quoted q;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), tag); it != std::sregex_iterator(); ++it) {
    ++q.tags;
    const std::string key = (*it)[1], quoted = (*it)[2];
    if (!figures.contains(key))
      q.mismatches.push_back(where + ": fig:" + key + " quotes " + quoted + ", not in figures.json");
    else if (figures.at(key).get<std::string>() != quoted)
      q.mismatches.push_back(where + ": fig:" + key + " quotes " + quoted + ", stored " +
                             figures.at(key).get<std::string>());
  }
  return q;
}

TEST(DocFigures, TheCheckFindsAWrongFigure) {
  const auto figures = nlohmann::json::parse(R"({"a_px": "0.068", "b": "70-72"})");
  const auto ok = check_quoted("RMSE <!-- fig:a_px -->0.068 px, <!-- fig:b -->70-72 of 73.", "t", figures);
  EXPECT_EQ(ok.tags, 2u);
  EXPECT_TRUE(ok.mismatches.empty());
  const auto bad = check_quoted("RMSE <!-- fig:a_px -->0.066 px; <!-- fig:c -->3", "t", figures);
  EXPECT_EQ(bad.tags, 2u);
  ASSERT_EQ(bad.mismatches.size(), 2u);
  EXPECT_EQ(bad.mismatches[0], "t: fig:a_px quotes 0.066, stored 0.068");
}

TEST(DocFigures, ReadmeAndDocsQuoteTheStoredFigures) {
  const fs::path root = PTV_SOURCE_DIR;
  std::vector<fs::path> pages{root / "README.md"};
  for (const auto& e : fs::directory_iterator(root / "docs"))
    if (e.path().extension() == ".md") pages.push_back(e.path());
  std::size_t tags = 0;
  for (const auto& page : pages) {
    const auto q = check_quoted(read_text(page), fs::relative(page, root).string(), stored_figures());
    tags += q.tags;
    for (const auto& m : q.mismatches) ADD_FAILURE() << m << " (run scripts/regenerate-golden.sh, then update the page)";
  }
  std::printf("%zu quoted figures checked in %zu pages\n", tags, pages.size());
  EXPECT_GE(tags, 10u);  // README's real-footage and mode-fast figures at least
}

}  // namespace
}  // namespace ptv::test
