#include "ptv/io/frames.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "frame_sources.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::io {
namespace detail {

SelectionPlan plan_selection(const FrameSelection& s, std::int64_t total, const std::string& where) {
  const std::string w = where + ": frame selection";
  if (s.first < 0) throw ConfigError(describe(w, "first frame must be >= 0, got " + std::to_string(s.first)));
  if (s.step < 1) throw ConfigError(describe(w, "step must be >= 1, got " + std::to_string(s.step)));
  if (s.last && *s.last < s.first)
    throw ConfigError(describe(w, "last frame " + std::to_string(*s.last) + " is before first frame " +
                                      std::to_string(s.first)));
  SelectionPlan p{s.first, s.step, s.last, -1};
  if (total >= 0) {
    if (s.first >= total)
      throw ConfigError(describe(w, "first frame " + std::to_string(s.first) + " is past the end (the source has " +
                                        std::to_string(total) + " frames, 0.." + std::to_string(total - 1) + ")"));
    if (s.last && *s.last >= total)
      throw ConfigError(describe(w, "last frame " + std::to_string(*s.last) + " is past the end (the source has " +
                                        std::to_string(total) + " frames, 0.." + std::to_string(total - 1) + ")"));
    const std::int64_t end = s.last ? *s.last : total - 1;
    p.last = end;
    p.count = (end - s.first) / s.step + 1;
  }
  return p;
}


std::string check_channel(const std::string& channel) {
  if (channel == "grey" || channel == "gray") return "grey";
  if (channel == "red" || channel == "green" || channel == "blue") return channel;
  throw ConfigError("frame channel: must be grey, red, green or blue, got '" + channel + "'");
}

cv::Mat to_single_channel(const cv::Mat& image, const std::string& channel) {
  if (image.channels() == 1) return image;
  if (image.channels() != 3 && image.channels() != 4)
    throw InputError("image has " + std::to_string(image.channels()) + " channels (expected 1, 3 or 4)");
  if (channel == "grey") {
    cv::Mat out;
    cv::cvtColor(image, out, image.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    return out;
  }
  // OpenCV keeps colour as BGR(A).
  const int index = channel == "blue" ? 0 : channel == "green" ? 1 : 2;
  cv::Mat out;
  cv::extractChannel(image, out, index);
  return out;
}

}  // namespace detail

OnBadFrame parse_on_bad_frame(const std::string& text, const std::string& where) {
  if (text == "error") return OnBadFrame::error;
  if (text == "skip") return OnBadFrame::skip;
  throw ConfigError(describe(where, "expected error or skip, got '" + text + "'"));
}

const char* to_string(OnBadFrame policy) { return policy == OnBadFrame::skip ? "skip" : "error"; }

FrameSelection parse_frame_selection(const std::string& text, const std::string& where) {
  FrameSelection s;
  if (text.empty()) return s;
  std::vector<std::string> parts;
  std::size_t pos = 0;
  while (true) {
    const auto next = text.find(':', pos);
    parts.push_back(text.substr(pos, next == std::string::npos ? std::string::npos : next - pos));
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  const auto bad = [&](const std::string& why) {
    return ConfigError(describe(where, why + "; expected FIRST[:LAST[:STEP]] (inclusive), got '" + text + "'"));
  };
  if (parts.size() > 3) throw bad("too many parts");
  auto parse = [&](const std::string& p, const char* name) -> std::optional<std::int64_t> {
    if (p.empty()) return std::nullopt;
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(p, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != p.size()) throw bad(std::string(name) + " is not an integer ('" + p + "')");
    return v;
  };
  if (auto v = parse(parts[0], "FIRST")) s.first = *v;
  if (parts.size() > 1) s.last = parse(parts[1], "LAST");
  if (parts.size() > 2)
    if (auto v = parse(parts[2], "STEP")) s.step = *v;
  if (s.first < 0) throw bad("FIRST must be >= 0");
  if (s.step < 1) throw bad("STEP must be >= 1");
  if (s.last && *s.last < s.first) throw bad("LAST is before FIRST");
  return s;
}

std::unique_ptr<FrameSource> open_frames(const std::filesystem::path& input, const FrameSourceOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const auto why = unreadable_reason(input); !why.empty()) throw InputError(describe(input.string(), why));
  if (fs::is_directory(input, ec)) return detail::open_image_folder(input, options);
  std::string ext = input.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".cih" || ext == ".cihx") return detail::open_photron(input, options);
  if (detail::is_image_file(input)) return detail::open_image_file(input, options);
  if (ext == ".mraw") {
    // Accept the data file too: its header is beside it with the same stem.
    for (const char* e : {".cihx", ".cih", ".CIHX", ".CIH"}) {
      auto header = fs::path(input).replace_extension(e);
      if (fs::exists(header, ec)) return detail::open_photron(header, options);
    }
    throw InputError(describe(input.string(), "no .cih or .cihx header beside this .mraw file (same name expected)"));
  }
  return detail::open_video(input, options);
}

}  // namespace ptv::io
