#pragma once
// The runs table (one row per discharge) and the clogging diagram.
//
// CSV columns: shape, W_mm, L_mm, repeat, outcome[, q_g_s]
//   shape   : none | circle | triangle | inverted_triangle | bar
//   W_mm    : exit width, mm (> 0)
//   L_mm    : obstacle height above the exit, mm (>= 0); empty (or "inf") for shape none
//   repeat  : integer >= 0 (repeats of one condition)
//   outcome : no_clog | clog_exit | clog_obstacle | no_flow
//   q_g_s   : optional steady flow rate, g/s (> 0), empty when unknown
//   grains_out   : optional, grains out before the first clog (the avalanche
//                  size; for a run that did not clog, all grains out); integer >= 0
//   clog_last_exit_s : optional, s after opening of the last grain out before the
//                  first clog (when the arch formed; 0 for no_flow); empty without a clog
// Other columns are ignored (the workflow adds name, seed, ... for reading).
// Every error names the file, line and value.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptv::flow {

enum class Shape { none, circle, triangle, inverted_triangle, bar };
enum class Outcome { no_clog, clog_exit, clog_obstacle, no_flow };

std::string to_string(Shape s);
std::string to_string(Outcome o);
/// Parse names as written in the table; nullopt when unknown.
std::optional<Shape> parse_shape(const std::string& s);
std::optional<Outcome> parse_outcome(const std::string& s);

struct RunRecord {
  Shape shape = Shape::none;
  double W_mm = 0;                ///< mm
  std::optional<double> L_mm;     ///< mm; nullopt = no obstacle (L = infinity)
  int repeat = 0;
  Outcome outcome = Outcome::no_clog;
  std::optional<double> q_g_s;    ///< g/s
  std::optional<std::int64_t> grains_out;  ///< grains out before the first clog (all, without a clog)
  std::optional<double> clog_last_exit_s;  ///< s after opening: last grain out before the first clog
  std::size_t line = 0;           ///< file line
  bool clogged() const { return outcome != Outcome::no_clog; }
};

struct RunsTable {
  std::string source;
  std::vector<RunRecord> runs;
};

RunsTable read_runs_table(const std::filesystem::path& path);
RunsTable parse_runs_table(const std::string& text, const std::string& where);

/// A 95 % (z = 1.96) Wilson score interval of a proportion k / n:
///   centre (k + z^2/2) / (n + z^2), half width z sqrt(k (n - k) / n + z^2 / 4) / (n + z^2).
/// Unlike k/n +- z sqrt(p(1-p)/n) it stays inside [0, 1] and is not empty at k = 0 or n.
/// InputError unless 0 <= k <= n and n > 0.
struct Proportion {
  int k = 0, n = 0;
  double p = 0;             ///< k / n
  double lo = 0, hi = 0;    ///< Wilson interval
};
Proportion wilson_interval(int k, int n, double z = 1.959963984540054);

/// One (shape, W, L) condition of the diagram, aggregated over its repeats.
struct ClogCondition {
  Shape shape = Shape::none;
  double W_mm = 0;
  std::optional<double> L_mm;            ///< nullopt: L = infinity (no obstacle)
  std::array<int, 4> counts{};           ///< runs per Outcome (indexed by the enum)
  int n_runs = 0;
  bool clogging = false;                 ///< any repeat clogged or did not flow (the paper's rule)
  /// Symbol: no_clog if no repeat clogged; no_flow if every clogging repeat
  /// was no_flow; otherwise the more frequent arch type (ties: clog_obstacle,
  /// the mode the obstacle adds).
  Outcome summary = Outcome::no_clog;
  /// Fraction of runs that clogged (any clog outcome, no_flow included), Wilson interval.
  Proportion clogged;
  /// Fraction of runs whose first clog formed (clog_last_exit_s) within
  /// `early_s` of opening; absent when a clogged run has no clog_last_exit_s.
  std::optional<Proportion> early;
  /// Grains out before the clog over the clogged runs with grains_out (the
  /// avalanche size): mean, standard error s / sqrt(n) (n >= 2), n. Runs
  /// that did not clog are censored (their avalanche is longer than the
  /// silo) and not averaged: n_censored.
  std::optional<double> avalanche_mean, avalanche_stderr;
  int n_avalanche = 0, n_censored = 0;
};

/// Conditions sorted by shape, W, L (infinity last); `early_s`: s after
/// opening within which a clog counts as early (the LAMMPS comparison's 1 s).
std::vector<ClogCondition> clogging_diagram(const RunsTable& table, double early_s = 1.0);

nlohmann::json to_json(const std::vector<ClogCondition>& conditions);

}  // namespace ptv::flow
