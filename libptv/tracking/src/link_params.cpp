#include <cmath>
#include <string>

#include "ptv/core/error.hpp"
#include "ptv/tracking/link.hpp"

namespace ptv::tracking {

void LinkParams::validate(const std::string& where) const {
  require_positive(search_radius_px, where + ": search_radius_px");
  if (memory < 0) throw ConfigError(describe(where + ": memory", "must be >= 0, got " + std::to_string(memory)));
  if (min_track_length < 1)
    throw ConfigError(
        describe(where + ": min_track_length", "must be >= 1, got " + std::to_string(min_track_length)));
  if (max_subnet_tracks < 0)
    throw ConfigError(
        describe(where + ": max_subnet_tracks", "must be >= 0, got " + std::to_string(max_subnet_tracks)));
}

namespace {
int int_in_range(const Config& config, const char* key, int fallback, int lo, int hi) {
  const std::int64_t v = config.get_int(key, fallback);
  if (v < lo || v > hi)
    throw ConfigError(describe(config.where(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                                      "], got " + std::to_string(v)));
  return static_cast<int>(v);
}
}  // namespace

const KnownKeys& known_keys() {
  static const KnownKeys keys = {"link.max_speed_mm_s", "link.search_radius_px", "link.predict",
                                                 "link.memory",         "link.min_track_length",
                                                 "link.max_subnet_tracks"};
  return keys;
}

LinkParams link_params(const Config& config, const calib::Calibration& calibration) {
  config.reject_unknown_keys(known_keys(), KeyScope::own_sections);

  LinkParams p;
  if (config.has("link.search_radius_px")) {
    p.search_radius_px = config.get_positive("link.search_radius_px", p.search_radius_px);
  } else if (config.has("link.max_speed_mm_s")) {
    const double v = config.get_positive("link.max_speed_mm_s", 1.0);
    calibration.validate("tracking::link_params: calibration");
    // Largest displacement in one frame, px, plus a margin for detection noise.
    p.search_radius_px = v / calibration.fps / calibration.mm_per_px + kSpeedRadiusMarginPx;
  }
  p.predict = config.get_bool("link.predict", p.predict);
  p.memory = int_in_range(config, "link.memory", p.memory, 0, 1000);
  p.min_track_length = int_in_range(config, "link.min_track_length", p.min_track_length, 1, 1000000);
  p.max_subnet_tracks = int_in_range(config, "link.max_subnet_tracks", p.max_subnet_tracks, 0, 64);
  p.validate(config.name() + ": [link]");
  return p;
}

}  // namespace ptv::tracking
