#include <cmath>
#include <sstream>

#include "ptv/analysis/region_stats.hpp"
#include "ptv/core/error.hpp"

namespace ptv::analysis {

void StatsParams::validate() const {
  velocity.validate();
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(region_mm.x0) || !finite(region_mm.x1) || !finite(region_mm.y0) || !finite(region_mm.y1) ||
      !(region_mm.x1 > region_mm.x0) || !(region_mm.y1 > region_mm.y0)) {
    std::ostringstream s;
    s << "region A must have positive width and height, got x [" << region_mm.x0 << ", " << region_mm.x1
      << "], y [" << region_mm.y0 << ", " << region_mm.y1 << "] mm";
    throw ConfigError(describe("stats.region", s.str()));
  }
  require_positive(pdf_bin_mm_s, "stats.pdf_bin_mm_s");
  if (disk_diameter_mm) require_positive(*disk_diameter_mm, "particles.diameter_mm");
  if (field_bin_mm) require_positive(*field_bin_mm, "stats.field_bin_mm");
  if (n_blocks < 1) throw ConfigError(describe("stats.n_blocks", "must be >= 1, got " + std::to_string(n_blocks)));
  if (alternation) alternation->validate();
  if (block_frames && *block_frames < 1)
    throw ConfigError(describe("stats.block_frames", "must be >= 1, got " + std::to_string(*block_frames)));
}

const KnownKeys& known_keys() {
  static const KnownKeys keys = {
      "stats.region_half_width_mm", "stats.region_height_mm", "stats.region_follows_L", "stats.pdf_bin_mm_s",
      "stats.pdf_range_mm_s", "stats.field_bin_mm", "stats.smoothing", "stats.sg_window", "stats.sg_order",
      "stats.max_gap_frames", "stats.n_blocks", "stats.block_frames", "stats.disk_radius",
      "stats.t_min_s", "stats.t_max_s", "stats.alternation_line_y_mm", "stats.alternation_bin_s",
      "stats.alternation_hysteresis"};
  return keys;
}

StatsParams stats_params(const Config& config, const RunInfo& run) {
  // Only [stats] is ours: other sections of a shared config are left to their modules.
  config.reject_unknown_keys(known_keys(), KeyScope::own_sections);
  StatsParams p;
  const double half_width = config.get_positive("stats.region_half_width_mm", 25.0);
  double height = config.get_positive("stats.region_height_mm", 30.0);
  if (config.get_bool("stats.region_follows_L", true) && run.obstacle_height_mm) {
    const double L = *run.obstacle_height_mm;
    if (L > 0 && L < height) {
      std::ostringstream s;
      s << "region A height = L = " << L << " mm (L < " << height << " mm)";
      p.notes.push_back(s.str());
      height = L;
    }
  }
  p.region_mm = Rect{-half_width, half_width, -height, 0.0};
  p.pdf_bin_mm_s = config.get_positive("stats.pdf_bin_mm_s", p.pdf_bin_mm_s);
  if (auto r = config.get_doubles("stats.pdf_range_mm_s")) {
    if (r->size() != 2 || !((*r)[1] > (*r)[0]))
      throw ConfigError(config.where("stats.pdf_range_mm_s") + ": must be [lo, hi] with lo < hi (mm/s)");
    p.pdf_range_mm_s = std::array<double, 2>{(*r)[0], (*r)[1]};
  }
  if (config.has("stats.field_bin_mm")) p.field_bin_mm = config.get_positive("stats.field_bin_mm", 1.0);
  const std::string smoothing = config.get_string("stats.smoothing", "none");
  // Checked whether or not Savitzky-Golay is chosen: a bad value is a bad file.
  SavitzkyGolay sg;
  sg.window = config.get_int_in("stats.sg_window", sg.window, 3, 100001);
  sg.order = config.get_int_in("stats.sg_order", sg.order, 1, sg.window - 1);
  if (smoothing == "savitzky_golay") {
    p.velocity.smoothing = sg;
  } else if (smoothing != "none") {
    throw ConfigError(config.where("stats.smoothing") + ": must be \"none\" or \"savitzky_golay\", got \"" +
                      smoothing + "\"");
  }
  p.velocity.max_gap_frames = config.get_positive("stats.max_gap_frames", p.velocity.max_gap_frames);
  p.n_blocks = config.get_int_in("stats.n_blocks", p.n_blocks, 1, 1000000);
  if (auto b = config.get_int_in("stats.block_frames", 1, std::int64_t{1} << 40)) p.block_frames = *b;
  const std::string radius = config.get_string("stats.disk_radius", "nominal");
  if (radius == "nominal") {
    p.disk_diameter_mm = config.get_positive("particles.diameter_mm", 6.35);
  } else if (radius == "measured") {
    p.disk_diameter_mm.reset();
  } else {
    throw ConfigError(config.where("stats.disk_radius") + ": must be \"nominal\" or \"measured\", got \"" + radius +
                      "\"");
  }
  if (run.obstacle_shape != "none" && run.obstacle_height_mm) {
    AlternationParams a;
    a.line_y_mm = config.get_double("stats.alternation_line_y_mm", -*run.obstacle_height_mm);
    a.bin_s = config.get_positive("stats.alternation_bin_s", a.bin_s);
    a.hysteresis = config.get_double("stats.alternation_hysteresis", a.hysteresis);
    a.max_gap_frames = p.velocity.max_gap_frames;
    p.alternation = a;
  }
  try {
    p.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(config.name() + ": " + e.what());
  }
  return p;
}

}  // namespace ptv::analysis
