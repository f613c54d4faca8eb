// Tracks CSV: exact round trip (%.17g) and malformed-file errors.
#include <cstring>
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/io/tracks_csv.hpp"
#include "test_util.hpp"

using namespace ptv;
using namespace ptv::io;
using ptv::io::test::message_of;
using ptv::io::test::scratch;
using ptv::io::test::write_bytes;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Values with full 53-bit mantissas and awkward magnitudes.
void random_tables(PixelTracks& px, Trajectories& phys) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::int64_t f = 0; f < 20; ++f)
    for (std::int64_t id = 0; id < 7; id += 1 + (f % 2)) {
      PixelTrackPoint p;
      p.frame = f;
      p.particle = id;
      p.x = 832 * (u(rng) + 1) / 2;
      p.y = 1e-300 * u(rng) + 440 * (u(rng) + 1);
      p.r = 12.2 + u(rng) * 1e-9;
      px.push_back(p);
      TrajectoryPoint q;
      q.frame = f;
      q.id = id;
      q.time_s = static_cast<double>(f) / 491.3;
      q.x_mm = 0.26 * p.x - 108.1 + 1e-17 * u(rng);
      q.y_mm = -0.26 * p.y;
      phys.points.push_back(q);
    }
  px.front().x = -0.0;  // sign of zero survives
  px.back().y = 5e-324;  // a subnormal survives
}

}  // namespace

TEST(TracksCsv, RoundTripIsBitExact) {
  PixelTracks px;
  Trajectories phys;
  random_tables(px, phys);
  const auto dir = scratch("rt");
  write_tracks_csv(dir / "t.csv", px, &phys);
  const auto back = read_tracks_csv(dir / "t.csv");
  ASSERT_EQ(back.pixels.size(), px.size());
  ASSERT_TRUE(back.physical.has_value());
  ASSERT_EQ(back.physical->points.size(), px.size());
  for (std::size_t i = 0; i < px.size(); ++i) {
    EXPECT_EQ(back.pixels[i].frame, px[i].frame);
    EXPECT_EQ(back.pixels[i].particle, px[i].particle);
    EXPECT_TRUE(same_bits(back.pixels[i].x, px[i].x)) << i;
    EXPECT_TRUE(same_bits(back.pixels[i].y, px[i].y)) << i;
    EXPECT_TRUE(same_bits(back.pixels[i].r, px[i].r)) << i;
    const auto& a = back.physical->points[i];
    const auto& b = phys.points[i];
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_EQ(a.id, b.id);
    EXPECT_TRUE(same_bits(a.time_s, b.time_s)) << i;
    EXPECT_TRUE(same_bits(a.x_mm, b.x_mm)) << i;
    EXPECT_TRUE(same_bits(a.y_mm, b.y_mm)) << i;
  }
  // Mean interval over the table: 19 frame steps over 19/491.3 s.
  EXPECT_NEAR(back.physical->frame_interval_s, 1 / 491.3, 1e-15);
  const std::string text = ptv::read_text(dir / "t.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), "frame,particle,x,y,r,time_s,x_mm,y_mm");
}

TEST(TracksCsv, PixelOnlyHeader) {
  PixelTracks px = {{0, 3, 1.5, 2.5, 12, 0.9}, {1, 3, 1.75, 2.25, 12, 0.8}};
  const auto dir = scratch("px");
  write_tracks_csv(dir / "p.csv", px);
  const std::string text = ptv::read_text(dir / "p.csv");
  EXPECT_EQ(text, "frame,particle,x,y,r\n0,3,1.5,2.5,12\n1,3,1.75,2.25,12\n");
  const auto back = read_tracks_csv(dir / "p.csv");
  EXPECT_FALSE(back.physical.has_value());
  ASSERT_EQ(back.pixels.size(), 2u);
  EXPECT_EQ(back.pixels[1].x, 1.75);
}

TEST(TracksCsv, ReadsColumnsByNameAndTrackpyStyleFloats) {
  const auto dir = scratch("order");
  write_bytes(dir / "o.csv", "y,x,frame,particle,r,mass\r\n2.5,1.5,0,4.0,11,100\r\n\r\n# comment\n3.5,1.25,1,4,11,99\n");
  const auto back = read_tracks_csv(dir / "o.csv");
  ASSERT_EQ(back.pixels.size(), 2u);
  EXPECT_EQ(back.pixels[0].particle, 4);
  EXPECT_EQ(back.pixels[0].x, 1.5);
  EXPECT_EQ(back.pixels[1].y, 3.5);
}

TEST(TracksCsv, NonParallelPhysicalIsRefused) {
  PixelTracks px = {{0, 1, 1, 1, 1, 0}, {0, 2, 1, 1, 1, 0}};
  Trajectories phys;
  phys.points = {{0, 0.0, 1, 0, 0, 0}, {0, 0.0, 3, 0, 0, 0}};
  const auto dir = scratch("np");
  const auto m = message_of<InputError>([&] { write_tracks_csv(dir / "n.csv", px, &phys); });
  EXPECT_NE(m.find("not parallel"), std::string::npos) << m;
  EXPECT_FALSE(std::filesystem::exists(dir / "n.csv"));
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "temporary left behind";
  px[0].x = std::nan("");
  phys.points.resize(1);
  px.resize(1);
  EXPECT_THROW(write_tracks_csv(dir / "n.csv", px), InputError);
}

TEST(TracksCsv, MalformedFilesNameLineAndColumn) {
  const auto dir = scratch("bad");
  auto error_of = [&](const std::string& name, const std::string& content) {
    write_bytes(dir / name, content);
    return message_of<InputError>([&] { read_tracks_csv(dir / name); });
  };
  auto m = error_of("cells.csv", "frame,particle,x,y,r\n0,1,2,3,4\n1,1,2,3\n");
  EXPECT_NE(m.find("cells.csv:3"), std::string::npos) << m;
  EXPECT_NE(m.find("4 cells"), std::string::npos) << m;

  m = error_of("num.csv", "frame,particle,x,y,r\n0,1,2,3,4\n1,1,2,abc,4\n");
  EXPECT_NE(m.find("num.csv:3"), std::string::npos) << m;
  EXPECT_NE(m.find("column 'y'"), std::string::npos) << m;
  EXPECT_NE(m.find("'abc'"), std::string::npos) << m;

  m = error_of("empty_cell.csv", "frame,particle,x,y,r\n0,1,,3,4\n");
  EXPECT_NE(m.find("empty_cell.csv:2"), std::string::npos) << m;
  EXPECT_NE(m.find("column 'x'"), std::string::npos) << m;

  m = error_of("nan.csv", "frame,particle,x,y,r\n0,1,nan,3,4\n");
  EXPECT_NE(m.find("not a finite number"), std::string::npos) << m;

  m = error_of("trailing.csv", "frame,particle,x,y,r\n0,1,2.5x,3,4\n");
  EXPECT_NE(m.find("'2.5x'"), std::string::npos) << m;

  m = error_of("missing.csv", "frame,particle,x,r\n0,1,2,3\n");
  EXPECT_NE(m.find("missing.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("missing column 'y'"), std::string::npos) << m;

  m = error_of("frame.csv", "frame,particle,x,y,r\n0.5,1,2,3,4\n");
  EXPECT_NE(m.find("column 'frame'"), std::string::npos) << m;
  EXPECT_NE(m.find("integer"), std::string::npos) << m;

  m = error_of("half_physical.csv", "frame,particle,x,y,r,time_s\n0,1,2,3,4,0\n");
  EXPECT_NE(m.find("x_mm"), std::string::npos) << m;

  m = error_of("empty.csv", "");
  EXPECT_NE(m.find("empty file"), std::string::npos) << m;

  m = message_of<InputError>([&] { read_tracks_csv(dir / "does_not_exist.csv"); });
  EXPECT_NE(m.find("does_not_exist.csv"), std::string::npos) << m;
}

// The streamed writer, given a table in uneven pieces (some empty, across the
// 1 MB blocks it writes in), writes the bytes write_tracks_csv writes of the
// whole table; nothing is at the path until commit().
TEST(TracksCsv, WriterInPiecesGivesTheWholeTablesBytes) {
  PixelTracks px;
  Trajectories phys;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 800);
  for (std::int64_t f = 0; f < 500; ++f)
    for (std::int64_t id = f; id < f + 40; ++id) {
      px.push_back({f, id, u(rng), u(rng), 12.2, 0.9});
      phys.points.push_back({f, static_cast<double>(f) / 500.0, id, u(rng) - 400, -u(rng), 3.2});
    }
  const auto dir = scratch("pieces");
  write_tracks_csv(dir / "whole.csv", px, &phys);
  const std::string whole = ptv::read_text(dir / "whole.csv");
  ASSERT_GT(whole.size(), 2u << 20) << "the table should span several 1 MB blocks";
  {
    TracksCsvWriter w(dir / "streamed.csv", true);
    std::size_t i = 0;
    for (std::size_t piece = 0; i < px.size(); piece = (piece * 7 + 3) % 1000) {
      const std::size_t n = std::min(piece, px.size() - i);
      w.append(px.data() + i, n, phys.points.data() + i);
      i += n;
      EXPECT_FALSE(std::filesystem::exists(dir / "streamed.csv"));
    }
    EXPECT_EQ(w.rows(), px.size());
    w.commit();
  }
  EXPECT_EQ(ptv::read_text(dir / "streamed.csv"), whole);
}

TEST(TracksCsv, WriterErrorsCountRowsFromTheFirstAndLeaveNoFile) {
  const auto dir = scratch("writer-errors");
  {
    TracksCsvWriter w(dir / "t.csv", false);
    w.append(PixelTracks{{0, 0, 1, 1, 1, 1}, {0, 1, 2, 2, 1, 1}});
    const auto m = message_of<InputError>([&] { w.append(PixelTracks{{1, 0, std::nan(""), 1, 1, 1}}); });
    EXPECT_NE(m.find("row 2 (frame 1, particle 0)"), std::string::npos) << m;
    std::vector<TrajectoryPoint> phys(1);
    EXPECT_THROW(w.append(PixelTracks{{2, 0, 1, 1, 1, 1}}, &phys), InputError);  // no physical columns
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "a writer destroyed before commit() leaves nothing";
  TracksCsvWriter w(dir / "p.csv", true);
  std::vector<TrajectoryPoint> none;
  const auto m = message_of<InputError>([&] { w.append(PixelTracks{{0, 0, 1, 1, 1, 1}}, &none); });
  EXPECT_NE(m.find("0 physical rows for 1 pixel rows"), std::string::npos) << m;
}
