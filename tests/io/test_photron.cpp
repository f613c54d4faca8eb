// Photron .cih/.cihx + .mraw: files written here by an independent writer
// (headers as text, pixels packed by hand) and read back bit-exact.
#include <random>

#include "ptv/core/error.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/io/photron_writer.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace ptv::io;
using ptv::io::test::message_of;
using ptv::io::test::scratch;
using ptv::io::test::write_bytes;

namespace {

/// Frames of random pixel values limited to `bits`.
std::vector<std::vector<std::uint16_t>> random_frames(int n, int w, int h, int bits, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, (1 << bits) - 1);
  std::vector<std::vector<std::uint16_t>> frames(static_cast<std::size_t>(n));
  for (auto& f : frames) {
    f.resize(static_cast<std::size_t>(w * h));
    for (auto& p : f) p = static_cast<std::uint16_t>(d(rng));
    f[0] = static_cast<std::uint16_t>((1 << bits) - 1);  // extremes always present
    f[1] = 0;
  }
  return frames;
}

/// The Photron byte layouts, written out by hand.
std::string pack(const std::vector<std::vector<std::uint16_t>>& frames, int bits) {
  std::string out;
  for (const auto& f : frames) {
    if (bits == 8) {
      for (auto p : f) out.push_back(static_cast<char>(p));
    } else if (bits == 16) {  // little-endian
      for (auto p : f) {
        out.push_back(static_cast<char>(p & 0xFF));
        out.push_back(static_cast<char>(p >> 8));
      }
    } else {  // 12-bit, MSB first: aaaaaaaa aaaabbbb bbbbbbbb
      for (std::size_t i = 0; i < f.size(); i += 2) {
        const unsigned a = f[i], b = f[i + 1];
        out.push_back(static_cast<char>(a >> 4));
        out.push_back(static_cast<char>(((a & 0xF) << 4) | (b >> 8)));
        out.push_back(static_cast<char>(b & 0xFF));
      }
    }
  }
  return out;
}

std::string cih_text(int w, int h, int bits, int frames, double fps, int effective = 0) {
  std::string s = "#Camera Information Header\r\n";
  s += "Date : 2024/01/01\r\nCamera Type : FASTCAM SA4\r\n";
  s += "Record Rate(fps) : " + std::to_string(fps) + "\r\n";
  s += "Shutter Speed(s) : 1/1000\r\nTotal Frame : " + std::to_string(frames) + "\r\n";
  s += "Start Frame : -5\r\nImage Width : " + std::to_string(w) + "\r\nImage Height : " + std::to_string(h) + "\r\n";
  s += "Color Type : Mono\r\nColor Bit : " + std::to_string(bits) + "\r\nFile Format : MRaw\r\n";
  if (effective) s += "EffectiveBit Depth : " + std::to_string(effective) + "\r\nEffectiveBit Side : Lower\r\n";
  s += "Comment Text : a : colon\r\n#END\r\n";
  return s;
}

void expect_frames(FrameSource& s, const std::vector<std::vector<std::uint16_t>>& truth, int w, int h, int type) {
  Frame f;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ASSERT_TRUE(s.next(f)) << "frame " << k;
    EXPECT_EQ(f.index, static_cast<std::int64_t>(k));
    ASSERT_EQ(f.image.type(), type);
    ASSERT_EQ(f.image.cols, w);
    ASSERT_EQ(f.image.rows, h);
    int mismatches = 0;
    for (int i = 0; i < h; ++i)
      for (int j = 0; j < w; ++j) {
        const unsigned got = type == CV_8U ? f.image.at<std::uint8_t>(i, j) : f.image.at<std::uint16_t>(i, j);
        mismatches += got != truth[k][static_cast<std::size_t>(i * w + j)];
      }
    EXPECT_EQ(mismatches, 0) << "frame " << k;
  }
  EXPECT_FALSE(s.next(f));
}

}  // namespace

class PhotronRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(PhotronRoundTrip, CihAndMrawBitExact) {
  const int bits = GetParam();
  const int w = 10, h = 6, n = 4;
  const auto dir = scratch("cih");
  const auto truth = random_frames(n, w, h, bits, 7u + static_cast<unsigned>(bits));
  write_bytes(dir / "run.cih", cih_text(w, h, bits, n, 500));
  write_bytes(dir / "run.mraw", pack(truth, bits));
  auto s = open_frames(dir / "run.cih");
  EXPECT_EQ(s->info().kind, "photron");
  EXPECT_EQ(s->info().width, w);
  EXPECT_EQ(s->info().height, h);
  EXPECT_EQ(s->info().bit_depth, bits);
  ASSERT_TRUE(s->info().fps.has_value());
  EXPECT_DOUBLE_EQ(*s->info().fps, 500.0);
  EXPECT_EQ(s->info().frame_count, n);
  expect_frames(*s, truth, w, h, bits == 8 ? CV_8U : CV_16U);
  // Opening the .mraw finds the header beside it.
  EXPECT_EQ(open_frames(dir / "run.mraw")->info().frame_count, n);
}

INSTANTIATE_TEST_SUITE_P(Depths, PhotronRoundTrip, ::testing::Values(8, 12, 16));

TEST(Photron, TwelveBitPackingByHandKnownBytes) {
  // Two pixels 0xABC, 0x123 -> bytes AB C1 23 (MSB first).
  const auto dir = scratch("known");
  write_bytes(dir / "k.cih", cih_text(2, 1, 12, 1, 1000));
  write_bytes(dir / "k.mraw", std::string("\xAB\xC1\x23", 3));
  auto s = open_frames(dir / "k.cih");
  Frame f;
  ASSERT_TRUE(s->next(f));
  EXPECT_EQ(f.image.at<std::uint16_t>(0, 0), 0xABC);
  EXPECT_EQ(f.image.at<std::uint16_t>(0, 1), 0x123);
  EXPECT_EQ(f.origin, "k.mraw#0");
}

TEST(Photron, SixteenBitWordsWithTwelveEffectiveBits) {
  const auto dir = scratch("eff");
  const auto truth = random_frames(2, 4, 4, 12, 3);
  write_bytes(dir / "e.cih", cih_text(4, 4, 16, 2, 250, 12));
  write_bytes(dir / "e.mraw", pack(truth, 16));
  auto s = open_frames(dir / "e.cih");
  EXPECT_EQ(s->info().bit_depth, 12);
  expect_frames(*s, truth, 4, 4, CV_16U);
}

TEST(Photron, CihxXmlHeader) {
  const auto dir = scratch("cihx");
  const int w = 6, h = 4, n = 3;
  const auto truth = random_frames(n, w, h, 12, 11);
  // A first line that is not XML, then the XML; a decoy <width> outside
  // imageDataInfo/resolution must not be taken.
  const std::string xml =
      "\xEF\xBB\xBF" "CIH header binary junk\n"
      "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\"?>\n"
      "<cih>\n"
      " <fileInfo><date>2024/01/01</date></fileInfo>\n"
      " <deviceInfo><deviceName>FASTCAM Mini</deviceName></deviceInfo>\n"
      " <displayInfo><width>999</width><height>999</height></displayInfo>\n"
      " <recordInfo><recordRate>5000</recordRate><shutterSpeed>10000</shutterSpeed></recordInfo>\n"
      " <frameInfo><totalFrame>3</totalFrame><recordedFrame>3</recordedFrame><startFrame>0</startFrame></frameInfo>\n"
      " <imageDataInfo>\n"
      "  <resolution><width>6</width><height>4</height></resolution>\n"
      "  <colorInfo><type>Mono</type><bit>12</bit></colorInfo>\n"
      "  <effectiveBit><depth>12</depth><side>Lower</side></effectiveBit>\n"
      " </imageDataInfo>\n"
      " <imageFileInfo><fileFormat>MRaw</fileFormat></imageFileInfo>\n"
      "</cih>\n";
  write_bytes(dir / "x.cihx", xml);
  write_bytes(dir / "x.mraw", pack(truth, 12));
  auto s = open_frames(dir / "x.cihx");
  EXPECT_EQ(s->info().width, w);
  EXPECT_EQ(s->info().height, h);
  EXPECT_EQ(s->info().bit_depth, 12);
  EXPECT_EQ(s->info().frame_count, n);
  ASSERT_TRUE(s->info().fps.has_value());
  EXPECT_DOUBLE_EQ(*s->info().fps, 5000.0);
  expect_frames(*s, truth, w, h, CV_16U);

  write_bytes(dir / "bad.cihx", "junk\n<cih><frameInfo><totalFrame>3</totalFrame></frameInfo></cih>");
  write_bytes(dir / "bad.mraw", "");
  const auto m = message_of<ptv::InputError>([&] { open_frames(dir / "bad.cihx"); });
  EXPECT_NE(m.find("bad.cihx"), std::string::npos) << m;
  EXPECT_NE(m.find("width"), std::string::npos) << m;
}

TEST(Photron, TruncatedMrawNamesFileAndBytes) {
  const auto dir = scratch("trunc");
  write_bytes(dir / "t.cih", cih_text(10, 10, 16, 5, 500));
  write_bytes(dir / "t.mraw", std::string(999, '\0'));  // 5 frames need 1000 bytes
  const auto m = message_of<ptv::InputError>([&] { open_frames(dir / "t.cih"); });
  EXPECT_NE(m.find("t.mraw"), std::string::npos) << m;
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  EXPECT_NE(m.find("expected 1000 bytes"), std::string::npos) << m;
  EXPECT_NE(m.find("found 999"), std::string::npos) << m;
}

TEST(Photron, OversizedMrawIsRefused) {
  const auto dir = scratch("big");
  write_bytes(dir / "b.cih", cih_text(10, 10, 8, 2, 500));
  write_bytes(dir / "b.mraw", std::string(300, '\0'));
  const auto m = message_of<ptv::InputError>([&] { open_frames(dir / "b.cih"); });
  EXPECT_NE(m.find("larger than its header"), std::string::npos) << m;
  EXPECT_NE(m.find("expected 200 bytes"), std::string::npos) << m;
}

TEST(Photron, HeaderErrors) {
  const auto dir = scratch("hdr");
  write_bytes(dir / "nomraw.cih", cih_text(4, 4, 8, 1, 500));
  EXPECT_NE(message_of<ptv::InputError>([&] { open_frames(dir / "nomraw.cih"); }).find("nomraw.mraw"), std::string::npos);
  write_bytes(dir / "colour.cih", cih_text(4, 4, 24, 1, 500));
  write_bytes(dir / "colour.mraw", std::string(48, '\0'));
  EXPECT_NE(message_of<ptv::InputError>([&] { open_frames(dir / "colour.cih"); }).find("Color Bit 24"), std::string::npos);
  write_bytes(dir / "nowidth.cih", "Image Height : 4\nColor Bit : 8\nTotal Frame : 1\n");
  write_bytes(dir / "nowidth.mraw", std::string(16, '\0'));
  const auto m = message_of<ptv::InputError>([&] { open_frames(dir / "nowidth.cih"); });
  EXPECT_NE(m.find("nowidth.cih"), std::string::npos) << m;
  EXPECT_NE(m.find("Image Width"), std::string::npos) << m;
  write_bytes(dir / "badnum.cih", "Image Width : four\nImage Height : 4\nColor Bit : 8\nTotal Frame : 1\n");
  write_bytes(dir / "badnum.mraw", std::string(16, '\0'));
  EXPECT_NE(message_of<ptv::InputError>([&] { open_frames(dir / "badnum.cih"); }).find("'four'"), std::string::npos);
}

TEST(Photron, SelectionSeeksFrames) {
  const auto dir = scratch("sel");
  const auto truth = random_frames(7, 4, 2, 12, 5);
  write_bytes(dir / "s.cih", cih_text(4, 2, 12, 7, 500));
  write_bytes(dir / "s.mraw", pack(truth, 12));
  FrameSourceOptions o;
  o.selection.first = 1;
  o.selection.step = 2;
  auto s = open_frames(dir / "s.cih", o);
  EXPECT_EQ(s->info().frame_count, 3);  // 1, 3, 5
  EXPECT_EQ(s->info().last_origin, "s.mraw#5");
  Frame f;
  for (int k : {1, 3, 5}) {
    ASSERT_TRUE(s->next(f));
    EXPECT_EQ(f.index, k);
    EXPECT_EQ(f.image.at<std::uint16_t>(1, 3), truth[static_cast<std::size_t>(k)][7]);
  }
  EXPECT_FALSE(s->next(f));
  o.selection = {};
  o.selection.first = 7;
  EXPECT_NE(message_of<ptv::ConfigError>([&] { open_frames(dir / "s.cih", o); }).find("past the end"), std::string::npos);
}

// ---- Issue 14.8: header sizes are claims; every product is checked ----

TEST(Photron, TotalFrameOverflowIsRefused) {
  // 2 x 2 px x 4611686018427387905 frames: 4 * that wraps to 4 bytes, the size of the .mraw.
  const auto dir = scratch("overflow");
  write_bytes(dir / "o.cih", "Image Width : 2\nImage Height : 2\nColor Bit : 8\nTotal Frame : 4611686018427387905\n");
  write_bytes(dir / "o.mraw", std::string(4, '\0'));
  const auto m = message_of<ptv::InputError>([&] { open_frames(dir / "o.cih"); });
  EXPECT_NE(m.find("o.cih"), std::string::npos) << m;
  EXPECT_NE(m.find("Total Frame 4611686018427387905"), std::string::npos) << m;
}

TEST(Photron, HugeImageSizeIsRefused) {
  // 4294967296 x 4294967296 px: the product wraps to 0, as does an int cast of each side.
  const auto dir = scratch("huge");
  write_bytes(dir / "h.cih", "Image Width : 4294967296\nImage Height : 4294967296\nColor Bit : 8\nTotal Frame : 1\n");
  write_bytes(dir / "h.mraw", "");
  const auto m = message_of<ptv::InputError>([&] { open_frames(dir / "h.cih"); });
  EXPECT_NE(m.find("4294967296x4294967296"), std::string::npos) << m;
  EXPECT_NE(m.find("too large"), std::string::npos) << m;
  // One side within int, the product not: 65536 x 65536 at 16 bits.
  write_bytes(dir / "w.cih", "Image Width : 65536\nImage Height : 65536\nColor Bit : 16\nTotal Frame : 1\n");
  write_bytes(dir / "w.mraw", "");
  EXPECT_NE(message_of<ptv::InputError>([&] { open_frames(dir / "w.cih"); }).find("too large"), std::string::npos);
}

TEST(Photron, ColourBitBeyondIntIsNotTruncated) {
  // 4294967304 = 2^32 + 8 would be "8" after a cast to int.
  const auto dir = scratch("bits");
  write_bytes(dir / "b.cih", "Image Width : 2\nImage Height : 2\nColor Bit : 4294967304\nTotal Frame : 1\n");
  write_bytes(dir / "b.mraw", std::string(4, '\0'));
  const auto m = message_of<ptv::InputError>([&] { open_frames(dir / "b.cih"); });
  EXPECT_NE(m.find("Color Bit"), std::string::npos) << m;
}

// io::PhotronWriter: what it writes reads back bit-exact through open_frames
// (the reader itself is tested above against hand-packed files).
TEST(PhotronWriter, WritesFootageTheReaderReadsBack) {
  for (int bits : {8, 16}) {
    const auto dir = scratch("writer" + std::to_string(bits));
    const auto truth = random_frames(3, 6, 4, bits, 17);
    {
      PhotronWriter w(dir / "run.cih", 6, 4, bits, 1000.0);
      for (const auto& f : truth) {
        cv::Mat m(4, 6, bits == 8 ? CV_8U : CV_16U);
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 6; ++j) {
            const auto v = f[static_cast<std::size_t>(i * 6 + j)];
            if (bits == 8) m.at<std::uint8_t>(i, j) = static_cast<std::uint8_t>(v);
            else m.at<std::uint16_t>(i, j) = v;
          }
        w.add(m);
      }
      EXPECT_FALSE(fs::exists(dir / "run.cih"));  // nothing appears before finish()
      w.finish();
    }
    auto s = open_frames(dir / "run.cih");
    EXPECT_EQ(s->info().frame_count, 3);
    ASSERT_TRUE(s->info().fps);
    EXPECT_EQ(*s->info().fps, 1000.0);
    expect_frames(*s, truth, 6, 4, bits == 8 ? CV_8U : CV_16U);
  }
}

TEST(PhotronWriter, RefusesWrongFramesAndLeavesNothingUnfinished) {
  const auto dir = scratch("writer_bad");
  {
    PhotronWriter w(dir / "bad.cih", 6, 4, 8, 500.0);
    w.add(cv::Mat(4, 6, CV_8U, cv::Scalar(1)));
    const std::string m = message_of<ptv::InputError>([&] { w.add(cv::Mat(5, 6, CV_8U, cv::Scalar(1))); });
    EXPECT_NE(m.find("bad.mraw"), std::string::npos) << m;
    EXPECT_NE(m.find("6x5"), std::string::npos) << m;
    EXPECT_NE(message_of<ptv::InputError>([&] { w.add(cv::Mat(4, 6, CV_16U, cv::Scalar(1))); }).find("8-bit"), std::string::npos);
  }  // never finished
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_THROW(PhotronWriter(dir / "x.cih", 6, 4, 12, 500.0), ptv::ConfigError);
  EXPECT_THROW(PhotronWriter(dir / "x.cih", 6, 4, 8, 0.0), ptv::ConfigError);
}

// Issue 23.13: the .cihx is read by an XML parser: a tag inside a comment, CDATA
// or an attribute is not a field; a document type (entities) is refused.
TEST(Photron, CihxCommentsAreNotFields) {
  const auto dir = scratch("photron_cihx_xml");
  const int w = 4, h = 2, n = 3;
  const auto truth = random_frames(n, w, h, 8, 5);
  const std::string body =
      "<imageDataInfo>\n"
      "  <!-- <resolution><width>208</width><height>440</height></resolution> -->\n"
      "  <resolution><width>4</width><height>2</height></resolution>\n"
      "  <colorInfo><type>Mono</type><bit>8</bit></colorInfo>\n"
      "</imageDataInfo>\n"
      "<frameInfo><totalFrame>3</totalFrame><![CDATA[<totalFrame>99</totalFrame>]]></frameInfo>\n";
  write_bytes(dir / "c.cihx", "junk line\n<cih>\n" + body + "</cih>\n\x01\x02 trailing binary");
  write_bytes(dir / "c.mraw", pack(truth, 8));
  auto s = open_frames(dir / "c.cihx");
  EXPECT_EQ(s->info().width, w);
  EXPECT_EQ(s->info().height, h);
  EXPECT_EQ(s->info().frame_count, n);
  expect_frames(*s, truth, w, h, CV_8U);
  // Entities are never defined or expanded.
  write_bytes(dir / "e.cihx", "x\n<!DOCTYPE cih [<!ENTITY w \"4\">]>\n<cih><imageDataInfo><resolution><width>&w;</width>"
                              "<height>2</height></resolution></imageDataInfo></cih>");
  write_bytes(dir / "e.mraw", "");
  auto m = message_of<ptv::InputError>([&] { open_frames(dir / "e.cihx"); });
  EXPECT_NE(m.find("e.cihx"), std::string::npos) << m;
  write_bytes(dir / "bad.cihx", "x\n<cih><frameInfo><totalFrame>3</frameInfo></cih>");
  write_bytes(dir / "bad.mraw", "");
  m = message_of<ptv::InputError>([&] { open_frames(dir / "bad.cihx"); });
  EXPECT_NE(m.find("not well-formed XML"), std::string::npos) << m;
}

// Issue 23.9, 23.19: a header is read with a bound; bit depth and rate must be possible.
TEST(Photron, HeaderReadIsBoundedAndFieldsChecked) {
  const auto dir = scratch("photron_bounds");
  write_bytes(dir / "big.cih", std::string((1 << 20) + 1, 'x'));
  write_bytes(dir / "big.mraw", "");
  auto m = message_of<ptv::InputError>([&] { open_frames(dir / "big.cih"); });
  EXPECT_NE(m.find("larger than"), std::string::npos) << m;
  write_bytes(dir / "x.mraw", std::string(16 * 2 * 2, '\0'));
  for (const auto& [line, field] : std::vector<std::pair<std::string, std::string>>{
           {"EffectiveBit Depth : 0", "EffectiveBit Depth 0"}, {"EffectiveBit Depth : 17", "EffectiveBit Depth 17"},
           {"Record Rate(fps) : 1e-300", "Record Rate(fps) 1e-300"}}) {
    write_bytes(dir / "x.cih", "Image Width : 16\r\nImage Height : 2\r\nColor Bit : 16\r\nTotal Frame : 1\r\n" + line + "\r\n");
    m = message_of<ptv::InputError>([&] { open_frames(dir / "x.cih"); });
    EXPECT_NE(m.find(field), std::string::npos) << m;
  }
}
