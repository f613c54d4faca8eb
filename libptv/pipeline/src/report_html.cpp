#include "report_html.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/io/h5md.hpp"
#include "ptv/pipeline/overlay.hpp"

namespace ptv::pipeline::detail {

namespace fs = std::filesystem;

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? table[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string number_cell(const std::string& key, std::optional<double> value, int significant) {
  if (!value || !std::isfinite(*value)) return "<td data-key=\"" + escape(key) + "\" class=\"undefined\">-</td>";
  return "<td data-key=\"" + escape(key) + "\" data-value=\"" + format_exact(*value) + "\">" +
         format_sig(*value, significant) + "</td>";
}

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(describe(p.string(), "cannot open"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string png_img(const std::string& png_bytes, const std::string& alt) {
  return "<img alt=\"" + escape(alt) + "\" src=\"data:image/png;base64," + base64(png_bytes) + "\">";
}

// The rows of tracks.h5 by frame, and the frames to show: evenly spread over
// those after the first tail_frames (so tails have history), at most `n`.
std::vector<std::int64_t> strip_frames(const PixelTracks& px, int n, int tail_frames) {
  std::vector<std::int64_t> all;
  for (const auto& p : px)
    if (all.empty() || all.back() != p.frame) all.push_back(p.frame);
  if (all.empty() || n <= 0) return {};
  const std::size_t start = std::min<std::size_t>(static_cast<std::size_t>(tail_frames), all.size() - 1);
  std::vector<std::int64_t> out;
  const std::size_t span = all.size() - start;
  for (int k = 0; k < n && static_cast<std::size_t>(k) < span; ++k)
    out.push_back(all[start + (span - 1) * static_cast<std::size_t>(k) / std::max(1, n - 1)]);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// One frame drawn: detections (draw_overlay) and each particle's last positions.
cv::Mat draw_frame(const cv::Mat& image, const PixelTracks& px, std::int64_t frame, int tail_frames) {
  std::vector<Detection> dets;
  std::map<std::int64_t, std::vector<cv::Point>> tails;
  for (const auto& p : px) {
    if (p.frame == frame) dets.push_back({p.x, p.y, p.r, p.quality});
    if (p.frame <= frame && p.frame > frame - tail_frames)
      tails[p.particle].emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  }
  cv::Mat out = draw_overlay(image, dets);
  for (const auto& [id, pts] : tails)
    if (pts.size() > 1) cv::polylines(out, pts, false, cv::Scalar(255, 64, 255), 1, cv::LINE_AA);  // magenta tails
  return out;
}

}  // namespace

std::string inline_image(const fs::path& file) {
  if (file.extension() == ".svg") {
    std::string svg = slurp(file);
    const auto start = svg.find("<svg");  // drop an XML prolog or doctype
    return start == std::string::npos ? "<p>(not an SVG: " + escape(file.string()) + ")</p>" : svg.substr(start);
  }
  return png_img(slurp(file), file.filename().string());
}

std::string overlay_strip(const fs::path& dir, const nlohmann::json& run, int frames, int tail_frames,
                          std::vector<std::string>& warnings) {
  if (frames <= 0) return "<p>No overlay strip asked for.</p>\n";
  const fs::path tracks = dir / "tracks.h5";
  const std::string footage = run.is_object() && run.contains("input") && run["input"].contains("path")
                                  ? run["input"]["path"].get<std::string>() : std::string();
  const auto skip = [&](const std::string& why) {
    warnings.push_back("overlay strip: " + why);
    return "<p>No overlay strip: " + escape(why) + ".</p>\n";
  };
  if (!fs::is_regular_file(tracks)) return skip("no tracks.h5 in " + dir.string());
  if (footage.empty() || !fs::exists(footage)) return skip("the footage run.json names (" + footage + ") is not there");
  const auto h = io::read_trajectories_h5(tracks);
  if (h.pixels.empty()) return skip(tracks.string() + " holds no pixel tracks");
  const auto wanted = strip_frames(h.pixels, frames, tail_frames);
  io::FrameSourceOptions fo;
  fo.selection.first = wanted.front();
  fo.selection.last = wanted.back();
  auto source = io::open_frames(footage, fo);
  std::string html = "<div class=\"strip\">\n";
  io::Frame f;
  std::size_t next = 0;
  while (next < wanted.size() && source->next(f)) {
    if (f.index != wanted[next]) continue;
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", draw_frame(f.image, h.pixels, f.index, tail_frames), png))
      throw InputError(describe(footage, "cannot encode frame " + std::to_string(f.index) + " as PNG"));
    html += "<figure>" + png_img(std::string(png.begin(), png.end()), "frame " + std::to_string(f.index)) +
            "<figcaption>frame " + std::to_string(f.index) + "</figcaption></figure>\n";
    ++next;
  }
  if (next < wanted.size()) warnings.push_back("overlay strip: frame " + std::to_string(wanted[next]) + " not in " + footage);
  return html + "</div>\n<p>Circles: tracked detections (green: quality &ge; 0.6, yellow below); magenta: each track's last " +
         std::to_string(tail_frames) + " frames.</p>\n";
}

std::string page(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + escape(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:2em;max-width:75em;color:#222}\n"
         "table{border-collapse:collapse;margin:0.5em 0}th,td{border:1px solid #bbb;padding:0.2em 0.6em;"
         "text-align:left;vertical-align:top}\n"
         "td[data-value]{text-align:right;font-family:monospace}\n"
         "table.provenance td{font-family:monospace;font-size:85%;word-break:break-all}\n"
         "figure{display:inline-block;margin:0.5em;vertical-align:top}figure img,figure svg{max-width:36em;height:auto}\n"
         ".strip figure img{max-width:18em}\n"
         "ul.warnings li{color:#a40}\n"
         "</style>\n</head>\n<body>\n" + body + "</body>\n</html>\n";
}

}  // namespace ptv::pipeline::detail
