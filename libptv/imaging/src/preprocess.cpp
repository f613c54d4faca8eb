// Grey-level preparation and polarity decisions.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "internal.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"

namespace ptv::imaging::detail {

namespace {
// Percentiles from a strided sample (exact enough for a stretch, fast).
std::pair<float, float> percentiles(const cv::Mat& f32, double lo, double hi) {
  std::vector<float> v;
  const int step = std::max(1, static_cast<int>(std::sqrt(f32.total() / 40000.0)));
  v.reserve(f32.total() / (step * step) + 1);
  for (int i = 0; i < f32.rows; i += step) {
    const float* row = f32.ptr<float>(i);
    for (int j = 0; j < f32.cols; j += step) v.push_back(row[j]);
  }
  auto at = [&](double q) {
    auto k = static_cast<std::size_t>(q * (v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[k];
  };
  const float a = at(lo), b = at(hi);
  return {a, b};
}

cv::Mat stretch(const cv::Mat& f32) {
  auto [lo, hi] = percentiles(f32, 0.01, 0.99);
  cv::Mat out;
  const double span = hi > lo ? hi - lo : 1.0;
  f32.convertTo(out, CV_32F, 1.0 / span, -lo / span);
  return out;
}
}  // namespace

cv::Mat to_unit_float(const cv::Mat& image) {
  if (image.empty()) throw InputError("imaging::detect: empty image");
  if (image.channels() != 1)
    throw InputError("imaging::detect: image has " + std::to_string(image.channels()) +
                     " channels; expected one (choose a channel when reading frames)");
  if (image.depth() != CV_8U && image.depth() != CV_16U)
    throw InputError("imaging::detect: unsupported pixel depth (OpenCV depth " + std::to_string(image.depth()) +
                     "); expected CV_8U or CV_16U");
  cv::Mat f;
  image.convertTo(f, CV_32F);
  return stretch(f);
}

cv::Mat flatten_illumination(const cv::Mat& unit, double r_px, double reach_radii) {
  // Work at reduced resolution: the illumination varies over many disks.
  const double scale = std::clamp(2.0 / r_px, 0.02, 1.0);
  cv::Mat small;
  cv::resize(unit, small, cv::Size(), scale, scale, cv::INTER_AREA);
  const int k = std::max(3, static_cast<int>(std::lround(reach_radii * r_px * scale)) | 1);
  cv::Mat env;
  cv::dilate(small, env, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  cv::GaussianBlur(env, env, cv::Size(), 1.5 * k);
  cv::resize(env, env, unit.size(), 0, 0, cv::INTER_LINEAR);
  cv::max(env, 0.05, env);  // never divide by ~0
  cv::Mat flat;
  cv::divide(unit - 0.0f, env, flat);
  return stretch(flat);
}

bool sample(const cv::Mat& f, double x, double y, float& value) {
  if (!(x >= 0 && y >= 0 && x <= f.cols - 1 && y <= f.rows - 1)) return false;
  const int j = std::min(static_cast<int>(x), f.cols - 2), i = std::min(static_cast<int>(y), f.rows - 2);
  const float a = static_cast<float>(x - j), b = static_cast<float>(y - i);
  const float* r0 = f.ptr<float>(i);
  const float* r1 = f.ptr<float>(i + 1);
  value = (1 - b) * ((1 - a) * r0[j] + a * r0[j + 1]) + b * ((1 - a) * r1[j] + a * r1[j + 1]);
  return true;
}

std::vector<Candidate> hough_seeds(const cv::Mat& unit, const DetectParams& p, double param2_scale) {
  // Large disks: Hough on an image reduced by the largest integer factor that
  // keeps the smallest radius >= hough_min_radius_px there. Seeds only need to
  // land on the disk (the outline fit is at full resolution), and HoughCircles'
  // cost grows with the edge pixels and radii it scans.
  const int f = std::clamp(static_cast<int>(std::floor(p.r_min_px / p.hough_min_radius_px)), 1, 8);
  cv::Mat small = unit;
  if (f > 1) cv::resize(unit, small, cv::Size(), 1.0 / f, 1.0 / f, cv::INTER_AREA);
  cv::Mat u8;
  small.convertTo(u8, CV_8U, 255.0);
  std::vector<cv::Vec3f> circles;
  const double min_dist = p.min_dist_frac * 2.0 * p.r_min_px / f;
  cv::HoughCircles(u8, circles, cv::HOUGH_GRADIENT, 1.0, min_dist, p.hough_param1, p.hough_param2 * param2_scale,
                   static_cast<int>(std::floor(p.r_min_px / f)), static_cast<int>(std::ceil(p.r_max_px / f)));
  std::vector<Candidate> out;
  out.reserve(circles.size());
  for (const auto& c : circles) {
    Candidate s;
    s.x = (c[0] + 0.5) * f - 0.5;  // pixel centres: x = j in both images
    s.y = (c[1] + 0.5) * f - 0.5;
    s.r = std::clamp(static_cast<double>(c[2]) * f, p.r_min_px, p.r_max_px);
    s.ok = true;
    out.push_back(s);
  }
  return out;
}

namespace {
double ring_mean(const cv::Mat& f, const Candidate& s, double rho0, double rho1) {
  double sum = 0;
  int n = 0;
  for (int a = 0; a < 32; ++a) {
    const double t = 2 * units::pi * a / 32, c = std::cos(t), sn = std::sin(t);
    for (double rho = rho0; rho <= rho1; rho += 0.5) {
      float v;
      if (sample(f, s.x + rho * c, s.y + rho * sn, v)) {
        sum += v;
        ++n;
      }
    }
  }
  return n ? sum / n : 0.0;
}
}  // namespace

double surround_minus_inside(const cv::Mat& unit, const Candidate& c) {
  return ring_mean(unit, c, 1.1 * c.r, 1.4 * c.r) - ring_mean(unit, c, 0.0, 0.6 * c.r);
}

Polarity polarity_from_seeds(const cv::Mat& unit, const std::vector<Candidate>& seeds, double* agreement) {
  int dark = 0, bright = 0;
  const std::size_t stride = std::max<std::size_t>(1, seeds.size() / 200);
  for (std::size_t k = 0; k < seeds.size(); k += stride) {
    (surround_minus_inside(unit, seeds[k]) > 0 ? dark : bright)++;
  }
  if (agreement) *agreement = dark + bright > 0 ? static_cast<double>(std::max(dark, bright)) / (dark + bright) : 1.0;
  return dark >= bright ? Polarity::DarkOnBright : Polarity::BrightOnDark;
}

int outer_edge_sign(const cv::Mat& smooth, const std::vector<Candidate>& seeds, const DetectParams& p,
                    double* agreement) {
  const double rho_a = (1 - p.edge_search_frac) * p.r_min_px, rho_b = (1 + p.edge_search_frac) * p.r_max_px;
  const double h = 0.5;
  const int n = static_cast<int>((rho_b - rho_a) / h) + 1;
  int plus = 0, minus = 0;
  const std::size_t stride = std::max<std::size_t>(1, seeds.size() / 200);
  std::vector<double> prof(n), cnt(n);
  for (std::size_t k = 0; k < seeds.size(); k += stride) {
    std::fill(prof.begin(), prof.end(), 0.0);
    std::fill(cnt.begin(), cnt.end(), 0.0);
    for (int a = 0; a < 32; ++a) {
      const double t = 2 * units::pi * a / 32, c = std::cos(t), sn = std::sin(t);
      for (int i = 0; i < n; ++i) {
        float v;
        const double rho = rho_a + i * h;
        if (sample(smooth, seeds[k].x + rho * c, seeds[k].y + rho * sn, v)) {
          prof[i] += v;
          cnt[i] += 1;
        }
      }
    }
    std::vector<double> d(n, 0.0);
    double dmax = 0;
    for (int i = 1; i + 1 < n; ++i) {
      if (cnt[i - 1] == 0 || cnt[i + 1] == 0) continue;
      d[i] = (prof[i + 1] / cnt[i + 1] - prof[i - 1] / cnt[i - 1]) / (2 * h);
      dmax = std::max(dmax, std::abs(d[i]));
    }
    if (dmax <= 0) continue;
    // The strongest extremum: the disk's own outline is a full circle around
    // the seed, a neighbour's edge only an arc of it.
    int best = 1;
    for (int i = 1; i + 1 < n; ++i)
      if (std::abs(d[i]) > std::abs(d[best])) best = i;
    (d[best] > 0 ? plus : minus)++;
  }
  if (agreement) *agreement = plus + minus > 0 ? static_cast<double>(std::max(plus, minus)) / (plus + minus) : 1.0;
  return plus >= minus ? +1 : -1;
}

}  // namespace ptv::imaging::detail
