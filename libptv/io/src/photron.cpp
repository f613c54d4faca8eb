// Photron recordings: a .cih (Key : Value text) or .cihx (XML in a <cih>
// block) header beside a headerless .mraw of frames, 8-bit, 16-bit
// little-endian, or 12-bit packed MSB-first (3 bytes -> 2 pixels).
#include <algorithm>
#include <cmath>
#include <cctype>
#include <fstream>
#include <map>
#include <memory>
#include <type_traits>
#include <sstream>
#include <vector>

#include "frame_sources.hpp"
#include "photron_header.hpp"
#include <expat.h>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/inputs.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::io::detail {
namespace {

namespace fs = std::filesystem;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A header is a few kB of text; /dev/zero or a 2 GB sparse file is refused by
// read_text (regular files of at most 1 MiB) before anything is held.
constexpr std::uintmax_t kMaxHeaderBytes = std::uintmax_t{1} << 20;

long long to_integer(const std::string& value, const std::string& where, const std::string& key) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(value, &used);
    if (trim(value.substr(used)).empty()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(describe(where, "field '" + key + "' is not an integer: " + quoted_text(value)));
}

// For fields that are small numbers (bits): a value beyond int must not wrap to a valid one.
int to_int(const std::string& value, const std::string& where, const std::string& key) {
  const long long v = to_integer(value, where, key);
  if (v < -1000000 || v > 1000000) throw InputError(describe(where, "field '" + key + "' is out of range: " + quoted_text(value)));
  return static_cast<int>(v);
}

double to_number(const std::string& value, const std::string& where, const std::string& key) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (trim(value.substr(used)).empty() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(describe(where, "field '" + key + "' is not a number: " + quoted_text(value)));
}

// The text of every element of a .cihx, by its path below the root
// ("cih/imageDataInfo/resolution/width"), through expat: comments, CDATA and
// attributes are XML's, not a text search's (a tag inside <!-- --> is not read).
// A document type declaration is refused, so no entity is ever defined or expanded.
struct XmlFields {
  std::map<std::string, std::string> text;  // path -> text of its first element
  std::vector<std::string> open;            // the path being read
  std::string current;
  std::string refusal;
  XML_Parser parser = nullptr;
};

std::string joined(const std::vector<std::string>& parts) {
  std::string path;
  for (const auto& p : parts) path += (path.empty() ? "" : "/") + p;
  return path;
}

void XMLCALL on_start(void* data, const XML_Char* name, const XML_Char**) {
  auto& f = *static_cast<XmlFields*>(data);
  if (f.open.size() >= 16) {  // the header is four levels deep: a deeper nest is not a header
    f.refusal = "elements nested deeper than 16 levels";
    XML_StopParser(f.parser, XML_FALSE);
    return;
  }
  f.open.emplace_back(name);
  f.current.clear();
}

void XMLCALL on_end(void* data, const XML_Char*) {
  auto& f = *static_cast<XmlFields*>(data);
  f.text.emplace(joined(f.open), trim(f.current));  // the first element of a path wins
  f.open.pop_back();
  f.current.clear();
}

void XMLCALL on_text(void* data, const XML_Char* s, int len) {
  auto& f = *static_cast<XmlFields*>(data);
  f.current.append(s, static_cast<std::size_t>(len));
}

void XMLCALL on_doctype(void* data, const XML_Char*, const XML_Char*, const XML_Char*, int) {
  auto& f = *static_cast<XmlFields*>(data);
  f.refusal = "a document type declaration (<!DOCTYPE>: entities are not read)";
  XML_StopParser(f.parser, XML_FALSE);
}

std::map<std::string, std::string> xml_fields(const std::string& xml, const std::string& where) {
  XmlFields f;
  std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(XML_ParserCreate("UTF-8"),
                                                                                       &XML_ParserFree);
  if (!parser) throw InputError(describe(where, "cannot create an XML parser"));
  f.parser = parser.get();
  XML_SetUserData(f.parser, &f);
  XML_SetElementHandler(f.parser, on_start, on_end);
  XML_SetCharacterDataHandler(f.parser, on_text);
  XML_SetStartDoctypeDeclHandler(f.parser, on_doctype);
  if (XML_Parse(f.parser, xml.data(), static_cast<int>(xml.size()), XML_TRUE) == XML_STATUS_ERROR) {
    if (!f.refusal.empty()) throw InputError(describe(where, "not a Photron header: " + f.refusal));
    throw InputError(describe(where, std::string("not well-formed XML at line ") +
                                         std::to_string(XML_GetCurrentLineNumber(f.parser)) + ": " +
                                         XML_ErrorString(XML_GetErrorCode(f.parser))));
  }
  return f.text;
}

}  // namespace

PhotronHeader parse_cih(const std::string& text, const std::string& where) {
  std::map<std::string, std::string> fields;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(" : ");
    if (colon == std::string::npos) continue;
    fields.emplace(trim(line.substr(0, colon)), trim(line.substr(colon + 3)));
  }
  auto need = [&](const char* key) -> const std::string& {
    auto it = fields.find(key);
    if (it == fields.end()) throw InputError(describe(where, std::string("missing field '") + key + "'"));
    return it->second;
  };
  auto opt = [&](const char* key) -> std::optional<std::string> {
    auto it = fields.find(key);
    return it == fields.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
  PhotronHeader h;
  h.width = to_integer(need("Image Width"), where, "Image Width");
  h.height = to_integer(need("Image Height"), where, "Image Height");
  h.color_bit = to_int(need("Color Bit"), where, "Color Bit");
  h.total_frames = to_integer(need("Total Frame"), where, "Total Frame");
  if (auto v = opt("Record Rate(fps)")) h.fps = to_number(*v, where, "Record Rate(fps)");
  if (auto v = opt("EffectiveBit Depth")) h.effective_bits = to_int(*v, where, "EffectiveBit Depth");
  if (auto v = opt("EffectiveBit Side")) h.effective_side = lower(*v);
  if (auto v = opt("Start Frame")) h.start_frame = to_integer(*v, where, "Start Frame");
  if (auto v = opt("File Format")) h.file_format = *v;
  if (auto v = opt("Color Type")) h.color_type = *v;
  return h;
}

PhotronHeader parse_cihx(const std::string& text, const std::string& where) {
  // A .cihx starts with a non-XML line, then an XML document whose root is <cih>.
  const auto root = text.find("<cih>");
  if (root == std::string::npos) throw InputError(describe(where, "no <cih> block found (not a .cihx header?)"));
  const auto stop = text.rfind("</cih>");  // anything after the root element is not XML
  const auto fields = xml_fields(text.substr(root, stop == std::string::npos ? std::string::npos : stop + 6 - root), where);
  auto get = [&](const char* path) -> std::optional<std::string> {
    const auto it = fields.find(std::string("cih/") + path);
    if (it == fields.end() || it->second.empty()) return std::nullopt;
    return it->second;
  };
  auto need = [&](const char* path) {
    auto v = get(path);
    if (!v) throw InputError(describe(where, std::string("missing tag <") + path + ">"));
    return *v;
  };
  PhotronHeader h;
  h.width = to_integer(need("imageDataInfo/resolution/width"), where, "width");
  h.height = to_integer(need("imageDataInfo/resolution/height"), where, "height");
  h.color_bit = to_int(need("imageDataInfo/colorInfo/bit"), where, "colorInfo/bit");
  h.total_frames = to_integer(need("frameInfo/totalFrame"), where, "totalFrame");
  if (auto v = get("recordInfo/recordRate")) h.fps = to_number(*v, where, "recordRate");
  if (auto v = get("imageDataInfo/effectiveBit/depth")) h.effective_bits = to_int(*v, where, "effectiveBit/depth");
  if (auto v = get("imageDataInfo/effectiveBit/side")) h.effective_side = lower(*v);
  if (auto v = get("frameInfo/startFrame")) h.start_frame = to_integer(*v, where, "startFrame");
  if (auto v = get("imageFileInfo/fileFormat")) h.file_format = *v;
  if (auto v = get("imageDataInfo/colorInfo/type")) h.color_type = *v;
  return h;
}

void check_photron_header(const PhotronHeader& h, const std::string& where) {
  // Bounds first, so that every product below is small: a header is text
  // anyone can write ("Total Frame : 4611686018427387905").
  constexpr std::int64_t kMaxSide = 65535;
  const std::string size = std::to_string(h.width) + "x" + std::to_string(h.height);
  if (h.width <= 0 || h.height <= 0) throw InputError(describe(where, "image size must be positive, got " + size));
  if (h.width > kMaxSide || h.height > kMaxSide || h.width * h.height > kMaxFramePixels)
    throw InputError(describe(where, "image size " + size + " px is too large (at most " + std::to_string(kMaxSide) +
                                         " px a side and " + std::to_string(kMaxFramePixels) + " px a frame)"));
  if (h.total_frames <= 0) throw InputError(describe(where, "Total Frame must be positive, got " + std::to_string(h.total_frames)));
  if (h.color_bit != 8 && h.color_bit != 12 && h.color_bit != 16)
    throw InputError(describe(where, "Color Bit " + std::to_string(h.color_bit) +
                                         " is not supported (8, 12 packed, or 16; colour recordings are not)"));
  if (h.color_bit == 12 && (h.width * h.height) % 2 != 0)
    throw InputError(describe(where, "12-bit packed frames need an even number of pixels per frame"));
  if (!h.file_format.empty() && lower(h.file_format) != "mraw")
    throw InputError(describe(where, "File Format " + quoted_text(h.file_format) + " is not supported (only MRaw)"));
  if (h.effective_bits && (*h.effective_bits < 1 || *h.effective_bits > h.color_bit))
    throw InputError(describe(where, "EffectiveBit Depth " + std::to_string(*h.effective_bits) + " must be in 1.." +
                                         std::to_string(h.color_bit) + " (the Color Bit)"));
  // The frame clock is 1 / fps: 1e-300 fps would put frame 1 at 1e300 s.
  if (h.fps && !(*h.fps >= 1e-3 && *h.fps <= 1e9))
    throw InputError(describe(where, "Record Rate(fps) " + format_exact(*h.fps) + " must be in [0.001, 1e9] frames per second"));
  (void)mraw_bytes(h, where);
}

PhotronHeader read_photron_header(const fs::path& header) {
  const std::string text = read_text(header, kMaxHeaderBytes);
  const std::string where = header.string();
  PhotronHeader h = lower(header.extension().string()) == ".cihx" ? parse_cihx(text, where) : parse_cih(text, where);
  check_photron_header(h, where);
  return h;
}

std::int64_t frame_bytes(const PhotronHeader& h) {
  const std::int64_t pixels = h.width * h.height;  // <= kMaxFramePixels (checked)
  return h.color_bit == 8 ? pixels : h.color_bit == 16 ? 2 * pixels : pixels / 2 * 3;
}

std::int64_t mraw_bytes(const PhotronHeader& h, const std::string& where) {
  std::int64_t total = 0;
  if (__builtin_mul_overflow(frame_bytes(h), h.total_frames, &total))
    throw InputError(describe(where, "Total Frame " + std::to_string(h.total_frames) + " of " + std::to_string(h.width) +
                                         "x" + std::to_string(h.height) + " px frames is more data than a file can hold"));
  return total;
}

void unpack_frame(const std::uint8_t* data, const PhotronHeader& h, cv::Mat& out) {
  const std::int64_t pixels = h.width * h.height;
  if (h.color_bit == 8) {
    out.create(static_cast<int>(h.height), static_cast<int>(h.width), CV_8U);
    std::copy(data, data + pixels, out.ptr<std::uint8_t>());
    return;
  }
  out.create(static_cast<int>(h.height), static_cast<int>(h.width), CV_16U);
  auto* p = out.ptr<std::uint16_t>();  // freshly created: continuous
  if (h.color_bit == 16) {
    for (std::int64_t i = 0; i < pixels; ++i)  // little-endian, whatever the host order
      p[i] = static_cast<std::uint16_t>(data[2 * i] | (data[2 * i + 1] << 8));
    return;
  }
  for (std::int64_t k = 0; k < pixels / 2; ++k) {  // 12-bit packed, MSB first
    const std::uint8_t b0 = data[3 * k], b1 = data[3 * k + 1], b2 = data[3 * k + 2];
    p[2 * k] = static_cast<std::uint16_t>((b0 << 4) | (b1 >> 4));
    p[2 * k + 1] = static_cast<std::uint16_t>(((b1 & 0x0F) << 8) | b2);
  }
}

namespace {

class Photron final : public FrameSource {
 public:
  Photron(const fs::path& header, const FrameSourceOptions& o) : header_(read_photron_header(header)) {
    check_channel(o.channel);  // validated for consistency; Photron input is monochrome
    mraw_ = fs::path(header).replace_extension(".mraw");
    std::error_code ec;
    if (!fs::exists(mraw_, ec)) {
      auto upper = fs::path(header).replace_extension(".MRAW");
      if (fs::exists(upper, ec)) mraw_ = upper;
      else throw InputError(describe(header.string(), "data file " + mraw_.filename().string() + " not found beside the header"));
    }
    note_input(mraw_);
    if (const auto why = not_regular_reason(mraw_); !why.empty()) throw InputError(describe(mraw_.string(), why));
    const auto actual = static_cast<std::int64_t>(fs::file_size(mraw_, ec));
    if (ec) throw InputError(describe(mraw_.string(), "cannot get file size: " + ec.message()));
    bytes_per_frame_ = frame_bytes(header_);
    const std::int64_t expected = mraw_bytes(header_, header.string());
    const std::string geometry = std::to_string(header_.total_frames) + " frames of " + std::to_string(header_.width) + "x" +
                                 std::to_string(header_.height) + " at " + std::to_string(header_.color_bit) + " bits";
    // Any mismatch means the header does not describe this file (a truncated
    // copy, or the wrong width/depth): refuse rather than decode garbage.
    if (actual < expected)
      throw InputError(describe(mraw_.string(), "file is truncated: expected " + std::to_string(expected) + " bytes (" +
                                                    geometry + " from " + header.filename().string() + "), found " +
                                                    std::to_string(actual)));
    if (actual > expected)
      throw InputError(describe(mraw_.string(), "file is larger than its header says: expected " + std::to_string(expected) +
                                                    " bytes (" + geometry + " from " + header.filename().string() +
                                                    "), found " + std::to_string(actual) + "; check the header"));
    plan_ = plan_selection(o.selection, header_.total_frames, header.string());
    next_index_ = plan_.first;
    in_.open(mraw_, std::ios::binary);
    if (!in_) throw InputError(describe(mraw_.string(), "cannot open file"));
    buffer_.resize(static_cast<std::size_t>(bytes_per_frame_));
    name_ = mraw_.filename().string();

    info_.kind = "photron";
    info_.width = static_cast<int>(header_.width);
    info_.height = static_cast<int>(header_.height);
    // 16-bit words holding fewer significant bits in the low end report those bits.
    info_.bit_depth = header_.color_bit;
    if (header_.color_bit == 16 && header_.effective_bits && *header_.effective_bits < 16 &&
        header_.effective_side != "higher")
      info_.bit_depth = *header_.effective_bits;
    info_.fps = header_.fps;
    info_.frame_count = plan_.count;
    info_.last_origin = name_ + "#" + std::to_string(plan_.first + (plan_.count - 1) * plan_.step);
    info_.description = header.string() + ": Photron " + geometry + (header_.fps ? ", " + format_sig(*header_.fps, 10) + " fps" : "") +
                        (header_.start_frame ? ", start frame " + std::to_string(*header_.start_frame) : "");
  }

  const FrameSourceInfo& info() const override { return info_; }

  bool next(Frame& out) override {
    if (next_index_ > *plan_.last) return false;
    in_.seekg(next_index_ * bytes_per_frame_);
    in_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(buffer_.size()));
    if (!in_) throw InputError(describe(mraw_.string(), "read failed at frame " + std::to_string(next_index_)));
    cv::Mat image;  // a fresh Mat per frame: callers may keep the previous one
    unpack_frame(buffer_.data(), header_, image);
    out.index = next_index_;
    out.image = image;
    out.origin = name_ + "#" + std::to_string(next_index_);
    next_index_ += plan_.step;
    return true;
  }

 private:
  PhotronHeader header_;
  fs::path mraw_;
  std::string name_;
  std::int64_t bytes_per_frame_ = 0;
  SelectionPlan plan_;
  std::int64_t next_index_ = 0;
  std::ifstream in_;
  std::vector<std::uint8_t> buffer_;
  FrameSourceInfo info_;
};

}  // namespace

std::unique_ptr<FrameSource> open_photron(const std::filesystem::path& header, const FrameSourceOptions& o) {
  return std::make_unique<Photron>(header, o);
}

}  // namespace ptv::io::detail
