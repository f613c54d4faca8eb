#pragma once
// Figures that README.md and docs/ quote, kept where their tests print them.
// A test calls expect_figure(key, text): the line "[fig] key text" is printed
// (scripts/regenerate-golden.sh collects these lines into
// tests/data/golden/figures.json), and the text is compared with the stored
// one, so a change in what the test measures fails until the figures are
// regenerated; test_golden_footage's DocFigures then checks that every figure
// the README and docs/ mark with <!-- fig:KEY --> equals the stored one.
// With PTV_REGENERATE_GOLDEN set the comparison is left out (the script's run).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ptv/core/output_dir.hpp"

namespace ptv::test {

inline std::filesystem::path golden_dir() { return std::filesystem::path(PTV_SOURCE_DIR) / "tests/data/golden"; }

inline bool regenerating_golden() { return std::getenv("PTV_REGENERATE_GOLDEN") != nullptr; }

/// `value` with `decimals` digits after the point, as the README quotes it.
inline std::string fixed_text(double value, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, value);
  return b;
}

/// figures.json, read once (empty when absent).
inline const nlohmann::json& stored_figures() {
  static const nlohmann::json j = [] {
    const auto path = golden_dir() / "figures.json";
    return std::filesystem::exists(path) ? nlohmann::json::parse(read_text(path)) : nlohmann::json::object();
  }();
  return j;
}

inline void expect_figure(const std::string& key, const std::string& text) {
  std::printf("[fig] %s %s\n", key.c_str(), text.c_str());
  if (regenerating_golden()) return;
  const auto& f = stored_figures();
  if (!f.contains(key)) {
    ADD_FAILURE() << "figure " << key << " = " << text
                  << " is not in tests/data/golden/figures.json: run scripts/regenerate-golden.sh";
    return;
  }
  EXPECT_EQ(f.at(key).get<std::string>(), text)
      << "figure " << key << " changed from its stored value (tests/data/golden/figures.json): if the change is "
      << "meant, run scripts/regenerate-golden.sh and update what README.md and docs/ say about it";
}

}  // namespace ptv::test
