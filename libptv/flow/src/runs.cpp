#include "ptv/flow/runs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "ptv/core/csv.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::flow {

namespace {
constexpr std::array<const char*, 5> kShapes{"none", "circle", "triangle", "inverted_triangle", "bar"};
constexpr std::array<const char*, 4> kOutcomes{"no_clog", "clog_exit", "clog_obstacle", "no_flow"};

template <std::size_t N>
std::string choices(const std::array<const char*, N>& names) {
  std::string s;
  for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}
// The optional avalanche-size and clog-time cells of one row.
void read_clog_columns(const std::vector<std::string>& row, std::optional<std::size_t> c_n,
                       std::optional<std::size_t> c_t, const std::string& at, RunRecord& r) {
  double v = 0;
  if (c_n) {
    const auto kind = csv::classify(row[*c_n], v);
    if (kind == csv::Cell::number) {
      if (v < 0 || v != std::floor(v) || v > 1e15)
        throw InputError(describe(at, "grains_out must be an integer >= 0, got '" + row[*c_n] + "'"));
      r.grains_out = static_cast<std::int64_t>(v);
    } else if (kind != csv::Cell::empty) {
      throw InputError(describe(at, "grains_out must be an integer or empty, got '" + row[*c_n] + "'"));
    }
  }
  if (c_t) {
    const auto kind = csv::classify(row[*c_t], v);
    if (kind == csv::Cell::number) {
      if (!(v >= 0)) throw InputError(describe(at, "clog_last_exit_s must be >= 0, got '" + row[*c_t] + "'"));
      if (!r.clogged())
        throw InputError(describe(at, "outcome no_clog but clog_last_exit_s = '" + row[*c_t] + "'"));
      r.clog_last_exit_s = v;
    } else if (kind != csv::Cell::empty) {
      throw InputError(describe(at, "clog_last_exit_s must be a number or empty, got '" + row[*c_t] + "'"));
    }
  }
}

// Clog fractions and the avalanche size of one condition's runs.
void clog_statistics(const std::vector<const RunRecord*>& runs, double early_s, ClogCondition& c) {
  int clogged = 0, early = 0;
  bool early_known = true;
  std::vector<double> sizes;
  for (const RunRecord* r : runs) {
    if (!r->clogged()) {
      ++c.n_censored;
      continue;
    }
    ++clogged;
    if (!r->clog_last_exit_s) early_known = false;
    else early += *r->clog_last_exit_s <= early_s;
    if (r->grains_out) sizes.push_back(static_cast<double>(*r->grains_out));
  }
  const int n = static_cast<int>(runs.size());
  c.clogged = wilson_interval(clogged, n);
  if (early_known) c.early = wilson_interval(early, n);
  c.n_avalanche = static_cast<int>(sizes.size());
  if (sizes.empty()) return;
  // Two-pass mean and variance (a few values; no cancellation).
  double mean = 0;
  for (double x : sizes) mean += x;
  mean /= static_cast<double>(sizes.size());
  c.avalanche_mean = mean;
  if (sizes.size() < 2) return;
  double ss = 0;
  for (double x : sizes) ss += (x - mean) * (x - mean);
  c.avalanche_stderr = std::sqrt(ss / static_cast<double>(sizes.size() - 1) / static_cast<double>(sizes.size()));
}

nlohmann::json proportion_json(const Proportion& p) {
  return {{"k", p.k}, {"n", p.n}, {"p", p.p}, {"ci95_wilson", {p.lo, p.hi}}};
}

}  // namespace

Proportion wilson_interval(int k, int n, double z) {
  if (n <= 0 || k < 0 || k > n)
    throw InputError(describe("wilson_interval", "needs 0 <= k <= n, n > 0; got k = " + std::to_string(k) +
                                                     ", n = " + std::to_string(n)));
  const double N = n, K = k, z2 = z * z;
  const double centre = (K + 0.5 * z2) / (N + z2);
  const double half = z * std::sqrt(K * (N - K) / N + 0.25 * z2) / (N + z2);
  Proportion p;
  p.k = k;
  p.n = n;
  p.p = K / N;
  // Exact ends at k = 0 and k = n (the formula gives them up to round-off).
  p.lo = k == 0 ? 0.0 : std::max(0.0, centre - half);
  p.hi = k == n ? 1.0 : std::min(1.0, centre + half);
  return p;
}

std::string to_string(Shape s) { return kShapes[static_cast<std::size_t>(s)]; }
std::string to_string(Outcome o) { return kOutcomes[static_cast<std::size_t>(o)]; }

std::optional<Shape> parse_shape(const std::string& s) {
  for (std::size_t i = 0; i < kShapes.size(); ++i)
    if (s == kShapes[i]) return static_cast<Shape>(i);
  return std::nullopt;
}
std::optional<Outcome> parse_outcome(const std::string& s) {
  for (std::size_t i = 0; i < kOutcomes.size(); ++i)
    if (s == kOutcomes[i]) return static_cast<Outcome>(i);
  return std::nullopt;
}

RunsTable parse_runs_table(const std::string& text, const std::string& where) {
  const auto csv = csv::parse_table(text, where);
  const std::size_t c_shape = csv.require("shape"), c_w = csv.require("W_mm"), c_l = csv.require("L_mm"),
                    c_rep = csv.require("repeat"), c_out = csv.require("outcome");
  const auto c_q = csv.find("q_g_s");
  const auto c_out_n = csv.find("grains_out"), c_t_clog = csv.find("clog_last_exit_s");
  RunsTable table;
  table.source = where;
  std::map<std::tuple<int, double, double, int>, std::size_t> seen;  // duplicate check
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& row = csv.rows[i];
    const std::string at = csv.at(i);
    RunRecord r;
    r.line = csv.lines[i];
    auto shape = parse_shape(row[c_shape]);
    if (!shape) throw InputError(describe(at, "unknown shape '" + row[c_shape] + "' (expected one of: " + choices(kShapes) + ")"));
    r.shape = *shape;
    auto outcome = parse_outcome(row[c_out]);
    if (!outcome)
      throw InputError(describe(at, "unknown outcome '" + row[c_out] + "' (expected one of: " + choices(kOutcomes) + ")"));
    r.outcome = *outcome;
    double v = 0;
    if (csv::classify(row[c_w], v) != csv::Cell::number || v <= 0)
      throw InputError(describe(at, "W_mm must be a positive number, got '" + row[c_w] + "'"));
    r.W_mm = v;
    const std::string& l = row[c_l];
    if (r.shape == Shape::none) {
      if (!l.empty() && l != "inf" && l != "infinity")
        throw InputError(describe(at, "L_mm must be empty (or inf) for shape none, got '" + l + "'"));
    } else {
      if (csv::classify(l, v) != csv::Cell::number || v < 0)
        throw InputError(describe(at, "L_mm must be a number >= 0 for shape " + row[c_shape] + ", got '" + l + "'"));
      r.L_mm = v;
    }
    if (csv::classify(row[c_rep], v) != csv::Cell::number || v < 0 || v != std::floor(v) || v > 1e9)
      throw InputError(describe(at, "repeat must be an integer >= 0, got '" + row[c_rep] + "'"));
    r.repeat = static_cast<int>(v);
    if (c_q) {
      const auto kind = csv::classify(row[*c_q], v);
      if (kind == csv::Cell::number) {
        if (v <= 0) throw InputError(describe(at, "q_g_s must be > 0 (leave it empty when unknown), got '" + row[*c_q] + "'"));
        if (r.outcome == Outcome::no_flow)
          throw InputError(describe(at, "outcome no_flow but q_g_s = '" + row[*c_q] + "' (a run without flow has no flow rate)"));
        r.q_g_s = v;
      } else if (kind != csv::Cell::empty) {
        throw InputError(describe(at, "q_g_s must be a number or empty, got '" + row[*c_q] + "'"));
      }
    }
    read_clog_columns(row, c_out_n, c_t_clog, at, r);
    const auto key = std::make_tuple(static_cast<int>(r.shape), r.W_mm, r.L_mm.value_or(-1.0), r.repeat);
    if (auto it = seen.find(key); it != seen.end())
      throw InputError(describe(at, "duplicate run (same shape, W_mm, L_mm and repeat as line " +
                                        std::to_string(it->second) + ")"));
    seen[key] = r.line;
    table.runs.push_back(r);
  }
  if (table.runs.empty()) throw InputError(describe(where, "no runs in the table"));
  return table;
}

RunsTable read_runs_table(const std::filesystem::path& path) {
  return parse_runs_table(read_text(path), path.string());
}

std::vector<ClogCondition> clogging_diagram(const RunsTable& table, double early_s) {
  const double inf = std::numeric_limits<double>::infinity();
  std::map<std::tuple<int, double, double>, ClogCondition> by;
  std::map<std::tuple<int, double, double>, std::vector<const RunRecord*>> runs_of;
  for (const auto& r : table.runs) {
    runs_of[{static_cast<int>(r.shape), r.W_mm, r.L_mm.value_or(inf)}].push_back(&r);
    auto& c = by[{static_cast<int>(r.shape), r.W_mm, r.L_mm.value_or(inf)}];
    c.shape = r.shape;
    c.W_mm = r.W_mm;
    c.L_mm = r.L_mm;
    ++c.counts[static_cast<std::size_t>(r.outcome)];
    ++c.n_runs;
  }
  std::vector<ClogCondition> out;
  for (auto& [key, c] : by) {
    const int exit = c.counts[1], obstacle = c.counts[2], none = c.counts[3];
    c.clogging = exit + obstacle + none > 0;
    if (!c.clogging) c.summary = Outcome::no_clog;
    else if (exit + obstacle == 0) c.summary = Outcome::no_flow;
    else c.summary = exit > obstacle ? Outcome::clog_exit : Outcome::clog_obstacle;
    clog_statistics(runs_of[key], early_s, c);
    out.push_back(c);
  }
  return out;
}

nlohmann::json to_json(const std::vector<ClogCondition>& conds) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : conds) {
    nlohmann::json counts;
    for (std::size_t k = 0; k < 4; ++k) counts[kOutcomes[k]] = c.counts[k];
    a.push_back({{"shape", to_string(c.shape)},
                 {"W_mm", c.W_mm},
                 {"L_mm", c.L_mm ? nlohmann::json(*c.L_mm) : nlohmann::json("inf")},
                 {"n_runs", c.n_runs},
                 {"counts", counts},
                 {"clogging", c.clogging},
                 {"summary", to_string(c.summary)},
                 {"clogged", proportion_json(c.clogged)},
                 {"early_clog", c.early ? proportion_json(*c.early) : nlohmann::json(nullptr)},
                 {"avalanche_mean_grains", c.avalanche_mean ? nlohmann::json(*c.avalanche_mean) : nlohmann::json(nullptr)},
                 {"avalanche_stderr_grains", c.avalanche_stderr ? nlohmann::json(*c.avalanche_stderr) : nlohmann::json(nullptr)},
                 {"n_avalanche", c.n_avalanche},
                 {"n_censored", c.n_censored}});
  }
  return a;
}

}  // namespace ptv::flow
