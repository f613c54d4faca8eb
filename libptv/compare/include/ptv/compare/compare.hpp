#pragma once
// Simulation vs footage (or any runs) side by side, from their stats.json.
//
// Works only on what `ptv stats` wrote, so both sides went through the same
// statistics code path (velocities from camera-rate positions). A difference
// is reported in the quantity's units and in combined standard errors:
//   z = (b - a) / sqrt(se_a^2 + se_b^2)
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptv::compare {

struct Run {
  std::string label;     ///< e.g. "footage", "dem kn=2e5"
  nlohmann::json stats;  ///< the content of a stats.json
  std::string where;     ///< file it came from, for messages
};

/// Reads a stats.json (or a folder holding one); throws InputError naming the
/// file when it is missing or lacks the statistics keys.
Run load_run(const std::filesystem::path& path, const std::string& label);

struct Quantity {
  std::string name, unit;
  std::vector<std::optional<double>> value, stderr_;  ///< one per run; nullopt: undefined there
  /// Run k vs run 0 (k >= 1): difference and z; nullopt when either is undefined.
  std::vector<std::optional<double>> diff, z;
};

struct PdfDistance {
  std::string component;  ///< "vx" or "vy"
  /// Kolmogorov distance max|F_k - F_0| between the CDFs (piecewise linear in
  /// each histogram bin), run k vs run 0; nullopt when a PDF is empty.
  std::vector<std::optional<double>> ks;
};

struct Comparison {
  std::vector<std::string> labels;
  std::vector<Quantity> quantities;  ///< phi, Tgx, Tgy, <Vx>, <Vy>
  std::vector<PdfDistance> pdfs;
  std::vector<std::string> notes;    ///< e.g. region or kn differences between runs
};

/// At least two runs; run 0 is the reference.
Comparison compare_runs(const std::vector<Run>& runs);

nlohmann::json to_json(const Comparison& c);
/// A fixed-width table for the terminal.
std::string table(const Comparison& c);

}  // namespace ptv::compare
