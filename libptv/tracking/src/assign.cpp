#include "assign.hpp"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace ptv::tracking::detail {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(int a, int b) { parent[find(a)] = find(b); }
};

// Exact minimum-cost matching of one small subnetwork by depth-first branch and bound.
class SubnetSolver {
 public:
  struct Option {
    double d2;
    int detection;  // local index
  };
  SubnetSolver(std::vector<std::vector<Option>> options, int n_detections, double null_cost)
      : options_(std::move(options)), used_(static_cast<std::size_t>(n_detections), false), null_cost_(null_cost) {
    // Cheapest conceivable cost of tracks k.. (conflicts ignored): the bound.
    rest_bound_.assign(options_.size() + 1, 0.0);
    for (std::size_t k = options_.size(); k-- > 0;) {
      double best = null_cost_;
      for (const Option& o : options_[k]) best = std::min(best, o.d2);
      rest_bound_[k] = rest_bound_[k + 1] + best;
    }
    current_.assign(options_.size(), -1);
  }
  /// Returns true and fills `best` when a solution cheaper than `bound` exists
  /// and the search finished within the node budget.
  bool solve(double bound, std::vector<int>& best) {
    best_cost_ = bound;
    found_ = false;
    nodes_ = 0;
    search(0, 0.0);
    if (budget_exceeded() || !found_) return false;
    best = best_;
    return true;
  }
  bool budget_exceeded() const { return nodes_ > kNodeBudget; }

 private:
  static constexpr long kNodeBudget = 200000;
  void search(std::size_t k, double cost) {
    if (++nodes_ > kNodeBudget) return;
    if (cost + rest_bound_[k] >= best_cost_ * (1 - 1e-12)) return;
    if (k == options_.size()) {
      best_cost_ = cost;
      best_ = current_;
      found_ = true;
      return;
    }
    for (const Option& o : options_[k]) {  // sorted by d2: good solutions first
      if (used_[static_cast<std::size_t>(o.detection)]) continue;
      used_[static_cast<std::size_t>(o.detection)] = true;
      current_[k] = o.detection;
      search(k + 1, cost + o.d2);
      used_[static_cast<std::size_t>(o.detection)] = false;
    }
    current_[k] = -1;
    search(k + 1, cost + null_cost_);
  }

  std::vector<std::vector<Option>> options_;
  std::vector<bool> used_;
  double null_cost_;
  std::vector<double> rest_bound_;
  std::vector<int> current_, best_;
  double best_cost_ = 0;
  bool found_ = false;
  long nodes_ = 0;
};

// Global greedy: each candidate, nearest first (`candidates` sorted), links
// its track and detection when neither is linked yet.
std::vector<int> greedy_links(const std::vector<Candidate>& candidates, int n_tracks, int n_detections) {
  std::vector<int> track_to(static_cast<std::size_t>(n_tracks), -1);
  std::vector<int> det_to(static_cast<std::size_t>(n_detections), -1);
  for (const Candidate& c : candidates)
    if (track_to[c.track] < 0 && det_to[c.detection] < 0) {
      track_to[c.track] = c.detection;
      det_to[c.detection] = c.track;
    }
  return track_to;
}

// A connected conflict subnetwork: tracks and detections joined by candidates.
struct Subnet {
  std::vector<const Candidate*> candidates;  // still sorted by distance
  int n_tracks = 0;
};

// The subnetworks with at least 2 tracks and 2 detections (greedy is optimal
// for a star), in the order of their nearest candidate.
std::vector<Subnet> shared_subnets(const std::vector<Candidate>& candidates, int n_tracks, int n_detections) {
  // Connected components over tracks [0, n_tracks) and detections [n_tracks, ...).
  UnionFind uf(n_tracks + n_detections);
  for (const Candidate& c : candidates) uf.join(c.track, n_tracks + c.detection);
  std::vector<int> n_t(static_cast<std::size_t>(n_tracks + n_detections), 0), n_d(n_t);
  for (int t = 0; t < n_tracks; ++t) ++n_t[uf.find(t)];
  for (int d = 0; d < n_detections; ++d) ++n_d[uf.find(n_tracks + d)];
  std::vector<int> comp_slot(n_t.size(), -1);
  std::vector<Subnet> subnets;
  for (const Candidate& c : candidates) {
    const int root = uf.find(c.track);
    if (n_t[root] < 2 || n_d[root] < 2) continue;
    if (comp_slot[root] < 0) {
      comp_slot[root] = static_cast<int>(subnets.size());
      subnets.emplace_back();
      subnets.back().n_tracks = n_t[root];
    }
    subnets[static_cast<std::size_t>(comp_slot[root])].candidates.push_back(&c);
  }
  return subnets;
}

// Re-solves one subnetwork exactly; its links in `track_to` are replaced only
// when the exact answer is strictly cheaper than greedy's (and the search
// stayed within its node budget).
void improve_subnet(const Subnet& subnet, double null_cost_px2, std::vector<int>& track_to, AssignStats* stats) {
  const auto& comp = subnet.candidates;
  // Local numbering; tracks ordered by fewest options first (tighter search).
  std::vector<int> tracks, dets;
  for (const Candidate* c : comp) {
    tracks.push_back(c->track);
    dets.push_back(c->detection);
  }
  std::sort(tracks.begin(), tracks.end());
  tracks.erase(std::unique(tracks.begin(), tracks.end()), tracks.end());
  std::sort(dets.begin(), dets.end());
  dets.erase(std::unique(dets.begin(), dets.end()), dets.end());
  auto local_det = [&](int d) { return static_cast<int>(std::lower_bound(dets.begin(), dets.end(), d) - dets.begin()); };
  auto local_track = [&](int t) {
    return static_cast<std::size_t>(std::lower_bound(tracks.begin(), tracks.end(), t) - tracks.begin());
  };
  std::vector<std::vector<SubnetSolver::Option>> options(tracks.size());
  for (const Candidate* c : comp) options[local_track(c->track)].push_back({c->d2, local_det(c->detection)});
  std::vector<std::size_t> order(tracks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return options[a].size() < options[b].size(); });
  std::vector<std::vector<SubnetSolver::Option>> ordered;
  for (std::size_t k : order) ordered.push_back(options[k]);

  double greedy_cost = 0;
  for (int t : tracks) {
    const int d = track_to[t];
    if (d < 0) {
      greedy_cost += null_cost_px2;
      continue;
    }
    for (const SubnetSolver::Option& o : options[local_track(t)])
      if (o.detection == local_det(d)) greedy_cost += o.d2;
  }
  SubnetSolver solver(std::move(ordered), static_cast<int>(dets.size()), null_cost_px2);
  std::vector<int> best;
  const bool cheaper = solver.solve(greedy_cost, best);
  if (stats && !solver.budget_exceeded()) ++stats->subnets_solved;
  if (!cheaper) return;  // greedy already optimal (or budget hit: keep greedy)
  if (stats) ++stats->subnets_changed;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int t = tracks[order[k]];
    track_to[t] = best[k] < 0 ? -1 : dets[static_cast<std::size_t>(best[k])];
  }
}

}  // namespace

std::vector<int> assign(std::vector<Candidate> candidates, int n_tracks, int n_detections, double null_cost_px2,
                        int max_subnet_tracks, AssignStats* stats) {
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.d2, a.track, a.detection) < std::tie(b.d2, b.track, b.detection);
  });
  std::vector<int> track_to = greedy_links(candidates, n_tracks, n_detections);
  if (max_subnet_tracks < 2 || candidates.empty()) return track_to;
  for (const Subnet& subnet : shared_subnets(candidates, n_tracks, n_detections)) {
    if (stats) ++stats->subnets_seen;
    if (subnet.n_tracks > max_subnet_tracks) continue;
    improve_subnet(subnet, null_cost_px2, track_to, stats);
  }
  return track_to;
}

}  // namespace ptv::tracking::detail
