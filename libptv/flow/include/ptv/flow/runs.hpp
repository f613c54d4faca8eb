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
// Every error names the file, line and value.
#include <array>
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
  std::size_t line = 0;           ///< file line
};

struct RunsTable {
  std::string source;
  std::vector<RunRecord> runs;
};

RunsTable read_runs_table(const std::filesystem::path& path);
RunsTable parse_runs_table(const std::string& text, const std::string& where);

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
};

/// Conditions sorted by shape, W, L (infinity last).
std::vector<ClogCondition> clogging_diagram(const RunsTable& table);

nlohmann::json to_json(const std::vector<ClogCondition>& conditions);

}  // namespace ptv::flow
