// Image folder frame source: depth kept, natural order, channels, bad input.
#include <opencv2/imgcodecs.hpp>

#include "ptv/core/error.hpp"
#include "ptv/io/frames.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace ptv::io;
using ptv::io::test::message_of;
using ptv::io::test::scratch;

namespace {

/// A deterministic image whose every pixel encodes (frame, row, col), so any
/// reordering, flip or depth change is visible.
cv::Mat pattern(int frame, int rows, int cols, int type) {
  cv::Mat m(rows, cols, type);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const int v = frame * 37 + i * 11 + j * 3;
      if (type == CV_8U) m.at<std::uint8_t>(i, j) = static_cast<std::uint8_t>(v % 256);
      else m.at<std::uint16_t>(i, j) = static_cast<std::uint16_t>((v * 257 + 1) % 65536);
    }
  return m;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

std::vector<Frame> read_all(FrameSource& s) {
  std::vector<Frame> out;
  Frame f;
  while (s.next(f)) {
    out.push_back(f);
    f.image = cv::Mat();  // the source must hand out a fresh image each time
  }
  return out;
}

}  // namespace

TEST(NaturalOrder, DigitRunsCompareAsNumbers) {
  EXPECT_TRUE(natural_less("f2.png", "f10.png"));
  EXPECT_FALSE(natural_less("f10.png", "f2.png"));
  EXPECT_TRUE(natural_less("a9b", "a10a"));
  EXPECT_TRUE(natural_less("img_1_5", "img_1_40"));
  EXPECT_TRUE(natural_less("f2", "f02"));  // equal value: fewer zeros first, still a strict order
  EXPECT_FALSE(natural_less("f02", "f2"));
  EXPECT_FALSE(natural_less("same", "same"));
  EXPECT_TRUE(natural_less("abc", "abcd"));
  EXPECT_TRUE(natural_less("99999999999999999999998", "99999999999999999999999"));  // no integer overflow
}

class ImageFolderRoundTrip : public ::testing::TestWithParam<std::tuple<int, std::string>> {};

TEST_P(ImageFolderRoundTrip, BitExactInNaturalOrderIgnoringOtherFiles) {
  const auto [type, ext] = GetParam();
  const auto dir = scratch("folder");
  // Names chosen so that plain string order differs from natural order.
  const std::vector<int> numbers = {10, 2, 1, 33, 9};
  for (int n : numbers) ASSERT_TRUE(cv::imwrite((dir / ("f" + std::to_string(n) + ext)).string(), pattern(n, 12, 17, type)));
  ptv::io::test::write_bytes(dir / "notes.txt", "not an image");
  ptv::io::test::write_bytes(dir / ".hidden.png", "junk");
  fs::create_directories(dir / "sub.png");  // a folder with an image-like name is skipped

  auto source = open_frames(dir);
  EXPECT_EQ(source->info().kind, "image-folder");
  EXPECT_EQ(source->info().width, 17);
  EXPECT_EQ(source->info().height, 12);
  EXPECT_EQ(source->info().bit_depth, type == CV_8U ? 8 : 16);
  EXPECT_EQ(source->info().frame_count, 5);
  EXPECT_FALSE(source->info().fps.has_value());
  const auto frames = read_all(*source);
  const std::vector<int> expected = {1, 2, 9, 10, 33};
  ASSERT_EQ(frames.size(), expected.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].index, expected[i]);  // the number in the file name
    EXPECT_EQ(frames[i].origin, "f" + std::to_string(expected[i]) + ext);
    EXPECT_TRUE(identical(frames[i].image, pattern(expected[i], 12, 17, type))) << frames[i].origin;
  }
}

INSTANTIATE_TEST_SUITE_P(DepthsAndFormats, ImageFolderRoundTrip,
                         ::testing::Values(std::make_tuple(CV_8U, std::string(".png")),
                                           std::make_tuple(CV_16U, std::string(".png")),
                                           std::make_tuple(CV_8U, std::string(".tif")),
                                           std::make_tuple(CV_16U, std::string(".tiff"))));

TEST(ImageFolder, ColourChannelSelectionUsesBgrOrder) {
  const auto dir = scratch("colour");
  cv::Mat bgr(4, 5, CV_8UC3, cv::Scalar(10, 100, 200));  // B=10, G=100, R=200
  ASSERT_TRUE(cv::imwrite((dir / "c0.png").string(), bgr));
  auto value_of = [&](const std::string& channel) {
    FrameSourceOptions o;
    o.channel = channel;
    auto s = open_frames(dir, o);
    Frame f;
    EXPECT_TRUE(s->next(f));
    EXPECT_EQ(f.image.type(), CV_8U);
    return static_cast<int>(f.image.at<std::uint8_t>(2, 3));
  };
  EXPECT_EQ(value_of("blue"), 10);
  EXPECT_EQ(value_of("green"), 100);
  EXPECT_EQ(value_of("red"), 200);
  // OpenCV grey: 0.299 R + 0.587 G + 0.114 B = 59.8 + 58.7 + 1.14 = 119.64 -> 120
  EXPECT_EQ(value_of("grey"), 120);
  EXPECT_NE(message_of<ptv::ConfigError>([&] { value_of("purple"); }).find("purple"), std::string::npos);
}

TEST(ImageFolder, SixteenBitColourKeepsDepth) {
  const auto dir = scratch("colour16");
  cv::Mat bgr(3, 3, CV_16UC3, cv::Scalar(1000, 20000, 60000));
  ASSERT_TRUE(cv::imwrite((dir / "a.png").string(), bgr));
  FrameSourceOptions o;
  o.channel = "red";
  auto s = open_frames(dir, o);
  Frame f;
  ASSERT_TRUE(s->next(f));
  EXPECT_EQ(f.image.type(), CV_16U);
  EXPECT_EQ(f.image.at<std::uint16_t>(1, 1), 60000);
  EXPECT_EQ(s->info().bit_depth, 16);
}

TEST(ImageFolder, Selection) {
  const auto dir = scratch("sel");
  for (int n = 0; n < 10; ++n) ASSERT_TRUE(cv::imwrite((dir / ("s" + std::to_string(n) + ".png")).string(), pattern(n, 4, 4, CV_8U)));
  FrameSourceOptions o;
  o.selection.first = 2;
  o.selection.last = 9;  // 2, 5, 8: the last selected frame is 8, not 9
  o.selection.step = 3;
  auto s = open_frames(dir, o);
  EXPECT_EQ(s->info().frame_count, 3);
  EXPECT_EQ(s->info().last_origin, "s8.png");
  const auto frames = read_all(*s);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].index, 2);
  EXPECT_EQ(frames[1].index, 5);
  EXPECT_EQ(frames[2].index, 8);
  EXPECT_TRUE(identical(frames[1].image, pattern(5, 4, 4, CV_8U)));

  o.selection = {};
  o.selection.first = 10;
  auto past = message_of<ptv::ConfigError>([&] { open_frames(dir, o); });
  EXPECT_NE(past.find("first frame 10 is past the end"), std::string::npos) << past;
  EXPECT_NE(past.find("10 frames"), std::string::npos) << past;
  o.selection = {};
  o.selection.last = 10;
  EXPECT_NE(message_of<ptv::ConfigError>([&] { open_frames(dir, o); }).find("last frame 10"), std::string::npos);
  o.selection = {};
  o.selection.step = 0;
  EXPECT_NE(message_of<ptv::ConfigError>([&] { open_frames(dir, o); }).find("step"), std::string::npos);
  o.selection = {};
  o.selection.first = 5;
  o.selection.last = 4;
  EXPECT_NE(message_of<ptv::ConfigError>([&] { open_frames(dir, o); }).find("before first"), std::string::npos);
  o.selection = {};
  o.selection.first = -1;
  EXPECT_NE(message_of<ptv::ConfigError>([&] { open_frames(dir, o); }).find(">= 0"), std::string::npos);
}

TEST(ImageFolder, EmptyFolderNamesTheFolder) {
  const auto dir = scratch("empty");
  ptv::io::test::write_bytes(dir / "readme.txt", "x");
  const auto m = message_of<ptv::InputError>([&] { open_frames(dir); });
  EXPECT_NE(m.find(dir.string()), std::string::npos) << m;
  EXPECT_NE(m.find("no image files"), std::string::npos) << m;
}

TEST(ImageFolder, MissingPathIsNamed) {
  const auto m = message_of<ptv::InputError>([&] { open_frames("/nonexistent/frames_dir"); });
  EXPECT_NE(m.find("/nonexistent/frames_dir"), std::string::npos) << m;
}

TEST(ImageFolder, CorruptImageNamesTheFile) {
  const auto dir = scratch("corrupt");
  ASSERT_TRUE(cv::imwrite((dir / "a1.png").string(), pattern(1, 5, 5, CV_8U)));
  ptv::io::test::write_bytes(dir / "a2.png", "\x89PNG\r\n\x1a\n this is not really a png");
  auto s = open_frames(dir);
  Frame f;
  ASSERT_TRUE(s->next(f));
  const auto m = message_of<ptv::InputError>([&] { s->next(f); });
  EXPECT_NE(m.find("a2.png"), std::string::npos) << m;
  // Corrupt first image: reported at open.
  const auto dir2 = scratch("corrupt_first");
  ptv::io::test::write_bytes(dir2 / "b.tif", "II*\0garbage");
  EXPECT_NE(message_of<ptv::InputError>([&] { open_frames(dir2); }).find("b.tif"), std::string::npos);
}

TEST(ImageFolder, MixedSizesNameFileAndBothSizes) {
  const auto dir = scratch("sizes");
  ASSERT_TRUE(cv::imwrite((dir / "m1.png").string(), pattern(1, 6, 8, CV_8U)));
  ASSERT_TRUE(cv::imwrite((dir / "m2.png").string(), pattern(2, 7, 8, CV_8U)));
  auto s = open_frames(dir);
  Frame f;
  ASSERT_TRUE(s->next(f));
  const auto m = message_of<ptv::InputError>([&] { s->next(f); });
  EXPECT_NE(m.find("m2.png"), std::string::npos) << m;
  EXPECT_NE(m.find("8x7"), std::string::npos) << m;
  EXPECT_NE(m.find("8x6"), std::string::npos) << m;
  EXPECT_NE(m.find("m1.png"), std::string::npos) << m;
}

TEST(ImageFolder, MixedBitDepthIsRefused) {
  const auto dir = scratch("depths");
  ASSERT_TRUE(cv::imwrite((dir / "d1.png").string(), pattern(1, 6, 8, CV_8U)));
  ASSERT_TRUE(cv::imwrite((dir / "d2.png").string(), pattern(2, 6, 8, CV_16U)));
  auto s = open_frames(dir);
  Frame f;
  ASSERT_TRUE(s->next(f));
  const auto m = message_of<ptv::InputError>([&] { s->next(f); });
  EXPECT_NE(m.find("d2.png"), std::string::npos) << m;
  EXPECT_NE(m.find("mixed bit depth"), std::string::npos) << m;
}

TEST(ImageFolder, FrameNumbersFollowTheFileNames) {
  const auto dir = scratch("numbered");
  // A recording saved from frame 300, every second frame, plus one name of another pattern.
  for (int n : {300, 302, 304, 306})
    ASSERT_TRUE(cv::imwrite((dir / ("frame_" + std::string(n < 1000 ? "000" : "00") + std::to_string(n) + ".png")).string(),
                            pattern(n, 4, 5, CV_8U)));
  auto frames = read_all(*open_frames(dir));
  ASSERT_EQ(frames.size(), 4u);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].index, 300 + 2 * static_cast<std::int64_t>(k));
    EXPECT_TRUE(identical(frames[k].image, pattern(300 + 2 * static_cast<int>(k), 4, 5, CV_8U)));
  }
  // --frames selects by those numbers: 302..306, every 4th number from 302 -> 302, 306.
  FrameSourceOptions o;
  o.selection.first = 302;
  o.selection.step = 4;
  auto s = open_frames(dir, o);
  EXPECT_EQ(s->info().frame_count, 2);
  EXPECT_EQ(s->info().last_origin, "frame_000306.png");
  frames = read_all(*s);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].index, 302);
  EXPECT_EQ(frames[1].index, 306);
  o.selection = {};
  o.selection.first = 0;
  o.selection.last = 299;
  auto m = message_of<ptv::ConfigError>([&] { open_frames(dir, o); });
  EXPECT_NE(m.find("selects no frame"), std::string::npos) << m;
  EXPECT_NE(m.find("300..306"), std::string::npos) << m;
  o.selection = {};
  o.selection.first = 307;
  m = message_of<ptv::ConfigError>([&] { open_frames(dir, o); });
  EXPECT_NE(m.find("first frame 307 is past the end"), std::string::npos) << m;

  // One name without a number: positions 0, 1, ... in natural order, and the description says why.
  ASSERT_TRUE(cv::imwrite((dir / "background.png").string(), pattern(1, 4, 5, CV_8U)));
  s = open_frames(dir);
  EXPECT_NE(s->info().description.find("background.png has no number"), std::string::npos) << s->info().description;
  frames = read_all(*s);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames[0].origin, "background.png");
  EXPECT_EQ(frames[4].index, 4);
}

TEST(ImageFolder, RepeatedFrameNumbersFallBackToPositions) {
  const auto dir = scratch("repeated");
  ASSERT_TRUE(cv::imwrite((dir / "cam1_0007.png").string(), pattern(1, 3, 3, CV_8U)));
  ASSERT_TRUE(cv::imwrite((dir / "cam2_0007.png").string(), pattern(2, 3, 3, CV_8U)));
  auto s = open_frames(dir);
  EXPECT_NE(s->info().description.find("carry the same number 7"), std::string::npos) << s->info().description;
  const auto frames = read_all(*s);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].index, 0);
  EXPECT_EQ(frames[1].index, 1);
}
