#include "ptv/synth/scenes.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <unordered_map>

#include "ptv/core/error.hpp"
#include "ptv/core/units.hpp"
#include "ptv/synth/coverage.hpp"

namespace ptv::synth {
namespace {

/// Hexagonal packing fraction of disks with mean square radius r2 at spacing a.
double hex_phi(double mean_r2, double a) { return units::pi * mean_r2 / (std::sqrt(3.0) / 2.0 * a * a); }

/// Area of the disks inside [x0, x1] x [y0, y1] over the rectangle's area.
double area_fraction(const std::vector<Disk>& disks, double x0, double x1, double y0, double y1) {
  double a = 0;
  for (const auto& d : disks) a += disk_rect_area(d.x, d.y, d.r, x0, x1, y0, y1);
  return a / ((x1 - x0) * (y1 - y0));
}

/// Uniform-grid neighbour search over a fixed bounding box (cells of `cell` px).
class Grid {
 public:
  Grid(double x0, double y0, double x1, double y1, double cell)
      : x0_(x0), y0_(y0), cell_(cell), nx_(std::max(1, int((x1 - x0) / cell) + 1)), ny_(std::max(1, int((y1 - y0) / cell) + 1)),
        cells_(static_cast<std::size_t>(nx_) * ny_) {}
  void build(const std::vector<Disk>& d) {
    for (auto& c : cells_) c.clear();
    for (std::size_t i = 0; i < d.size(); ++i) cells_[index(d[i].x, d[i].y)].push_back(static_cast<int>(i));
  }
  /// Calls f(j) for every particle in the 3 x 3 cells around (x, y).
  template <class F>
  void around(double x, double y, F&& f) const {
    const int cx = ix(x), cy = iy(y);
    for (int a = std::max(0, cy - 1); a <= std::min(ny_ - 1, cy + 1); ++a)
      for (int b = std::max(0, cx - 1); b <= std::min(nx_ - 1, cx + 1); ++b)
        for (int j : cells_[static_cast<std::size_t>(a) * nx_ + b]) f(j);
  }

 private:
  int ix(double x) const { return std::clamp(int(std::floor((x - x0_) / cell_)), 0, nx_ - 1); }
  int iy(double y) const { return std::clamp(int(std::floor((y - y0_) / cell_)), 0, ny_ - 1); }
  std::size_t index(double x, double y) const { return static_cast<std::size_t>(iy(y)) * nx_ + ix(x); }
  double x0_, y0_, cell_;
  int nx_, ny_;
  std::vector<std::vector<int>> cells_;
};

/// Packing of the rectangle [x0, x1] x [y0, y1] (pixel-edge coordinates).
std::vector<Disk> packing_in_rect(double x0, double x1, double y0, double y1, double r_px, double phi,
                                  std::uint64_t seed, double spread) {
  const std::string where = "dense_packing";
  require_positive(r_px, where + " r_px");
  require_non_negative(spread, where + " r_spread_px");
  if (spread >= r_px) throw ConfigError(describe(where + " r_spread_px", "must be < r_px (" + std::to_string(spread) + ")"));
  if (!(phi > 0) || !std::isfinite(phi)) throw ConfigError(describe(where + " phi", "must be > 0 (" + std::to_string(phi) + ")"));
  const double r_max = r_px + spread, mean_r2 = r_px * r_px + spread * spread / 3.0;
  const double phi_max = hex_phi(mean_r2, 2.0 * r_max);
  if (phi > phi_max)
    throw ConfigError(describe(where + " phi", "above the hexagonal maximum " + std::to_string(phi_max) +
                                                   " for these radii (" + std::to_string(phi) + ")"));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // Lattice slightly denser than asked (3%), then vacancies bring phi down to it:
  // point defects as in real monolayers, and an exact phi despite the border.
  const double phi_lattice = std::min(phi * 1.03, phi_max);
  const double a = std::sqrt(units::pi * mean_r2 / (std::sqrt(3.0) / 2.0 * phi_lattice));
  const double jitter = 0.5 * (a - 2.0 * r_max);  // each centre moves at most this far: no overlap
  const double theta = u01(rng) * units::pi / 3.0;
  const double e1x = a * std::cos(theta), e1y = a * std::sin(theta);
  const double e2x = a * std::cos(theta + units::pi / 3.0), e2y = a * std::sin(theta + units::pi / 3.0);
  const double cx = 0.5 * (x0 + x1) + a * u01(rng), cy = 0.5 * (y0 + y1) + a * u01(rng);
  const double reach = 0.5 * std::hypot(x1 - x0, y1 - y0) + 2 * r_max + a;
  const int n = static_cast<int>(reach / (a * std::sqrt(3.0) / 2.0)) + 2;
  std::vector<Disk> disks;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      double x = cx + i * e1x + j * e2x, y = cy + i * e1y + j * e2y;
      const double rr = spread > 0 ? r_px + spread * (2 * u01(rng) - 1) : r_px;
      const double ang = 2 * units::pi * u01(rng), rad = jitter * std::sqrt(u01(rng));
      x += rad * std::cos(ang), y += rad * std::sin(ang);
      // Keep every disk that shows in the rectangle, even partly.
      if (x > x0 - rr && x < x1 + rr && y > y0 - rr && y < y1 + rr) disks.push_back({x, y, rr, 0, 0});
    }
  // Vacancies: remove random disks until phi reaches the target.
  std::shuffle(disks.begin(), disks.end(), rng);
  const double area = (x1 - x0) * (y1 - y0);
  double current = area_fraction(disks, x0, x1, y0, y1);
  while (!disks.empty()) {
    const Disk& d = disks.back();
    const double share = disk_rect_area(d.x, d.y, d.r, x0, x1, y0, y1) / area;
    if (std::abs(current - share - phi) >= std::abs(current - phi)) break;
    current -= share;
    disks.pop_back();
  }
  std::sort(disks.begin(), disks.end(), [](const Disk& p, const Disk& q) { return p.y != q.y ? p.y < q.y : p.x < q.x; });
  return disks;
}

}  // namespace

std::vector<Disk> dense_packing(int width, int height, double r_px, double phi, std::uint64_t seed, double r_spread_px) {
  if (width <= 0 || height <= 0)
    throw ConfigError(describe("dense_packing frame size", std::to_string(width) + " x " + std::to_string(height)));
  return packing_in_rect(-0.5, width - 0.5, -0.5, height - 0.5, r_px, phi, seed, r_spread_px);
}

namespace {

void check_lattice_options(int width, int height, const LatticeOptions& o) {
  const std::string where = "lattice_packing";
  if (width <= 0 || height <= 0)
    throw ConfigError(describe(where + " frame size", std::to_string(width) + " x " + std::to_string(height)));
  require_positive(o.r_px, where + " r_px");
  require_non_negative(o.gap_px, where + " gap_px");
  require_non_negative(o.jitter_px, where + " jitter_px");
  if (o.grains < 1 || o.grains > 10000)
    throw ConfigError(describe(where + " grains", "must be in 1..10000 (" + std::to_string(o.grains) + ")"));
  if (!(o.vacancy_frac >= 0 && o.vacancy_frac <= 0.5))
    throw ConfigError(describe(where + " vacancy_frac", "must be in [0, 0.5] (" + std::to_string(o.vacancy_frac) + ")"));
  if (o.faults < 0 || o.faults > 1000)
    throw ConfigError(describe(where + " faults", "must be in 0..1000 (" + std::to_string(o.faults) + ")"));
}

// What every grain of a lattice_packing shares, px.
struct Lattice {
  double x0, x1, y0, y1;  // the frame's pixel edges
  double r, a;            // disk radius; spacing 2 r + gap
  double jitter;          // largest site displacement
  double vacancy_frac;
  int rows;               // rows (and sites per row) each side of a grain's seed that reach across the frame
};

// A crystal grain: its seed point, orientation, lattice offset, and the rows
// where a stacking fault slips it.
struct Grain {
  double sx, sy, theta, ox, oy;
  std::vector<int> fault_rows;  // rows j >= each of these slip (cumulative)
};

// The grains, then the faults each falls to (the random numbers in this order).
std::vector<Grain> seed_grains(const Lattice& L, const LatticeOptions& o, std::mt19937_64& rng,
                               std::uniform_real_distribution<double>& u01) {
  std::vector<Grain> grains(static_cast<std::size_t>(o.grains));
  for (auto& g : grains) {
    g.sx = L.x0 + (L.x1 - L.x0) * u01(rng), g.sy = L.y0 + (L.y1 - L.y0) * u01(rng);
    g.theta = u01(rng) * units::pi / 3.0;  // the lattice repeats every 60 degrees
    g.ox = L.a * u01(rng), g.oy = L.a * u01(rng);
  }
  for (int k = 0; k < o.faults; ++k) {
    auto& g = grains[static_cast<std::size_t>(rng() % grains.size())];
    // A row near the grain's seed, so the fault crosses the grain, not its far edge.
    g.fault_rows.push_back(static_cast<int>(std::lround(6.0 * (u01(rng) - 0.5))));
  }
  return grains;
}

std::size_t nearest_grain(const std::vector<Grain>& grains, double x, double y) {
  std::size_t best = 0;
  double best_d2 = 1e300;
  for (std::size_t k = 0; k < grains.size(); ++k) {
    const double d2 = (x - grains[k].sx) * (x - grains[k].sx) + (y - grains[k].sy) * (y - grains[k].sy);
    if (d2 < best_d2) best_d2 = d2, best = k;
  }
  return best;
}

// The disks of grain gi: its lattice sites in the frame that lie nearer its
// seed than any other grain's, jittered, vacancies left out.
std::vector<Disk> grain_disks(const std::vector<Grain>& grains, std::size_t gi, const Lattice& L, std::mt19937_64& rng,
                              std::uniform_real_distribution<double>& u01) {
  // The half-plane beyond a fault row moves by a/2 along the rows and by
  // (1 - sqrt(3)/2) a across them: the two rows at the fault become square
  // stacked at spacing a (no overlap), the crystal on each side is unchanged.
  const double a = L.a, r = L.r, slip_across = (1.0 - std::sqrt(3.0) / 2.0) * a;
  const Grain& g = grains[gi];
  const double ux = std::cos(g.theta), uy = std::sin(g.theta);  // along the rows
  const double wx = -uy, wy = ux;                                 // across them
  const double cx = g.sx + g.ox, cy = g.sy + g.oy;
  std::vector<Disk> mine;
  for (int j = -L.rows; j <= L.rows; ++j) {
    int slips = 0;
    for (int fr : g.fault_rows) slips += j >= fr;
    const double along0 = 0.5 * a * j + 0.5 * a * slips, across = std::sqrt(3.0) / 2.0 * a * j + slip_across * slips;
    for (int i = -L.rows; i <= L.rows; ++i) {
      const double along = along0 + a * i;
      double x = cx + along * ux + across * wx, y = cy + along * uy + across * wy;
      if (!(x > L.x0 - r && x < L.x1 + r && y > L.y0 - r && y < L.y1 + r)) continue;
      if (nearest_grain(grains, x, y) != gi) continue;
      // Every site draws its random numbers, kept or not, so vacancies do
      // not shift the jitter of the sites after them.
      const double ang = 2 * units::pi * u01(rng), rad = L.jitter * std::sqrt(u01(rng));
      const bool vacant = u01(rng) < L.vacancy_frac;
      if (vacant) continue;
      x += rad * std::cos(ang), y += rad * std::sin(ang);
      mine.push_back({x, y, r, 0, 0});
    }
  }
  return mine;
}

// Grain boundaries: a disk of `mine` joins `kept` unless it overlaps one of an earlier grain.
void add_clear_of_earlier_grains(const std::vector<Disk>& mine, double r, Grid& grid, std::vector<Disk>& kept) {
  grid.build(kept);
  const std::size_t n_before = kept.size();
  for (const Disk& d : mine) {
    bool overlaps = false;
    grid.around(d.x, d.y, [&](int q) {
      if (static_cast<std::size_t>(q) < n_before && std::hypot(kept[q].x - d.x, kept[q].y - d.y) < 2 * r) overlaps = true;
    });
    if (!overlaps) kept.push_back(d);
  }
}

}  // namespace

std::vector<Disk> lattice_packing(int width, int height, const LatticeOptions& o) {
  check_lattice_options(width, height, o);
  Lattice L;
  L.r = o.r_px, L.a = 2.0 * L.r + o.gap_px;
  L.jitter = std::min(o.jitter_px, 0.5 * o.gap_px);  // neighbours a apart, each moves <= gap/2
  L.x0 = -0.5, L.x1 = width - 0.5, L.y0 = -0.5, L.y1 = height - 0.5;
  L.vacancy_frac = o.vacancy_frac;
  const double reach = 0.5 * std::hypot(L.x1 - L.x0, L.y1 - L.y0) + 2 * L.a;
  L.rows = static_cast<int>(reach / (L.a * std::sqrt(3.0) / 2.0)) + 2;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const std::vector<Grain> grains = seed_grains(L, o, rng, u01);
  Grid grid(L.x0 - 2 * L.a, L.y0 - 2 * L.a, L.x1 + 2 * L.a, L.y1 + 2 * L.a, L.a);
  std::vector<Disk> kept;
  for (std::size_t gi = 0; gi < grains.size(); ++gi)
    add_clear_of_earlier_grains(grain_disks(grains, gi, L, rng, u01), L.r, grid, kept);
  std::sort(kept.begin(), kept.end(), [](const Disk& p, const Disk& q) { return p.y != q.y ? p.y < q.y : p.x < q.x; });
  return kept;
}

namespace {

// Non-overlap by pushes: Gauss-Seidel pair separation, then the speed cap
// (displacement from `prev` clamped to max_speed); repeated until a sweep
// changes nothing. Each sweep only visits particles moved in the previous one.
// False when the disks could not be kept apart.
bool separate(std::vector<Disk>& disks, const std::vector<Disk>& prev, Grid& grid, double max_speed) {
  constexpr double kPushShare = 0.75;  // each disk moves this share of the overlap: 0.5 = just touching, 0.75 over-relaxes (2x faster settling, tiny extra gaps)
  const double tol = 1e-2;  // target gap (px): the slack lets clusters settle fast
  std::vector<char> active(disks.size(), 1), moved(disks.size(), 0);
  bool settled = false;
  for (int sweep = 0; sweep < 5000 && !settled; ++sweep) {
    settled = true;
    std::fill(moved.begin(), moved.end(), 0);
    grid.build(disks);
    for (std::size_t i = 0; i < disks.size(); ++i) {
      if (!active[i]) continue;
      grid.around(disks[i].x, disks[i].y, [&](int j) {
        if (j == static_cast<int>(i) || (active[j] && j < static_cast<int>(i))) return;  // each pair once
        Disk &a = disks[i], &b = disks[j];
        double nx = b.x - a.x, ny = b.y - a.y;
        const double dist = std::hypot(nx, ny), want = a.r + b.r + tol;
        if (dist >= a.r + b.r) return;
        settled = false;
        moved[i] = moved[j] = 1;
        if (dist > 0) nx /= dist, ny /= dist;
        else nx = 1, ny = 0;
        const double push = kPushShare * (want - dist);
        a.x -= push * nx, a.y -= push * ny;
        b.x += push * nx, b.y += push * ny;
      });
    }
    for (std::size_t i = 0; i < disks.size(); ++i) {
      const double dx = disks[i].x - prev[i].x, dy = disks[i].y - prev[i].y, m = std::hypot(dx, dy);
      if (m > max_speed) {
        const double k = max_speed / m * (1.0 - 1e-12);
        disks[i].x = prev[i].x + dx * k, disks[i].y = prev[i].y + dy * k;
        moved[i] = 1;
        settled = false;
      }
    }
    active.swap(moved);
  }
  return settled;
}

// The frames' rows: a disk is listed from the first frame it shows (even
// partly) until it leaves through the bottom, so tracks have no gaps when a
// disk at the side or top edge jiggles just out of view for a frame. Output
// ids are numbered in order of first view.
class TrackRecorder {
 public:
  TrackRecorder(int width, double frame_bottom) : width_(width), bottom_(frame_bottom) {}
  void record(std::int64_t frame, const std::vector<Disk>& disks, const std::vector<std::int64_t>& id) {
    std::vector<PixelTrackPoint> rows;
    for (std::size_t i = 0; i < disks.size(); ++i) {
      auto it = out_id_.find(id[i]);
      if (it == out_id_.end()) {
        if (!visible(disks[i])) continue;
        it = out_id_.emplace(id[i], static_cast<std::int64_t>(out_id_.size())).first;
      }
      rows.push_back({frame, it->second, disks[i].x, disks[i].y, disks[i].r, 1.0});
    }
    std::sort(rows.begin(), rows.end(), [](auto& a, auto& b) { return a.particle < b.particle; });
    tracks_.insert(tracks_.end(), rows.begin(), rows.end());
  }
  PixelTracks take() { return std::move(tracks_); }

 private:
  bool visible(const Disk& d) const {
    return d.x > -0.5 - d.r && d.x < width_ - 0.5 + d.r && d.y > -0.5 - d.r && d.y < bottom_ + d.r;
  }
  int width_;
  double bottom_;
  std::unordered_map<std::int64_t, std::int64_t> out_id_;  // internal id -> id in order of first view
  PixelTracks tracks_;
};

}  // namespace

PixelTracks flow_tracks(int width, int height, double r_px, double phi, int n_frames, double max_speed, std::uint64_t seed) {
  const std::string where = "flow_tracks";
  if (width <= 0 || height <= 0)
    throw ConfigError(describe(where + " frame size", std::to_string(width) + " x " + std::to_string(height)));
  if (n_frames <= 0) throw ConfigError(describe(where + " n_frames", "must be > 0 (" + std::to_string(n_frames) + ")"));
  require_positive(max_speed, where + " max_speed_px_per_frame");
  require_positive(r_px, where + " r_px");

  // Sink flow toward a point E below the frame's bottom centre: v = -Q (p - E) / |p - E|^2,
  // divergence-free away from E, so the packing keeps its density while it converges
  // (rows stretch radially and squeeze sideways; the pushes rearrange them).
  const double frame_bottom = height - 0.5;
  const double ex = 0.5 * (width - 1), d0 = std::max(0.3 * height, 3.0 * r_px), ey = frame_bottom + d0;
  const double nominal = 0.8 * max_speed;  // room for fluctuations and pushes under the cap
  const double Q = nominal * (d0 - r_px);  // nominal speed on the last visible row
  const double fluct = 0.05 * max_speed;   // random velocity fluctuation, px/frame per component
  // Reservoir: every point that flows into view within n_frames starts within rho_need of E
  // (along a ray rho^2 shrinks by 2Q per frame).
  const double far = std::hypot(ex + 0.5 + r_px, ey + 0.5 + r_px);
  const double rho_need = std::sqrt(far * far + 2.0 * Q * n_frames) + 4.0 * r_px;
  const double bx0 = ex - rho_need, bx1 = ex + rho_need, by0 = ey - rho_need, by1 = frame_bottom + r_px;
  auto disks = packing_in_rect(bx0, bx1, by0, by1, r_px, phi, seed, 0.0);
  std::erase_if(disks, [&](const Disk& d) { return std::hypot(d.x - ex, d.y - ey) > rho_need; });
  std::vector<std::int64_t> id(disks.size());
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<std::int64_t>(i);

  std::mt19937_64 rng(seed ^ 0x5eedf10bULL);
  std::normal_distribution<double> gauss(0.0, fluct);
  Grid grid(bx0 - 4 * r_px, by0 - 4 * r_px, bx1 + 4 * r_px, by1 + 4 * r_px, 2.0 * r_px + 1e-6);
  TrackRecorder recorder(width, frame_bottom);
  recorder.record(0, disks, id);
  for (int f = 1; f < n_frames; ++f) {
    const std::vector<Disk> prev = disks;
    for (auto& d : disks) {  // the sink flow plus fluctuations
      const double dx = d.x - ex, dy = d.y - ey, rho2 = dx * dx + dy * dy;
      const double s = std::min(Q / std::sqrt(rho2), nominal) / std::sqrt(rho2);
      d.x += -s * dx + gauss(rng);
      d.y += -s * dy + gauss(rng);
    }
    if (!separate(disks, prev, grid, max_speed))
      throw NumericalError(describe(where, "could not keep disks apart under the speed cap at frame " + std::to_string(f) +
                                               "; lower phi or max_speed_px_per_frame"));
    // Particles fully below the frame have left through the exit.
    std::vector<Disk> kept;
    std::vector<std::int64_t> kept_id;
    for (std::size_t i = 0; i < disks.size(); ++i)
      if (disks[i].y < frame_bottom + disks[i].r) kept.push_back(disks[i]), kept_id.push_back(id[i]);
    disks.swap(kept);
    id.swap(kept_id);
    recorder.record(f, disks, id);
  }
  return recorder.take();
}

}  // namespace ptv::synth
