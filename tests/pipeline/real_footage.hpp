#pragma once
// The repository's real footage through the library, as its tests run it
// (tests/data/real/README.md): the PeGS photo's disks and discs.mp4's tracks.
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ptv/calib/calibration.hpp"
#include "ptv/core/config.hpp"
#include "ptv/core/error.hpp"
#include "ptv/imaging/detect.hpp"
#include "ptv/io/frames.hpp"
#include "ptv/tracking/link.hpp"

namespace ptv::test {

/// The PeGS photo's disks: its red channel, radius 45-85 px (as
/// `ptv detect ... --channel red --radius-px 45,85`).
inline FrameDetections detect_pegs_disks() {
  const std::string path = std::string(PTV_SOURCE_DIR) + "/tests/data/real/pegs-disks/Step09-0001.jpg";
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw Error("cannot read " + path);
  cv::Mat red;
  cv::extractChannel(bgr, red, 2);  // the particles show in the red channel
  imaging::DetectParams p;
  p.r_min_px = 45;
  p.r_max_px = 85;
  return imaging::detect(red, 0, p);
}

struct DiscsRun {
  std::vector<FrameDetections> frames;
  PixelTracks tracks;
};

/// discs.mp4 detected and linked with tests/data/real/discs.toml, frame by
/// frame as ptv track does: the active tracks' expected positions (including
/// those missed within memory) are extra seeds.
inline DiscsRun track_discs() {
  const std::string root = PTV_SOURCE_DIR;
  const Config config = Config::load(root + "/tests/data/real/discs.toml");
  const calib::Calibration cal = calib::load_calibration(config);
  const imaging::DetectParams dp = imaging::detect_params(config, cal);
  tracking::Linker linker(tracking::link_params(config, cal));
  auto source = io::open_frames(root + "/tests/io/data/discs.mp4");
  DiscsRun r;
  io::Frame frame;
  while (source->next(frame)) {
    r.frames.push_back(imaging::detect(frame.image, frame.index, dp, &cal.masks, linker.expected_positions(frame.index)));
    linker.add_frame(r.frames.back());
  }
  r.tracks = linker.finish();
  return r;
}

}  // namespace ptv::test
