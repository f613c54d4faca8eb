// Video through OpenCV videoio, on the real clip from particletracker (see
// tests/io/data/README.md for its licence).
#include "ptv/core/error.hpp"
#include "ptv/io/frames.hpp"
#include "test_util.hpp"

using namespace ptv::io;

namespace {
const std::filesystem::path kClip = std::filesystem::path(PTV_SOURCE_DIR) / "tests/io/data/discs.mp4";
}

TEST(Video, RealClipOpensWithSizeAndCount) {
  ASSERT_TRUE(std::filesystem::exists(kClip)) << kClip;
  auto s = open_frames(kClip);
  EXPECT_EQ(s->info().kind, "video");
  EXPECT_EQ(s->info().width, 1280);
  EXPECT_EQ(s->info().height, 960);
  EXPECT_EQ(s->info().bit_depth, 8);
  ASSERT_TRUE(s->info().fps.has_value());
  EXPECT_GT(*s->info().fps, 0);
  Frame f;
  std::int64_t n = 0;
  while (s->next(f)) {
    ASSERT_EQ(f.image.type(), CV_8U);
    ASSERT_EQ(f.image.cols, 1280);
    EXPECT_EQ(f.index, n);
    ++n;
  }
  EXPECT_GE(n, 50);
  EXPECT_LE(n, 70);
  EXPECT_EQ(n, s->info().frame_count) << "frames decoded vs container count";
}

TEST(Video, SelectionStepsThroughFrames) {
  auto all = open_frames(kClip);
  std::vector<cv::Mat> frames;
  Frame f;
  while (all->next(f) && frames.size() < 12) frames.push_back(f.image.clone());
  FrameSourceOptions o;
  o.selection.first = 3;
  o.selection.last = 11;
  o.selection.step = 4;
  auto s = open_frames(kClip, o);
  EXPECT_EQ(s->info().frame_count, 3);
  EXPECT_EQ(s->info().last_origin, "discs.mp4#11");
  for (int k : {3, 7, 11}) {
    ASSERT_TRUE(s->next(f));
    EXPECT_EQ(f.index, k);
    EXPECT_EQ(f.origin, "discs.mp4#" + std::to_string(k));
    EXPECT_EQ(cv::norm(f.image, frames[static_cast<std::size_t>(k)], cv::NORM_INF), 0.0) << k;
  }
  EXPECT_FALSE(s->next(f));
  o.selection = {};
  o.selection.first = 100000;
  EXPECT_THROW(open_frames(kClip, o), ptv::ConfigError);
}

TEST(Video, NotAVideoIsNamed) {
  const auto dir = ptv::io::test::scratch("notvideo");
  ptv::io::test::write_bytes(dir / "x.mp4", "definitely not a video");
  const auto m = ptv::io::test::message_of<ptv::InputError>([&] { open_frames(dir / "x.mp4"); });
  EXPECT_NE(m.find("x.mp4"), std::string::npos) << m;
}
