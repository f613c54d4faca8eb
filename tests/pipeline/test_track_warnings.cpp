// ptv track says when its detections look little like disks: frames of pure
// noise (issue 14: 175 detections per frame and phi 0.455, exit 0, without a
// word) against rendered disks, both through pipeline::track_footage.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "ptv/pipeline/track.hpp"
#include "ptv/synth/render.hpp"
#include "ptv/synth/scenes.hpp"

namespace fs = std::filesystem;
using namespace ptv;

namespace {

fs::path folder(const std::string& name) {
  const fs::path p = fs::path(PTV_TEST_TMP) / ("track-warnings-" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

nlohmann::json warnings_of(const fs::path& footage) {
  pipeline::TrackOptions o;
  o.input = footage;
  o.quiet = true;
  return pipeline::track_footage(o).summary.at("warnings");
}

}  // namespace

TEST(TrackWarnings, PureNoiseIsSaidToLookLittleLikeDisks) {
  const auto dir = folder("noise");
  std::mt19937 rng(5);
  std::normal_distribution<double> grey(128, 30);
  for (int f = 0; f < 2; ++f) {
    cv::Mat img(240, 240, CV_8U);
    for (int i = 0; i < img.rows; ++i)
      for (int j = 0; j < img.cols; ++j) img.at<unsigned char>(i, j) = cv::saturate_cast<unsigned char>(grey(rng));
    cv::imwrite((dir / synth::frame_file_name(f)).string(), img);
  }
  const auto w = warnings_of(dir);
  ASSERT_EQ(w.size(), 1u) << w.dump();
  EXPECT_NE(w[0].get<std::string>().find("look little like disks"), std::string::npos) << w.dump();
}

TEST(TrackWarnings, RenderedDisksGiveNoWarning) {
  const auto dir = folder("disks");
  synth::RenderOptions ro;
  ro.width = 240;
  ro.height = 240;
  ro.appearance.noise_sigma = 0.01;
  const auto disks = synth::dense_packing(240, 240, 12.2, 0.75, 3);
  for (int f = 0; f < 2; ++f)
    cv::imwrite((dir / synth::frame_file_name(f)).string(), synth::render_frame(disks, ro, f));
  EXPECT_TRUE(warnings_of(dir).empty()) << warnings_of(dir).dump();
}

TEST(TrackWarnings, AnEmptyFieldSaysNothingWasDetected) {
  const auto dir = folder("empty");
  for (int f = 0; f < 2; ++f) cv::imwrite((dir / synth::frame_file_name(f)).string(), cv::Mat(240, 240, CV_8U, cv::Scalar(200)));
  const auto w = warnings_of(dir);
  ASSERT_EQ(w.size(), 1u) << w.dump();
  EXPECT_NE(w[0].get<std::string>().find("no particle detected"), std::string::npos) << w.dump();
}
