// Hand-made linking cases whose right answer can be worked out on paper.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/tracking/filter.hpp"
#include "ptv/tracking/link.hpp"

using namespace ptv;
using namespace ptv::tracking;

namespace {

FrameDetections frame_of(std::int64_t f, std::vector<std::pair<double, double>> xy) {
  FrameDetections fd;
  fd.frame = f;
  for (auto [x, y] : xy) fd.detections.push_back({x, y, 12.0, 1.0});
  return fd;
}

// Track id of the row at (frame, x, y); -1 if absent.
std::int64_t id_at(const PixelTracks& t, std::int64_t frame, double x, double y) {
  for (const auto& p : t)
    if (p.frame == frame && p.x == x && p.y == y) return p.particle;
  return -1;
}

std::map<std::int64_t, std::vector<PixelTrackPoint>> by_id(const PixelTracks& t) {
  std::map<std::int64_t, std::vector<PixelTrackPoint>> m;
  for (const auto& p : t) m[p.particle].push_back(p);
  return m;
}

// Two particles crossing: A x = 2 + 5f at y = 0 moving right, B x = 48 - 5f at
// y = 1 moving left. Between frames 4 and 5 they pass each other: at frame 5
// each one's new position is 1.4 px from the other's last position but 5 px
// from its own, so nearest-neighbour without prediction swaps them.
std::vector<FrameDetections> crossing_frames() {
  std::vector<FrameDetections> frames;
  for (int f = 0; f < 10; ++f) frames.push_back(frame_of(f, {{2.0 + 5 * f, 0.0}, {48.0 - 5 * f, 1.0}}));
  return frames;
}

}  // namespace

TEST(TrackingLink, CrossingPathsKeepIdentityWithPrediction) {
  LinkParams p;
  p.search_radius_px = 6;
  const PixelTracks t = link(crossing_frames(), p);
  const auto tracks = by_id(t);
  ASSERT_EQ(tracks.size(), 2u);
  for (const auto& [id, rows] : tracks) {
    ASSERT_EQ(rows.size(), 10u) << "track " << id;
    for (const auto& r : rows) EXPECT_EQ(r.y, rows.front().y) << "track " << id << " frame " << r.frame;
  }
}

TEST(TrackingLink, CrossingPathsSwapWithoutPrediction) {
  // The same case without prediction: the swap the previous test avoids.
  LinkParams p;
  p.search_radius_px = 6;
  p.predict = false;
  const PixelTracks t = link(crossing_frames(), p);
  EXPECT_EQ(id_at(t, 4, 22, 0), id_at(t, 5, 23, 1));
  EXPECT_EQ(id_at(t, 4, 28, 1), id_at(t, 5, 27, 0));
}

namespace {
// First-come assignment: tracks in id order each take their nearest free detection.
std::vector<int> naive_first_come(const std::vector<std::pair<double, double>>& tracks,
                                  const std::vector<std::pair<double, double>>& dets, double radius) {
  std::vector<int> out;
  std::vector<bool> used(dets.size(), false);
  for (auto [tx, ty] : tracks) {
    int best = -1;
    double best_d = radius;
    for (std::size_t i = 0; i < dets.size(); ++i) {
      const double d = std::hypot(dets[i].first - tx, dets[i].second - ty);
      if (!used[i] && d <= best_d) best = static_cast<int>(i), best_d = d;
    }
    if (best >= 0) used[static_cast<std::size_t>(best)] = true;
    out.push_back(best);
  }
  return out;
}
}  // namespace

TEST(TrackingLink, ConflictResolvedByDistanceNotByOrder) {
  // Tracks A (0,0) id 0 and B (5,0) id 1. Next frame: p (3, 0.5) is 3.04 px
  // from A but 2.06 from B; q (-3.5, 0) is 3.5 px from A and 8.5 from B.
  // First-come gives p to A and leaves B unlinked; the right answer (greedy by
  // distance, and also the exact optimum) is B->p, A->q.
  const std::vector<std::pair<double, double>> tr = {{0, 0}, {5, 0}}, dets = {{3, 0.5}, {-3.5, 0}};
  const std::vector<int> naive = naive_first_come(tr, dets, 6);
  ASSERT_EQ(naive[0], 0);   // A took p
  ASSERT_EQ(naive[1], -1);  // B got nothing: the naive answer differs
  for (int subnet : {0, 8}) {
    LinkParams p;
    p.search_radius_px = 6;
    p.memory = 0;
    p.max_subnet_tracks = subnet;
    const PixelTracks t = link({frame_of(0, tr), frame_of(1, dets)}, p);
    EXPECT_EQ(id_at(t, 1, 3, 0.5), 1) << "max_subnet_tracks " << subnet;
    EXPECT_EQ(id_at(t, 1, -3.5, 0), 0) << "max_subnet_tracks " << subnet;
  }
}

TEST(TrackingLink, SubnetSolvedExactlyWhereGreedyIsWorse) {
  // 1D: tracks A at 0, B at 4; detections p at 3, q at 8; radius 6.
  // Greedy takes B->p (1 px) first and leaves A with nothing (q is 8 px away):
  // cost 1 + 36 (unlinked A = radius^2). Exact: A->p (9) + B->q (16) = 25.
  const std::vector<std::pair<double, double>> tr = {{0, 0}, {4, 0}}, dets = {{3, 0}, {8, 0}};
  LinkParams p;
  p.search_radius_px = 6;
  p.memory = 0;
  p.max_subnet_tracks = 0;
  PixelTracks t = link({frame_of(0, tr), frame_of(1, dets)}, p);
  EXPECT_EQ(id_at(t, 1, 3, 0), 1);
  EXPECT_EQ(id_at(t, 1, 8, 0), 2);  // a new track
  p.max_subnet_tracks = 8;
  t = link({frame_of(0, tr), frame_of(1, dets)}, p);
  EXPECT_EQ(id_at(t, 1, 3, 0), 0);
  EXPECT_EQ(id_at(t, 1, 8, 0), 1);
}

TEST(TrackingLink, MemoryClosesGapsWithSameId) {
  // One particle moving +2 px/frame, missing in frame 3 (1-frame gap) and in
  // frames 6 and 7 (2-frame gap).
  std::vector<FrameDetections> frames;
  for (int f = 0; f < 11; ++f)
    frames.push_back(f == 3 || f == 6 || f == 7 ? frame_of(f, {}) : frame_of(f, {{10.0 + 2 * f, 10.0}}));
  auto n_ids = [&](int memory) {
    LinkParams p;
    p.search_radius_px = 3;
    p.memory = memory;
    return by_id(link(frames, p)).size();
  };
  EXPECT_EQ(n_ids(2), 1u);
  EXPECT_EQ(n_ids(1), 2u);  // the 2-frame gap is too long
  EXPECT_EQ(n_ids(0), 3u);
}

// expected_positions: one entry per active track (missed ones within memory
// too), constant velocity from the last two points in px per frame number.
TEST(TrackingLink, ExpectedPositionsFollowPredictionAndMemory) {
  LinkParams p;
  p.search_radius_px = 5;
  p.memory = 1;
  Linker linker(p);
  EXPECT_TRUE(linker.expected_positions(0).empty());
  linker.add_frame(frame_of(0, {{10.0, 20.0}, {100.0, 100.0}}));
  linker.add_frame(frame_of(2, {{14.0, 21.0}, {100.0, 100.0}}));  // A: +2, +0.5 px per frame
  auto e = linker.expected_positions(5);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_DOUBLE_EQ(e[0].x, 14.0 + 3 * 2.0);
  EXPECT_DOUBLE_EQ(e[0].y, 21.0 + 3 * 0.5);
  EXPECT_DOUBLE_EQ(e[0].r, 12.0);
  EXPECT_DOUBLE_EQ(e[1].x, 100.0);
  linker.add_frame(frame_of(5, {{100.0, 100.0}}));  // A missed once: still expected (memory 1)
  e = linker.expected_positions(6);
  ASSERT_EQ(e.size(), 2u);
  linker.add_frame(frame_of(6, {{100.0, 100.0}}));  // A missed twice: ended
  EXPECT_EQ(linker.expected_positions(7).size(), 1u);
  p.predict = false;  // without prediction: the last position
  Linker still(p);
  still.add_frame(frame_of(0, {{10.0, 20.0}}));
  still.add_frame(frame_of(1, {{12.0, 20.0}}));
  EXPECT_DOUBLE_EQ(still.expected_positions(4).at(0).x, 12.0);
}

TEST(TrackingLink, ParticlesEnterAndLeaveWithFreshIncreasingIds) {
  LinkParams p;
  p.search_radius_px = 5;
  p.memory = 2;
  Linker linker(p);
  std::vector<std::int64_t> first_ids;
  for (int f = 0; f < 12; ++f) {
    std::vector<std::pair<double, double>> xy;
    if (f <= 5) xy.push_back({100.0, 100.0 + f});  // A: frames 0..5
    if (f >= 3) xy.push_back({200.0, 50.0 + f});   // B: from frame 3
    if (f >= 8) xy.push_back({300.0, 10.0 - f});   // C: from frame 8
    const auto rows = linker.add_frame(frame_of(f, xy));
    ASSERT_EQ(rows.size(), xy.size());
    if (f == 0 || f == 3 || f == 8) first_ids.push_back(rows.back().particle);
    if (f == 7) {
      EXPECT_EQ(linker.active_tracks(), 2u);  // A still in memory (missed 6, 7)
      EXPECT_TRUE(linker.drain_finished().empty());
    }
    if (f == 8) {
      EXPECT_EQ(linker.active_tracks(), 2u);  // A ended (missed 3 > memory), C started
      const PixelTracks a = linker.drain_finished();
      ASSERT_EQ(a.size(), 6u);
      for (const auto& r : a) EXPECT_EQ(r.particle, 0);
    }
  }
  EXPECT_EQ(first_ids, (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(linker.tracks_started(), 3);
  const PixelTracks rest = linker.finish();
  EXPECT_EQ(rest.size(), 9u + 4u);  // B frames 3..11, C frames 8..11
  EXPECT_TRUE(std::is_sorted(rest.begin(), rest.end(), [](const auto& a, const auto& b) {
    return std::tie(a.frame, a.particle) < std::tie(b.frame, b.particle);
  }));
}

TEST(TrackingLink, PredictionUsesFrameNumbers) {
  // x = 2.5 px per frame NUMBER, source frames 0, 2, 4, 5, 6, 8. At frame 5
  // the true position is 12.5; a prediction per input step would say 15, where
  // a decoy sits at 16 (1 px off). Predicting per frame number (12.5) keeps the
  // particle; the decoy is 3.5 px away.
  std::vector<FrameDetections> frames;
  for (int f : {0, 2, 4, 5, 6, 8}) {
    std::vector<std::pair<double, double>> xy = {{2.5 * f, 0.0}};
    if (f == 5) xy.push_back({16.0, 0.0});
    frames.push_back(frame_of(f, xy));
  }
  LinkParams p;
  p.search_radius_px = 5.5;
  const PixelTracks t = link(frames, p);
  const auto tracks = by_id(t);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks.at(0).size(), 6u);
  for (const auto& r : tracks.at(0)) EXPECT_DOUBLE_EQ(r.x, 2.5 * static_cast<double>(r.frame));
}

TEST(TrackingLink, GridAndBruteForceGiveIdenticalLinks) {
  // Random walkers at random density (with a few far outliers that force the
  // grid's cell to grow): the grid search must find exactly the same pairs.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 300), step(-4, 4);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<std::pair<double, double>> pos(200 + 100 * trial);
    for (auto& q : pos) q = {u(rng), u(rng)};
    std::vector<FrameDetections> frames;
    for (int f = 0; f < 20; ++f) {
      std::vector<std::pair<double, double>> xy;
      for (auto& q : pos) {
        q.first += step(rng), q.second += step(rng);
        if (u(rng) > 3) xy.push_back(q);  // ~1% missing
      }
      if (trial % 2) xy.push_back({1e6 * (f + 1), -3e5});
      frames.push_back(frame_of(f, xy));
    }
    LinkParams p;
    p.search_radius_px = 7;
    const PixelTracks grid = link(frames, p);
    p.candidate_search = LinkParams::CandidateSearch::brute_force;
    const PixelTracks brute = link(frames, p);
    ASSERT_EQ(grid.size(), brute.size());
    for (std::size_t i = 0; i < grid.size(); ++i) {
      ASSERT_EQ(grid[i].frame, brute[i].frame);
      ASSERT_EQ(grid[i].particle, brute[i].particle) << "trial " << trial << " row " << i;
      ASSERT_EQ(grid[i].x, brute[i].x);
    }
  }
}

TEST(TrackingLink, MinTrackLengthDropsShortTracks) {
  LinkParams p;
  p.min_track_length = 3;
  std::vector<FrameDetections> frames;
  for (int f = 0; f < 5; ++f) {
    std::vector<std::pair<double, double>> xy = {{10.0, 10.0 + f}};
    if (f >= 3) xy.push_back({100.0, 100.0});  // only 2 points
    frames.push_back(frame_of(f, xy));
  }
  const PixelTracks t = link(frames, p);
  EXPECT_EQ(t.size(), 5u);
  for (const auto& r : t) EXPECT_EQ(r.particle, 0);
}

TEST(TrackingLink, BadInputThrowsNamingTheFrame) {
  Linker linker(LinkParams{});
  linker.add_frame(frame_of(5, {{1, 1}}));
  try {
    linker.add_frame(frame_of(5, {{1, 1}}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(linker.add_frame(frame_of(6, {{std::nan(""), 1}})), InputError);
  LinkParams bad;
  bad.search_radius_px = 0;
  EXPECT_THROW(Linker{bad}, ConfigError);
}

TEST(TrackingLinkParams, RadiusFromMaxSpeed) {
  calib::Calibration c;  // 0.26 mm/px, 500 fps
  const Config cfg = Config::parse("[link]\nmax_speed_mm_s = 520\nmemory = 1\npredict = false\n", "t.toml");
  const LinkParams p = link_params(cfg, c);
  // 520 mm/s / 500 fps = 1.04 mm/frame = 4 px/frame, plus the 1 px margin.
  EXPECT_NEAR(p.search_radius_px, 4.0 + kSpeedRadiusMarginPx, 1e-12);
  EXPECT_EQ(p.memory, 1);
  EXPECT_FALSE(p.predict);
  const LinkParams q =
      link_params(Config::parse("[link]\nmax_speed_mm_s = 520\nsearch_radius_px = 9\n", "t.toml"), c);
  EXPECT_EQ(q.search_radius_px, 9.0);  // explicit radius overrides
  const LinkParams d = link_params(Config{}, c);
  EXPECT_EQ(d.search_radius_px, 6.0);
  EXPECT_EQ(d.memory, 2);
}

TEST(TrackingLinkParams, ErrorsNameKeyAndValue) {
  calib::Calibration c;
  auto message = [&](const std::string& toml) {
    try {
      link_params(Config::parse(toml, "t.toml"), c);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string m1 = message("[link]\nsearch_radius_px = -2\n");
  EXPECT_NE(m1.find("link.search_radius_px"), std::string::npos) << m1;
  EXPECT_NE(m1.find("-2"), std::string::npos) << m1;
  const std::string m2 = message("[link]\nmemory = -1\n");
  EXPECT_NE(m2.find("link.memory"), std::string::npos) << m2;
  EXPECT_NE(m2.find("-1"), std::string::npos) << m2;
  const std::string m3 = message("[link]\nradius = 3\n");
  EXPECT_NE(m3.find("link.radius"), std::string::npos) << m3;
  const std::string m4 = message("[link]\npredict = 3\n");
  EXPECT_NE(m4.find("link.predict"), std::string::npos) << m4;
}

TEST(TrackingFilter, MinLengthAndJumpSplit) {
  // Track 0: steady 2 px/frame, then a 10 px jump at frame 4 (a wrong link).
  PixelTracks t;
  for (int f = 0; f < 7; ++f) {
    const double x = 2.0 * f + (f >= 4 ? 10.0 : 0.0);
    t.push_back({f, 0, x, 0, 12, 1});
    if (f < 2) t.push_back({f, 1, 50, 50, 12, 1});
  }
  std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) {
    return std::tie(a.frame, a.particle) < std::tie(b.frame, b.particle);
  });
  EXPECT_EQ(filter_min_length(t, 3).size(), 7u);
  const PixelTracks s = split_at_jumps(t, 3.0);  // the jump is a 10 px/frame^2 change
  ASSERT_EQ(s.size(), t.size());
  for (const auto& r : s) {
    if (r.particle == 1) continue;
    EXPECT_EQ(r.particle, r.frame >= 4 ? 2 : 0) << "frame " << r.frame;
  }
  EXPECT_THROW(split_at_jumps(t, 0.0), ConfigError);
}

TEST(TrackingLink, DuplicateDetectionNeitherSplitsNorDoublesATrack) {
  // One particle moving +2 px/frame; in frame 3 the detector reports it twice
  // (0.4 px apart, as an unsuppressed duplicate would be). With prediction
  // (the default) the track takes the nearer one and goes on with one id: in
  // frame 4 its prediction (18) is exact while the duplicate's one-point track
  // has no velocity (16.4, 1.6 px off). The duplicate stays a one-point track
  // (dropped by min_track_length); no track holds two points of one frame.
  std::vector<FrameDetections> frames;
  for (int f = 0; f < 9; ++f) {
    const double x = 10.0 + 2 * f;
    frames.push_back(f == 3 ? frame_of(f, {{x + 0.4, 10.0}, {x, 10.0}}) : frame_of(f, {{x, 10.0}}));
  }
  LinkParams p;
  p.search_radius_px = 3;
  p.memory = 1;
  const PixelTracks t = link(frames, p);
  const std::int64_t main_id = id_at(t, 0, 10.0, 10.0);
  ASSERT_GE(main_id, 0);
  for (int f = 0; f < 9; ++f) EXPECT_EQ(id_at(t, f, 10.0 + 2 * f, 10.0), main_id) << "frame " << f;
  const auto tracks = by_id(t);
  for (const auto& [id, pts] : tracks)
    for (std::size_t k = 1; k < pts.size(); ++k) EXPECT_LT(pts[k - 1].frame, pts[k].frame) << "track " << id;
  const std::int64_t dup = id_at(t, 3, 16.4, 10.0);
  ASSERT_GE(dup, 0);
  EXPECT_NE(dup, main_id);
  EXPECT_EQ(tracks.at(dup).size(), 1u);
  EXPECT_EQ(t.size(), 10u);  // 9 + the duplicate, none lost
  p.min_track_length = 2;
  EXPECT_EQ(link(frames, p).size(), 9u);
}

// The radius for beads of a given size when nothing says how far they move:
// 0.3 diameters, never below the default 6 px.
TEST(TrackingLink, SearchRadiusFromTheBeadSize) {
  EXPECT_DOUBLE_EQ(bead_search_radius_px(45.4), 0.3 * 2 * 45.4);
  EXPECT_DOUBLE_EQ(bead_search_radius_px(12.2), 0.3 * 2 * 12.2);
  EXPECT_DOUBLE_EQ(bead_search_radius_px(5.0), LinkParams{}.search_radius_px);
  EXPECT_DOUBLE_EQ(bead_search_radius_px(std::nan("")), LinkParams{}.search_radius_px);
  EXPECT_DOUBLE_EQ(bead_search_radius_px(-3.0), LinkParams{}.search_radius_px);
}

// A particle moving 15 px per frame: one track with a 20 px radius set before
// the first track, broken at every frame with the default 6 px. The radius is
// refused once a track has started, and when it is not a positive number.
TEST(TrackingLink, SearchRadiusSetBeforeTheFirstTrackOnly) {
  std::vector<FrameDetections> frames;
  for (int f = 0; f < 6; ++f) frames.push_back(frame_of(f, {{10.0 + 15 * f, 50.0}}));
  Linker narrow{LinkParams{}};
  for (const auto& f : frames) narrow.add_frame(f);
  EXPECT_EQ(by_id(narrow.finish()).size(), frames.size());

  Linker wide{LinkParams{}};
  wide.add_frame(frame_of(0, {}));  // an empty first frame starts no track: still settable
  EXPECT_THROW(wide.set_search_radius_px(0.0), ConfigError);
  EXPECT_THROW(wide.set_search_radius_px(std::nan("")), ConfigError);
  wide.set_search_radius_px(20.0);
  EXPECT_DOUBLE_EQ(wide.search_radius_px(), 20.0);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    FrameDetections f = frames[k];
    f.frame = static_cast<std::int64_t>(k);
    wide.add_frame(f);
  }
  EXPECT_THROW(wide.set_search_radius_px(30.0), std::logic_error);
  EXPECT_EQ(by_id(wide.finish()).size(), 1u);
}
