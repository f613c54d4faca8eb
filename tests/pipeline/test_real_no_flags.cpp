// Real footage as a new user runs it (label regression): `ptv track` with no
// flags at all on tests/io/data/discs.mp4 (particletracker, MIT; 1280 x 960,
// 60 frames, 30 fps; 73 discs in the cell, counted by eye, see
// test_discs_footage.cpp). Nothing about the clip is given: the first frame
// decides the radius range (r ~ 45 px where the built-in camera expects 12 px),
// the outline, and from the bead size the link search radius (0.3 diameters).
// Without a cell polygon the round hardware outside the cell is detected too
// (~8 per frame), in tracks that come and go: the share of detections in long
// tracks misses its target by those.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "ptv/pipeline/track.hpp"
#include "../common/tiers.hpp"

namespace ptv {
namespace {

TEST(RealFootageNoFlags, DiscsDecideTheirRadiusAndLinkAtTheirSize) {
  pipeline::TrackOptions o;
  o.input = std::string(PTV_SOURCE_DIR) + "/tests/io/data/discs.mp4";
  o.quiet = true;
  const pipeline::TrackResult r = pipeline::track_footage(o);
  const auto& link = r.summary.at("link");
  const double radius = link.at("search_radius_px").get<double>();
  std::printf("link: search radius %.2f px from %s\n", radius, link.at("search_radius_from").get<std::string>().c_str());
  // 0.3 diameters of the decided radius range's middle (33.5..57.25 px).
  EXPECT_NEAR(radius, 0.3 * (33.5 + 57.25), 1.5);
  EXPECT_EQ(link.at("search_radius_from").get<std::string>(), "the bead radius (0.3 diameters)");

  std::map<std::int64_t, int> length;
  for (const auto& p : r.pixels) ++length[p.particle];
  std::size_t in_long = 0;
  for (const auto& p : r.pixels)
    if (length[p.particle] >= 48) ++in_long;  // spanning >= 80 % of the 60 frames
  const double share = static_cast<double>(in_long) / static_cast<double>(r.pixels.size());
  std::printf("%zu detections, %zu tracks, %.3f of the detections in tracks of >= 48 of the 60 frames\n",
              r.pixels.size(), length.size(), share);
  // Target: the issue's >= 90 % (known miss: the hardware outside the cell);
  // guard near the measured 0.859 (0.733 with the former fixed 6 px radius).
  test::expect_tiers("share of detections in tracks >= 80 % of the clip", share, test::Better::Higher,
                     test::Target::missed(0.90), 0.85);
}

}  // namespace
}  // namespace ptv
