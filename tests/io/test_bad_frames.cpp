// Issue 14.6: corrupt media are named, and refused or skipped visibly
// (FrameSourceOptions::on_bad_frame), never passed on as if they were whole.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <random>

#include "ptv/core/error.hpp"
#include "ptv/io/frames.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace ptv::io;
using ptv::io::test::message_of;
using ptv::io::test::scratch;
using ptv::io::test::write_bytes;

namespace {

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Busy 8-bit image (noise over a gradient), so the JPEG scan is long.
cv::Mat busy(int rows, int cols, int channels, unsigned seed) {
  cv::Mat m(rows, cols, channels == 1 ? CV_8UC1 : CV_8UC3);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, 60);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      for (int c = 0; c < channels; ++c) m.ptr<std::uint8_t>(i)[j * channels + c] = static_cast<std::uint8_t>(i + 2 * j + 30 * c + d(rng));
  return m;
}

/// The JPEG with bytes in the middle of its entropy-coded scan replaced (no
/// 0xFF, so no marker appears): libjpeg decodes it with a "Corrupt JPEG data" warning.
std::string damage_scan(std::string jpeg) {
  const auto sos = jpeg.find("\xFF\xDA");
  EXPECT_NE(sos, std::string::npos);
  const std::size_t header = static_cast<std::size_t>(static_cast<unsigned char>(jpeg[sos + 2]) << 8 |
                                                      static_cast<unsigned char>(jpeg[sos + 3]));
  const std::size_t begin = sos + 2 + header, end = jpeg.size() - 2;  // scan data, before EOI
  for (std::size_t k = begin + (end - begin) / 3; k < begin + (end - begin) / 2; ++k) jpeg[k] = static_cast<char>(0x5A);
  return jpeg;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

}  // namespace

TEST(BadFrames, DamagedJpegThatImreadAcceptsIsRefused) {
  const auto dir = scratch("jpeg");
  std::vector<unsigned char> good;
  ASSERT_TRUE(cv::imencode(".jpg", busy(48, 64, 1, 1), good, {cv::IMWRITE_JPEG_QUALITY, 95}));
  const std::string good_bytes(good.begin(), good.end());
  write_bytes(dir / "f1.jpg", good_bytes);
  write_bytes(dir / "f2.jpg", damage_scan(good_bytes));
  write_bytes(dir / "f3.jpg", good_bytes);
  // The hazard: OpenCV hands out a full-size image for the damaged file.
  const cv::Mat patched = cv::imread((dir / "f2.jpg").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(patched.empty()) << "imread refuses this file itself: the test no longer shows the hazard";
  ASSERT_EQ(patched.size(), cv::Size(64, 48));

  auto s = open_frames(dir);
  Frame f;
  ASSERT_TRUE(s->next(f));
  const auto m = message_of<ptv::InputError>([&] { s->next(f); });
  EXPECT_NE(m.find("f2.jpg"), std::string::npos) << m;
  EXPECT_NE(m.find("orrupt JPEG data"), std::string::npos) << m;
}

TEST(BadFrames, SkipPolicyRecordsTheFrame) {
  const auto dir = scratch("skip");
  std::vector<unsigned char> good;
  ASSERT_TRUE(cv::imencode(".jpg", busy(48, 64, 1, 2), good));
  const std::string bytes(good.begin(), good.end());
  write_bytes(dir / "f1.jpg", damage_scan(bytes));  // the first one too: size comes from the next good one
  write_bytes(dir / "f2.jpg", bytes);
  write_bytes(dir / "f3.jpg", bytes.substr(0, bytes.size() / 2));  // truncated
  write_bytes(dir / "f4.png", "\x89PNG\r\n\x1a\n not a png");
  write_bytes(dir / "f5.jpg", bytes);
  FrameSourceOptions o;
  o.on_bad_frame = OnBadFrame::skip;
  auto s = open_frames(dir, o);
  std::vector<std::int64_t> read;
  Frame f;
  while (s->next(f)) read.push_back(f.index);
  EXPECT_EQ(read, (std::vector<std::int64_t>{2, 5}));  // frame numbers from the names f1..f5
  ASSERT_EQ(s->skipped().size(), 3u);
  EXPECT_EQ(s->skipped()[0].origin, "f1.jpg");
  EXPECT_EQ(s->skipped()[1].index, 3);
  EXPECT_EQ(s->skipped()[2].origin, "f4.png");
  EXPECT_NE(s->skipped()[1].reason.find("JPEG"), std::string::npos) << s->skipped()[1].reason;
  // Nothing readable at all: an error even when skipping.
  const auto none = scratch("none");
  write_bytes(none / "a.jpg", damage_scan(bytes));
  EXPECT_NE(message_of<ptv::InputError>([&] { open_frames(none, o); }).find("every selected image"), std::string::npos);
}

TEST(BadFrames, StrictJpegDecodeEqualsImread) {
  // The libjpeg path must give what OpenCV gave before: grey and BGR colour, bit for bit.
  const auto dir = scratch("same");
  for (int channels : {1, 3}) {
    const auto name = dir / ("c" + std::to_string(channels) + ".jpg");
    ASSERT_TRUE(cv::imwrite(name.string(), busy(37, 53, channels, 3)));
    const cv::Mat expected = cv::imread(name.string(), cv::IMREAD_UNCHANGED);
    for (const char* channel : {"grey", "red"}) {
      FrameSourceOptions o;
      o.channel = channel;
      auto s = open_frames(name, o);
      Frame f;
      ASSERT_TRUE(s->next(f));
      cv::Mat want = expected;
      if (channels == 3 && std::string(channel) == "grey") cv::cvtColor(expected, want, cv::COLOR_BGR2GRAY);
      if (channels == 3 && std::string(channel) == "red") cv::extractChannel(expected, want, 2);
      EXPECT_TRUE(identical(f.image, want)) << name << " " << channel;
    }
  }
}

TEST(BadFrames, OnBadFrameParses) {
  EXPECT_EQ(parse_on_bad_frame("skip", "--on-bad-frame"), OnBadFrame::skip);
  EXPECT_EQ(parse_on_bad_frame("error", "--on-bad-frame"), OnBadFrame::error);
  EXPECT_NE(message_of<ptv::ConfigError>([] { parse_on_bad_frame("ignore", "--on-bad-frame"); }).find("'ignore'"),
            std::string::npos);
}

namespace {

/// A 10-frame MJPEG AVI (25 fps) whose frame `bad` has its JPEG payload wiped:
/// FFmpeg cannot decode it, and OpenCV's read() says the video ended there.
fs::path avi_with_bad_frame(const fs::path& dir, int bad) {
  const auto path = dir / "clip.avi";
  {
    cv::VideoWriter w(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(64, 48), true);
    if (!w.isOpened()) return {};
    for (int i = 0; i < 10; ++i) {
      cv::Mat m(48, 64, CV_8UC3, cv::Scalar(20 * i, 100, 200));
      cv::circle(m, {10 + 4 * i, 24}, 6, cv::Scalar(255, 255, 255), -1);
      w.write(m);
    }
  }
  if (bad < 0) return path;
  std::string bytes = read_bytes(path);
  std::size_t at = bytes.find("movi");  // frames are '00dc' chunks after it
  for (int k = 0; k <= bad && at != std::string::npos; ++k) at = bytes.find("00dc", at + 4);
  if (at == std::string::npos) return {};
  const std::size_t size = static_cast<unsigned char>(bytes[at + 4]) | static_cast<unsigned char>(bytes[at + 5]) << 8;
  for (std::size_t k = 0; k < size; ++k) bytes[at + 8 + k] = 0;
  write_bytes(path, bytes);
  return path;
}

std::vector<std::int64_t> indices(FrameSource& s) {
  std::vector<std::int64_t> out;
  Frame f;
  while (s.next(f)) out.push_back(f.index);
  return out;
}

}  // namespace

TEST(BadFrames, VideoFrameThatDoesNotDecodeIsNamed) {
  const auto dir = scratch("video");
  const auto clean = avi_with_bad_frame(dir, -1);
  if (clean.empty()) GTEST_SKIP() << "no FFmpeg MJPEG writer in this OpenCV";
  auto ok = open_frames(clean);
  EXPECT_EQ(indices(*ok), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));

  const auto path = avi_with_bad_frame(dir, 4);
  ASSERT_FALSE(path.empty());
  auto s = open_frames(path);
  Frame f;
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(s->next(f));
  const auto m = message_of<ptv::InputError>([&] { s->next(f); });
  EXPECT_NE(m.find("clip.avi"), std::string::npos) << m;
  EXPECT_NE(m.find("frame 4"), std::string::npos) << m;

  FrameSourceOptions o;
  o.on_bad_frame = OnBadFrame::skip;
  auto skip = open_frames(path, o);
  EXPECT_EQ(indices(*skip), (std::vector<std::int64_t>{0, 1, 2, 3, 5, 6, 7, 8, 9}));  // later frames keep their numbers
  ASSERT_EQ(skip->skipped().size(), 1u);
  EXPECT_EQ(skip->skipped()[0].index, 4);
  EXPECT_EQ(skip->skipped()[0].origin, "clip.avi#4");

  // With a step of 2 (0, 2, 4, 6, 8) the lost frame 4 is skipped and the grid is kept.
  o.selection.first = 0;
  o.selection.step = 2;
  auto stepped = open_frames(path, o);
  EXPECT_EQ(indices(*stepped), (std::vector<std::int64_t>{0, 2, 6, 8}));
  ASSERT_EQ(stepped->skipped().size(), 1u);
  EXPECT_EQ(stepped->skipped()[0].index, 4);
}
