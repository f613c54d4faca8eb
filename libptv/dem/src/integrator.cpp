// The pair loop (written once) and velocity Verlet, instantiated per Law x Friction.
#include "ptv/dem/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <istream>
#include <ostream>

#include "cell_grid.hpp"
#include "contact_batch.hpp"
#include "verlet_kernels.hpp"
#include "ptv/core/units.hpp"
#include "ptv/dem/collision.hpp"
#include "ptv/core/error.hpp"
#include "serialize.hpp"
#include "ptv/core/thread_pool.hpp"

namespace ptv::dem {
namespace {

/// CSR neighbour list with an optional 2-vector history per entry.
struct NeighborList {
  std::vector<std::int32_t> start{0};  ///< entries of grain i: [start[i], start[i+1])
  std::vector<std::int32_t> partner;
  std::vector<double> shear;           ///< 2 per entry (friction only)
  // Derived from start and the grains (not saved): grain i of each entry,
  // m_eff and R_eff (these two are constant per pair, so computed once per
  // rebuild instead of two divisions per contact and step).
  std::vector<std::int32_t> owner;
  std::vector<double> meff, reff;

  /// `fixed` null: partners are grains; else partners index the fixed spheres (m_eff = m_i).
  void derive(const Grains& g, const FixedSpheres* fixed) {
    owner.resize(partner.size());
    meff.resize(partner.size());
    reff.resize(partner.size());
    for (std::size_t i = 0; i + 1 < start.size(); ++i)
      for (std::int32_t e = start[i]; e < start[i + 1]; ++e) {
        const std::int32_t j = partner[e];
        const double ri = g.radius[i], rj = fixed ? fixed->radius[j] : g.radius[j];
        owner[e] = static_cast<std::int32_t>(i);
        meff[e] = fixed ? g.mass[i] : g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]);
        reff[e] = ri * rj / (ri + rj);
      }
  }
  void save(std::ostream& o) const { write_vec(o, start); write_vec(o, partner); write_vec(o, shear); }
  void load(std::istream& in) { read_vec(in, start); read_vec(in, partner); read_vec(in, shear); }
};

/// One thread's share of a list search: partners of its grains, in order.
struct FoundPartners {
  std::vector<std::int32_t> grains, fixed, buf;
};

/// Copies the history of pairs present in both lists (both segments sorted by partner).
void carry_history(const NeighborList& old_list, NeighborList& new_list, std::size_t n_old) {
  const std::size_t n = new_list.start.size() - 1;
  for (std::size_t i = 0; i < n && i < n_old; ++i) {
    std::int32_t a = old_list.start[i], a_end = old_list.start[i + 1];
    for (std::int32_t b = new_list.start[i]; b < new_list.start[i + 1]; ++b) {
      while (a < a_end && old_list.partner[a] < new_list.partner[b]) ++a;
      if (a < a_end && old_list.partner[a] == new_list.partner[b]) {
        new_list.shear[2 * b] = old_list.shear[2 * a];
        new_list.shear[2 * b + 1] = old_list.shear[2 * a + 1];
      }
    }
  }
}

template <class Normal, class Friction>
class Engine final : public Integrator {
 public:
  static constexpr bool kFriction = Friction::enabled;

  Engine(World& w, const ContactParams& p, const IntegratorOptions& o) : Integrator(w, p, o) {
    threads_ = o.threads;
    auto& g = world_.grains;
    if constexpr (kFriction) {
      g.omega.assign(g.size(), 0.0);
      g.torque.assign(g.size(), 0.0);
      wall_shear_.assign(4 * g.size(), 0.0);
    } else {
      g.omega.clear();
      g.torque.clear();
    }
    update_inverse_masses();
    // Threads start here, not at the first step: a thread that cannot start
    // is reported before a run has begun.
    if (threads_ > 1) pool_ = std::make_unique<ThreadPool>(threads_, "the DEM force loop");
  }

  const char* law_name() const override { return Normal::name; }
  bool has_friction() const override { return kFriction; }
  std::size_t history_size() const override {
    return kFriction ? (grain_list_.shear.size() + fixed_list_.shear.size() + wall_shear_.size()) / 2 : 0;
  }
  std::int64_t rebuilds() const override { return rebuilds_; }
  void invalidate() override { need_rebuild_ = true; }

  void refresh() override {
    if (need_rebuild_ || !built_) rebuild();
    compute_forces(/*update_history=*/false);
  }

  void run(std::int64_t steps) override {
    if (!built_ || need_rebuild_) {
      rebuild();
      if (!forces_valid_) compute_forces(false);
    }
    auto& g = world_.grains;
    if (inv_mass_.size() != g.size()) update_inverse_masses();
    if (threads_ > 1) {
      run_threaded(steps);
      return;
    }
    const std::size_t n = g.size();
    for (std::int64_t s = 0; s < steps; ++s) {
      const bool moved_far = kick_and_drift(0, n);
      world_.time += options_.dt;
      ++world_.step;
      if (moved_far || need_rebuild_) rebuild();
      compute_forces(true);
      kick(0, n);
      if (check_due()) check_velocities();
    }
  }

  void remove_grains(const std::vector<std::uint8_t>& remove) override {
    auto& g = world_.grains;
    const std::size_t n = g.size();
    std::vector<std::int32_t> new_index(n, -1);
    std::int32_t k = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!remove[i]) new_index[i] = k++;
    if (static_cast<std::size_t>(k) == n) return;
    auto compact = [&](auto& v, std::size_t stride) {
      if (v.empty()) return;
      std::size_t out = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (!remove[i])
          for (std::size_t c = 0; c < stride; ++c) v[out++] = v[stride * i + c];
      v.resize(out);
    };
    compact(g.x, 1); compact(g.y, 1); compact(g.vx, 1); compact(g.vy, 1); compact(g.omega, 1);
    compact(g.fx, 1); compact(g.fy, 1); compact(g.torque, 1); compact(g.radius, 1); compact(g.mass, 1);
    compact(g.id, 1); compact(x0_, 1); compact(y0_, 1); compact(wall_shear_, 4);
    update_inverse_masses();
    if (built_) {
      compact_list(grain_list_, remove, new_index, true);
      compact_list(fixed_list_, remove, new_index, false);
      update_wall_band();
      if (threads_ > 1) update_ranges();
    }
  }

  std::vector<Pair> touching_grain_pairs() const override { return touching(grain_list_, true); }
  std::vector<Pair> touching_fixed_pairs() const override { return touching(fixed_list_, false); }

  std::array<double, 2> shear_of(std::int32_t i, std::int32_t j) const override {
    if constexpr (kFriction) {
      if (built_ && static_cast<std::size_t>(i) + 1 < grain_list_.start.size())
        for (std::int32_t e = grain_list_.start[i]; e < grain_list_.start[i + 1]; ++e)
          if (grain_list_.partner[e] == j) return {grain_list_.shear[2 * e], grain_list_.shear[2 * e + 1]};
    }
    return {0, 0};
  }

  double kinetic_energy() const override {
    const auto& g = world_.grains;
    double e = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      e += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]);
      if constexpr (kFriction) e += 0.5 * g.omega[i] * g.omega[i] / inv_inertia(i);
    }
    return e;
  }

  void save(std::ostream& o) const override {
    write_pod(o, static_cast<std::uint8_t>(built_));
    write_pod(o, static_cast<std::uint8_t>(need_rebuild_));
    write_pod(o, static_cast<std::uint8_t>(forces_valid_));
    write_pod(o, rebuilds_);
    grain_list_.save(o);
    fixed_list_.save(o);
    write_vec(o, wall_shear_);
    write_vec(o, x0_);
    write_vec(o, y0_);
  }
  void load(std::istream& in) override {
    built_ = read_pod<std::uint8_t>(in) != 0;
    need_rebuild_ = read_pod<std::uint8_t>(in) != 0;
    forces_valid_ = read_pod<std::uint8_t>(in) != 0;
    rebuilds_ = read_pod<std::int64_t>(in);
    grain_list_.load(in);
    fixed_list_.load(in);
    grain_list_.derive(world_.grains, nullptr);
    fixed_list_.derive(world_.grains, &world_.fixed);
    read_vec(in, wall_shear_);
    read_vec(in, x0_);
    read_vec(in, y0_);
    update_wall_band();
    if (threads_ > 1) update_ranges();
  }

 private:
  double inv_inertia(std::size_t i) const { return inv_inertia_[i]; }
  /// 1/m and 1/I (I = 2/5 m r^2, a sphere) per grain, refreshed when grains change.
  void update_inverse_masses() {
    const auto& g = world_.grains;
    inv_mass_.resize(g.size());
    inv_inertia_.resize(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
      inv_mass_[i] = 1.0 / g.mass[i];
      inv_inertia_[i] = 1.0 / (0.4 * g.mass[i] * g.radius[i] * g.radius[i]);
    }
  }

  /// First half kick and drift of grains [a, z); true when one of them has
  /// moved more than skin/2 since the last rebuild (or is NaN).
  bool kick_and_drift(std::size_t a, std::size_t z) {
    return detail::kick_and_drift(verlet_arrays(), a, z, options_.dt, 0.25 * options_.skin * options_.skin);
  }

  /// Second half kick of grains [a, z).
  void kick(std::size_t a, std::size_t z) { detail::kick(verlet_arrays(), a, z, options_.dt); }

  detail::VerletArrays verlet_arrays() {
    auto& g = world_.grains;
    return {g.x.data(),      g.y.data(),
            g.vx.data(),     g.vy.data(),
            kFriction ? g.omega.data() : nullptr,
            g.fx.data(),     g.fy.data(),
            kFriction ? g.torque.data() : nullptr,
            inv_mass_.data(), kFriction ? inv_inertia_.data() : nullptr,
            x0_.data(),      y0_.data()};
  }

  bool check_due() const { return options_.check_every > 0 && world_.step % options_.check_every == 0; }

  [[noreturn]] void fail(const std::string& what, std::size_t i, double value) const {
    char buf[512];
    const double ratio = options_.t_c > 0 ? options_.t_c / options_.dt : 0;
    std::snprintf(buf, sizeof buf,
                  "dem: instability at step %lld (t = %.6g sqrt(d/g)): %s, grain id %lld, value %.6g. "
                  "Remedy: reduce dt (now %.4g; t_c/dt = %.3g) or soften kn in stages (now %.4g)",
                  static_cast<long long>(world_.step), world_.time, what.c_str(),
                  static_cast<long long>(i < world_.grains.size() ? world_.grains.id[i] : -1), value, options_.dt,
                  ratio, params_.kn);
    throw NumericalError(buf);
  }

  void check_velocities() const {
    const auto& g = world_.grains;
    const double lim2 = options_.max_speed * options_.max_speed;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double v2 = g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i];
      if (!(v2 <= lim2)) {
        if (!std::isfinite(v2)) fail("non-finite velocity", i, v2);
        fail("speed above stability.max_speed (energy blow-up)", i, std::sqrt(v2));
      }
    }
  }

  /// Partners of grains [a, z): grains j > i within R_i + R_j + skin, and
  /// (when `fixed`) active fixed spheres likewise, each grain's sorted, appended
  /// to out; grain i's counts into list.start[i + 1] and flist.start[i + 1].
  void find_partners(std::size_t a, std::size_t z, bool fixed, NeighborList& list, NeighborList& flist,
                     FoundPartners& out) {
    const auto& g = world_.grains;
    const auto& f = world_.fixed;
    const double skin = options_.skin;
    out.grains.clear();
    out.fixed.clear();
    auto& buf = out.buf;
    for (std::size_t i = a; i < z; ++i) {
      buf.clear();
      grid_.for_each_near(g.x[i], g.y[i], [&](std::int32_t j) {
        if (j <= static_cast<std::int32_t>(i)) return;
        const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j];
        const double cut = g.radius[i] + g.radius[j] + skin;
        if (dx * dx + dy * dy < cut * cut) buf.push_back(j);
      });
      std::sort(buf.begin(), buf.end());
      out.grains.insert(out.grains.end(), buf.begin(), buf.end());
      list.start[i + 1] = static_cast<std::int32_t>(buf.size());
      if (!fixed) continue;
      buf.clear();
      fixed_grid_.for_each_near(g.x[i], g.y[i], [&](std::int32_t j) {
        const double dx = g.x[i] - f.x[j], dy = g.y[i] - f.y[j];
        const double cut = g.radius[i] + f.radius[j] + skin;
        if (dx * dx + dy * dy < cut * cut) buf.push_back(j);
      });
      std::sort(buf.begin(), buf.end());
      out.fixed.insert(out.fixed.end(), buf.begin(), buf.end());
      flist.start[i + 1] = static_cast<std::int32_t>(buf.size());
    }
  }

  void rebuild() {
    auto& g = world_.grains;
    const std::size_t n = g.size();
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(g.x[i]) || !std::isfinite(g.y[i])) fail("non-finite position", i, g.x[i] + g.y[i]);
    const double skin = options_.skin;
    double rmax = 0;
    for (double r : g.radius) rmax = std::max(rmax, r);
    // Grain pairs (half list) and grain / fixed-sphere pairs, partners
    // sorted; on the threads, each a range of grains (the lists do not depend
    // on the split).
    NeighborList list, flist;
    list.start.assign(n + 1, 0);
    flist.start.assign(n + 1, 0);
    const auto& f = world_.fixed;
    if (n > 0) grid_.build(g.x, g.y, 2 * rmax + skin);
    const bool fixed = f.size() > 0 && n > 0;
    if (fixed) {
      double fmax = 0;
      for (double r : f.radius) fmax = std::max(fmax, r);
      fixed_grid_.build(f.x, f.y, rmax + fmax + skin, &f.active);
    }
    const int nt = threads_ > 1 && n > 0 ? threads_ : 1;
    found_.resize(static_cast<std::size_t>(nt));
    auto search = [&](int t) {
      find_partners(n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt),
                    n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt), fixed, list, flist,
                    found_[static_cast<std::size_t>(t)]);
    };
    if (nt > 1)
      team(search);
    else
      search(0);
    for (std::size_t i = 0; i < n; ++i) {
      list.start[i + 1] += list.start[i];
      flist.start[i + 1] += flist.start[i];
    }
    for (const auto& fd : found_) {
      list.partner.insert(list.partner.end(), fd.grains.begin(), fd.grains.end());
      flist.partner.insert(flist.partner.end(), fd.fixed.begin(), fd.fixed.end());
    }
    if constexpr (kFriction) {
      list.shear.assign(2 * list.partner.size(), 0.0);
      flist.shear.assign(2 * flist.partner.size(), 0.0);
      if (built_) {
        carry_history(grain_list_, list, grain_list_.start.size() - 1);
        carry_history(fixed_list_, flist, fixed_list_.start.size() - 1);
      }
      if (wall_shear_.size() != 4 * n) wall_shear_.resize(4 * n, 0.0);
    }
    list.derive(g, nullptr);
    flist.derive(g, &f);
    grain_list_ = std::move(list);
    fixed_list_ = std::move(flist);
    x0_ = g.x;
    y0_ = g.y;
    update_wall_band();
    if (threads_ > 1) update_ranges();
    built_ = true;
    need_rebuild_ = false;
    ++rebuilds_;
  }

  /// Grains within R_i + skin of a side wall at the last rebuild (x0_): until
  /// the next rebuild no other grain can touch a wall. The others' wall
  /// history is zeroed, as the per-step test would do on separation.
  void update_wall_band() {
    const auto& g = world_.grains;
    const auto& w = world_.walls;
    wall_band_.clear();
    for (std::size_t i = 0; i < x0_.size() && i < g.size(); ++i) {
      const double reach = g.radius[i] + options_.skin;
      if (std::fabs(x0_[i] - w.x_left) < reach || std::fabs(x0_[i] - w.x_right) < reach) {
        wall_band_.push_back(static_cast<std::int32_t>(i));
      } else if constexpr (kFriction) {
        std::fill_n(wall_shear_.begin() + 4 * static_cast<std::ptrdiff_t>(i), 4, 0.0);
      }
    }
  }

  void compact_list(NeighborList& l, const std::vector<std::uint8_t>& remove, const std::vector<std::int32_t>& map,
                    bool partner_is_grain) {
    NeighborList out;  // start = {0}
    for (std::size_t i = 0; i + 1 < l.start.size(); ++i) {
      if (remove[i]) continue;
      for (std::int32_t e = l.start[i]; e < l.start[i + 1]; ++e) {
        std::int32_t j = l.partner[e];
        if (partner_is_grain) {
          if (remove[j]) continue;
          j = map[j];
        }
        out.partner.push_back(j);
        if constexpr (kFriction) {
          out.shear.push_back(l.shear[2 * e]);
          out.shear.push_back(l.shear[2 * e + 1]);
        }
      }
      out.start.push_back(static_cast<std::int32_t>(out.partner.size()));
    }
    out.derive(world_.grains, partner_is_grain ? nullptr : &world_.fixed);
    l = std::move(out);
  }

  std::vector<Pair> touching(const NeighborList& l, bool grain) const {
    std::vector<Pair> out;
    if (!built_) return out;
    const auto& g = world_.grains;
    const auto& f = world_.fixed;
    for (std::size_t i = 0; i + 1 < l.start.size(); ++i)
      for (std::int32_t e = l.start[i]; e < l.start[i + 1]; ++e) {
        const std::int32_t j = l.partner[e];
        const double xj = grain ? g.x[j] : f.x[j], yj = grain ? g.y[j] : f.y[j];
        const double rj = grain ? g.radius[j] : f.radius[j];
        if (!grain && !f.active[j]) continue;
        const double dx = g.x[i] - xj, dy = g.y[i] - yj, rs = g.radius[i] + rj;
        if (dx * dx + dy * dy < rs * rs) out.push_back({static_cast<std::int32_t>(i), j});
      }
    return out;
  }

  void check_overlap(double delta, std::size_t i) const {
    if (delta > options_.max_overlap) [[unlikely]] fail("overlap above stability.max_overlap (d)", i, delta);
  }

  // Grain-grain forces of the pairs (i, j) with i in [i_begin, i_end), added
  // to fx, fy, tq (per grain; the grains' own arrays, or a thread's buffer).
  // Block by block of list entries: the block's touching contacts gathered
  // into columns (gather_contacts), their forces computed in one vectorised
  // loop (contact_forces_batch, the same contact_force), then added to the
  // grains in list order (add_batch_forces): the same sums, in the same
  // order, as one contact at a time.
  void grain_pair_forces(std::size_t i_begin, std::size_t i_end, double dt, bool update_history, double* fx,
                         double* fy, double* tq, detail::ContactBatch& batch) {
    const auto& start = grain_list_.start;
    const std::int32_t e_end = start[i_end];
    constexpr auto kRows = static_cast<std::int32_t>(detail::ContactBatch::kRows);
    for (std::int32_t e0 = start[i_begin]; e0 < e_end; e0 += kRows) {
      gather_contacts(e0, std::min(e0 + kRows, e_end), batch);
      detail::contact_forces_batch(Normal{}, Friction{}, batch, params_, params_.mu_grain, dt);
      add_batch_forces(batch, update_history, fx, fy, tq);
    }
  }

  /// The touching grain pairs of list entries [e0, e1) into the batch's
  /// rows, in list order; the history of the entries not touching is zeroed
  /// (it starts from zero at the next contact).
  void gather_contacts(std::int32_t e0, std::int32_t e1, detail::ContactBatch& b) {
    auto& g = world_.grains;
    const auto& gl = grain_list_;
    const double* __restrict x = g.x.data();
    const double* __restrict y = g.y.data();
    const double* __restrict vx = g.vx.data();
    const double* __restrict vy = g.vy.data();
    const double* __restrict om = kFriction ? g.omega.data() : nullptr;
    const double* __restrict rad = g.radius.data();
    const std::int32_t* __restrict partner = gl.partner.data();
    const double* __restrict meff = gl.meff.data();
    const double* __restrict reff = gl.reff.data();
    double* __restrict shear = kFriction ? grain_list_.shear.data() : nullptr;
    std::size_t k = 0;
    for (std::int32_t e = e0; e < e1;) {
      const auto i = static_cast<std::size_t>(gl.owner[e]);
      const double xi = x[i], yi = y[i], ri = rad[i], vxi = vx[i], vyi = vy[i];
      const double wi = kFriction ? ri * om[i] : 0.0;
      const std::int32_t seg_end = std::min(gl.start[i + 1], e1);  // grain i's entries in this block
      for (; e < seg_end; ++e) {
        const std::int32_t j = partner[e];
        const double dx = xi - x[j], dy = yi - y[j];
        const double rsq = dx * dx + dy * dy, radsum = ri + rad[j];
        if (rsq >= radsum * radsum) {
          if constexpr (kFriction) shear[2 * e] = shear[2 * e + 1] = 0.0;
          continue;
        }
        b.entry[k] = e;
        b.dx[k] = dx;
        b.dy[k] = dy;
        b.rsq[k] = rsq;
        b.radsum[k] = radsum;
        b.vrx[k] = vxi - vx[j];
        b.vry[k] = vyi - vy[j];
        b.meff[k] = meff[e];
        b.reff[k] = reff[e];
        if constexpr (kFriction) {
          b.wsum[k] = wi + rad[j] * om[j];
          b.shear0[k] = shear[2 * e];
          b.shear1[k] = shear[2 * e + 1];
        }
        ++k;
      }
    }
    b.size = k;
  }

  /// The rows' forces added to grains i (+) and j (-) in row (= list) order,
  /// each row's overlap checked, its history stored when update_history.
  /// The rows of one grain i are consecutive and their partners are all
  /// j > i: grain i's sums are kept in registers across its rows (nothing
  /// else writes them meanwhile), the same sums as adding into fx[i] (a grain
  /// whose entries span two blocks continues from fx[i] in the next).
  void add_batch_forces(const detail::ContactBatch& b, bool update_history, double* __restrict fx,
                        double* __restrict fy, double* __restrict tq) {
    const auto& gl = grain_list_;
    const double* __restrict rad = world_.grains.radius.data();
    const std::int32_t* __restrict owner = gl.owner.data();
    const std::int32_t* __restrict partner = gl.partner.data();
    double* __restrict shear = kFriction ? grain_list_.shear.data() : nullptr;
    for (std::size_t k = 0; k < b.size;) {
      const auto i = static_cast<std::size_t>(owner[b.entry[k]]);
      const double ri = rad[i];
      double fxi = fx[i], fyi = fy[i], ti = kFriction ? tq[i] : 0.0;
      for (; k < b.size && static_cast<std::size_t>(owner[b.entry[k]]) == i; ++k) {
        const std::int32_t e = b.entry[k];
        const std::int32_t j = partner[e];
        check_overlap(b.delta[k], i);
        fxi += b.fx[k];
        fyi += b.fy[k];
        fx[j] -= b.fx[k];
        fy[j] -= b.fy[k];
        if constexpr (kFriction) {
          if (update_history) {
            shear[2 * e] = b.shear0[k];
            shear[2 * e + 1] = b.shear1[k];
          }
          ti -= ri * b.tor[k];
          tq[j] -= rad[j] * b.tor[k];
        }
      }
      fx[i] = fxi;
      fy[i] = fyi;
      if constexpr (kFriction) tq[i] = ti;
    }
  }

  // The steps on threads_ threads, deterministic for a given count. The
  // grains are split into ranges holding equal shares of the grain-list
  // entries (update_ranges); task t integrates range t and computes the
  // forces of range t's pairs, fixed-sphere and wall contacts into buffer t
  // (a pair (i, j) may reach a grain j of a later range, up to reach_[t]).
  // Two team runs per step: (1) grain k's force summed from the buffers that
  // reach it, in range order, its second half kick (of the step before) and
  // the first half kick and drift; (2) the forces. Only a list rebuild is
  // serial. Summed in another order than on one thread: results differ from
  // one thread's by round-off only. No atomics, no locks.
  void run_threaded(std::int64_t steps) {
    bool kick_due = false;  // the previous step's second half kick is still to do
    for (std::int64_t s = 0; s < steps; ++s) {
      team([&](int t) {
        const std::size_t a = range_begin_[t], z = range_begin_[t + 1];
        if (kick_due) {
          sum_task_forces(t);
          kick(a, z);
        }
        moved_[t] = kick_and_drift(a, z) ? 1 : 0;
      });
      world_.time += options_.dt;
      ++world_.step;
      if (std::any_of(moved_.begin(), moved_.end(), [](std::uint8_t m) { return m != 0; }) || need_rebuild_)
        rebuild();
      team([&](int t) { task_forces(t, options_.dt, true); });
      kick_due = true;
      if (check_due() || s + 1 == steps) {
        team([&](int t) {
          sum_task_forces(t);
          kick(range_begin_[t], range_begin_[t + 1]);
        });
        kick_due = false;
        if (check_due()) check_velocities();
      }
    }
    forces_valid_ = true;
  }

  /// Runs task(t) for every range on the team; rethrows the failure of the
  /// first range that failed, as one thread would have met it first.
  template <class Task>
  void team(const Task& task) {
    const auto nt = static_cast<std::size_t>(threads_);
    errors_.assign(nt, nullptr);
    pool_->run([&](int t) {
      try {
        task(t);
      } catch (...) {
        errors_[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
    for (const auto& e : errors_)
      if (e) std::rethrow_exception(e);
  }

  /// The ranges of the threads (equal shares of the grain-list entries) and
  /// how far each range's pairs reach; after every change of the list.
  void update_ranges() {
    const std::size_t n = world_.grains.size();
    const int nt = threads_;
    const auto& start = grain_list_.start;
    range_begin_.assign(static_cast<std::size_t>(nt) + 1, n);
    range_begin_[0] = 0;
    for (int t = 1; t < nt; ++t) {
      const auto share = static_cast<std::int32_t>(static_cast<std::int64_t>(start[n]) * t / nt);
      const auto first = std::lower_bound(start.begin(), start.begin() + static_cast<std::ptrdiff_t>(n), share);
      range_begin_[t] = static_cast<std::size_t>(first - start.begin());
    }
    reach_.assign(static_cast<std::size_t>(nt), 0);
    for (int t = 0; t < nt; ++t) {
      std::size_t hi = range_begin_[t + 1];
      for (auto e = start[range_begin_[t]]; e < start[range_begin_[t + 1]]; ++e)
        hi = std::max(hi, static_cast<std::size_t>(grain_list_.partner[e]) + 1);
      reach_[t] = hi;
    }
    moved_.assign(static_cast<std::size_t>(nt), 0);
    thread_forces_.resize(static_cast<std::size_t>(nt));
    batches_.resize(static_cast<std::size_t>(nt));
    for (auto& b : thread_forces_) {
      b.fx.resize(n);
      b.fy.resize(n);
      if constexpr (kFriction) b.tq.resize(n);
    }
  }

  /// Task t: the forces of range t's contacts into buffer t, over the grains
  /// [range_begin_[t], reach_[t]) it can touch.
  void task_forces(int t, double dt, bool update_history) {
    const std::size_t a = range_begin_[t], z = range_begin_[t + 1], hi = reach_[t];
    auto& b = thread_forces_[static_cast<std::size_t>(t)];
    std::fill(b.fx.begin() + static_cast<std::ptrdiff_t>(a), b.fx.begin() + static_cast<std::ptrdiff_t>(hi), 0.0);
    std::fill(b.fy.begin() + static_cast<std::ptrdiff_t>(a), b.fy.begin() + static_cast<std::ptrdiff_t>(hi), 0.0);
    double* tq = nullptr;
    if constexpr (kFriction) {
      std::fill(b.tq.begin() + static_cast<std::ptrdiff_t>(a), b.tq.begin() + static_cast<std::ptrdiff_t>(hi), 0.0);
      tq = b.tq.data();
    }
    grain_pair_forces(a, z, dt, update_history, b.fx.data(), b.fy.data(), tq, batches_[static_cast<std::size_t>(t)]);
    fixed_and_wall_forces(a, z, dt, update_history, b.fx.data(), b.fy.data(), tq);
  }

  /// The forces on range t's grains: gravity plus the buffers of the ranges
  /// s <= t that reach them, added in range order.
  void sum_task_forces(int t) {
    auto& g = world_.grains;
    const double gravity = world_.gravity;
    for (std::size_t k = range_begin_[t]; k < range_begin_[t + 1]; ++k) {
      double fx = 0, fy = -g.mass[k] * gravity, tq = 0;
      for (int s = 0; s <= t; ++s) {
        const auto& b = thread_forces_[static_cast<std::size_t>(s)];
        if (k >= reach_[s]) continue;
        fx += b.fx[k];
        fy += b.fy[k];
        if constexpr (kFriction) tq += b.tq[k];
      }
      g.fx[k] = fx;
      g.fy[k] = fy;
      if constexpr (kFriction) g.torque[k] = tq;
    }
  }

  // One contact of grain i with a body at rest (a fixed sphere or a flat wall):
  // `c` holds the geometry, m_eff, R_eff and mu; the grain's velocity and spin
  // are filled in here, the force is added to fx, fy, tq.
  [[gnu::always_inline]] void add_contact_with_body_at_rest(ContactGeometry& c, std::size_t i, double dt,
                                                            bool update_history, double* shear, double* __restrict fx,
                                                            double* __restrict fy, double* __restrict tq) {
    const auto& g = world_.grains;
    const double ri = g.radius[i];
    double scratch[2];  // saved history when only refreshing, so a refresh never changes the state
    c.vrx = g.vx[i];
    c.vry = g.vy[i];
    if constexpr (kFriction) {
      c.wsum = ri * g.omega[i];
      if (!update_history) { scratch[0] = shear[0]; scratch[1] = shear[1]; shear = scratch; }
    }
    const ContactForce cf = contact_force<Normal, Friction>(c, params_, dt, shear);
    check_overlap(cf.delta, i);
    fx[i] += cf.fx; fy[i] += cf.fy;
    if constexpr (kFriction) tq[i] -= ri * cf.tor;
  }

  // Grain-fixed sphere and side-wall forces on the grains [i_begin, i_end),
  // added to fx, fy, tq (the grains' own arrays, or a thread's buffer).
  void fixed_and_wall_forces(std::size_t i_begin, std::size_t i_end, double dt, bool update_history,
                             double* __restrict fx, double* __restrict fy, double* __restrict tq) {
    auto& g = world_.grains;
    const auto& f = world_.fixed;
    ContactGeometry c;
    // Grain-fixed sphere: m_eff = m_i, fixed sphere at rest. Over the entries
    // (few grains have any), which is the order of a loop over the grains.
    const auto& fl = fixed_list_;
    const auto e_end = static_cast<std::size_t>(fl.start[i_end]);
    for (auto e = static_cast<std::size_t>(fl.start[i_begin]); e < e_end; ++e) {
      const std::size_t i = static_cast<std::size_t>(fl.owner[e]);
      const std::int32_t j = fl.partner[e];
      const double ri = g.radius[i];
      c.dx = g.x[i] - f.x[j];
      c.dy = g.y[i] - f.y[j];
      c.rsq = c.dx * c.dx + c.dy * c.dy;
      c.radsum = ri + f.radius[j];
      double* shear = kFriction ? &fixed_list_.shear[2 * e] : nullptr;
      if (c.rsq >= c.radsum * c.radsum || !f.active[j]) {
        if constexpr (kFriction) shear[0] = shear[1] = 0.0;
        continue;
      }
      c.meff = fl.meff[e];
      c.reff = fl.reff[e];
      c.mu = params_.mu_fixed;
      add_contact_with_body_at_rest(c, i, dt, update_history, shear, fx, fy, tq);
    }
    // Flat side walls (LAMMPS fix wall/gran: R_eff = R_i, m_eff = m_i), for
    // the grains within reach of a wall at the last rebuild only.
    if (world_.walls.enabled) {
      const auto first = std::lower_bound(wall_band_.begin(), wall_band_.end(), static_cast<std::int32_t>(i_begin));
      for (auto k = first; k != wall_band_.end() && static_cast<std::size_t>(*k) < i_end; ++k) {
        const std::size_t i = static_cast<std::size_t>(*k);
        const double ri = g.radius[i];
        for (int side = 0; side < 2; ++side) {
          const double dx = side == 0 ? g.x[i] - world_.walls.x_left : g.x[i] - world_.walls.x_right;
          double* shear = kFriction ? &wall_shear_[4 * i + 2 * side] : nullptr;
          if (std::fabs(dx) >= ri) {
            if constexpr (kFriction) shear[0] = shear[1] = 0.0;
            continue;
          }
          c.dx = dx; c.dy = 0; c.rsq = dx * dx; c.radsum = ri;
          c.meff = g.mass[i]; c.reff = ri; c.mu = params_.mu_wall;
          add_contact_with_body_at_rest(c, i, dt, update_history, shear, fx, fy, tq);
        }
      }
    }
  }

  void compute_forces(bool update_history) {
    auto& g = world_.grains;
    const std::size_t n = g.size();
    const double dt = update_history ? options_.dt : 0.0;
    if (threads_ > 1 && n > 0) {
      team([&](int t) { task_forces(t, dt, update_history); });
      team([&](int t) { sum_task_forces(t); });
      forces_valid_ = true;
      return;
    }
    const double gravity = world_.gravity;
    for (std::size_t i = 0; i < n; ++i) {
      g.fx[i] = 0;
      g.fy[i] = -g.mass[i] * gravity;
    }
    if constexpr (kFriction) std::fill(g.torque.begin(), g.torque.end(), 0.0);
    double* tq = kFriction ? g.torque.data() : nullptr;
    if (batches_.empty()) batches_.resize(1);
    grain_pair_forces(0, n, dt, update_history, g.fx.data(), g.fy.data(), tq, batches_[0]);
    fixed_and_wall_forces(0, n, dt, update_history, g.fx.data(), g.fy.data(), tq);
    forces_valid_ = true;
  }

  NeighborList grain_list_, fixed_list_;
  std::vector<double> wall_shear_;  ///< 4 per grain: left (2), right (2)
  std::vector<std::int32_t> wall_band_;  ///< grains that may touch a side wall (update_wall_band)
  int threads_ = 1;                      ///< threads of the grain-grain loop
  struct ThreadForces {
    std::vector<double> fx, fy, tq;      ///< per grain, m g and m g d
  };
  std::vector<ThreadForces> thread_forces_;   ///< per range (update_ranges)
  std::vector<std::size_t> range_begin_;      ///< range t: grains [range_begin_[t], range_begin_[t + 1])
  std::vector<std::size_t> reach_;            ///< range t's pairs touch grains < reach_[t]
  std::vector<std::uint8_t> moved_;           ///< per range: a grain moved more than skin/2
  std::vector<std::exception_ptr> errors_;    ///< per range, of the last team run
  std::vector<detail::ContactBatch> batches_;
  std::vector<FoundPartners> found_;  ///< the list search's results, one per thread  ///< the pair loop's columns, one per thread
  std::unique_ptr<ThreadPool> pool_;  ///< made at the first threaded step
  std::vector<double> x0_, y0_;     ///< positions at the last rebuild
  std::vector<double> inv_mass_, inv_inertia_;
  detail::CellGrid grid_, fixed_grid_;
  bool built_ = false, need_rebuild_ = true, forces_valid_ = false;
  std::int64_t rebuilds_ = 0;
};

void pairs_by_cells(const World& w, double extra, bool fixed, std::vector<Pair>& out) {
  const auto& g = w.grains;
  const auto& f = w.fixed;
  double rmax = 0, fmax = 0;
  for (double r : g.radius) rmax = std::max(rmax, r);
  for (double r : f.radius) fmax = std::max(fmax, r);
  detail::CellGrid grid;
  if (fixed) {
    if (f.size() == 0) return;
    grid.build(f.x, f.y, rmax + fmax + extra, &f.active);
  } else {
    if (g.size() == 0) return;
    grid.build(g.x, g.y, 2 * rmax + extra);
  }
  for (std::size_t i = 0; i < g.size(); ++i)
    grid.for_each_near(g.x[i], g.y[i], [&](std::int32_t j) {
      if (!fixed && j <= static_cast<std::int32_t>(i)) return;
      const double xj = fixed ? f.x[j] : g.x[j], yj = fixed ? f.y[j] : g.y[j];
      const double rj = fixed ? f.radius[j] : g.radius[j];
      const double dx = g.x[i] - xj, dy = g.y[i] - yj, cut = g.radius[i] + rj + extra;
      if (dx * dx + dy * dy < cut * cut) out.push_back({static_cast<std::int32_t>(i), j});
    });
  std::sort(out.begin(), out.end());
}

}  // namespace

std::unique_ptr<Integrator> make_integrator(World& world, const ContactParams& params,
                                            const IntegratorOptions& options_in) {
  require_positive(options_in.dt, "dem integrator: dt");
  require_positive(options_in.skin, "dem integrator: skin");
  if (options_in.threads < 1)
    throw ConfigError(describe("dem integrator: threads", "must be >= 1 (" + std::to_string(options_in.threads) + ")"));
  IntegratorOptions options = options_in;
  auto& g = world.grains;
  if (options.t_c <= 0 && !g.radius.empty()) {
    // The shortest grain-grain contact: the smallest grains (mass ~ r^3).
    const double r = *std::min_element(g.radius.begin(), g.radius.end());
    const double m = unit_density * 4.0 / 3.0 * units::pi * r * r * r;
    require_positive(options.reference_speed, "dem integrator: reference_speed");
    options.t_c = two_body_collision(params.law, params.kn, params.gn, m / 2, r / 2, options.reference_speed).t_c;
  }
  if (options.t_c > 0 && options.t_c / options.dt < kMinStepsPerCollision * (1 - 1e-12)) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "dt = %.4g is more than t_c/%g (t_c = %.4g for kn = %.4g, %s): the contacts cannot be resolved; "
                  "reduce dt to t_c/50 = %.4g or soften kn",
                  options.dt, kMinStepsPerCollision, options.t_c, params.kn,
                  params.law == Law::hertz ? "hertz" : "hooke", options.t_c / 50);
    throw ConfigError(describe("dem integrator: dt", buf));
  }
  g.fx.assign(g.size(), 0.0);
  g.fy.assign(g.size(), 0.0);
  if (params.law == Law::hooke) {
    if (params.friction) return std::make_unique<Engine<HookeNormal, CoulombHistory>>(world, params, options);
    return std::make_unique<Engine<HookeNormal, Frictionless>>(world, params, options);
  }
  if (params.friction) return std::make_unique<Engine<HertzNormal, CoulombHistory>>(world, params, options);
  return std::make_unique<Engine<HertzNormal, Frictionless>>(world, params, options);
}

std::vector<Pair> brute_force_grain_pairs(const World& w, double extra) {
  std::vector<Pair> out;
  const auto& g = w.grains;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], cut = g.radius[i] + g.radius[j] + extra;
      if (dx * dx + dy * dy < cut * cut) out.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
    }
  return out;
}

std::vector<Pair> brute_force_fixed_pairs(const World& w, double extra) {
  std::vector<Pair> out;
  const auto& g = w.grains;
  const auto& f = w.fixed;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = 0; j < f.size(); ++j) {
      if (!f.active[j]) continue;
      const double dx = g.x[i] - f.x[j], dy = g.y[i] - f.y[j], cut = g.radius[i] + f.radius[j] + extra;
      if (dx * dx + dy * dy < cut * cut) out.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
    }
  return out;
}

std::vector<Pair> cell_grain_pairs(const World& w, double extra) {
  std::vector<Pair> out;
  pairs_by_cells(w, extra, false, out);
  return out;
}
std::vector<Pair> cell_fixed_pairs(const World& w, double extra) {
  std::vector<Pair> out;
  pairs_by_cells(w, extra, true, out);
  return out;
}

}  // namespace ptv::dem
