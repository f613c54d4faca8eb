#include "ptv/synth/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"
#include "ptv/synth/coverage.hpp"

namespace ptv::synth {
namespace {

void require_unit(double v, const std::string& field) {
  if (!std::isfinite(v) || v < 0.0 || v > 1.0)
    throw ConfigError(describe("render option " + field, "must be in [0, 1] (" + std::to_string(v) + ")"));
}

/// One nested circle of a disk's appearance: centre offset from the disk
/// centre (px), radius (px), and the intensity inside it (down to the next layer).
struct Layer {
  double dx, dy, r, value;
};

/// Layers from the outline inward. Each is nested inside the previous one, so
/// the premultiplied intensity of a pixel is v1 c1 + sum_k (v_k - v_{k-1}) c_k.
std::vector<Layer> appearance_layers(double r, const RenderedAppearance& a) {
  std::vector<Layer> layers;
  if (a.lighting == Lighting::FrontLitPointLight) return layers;  // shaded per subpixel instead
  if (a.lighting == Lighting::BackLit) {
    layers.push_back({0, 0, r, a.disk});
    return layers;
  }
  const double rim_w = std::min(a.rim_width_px, r);
  layers.push_back({0, 0, r, a.rim});
  const double body_r = r - rim_w;
  if (body_r <= 0) return layers;
  layers.push_back({0, 0, body_r, a.disk});
  // Soft specular highlight: four nested steps of equal height up to `highlight`,
  // kept inside the body (the offset is shortened if needed).
  const double hr = std::min(a.highlight_radius_frac * r, body_r);
  if (hr <= 0) return layers;
  double ox = a.highlight_offset_frac[0] * r, oy = a.highlight_offset_frac[1] * r;
  const double off = std::hypot(ox, oy), room = body_r - hr;
  if (off > room && off > 0) ox *= room / off, oy *= room / off;
  constexpr int steps = 4;
  for (int k = steps; k >= 1; --k) {
    // Concentric steps, so each is nested inside the previous one.
    layers.push_back({ox, oy, hr * k / steps, a.disk + (a.highlight - a.disk) * (steps - k + 1) / steps});
  }
  return layers;
}

/// Brightness of the sphere of radius r centred at (cx, cy, 0) seen at the
/// point (x, y) of its image (inside the outline), lit by a point light.
/// Orthographic camera: the view direction is +z everywhere. Lambert diffuse
/// + Blinn-Phong specular (half vector of light and view), as for a polished
/// steel bead with a little diffuse scatter.
double point_light_shade(double x, double y, double cx, double cy, double r, const RenderedAppearance& a, double min_ndoth) {
  const double dx = x - cx, dy = y - cy;
  const double nz2 = std::max(0.0, 1.0 - (dx * dx + dy * dy) / (r * r));
  const double nx = dx / r, ny = dy / r, nz = std::sqrt(nz2);
  // Surface point (x, y, r nz); light direction from it.
  double lx = a.light_px[0] - x, ly = a.light_px[1] - y, lz = a.light_px[2] - r * nz;
  const double ln = std::sqrt(lx * lx + ly * ly + lz * lz);
  lx /= ln, ly /= ln, lz /= ln;
  const double ndotl = nx * lx + ny * ly + nz * lz;
  double value = a.ambient;
  if (ndotl > 0) {
    value += a.diffuse * ndotl;
    double hx = lx, hy = ly, hz = lz + 1.0;  // light + view (0, 0, 1)
    const double hn = std::sqrt(hx * hx + hy * hy + hz * hz);
    const double ndoth = (nx * hx + ny * hy + nz * hz) / hn;
    if (ndoth > min_ndoth) value += a.specular * std::pow(ndoth, a.shininess);
  }
  return value;
}

/// Premultiplied intensity (coverage x mean shading) of a point-lit sphere
/// over a block, given the block's coverage `cov`. The shading is averaged on
/// ss x ss subpixel centres that fall inside the outline (ss_inside x
/// ss_inside in pixels wholly inside it, where the shading is smooth and the
/// cost is); a pixel the outline only grazes (no centre inside) takes the
/// shading of the outline point nearest to the pixel centre (nz = 0 there,
/// the darkest rim).
std::vector<double> point_light_premult(double cx, double cy, double r, const RenderedAppearance& a, const std::vector<double>& cov,
                                        int col0, int row0, int cols, int rows, int ss_edge, int ss_inside) {
  std::vector<double> out(cov.size(), 0.0);
  const double r2 = r * r;
  // Below this n.h the specular term is under 1e-9 of `specular` (invisible
  // even at 16 bit): skip its pow(), the bulk of the cost.
  const double min_ndoth = std::pow(1e-9, 1.0 / a.shininess);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * cols + j;
      if (cov[k] <= 0) continue;
      const double px = col0 + j, py = row0 + i;
      const int ss = cov[k] >= 1.0 ? ss_inside : ss_edge;
      double sum = 0;
      int n_in = 0;
      for (int u = 0; u < ss; ++u) {
        const double y = py - 0.5 + (u + 0.5) / ss;
        for (int v = 0; v < ss; ++v) {
          const double x = px - 0.5 + (v + 0.5) / ss;
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) >= r2) continue;
          sum += point_light_shade(x, y, cx, cy, r, a, min_ndoth);
          ++n_in;
        }
      }
      double mean = 0;
      if (n_in > 0) {
        mean = sum / n_in;
      } else {
        const double d = std::hypot(px - cx, py - cy);
        const double ex = d > 0 ? cx + (px - cx) * r / d : cx + r, ey = d > 0 ? cy + (py - cy) * r / d : cy;
        mean = point_light_shade(ex, ey, cx, cy, r, a, min_ndoth);
      }
      out[k] = cov[k] * mean;
    }
  return out;
}

/// Paints `value` with coverage `cov` (row-major block at col0,row0) onto canvas.
void paint(cv::Mat& canvas, const std::vector<double>& cov, const std::vector<double>& premult, int col0,
           int row0, int cols, int rows) {
  for (int i = 0; i < rows; ++i) {
    const int y = row0 + i;
    if (y < 0 || y >= canvas.rows) continue;
    auto* line = canvas.ptr<double>(y);
    for (int j = 0; j < cols; ++j) {
      const int x = col0 + j;
      if (x < 0 || x >= canvas.cols) continue;
      const std::size_t k = static_cast<std::size_t>(i) * cols + j;
      line[x] = line[x] * (1.0 - cov[k]) + premult[k];
    }
  }
}

/// Adds a block's coverage and premultiplied intensity into the frame-sized sums.
void accumulate(cv::Mat& coverage, cv::Mat& premult_sum, const std::vector<double>& cov,
                const std::vector<double>& premult, int col0, int row0, int cols, int rows) {
  for (int i = 0; i < rows; ++i) {
    auto* c = coverage.ptr<double>(row0 + i) + col0;
    auto* p = premult_sum.ptr<double>(row0 + i) + col0;
    for (int j = 0; j < cols; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * cols + j;
      c[j] += cov[k], p[j] += premult[k];
    }
  }
}

/// Adds one disk's coverage (of its outline) and premultiplied intensity
/// into the frame-sized sums; the block is clipped to the frame.
void draw_disk(cv::Mat& coverage, cv::Mat& premult_sum, const Disk& d, const RenderOptions& o) {
  const RenderedAppearance& a = o.appearance;
  const auto layers = appearance_layers(d.r, a);
  // Motion blur: average the coverage over sub-positions spread symmetrically
  // about the frame-time position (the truth), spaced <= 0.25 px.
  const double sx = d.vx * a.exposure_frames, sy = d.vy * a.exposure_frames;
  const double smear = std::hypot(sx, sy);
  const int n_pos = smear > 0 ? static_cast<int>(std::ceil(smear / 0.25)) + 1 : 1;
  const double reach = d.r + 0.5 * smear + 2.0;
  if (d.x + reach < 0 || d.y + reach < 0 || d.x - reach > coverage.cols || d.y - reach > coverage.rows) return;
  const int col0 = static_cast<int>(std::floor(d.x - reach)), row0 = static_cast<int>(std::floor(d.y - reach));
  const int col1 = static_cast<int>(std::ceil(d.x + reach)), row1 = static_cast<int>(std::ceil(d.y + reach));
  // Clip the block to the canvas.
  const int c0 = std::max(col0, 0), r0 = std::max(row0, 0);
  const int cols = std::min(col1, coverage.cols - 1) - c0 + 1, rows = std::min(row1, coverage.rows - 1) - r0 + 1;
  if (cols <= 0 || rows <= 0) return;
  const std::size_t n = static_cast<std::size_t>(cols) * rows;
  std::vector<double> cov(n, 0.0), premult(n, 0.0);
  for (int p = 0; p < n_pos; ++p) {
    const double t = n_pos == 1 ? 0.0 : -0.5 + static_cast<double>(p) / (n_pos - 1);
    const double px = d.x + t * sx, py = d.y + t * sy;
    if (a.lighting == Lighting::FrontLitPointLight) {
      const auto c = disk_coverage(px, py, d.r, c0, r0, cols, rows, o.supersample);
      const auto pre = point_light_premult(px, py, d.r, a, c, c0, r0, cols, rows, std::max(o.supersample, 8),
                                           std::max(o.supersample, 4));
      for (std::size_t k = 0; k < n; ++k) cov[k] += c[k] / n_pos, premult[k] += pre[k] / n_pos;
      continue;
    }
    double below = 0.0;  // value of the enclosing layer
    for (std::size_t l = 0; l < layers.size(); ++l) {
      const Layer& L = layers[l];
      const auto c = disk_coverage(px + L.dx, py + L.dy, L.r, c0, r0, cols, rows, o.supersample);
      const double step = L.value - below;
      for (std::size_t k = 0; k < n; ++k) {
        if (l == 0) cov[k] += c[k] / n_pos;
        premult[k] += step * c[k] / n_pos;
      }
      below = L.value;
    }
  }
  accumulate(coverage, premult_sum, cov, premult, c0, r0, cols, rows);
}

bool inside_polygon(const std::vector<double>& p, double x, double y) {
  bool in = false;
  const std::size_t n = p.size() / 2;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = p[2 * i], yi = p[2 * i + 1], xj = p[2 * j], yj = p[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

void draw_obstacle(cv::Mat& canvas, const Obstacle& ob, const RenderOptions& o) {
  if (ob.circle_px) {
    const auto [cx, cy, r] = *ob.circle_px;
    const int c0 = std::max(0, static_cast<int>(std::floor(cx - r - 1)));
    const int r0 = std::max(0, static_cast<int>(std::floor(cy - r - 1)));
    const int cols = std::min(canvas.cols - 1, static_cast<int>(std::ceil(cx + r + 1))) - c0 + 1;
    const int rows = std::min(canvas.rows - 1, static_cast<int>(std::ceil(cy + r + 1))) - r0 + 1;
    if (cols <= 0 || rows <= 0) return;
    auto cov = disk_coverage(cx, cy, r, c0, r0, cols, rows, o.supersample);
    std::vector<double> pre(cov.size());
    for (std::size_t k = 0; k < cov.size(); ++k) pre[k] = ob.intensity * cov[k];
    paint(canvas, cov, pre, c0, r0, cols, rows);
  }
  if (ob.polygon_px.size() >= 6) {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (std::size_t i = 0; i + 1 < ob.polygon_px.size(); i += 2) {
      xmin = std::min(xmin, ob.polygon_px[i]), xmax = std::max(xmax, ob.polygon_px[i]);
      ymin = std::min(ymin, ob.polygon_px[i + 1]), ymax = std::max(ymax, ob.polygon_px[i + 1]);
    }
    const int c0 = std::max(0, static_cast<int>(std::floor(xmin))), r0 = std::max(0, static_cast<int>(std::floor(ymin)));
    const int c1 = std::min(canvas.cols - 1, static_cast<int>(std::ceil(xmax)));
    const int r1 = std::min(canvas.rows - 1, static_cast<int>(std::ceil(ymax)));
    const int ss = std::max(o.supersample, 8);
    for (int i = r0; i <= r1; ++i) {
      auto* line = canvas.ptr<double>(i);
      for (int j = c0; j <= c1; ++j) {
        int in = 0;
        for (int a = 0; a < ss; ++a)
          for (int b = 0; b < ss; ++b)
            in += inside_polygon(ob.polygon_px, j - 0.5 + (b + 0.5) / ss, i - 0.5 + (a + 0.5) / ss);
        const double c = static_cast<double>(in) / (ss * ss);
        line[j] = line[j] * (1.0 - c) + ob.intensity * c;
      }
    }
  }
}

/// Illumination factor 1 + g (s - 1/2), s in [0, 1] the position along the
/// gradient direction between the frame's extreme pixel centres.
void apply_gradient(cv::Mat& canvas, const RenderedAppearance& a) {
  if (a.gradient == 0.0) return;
  const double ux = std::cos(a.gradient_angle_rad), uy = std::sin(a.gradient_angle_rad);
  double smin = 1e300, smax = -1e300;
  for (double cx : {0.0, canvas.cols - 1.0})
    for (double cy : {0.0, canvas.rows - 1.0}) smin = std::min(smin, cx * ux + cy * uy), smax = std::max(smax, cx * ux + cy * uy);
  const double span = smax - smin;
  if (span <= 0) return;
  for (int i = 0; i < canvas.rows; ++i) {
    auto* line = canvas.ptr<double>(i);
    for (int j = 0; j < canvas.cols; ++j) line[j] *= 1.0 + a.gradient * ((j * ux + i * uy - smin) / span - 0.5);
  }
}

/// SplitMix64 finaliser: decorrelates (seed, frame) pairs for the noise generator.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

RenderedAppearance default_appearance(Lighting lighting) {
  RenderedAppearance a;
  a.lighting = lighting;
  if (lighting == Lighting::FrontLitSpecular) a.background = 0.25, a.disk = 0.55, a.rim = 0.08, a.highlight = 0.95;
  if (lighting == Lighting::FrontLitPointLight) a.background = 0.1;
  return a;
}

void validate(const RenderOptions& o) {
  if (o.width <= 0 || o.height <= 0)
    throw ConfigError(describe("render options", "frame size must be positive (" + std::to_string(o.width) + " x " +
                                                     std::to_string(o.height) + ")"));
  // Before any allocation: a frame (and its supersampled and float copies) must fit in memory.
  constexpr std::int64_t kMaxPixels = std::int64_t{1} << 28;  // as ptv::io::kMaxFramePixels
  if (static_cast<std::int64_t>(o.width) * o.height > kMaxPixels)
    throw ConfigError(describe("render options", "frame size " + std::to_string(o.width) + " x " +
                                                     std::to_string(o.height) + " px is too large (at most " +
                                                     std::to_string(kMaxPixels) + " px a frame)"));
  if (o.supersample < 0 || o.supersample > 64)
    throw ConfigError(describe("render option supersample", "must be 0 (exact) or 1..64 (" + std::to_string(o.supersample) + ")"));
  const RenderedAppearance& a = o.appearance;
  require_unit(a.background, "background");
  require_unit(a.disk, "disk");
  require_unit(a.rim, "rim");
  require_unit(a.highlight, "highlight");
  require_unit(a.highlight_radius_frac, "highlight_radius_frac");
  require_non_negative(a.rim_width_px, "render option rim_width_px");
  require_non_negative(a.noise_sigma, "render option noise_sigma");
  require_non_negative(a.blur_sigma_px, "render option blur_sigma_px");
  if (a.blur_sigma_px > 100)  // the kernel is ~6 sigma wide: 1e5 px ran past a minute, 1e308 px overflowed
    throw ConfigError(describe("render option blur_sigma_px", "must be at most 100 px (" + std::to_string(a.blur_sigma_px) + ")"));
  require_unit(a.exposure_frames, "exposure_frames");
  require_finite(a.gradient_angle_rad, "render option gradient_angle_rad");
  require_finite(a.highlight_offset_frac[0], "render option highlight_offset_frac[0]");
  require_finite(a.highlight_offset_frac[1], "render option highlight_offset_frac[1]");
  for (int k = 0; k < 3; ++k) require_finite(a.light_px[k], "render option light_px[" + std::to_string(k) + "]");
  if (a.lighting == Lighting::FrontLitPointLight && !(a.light_px[2] > 0))
    throw ConfigError(describe("render option light_px[2]", "the light must be above the spheres, z > 0 px (" +
                                                                std::to_string(a.light_px[2]) + ")"));
  require_unit(a.ambient, "ambient");
  require_non_negative(a.diffuse, "render option diffuse");
  require_non_negative(a.specular, "render option specular");
  require_positive(a.shininess, "render option shininess");
  if (!std::isfinite(a.gradient) || std::abs(a.gradient) >= 2.0)
    throw ConfigError(describe("render option gradient", "must be in (-2, 2) so the illumination stays positive (" +
                                                             std::to_string(a.gradient) + ")"));
  if (a.bit_depth != 8 && a.bit_depth != 16)
    throw ConfigError(describe("render option bit_depth", "must be 8 or 16 (" + std::to_string(a.bit_depth) + ")"));
  for (std::size_t i = 0; i < o.obstacles.size(); ++i) {
    const auto& ob = o.obstacles[i];
    const std::string where = "render obstacle " + std::to_string(i);
    require_unit(ob.intensity, where + " intensity");
    if (!ob.polygon_px.empty() && (ob.polygon_px.size() % 2 != 0 || ob.polygon_px.size() < 6))
      throw ConfigError(describe(where, "polygon needs >= 3 x,y pairs (" + std::to_string(ob.polygon_px.size()) + " numbers)"));
    for (double v : ob.polygon_px) require_finite(v, where + " polygon");
    if (ob.circle_px) {
      require_finite((*ob.circle_px)[0], where + " circle x");
      require_finite((*ob.circle_px)[1], where + " circle y");
      require_positive((*ob.circle_px)[2], where + " circle r");
    }
  }
}

cv::Mat render_frame(const std::vector<Disk>& disks, const RenderOptions& o, std::int64_t frame_index) {
  validate(o);
  const RenderedAppearance& a = o.appearance;
  cv::Mat canvas(o.height, o.width, CV_64F, cv::Scalar(a.background));
  for (const auto& ob : o.obstacles) draw_obstacle(canvas, ob, o);
  // Disks do not overlap, so their coverages add exactly, also in the pixels
  // two touching disks share: I = under (1 - sum c) + sum(premultiplied).
  cv::Mat coverage(o.height, o.width, CV_64F, cv::Scalar(0.0)), premult(o.height, o.width, CV_64F, cv::Scalar(0.0));
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const Disk& d = disks[i];
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.vx) || !std::isfinite(d.vy) ||
        !(d.r > 0) || !std::isfinite(d.r))
      throw InputError(describe("render_frame: disk " + std::to_string(i) + " of frame " + std::to_string(frame_index),
                                "needs finite x, y, vx, vy and r > 0 (r = " + std::to_string(d.r) + ")"));
    if (std::hypot(d.vx, d.vy) * a.exposure_frames > std::hypot(o.width, o.height))
      throw InputError(describe("render_frame: disk " + std::to_string(i) + " of frame " + std::to_string(frame_index),
                                "motion smear longer than the frame diagonal (v = " + std::to_string(std::hypot(d.vx, d.vy)) +
                                    " px/frame)"));
    draw_disk(coverage, premult, d, o);
  }
  for (int i = 0; i < canvas.rows; ++i) {
    auto* under = canvas.ptr<double>(i);
    const auto* c = coverage.ptr<double>(i);
    const auto* p = premult.ptr<double>(i);
    for (int j = 0; j < canvas.cols; ++j) {
      // Overlapping disks (never made by scenes.hpp) would cover > 1: normalise.
      if (c[j] > 1.0) under[j] = p[j] / c[j];
      else under[j] = under[j] * (1.0 - c[j]) + p[j];
    }
  }
  apply_gradient(canvas, a);
  if (a.blur_sigma_px > 0) cv::GaussianBlur(canvas, canvas, cv::Size(0, 0), a.blur_sigma_px, a.blur_sigma_px, cv::BORDER_REPLICATE);
  if (a.noise_sigma > 0) {
    cv::Mat noise(canvas.size(), CV_64F);
    cv::RNG rng(mix(o.seed ^ mix(static_cast<std::uint64_t>(frame_index))));
    rng.fill(noise, cv::RNG::NORMAL, 0.0, a.noise_sigma);
    canvas += noise;
  }
  const double full = a.bit_depth == 16 ? 65535.0 : 255.0;
  cv::Mat out;
  // convertTo rounds to nearest and saturates to the type's range.
  canvas.convertTo(out, a.bit_depth == 16 ? CV_16U : CV_8U, full);
  return out;
}

std::vector<std::vector<Disk>> disks_by_frame(const PixelTracks& truth, std::vector<std::int64_t>* frames_out) {
  // Per particle: its points in frame order, for the velocities.
  std::map<std::int64_t, std::vector<const PixelTrackPoint*>> by_particle;
  std::map<std::int64_t, std::size_t> frame_slot;
  for (const auto& p : truth) {
    by_particle[p.particle].push_back(&p);
    frame_slot.emplace(p.frame, 0);
  }
  std::size_t slot = 0;
  std::vector<std::int64_t> frames;
  for (auto& [f, s] : frame_slot) s = slot++, frames.push_back(f);
  std::vector<std::vector<Disk>> out(frames.size());
  for (auto& [id, pts] : by_particle) {
    std::sort(pts.begin(), pts.end(), [](auto* a, auto* b) { return a->frame < b->frame; });
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (k > 0 && pts[k]->frame == pts[k - 1]->frame)
        throw InputError(describe("truth tracks", "particle " + std::to_string(id) + " appears twice in frame " +
                                                      std::to_string(pts[k]->frame)));
      const auto* lo = pts[k > 0 ? k - 1 : k];
      const auto* hi = pts[k + 1 < pts.size() ? k + 1 : k];
      Disk d{pts[k]->x, pts[k]->y, pts[k]->r, 0, 0};
      if (hi->frame != lo->frame) {
        const double dt = static_cast<double>(hi->frame - lo->frame);
        d.vx = (hi->x - lo->x) / dt, d.vy = (hi->y - lo->y) / dt;
      }
      out[frame_slot[pts[k]->frame]].push_back(d);
    }
  }
  if (frames_out) *frames_out = frames;
  return out;
}

void write_truth_csv(const PixelTracks& truth, const std::filesystem::path& path) {
  std::ofstream f(path);
  if (!f) throw InputError(describe(path.string(), "cannot open for writing"));
  f << "frame,particle,x,y,r\n";
  char line[160];
  for (const auto& p : truth) {
    std::snprintf(line, sizeof line, "%lld,%lld,%.17g,%.17g,%.17g\n", static_cast<long long>(p.frame),
                  static_cast<long long>(p.particle), p.x, p.y, p.r);
    f << line;
  }
  if (!f) throw InputError(describe(path.string(), "write failed"));
}

std::string frame_file_name(std::int64_t frame) {
  char name[48];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(frame));
  return name;
}

void write_png(const cv::Mat& image, const std::filesystem::path& path) {
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, 6};
  std::vector<unsigned char> png;
  bool ok = false;
  try {
    ok = cv::imencode(".png", image, png, params);
  } catch (const cv::Exception& e) {
    throw InputError(describe(display_path(path).string(), std::string("cannot encode PNG: ") + e.what()));
  }
  if (!ok) throw InputError(describe(display_path(path).string(), "cannot encode PNG"));
  // Written by the one checked writer: a full disk names the file and the system's reason.
  write_text_atomic(path, std::string(png.begin(), png.end()));
}

void render_sequence(const PixelTracks& truth, const RenderOptions& options, const std::filesystem::path& folder) {
  validate(options);
  std::filesystem::create_directories(folder);
  std::vector<std::int64_t> frames;
  const auto disks = disks_by_frame(truth, &frames);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto img = render_frame(disks[k], options, frames[k]);
    write_png(img, folder / frame_file_name(frames[k]));
  }
  write_truth_csv(truth, folder / "truth.csv");
}

}  // namespace ptv::synth
