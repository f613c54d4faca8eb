// ptv probe INPUT: what the frame readers see in INPUT (image folder, video,
// Photron .cih/.cihx/.mraw), or the layout of an HDF5 file (.h5).
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/core.hpp>

#include "cli.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/io/h5md.hpp"

namespace {
struct Options {
  std::string input;
  std::string channel = "grey";
  std::string frames;  ///< FIRST[:LAST[:STEP]], as for ptv track
  bool scan = false, quiet = false;
} opt;

bool is_hdf5_name(const std::string& p) {
  auto ends = [&](const char* e) { return p.size() >= std::char_traits<char>::length(e) && p.rfind(e) == p.size() - std::char_traits<char>::length(e); };
  return ends(".h5") || ends(".hdf5") || ends(".H5");
}

void probe_frames() {
  ptv::io::FrameSourceOptions o;
  o.channel = opt.channel;
  o.selection = ptv::io::parse_frame_selection(opt.frames, "--frames");
  auto source = ptv::io::open_frames(opt.input, o);
  const auto& info = source->info();
  std::printf("input        %s\n", opt.input.c_str());
  std::printf("kind         %s\n", info.kind.c_str());
  std::printf("size         %d x %d px\n", info.width, info.height);
  std::printf("bit depth    %d\n", info.bit_depth);
  if (info.fps) std::printf("fps          %.6g (from the file)\n", *info.fps);
  else std::printf("fps          unknown (not stored in this kind of input)\n");
  if (info.frame_count >= 0) std::printf("frames       %lld (after selection)\n", static_cast<long long>(info.frame_count));
  else std::printf("frames       unknown\n");
  std::printf("about        %s\n", info.description.c_str());
  ptv::io::Frame frame;
  if (!source->next(frame)) {
    std::printf("first frame  none\n");
    return;
  }
  double lo = 0, hi = 0;
  cv::minMaxLoc(frame.image, &lo, &hi);
  const double mean = cv::mean(frame.image)[0];
  std::printf("first frame  %s (index %lld)\n", frame.origin.c_str(), static_cast<long long>(frame.index));
  std::printf("intensity    min %.0f  mean %.3f  max %.0f  (first frame, %s)\n", lo, mean, hi,
              frame.image.depth() == CV_8U ? "8-bit" : "16-bit");
  if (!opt.scan) {
    std::printf("last frame   %s%s\n", info.last_origin.empty() ? "unknown" : info.last_origin.c_str(),
                info.kind == "video" ? " (from the container's count; --scan decodes all)" : "");
    return;
  }
  std::int64_t n = 1;
  std::string last = frame.origin;
  while (source->next(frame)) {
    ++n;
    last = frame.origin;
  }
  std::printf("last frame   %s (scanned)\n", last.c_str());
  std::printf("scanned      %lld frames read\n", static_cast<long long>(n));
}

ptv::cli::Registrar reg{{"probe", "Show what libptv reads from frames (folder, video, Photron) or an HDF5 file", [](CLI::App& sub) {
  sub.add_option("INPUT", opt.input, "image folder, video file, Photron .cih/.cihx/.mraw, or .h5 file")->required();
  sub.add_option("--channel", opt.channel, "grey|red|green|blue for colour input")->default_val("grey");
  sub.add_option("--frames", opt.frames, "frame range FIRST[:LAST[:STEP]] (inclusive, default all)");
  sub.add_flag("--scan", opt.scan, "read every selected frame (checks the whole input, gives the exact count)");
  sub.add_flag("-q,--quiet", opt.quiet, "accepted as by every command (probe prints results only, on stdout)");
  sub.callback([] {
    if (is_hdf5_name(opt.input)) {
      std::printf("%s", ptv::io::h5_outline(opt.input).c_str());
      return;
    }
    probe_frames();
  });
}}};
}  // namespace
