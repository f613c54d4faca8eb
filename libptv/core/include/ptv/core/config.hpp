#pragma once
// TOML configuration access with errors that name the file, the key and the value.
//
// Keys are dotted paths ("camera.fps"). Typed getters return std::nullopt when a
// key is absent and throw ConfigError when it is present with the wrong type or
// an impossible value, e.g.
//   calibration/default.toml: camera.fps = -500: must be a positive number
#include <cstdint>
#include <initializer_list>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace ptv {

/// The keys a module reads, declared once by that module (e.g.
/// calib::known_keys()): dotted keys ("camera.fps"); an entry ending in '.'
/// accepts every key below it (a free-form table).
using KnownKeys = std::vector<std::string>;

/// Concatenation of several modules' keys.
KnownKeys join_keys(std::initializer_list<KnownKeys> lists);

enum class KeyScope { whole_file, own_sections };

class Config {
 public:
  Config() = default;  ///< empty: every getter returns its default
  /// Parses a file (a regular file of at most 64 MiB, noted as an input of the
  /// run); ConfigError names the file, line and column on syntax errors.
  static Config load(const std::filesystem::path& path);
  /// Parses TOML text; `name` is used in messages in place of a file name.
  static Config parse(std::string_view text, std::string name);

  bool has(std::string_view key) const;
  std::optional<double> get_double(std::string_view key) const;  ///< integers accepted
  std::optional<std::int64_t> get_int(std::string_view key) const;
  std::optional<bool> get_bool(std::string_view key) const;
  std::optional<std::string> get_string(std::string_view key) const;
  std::optional<std::vector<double>> get_doubles(std::string_view key) const;

  double get_double(std::string_view key, double fallback) const { return get_double(key).value_or(fallback); }
  /// Present values must be finite and > 0 (absent: fallback, unchecked).
  double get_positive(std::string_view key, double fallback) const;
  std::int64_t get_int(std::string_view key, std::int64_t fallback) const { return get_int(key).value_or(fallback); }
  /// The one checked conversion for integer keys: an integer in [lo, hi], else
  /// ConfigError naming the key, the range and the value as written
  /// (4294967304 is refused, never read as 8).
  std::optional<std::int64_t> get_int_in(std::string_view key, std::int64_t lo, std::int64_t hi) const;
  /// get_int_in for a key held in an int (the range must lie within int).
  int get_int_in(std::string_view key, int fallback, int lo, int hi) const;
  bool get_bool(std::string_view key, bool fallback) const { return get_bool(key).value_or(fallback); }
  std::string get_string(std::string_view key, std::string fallback) const {
    return get_string(key).value_or(std::move(fallback));
  }

  /// Keys present in the file (dotted, leaves only) that are not in `known`
  /// and do not start with a prefix in `known` ending in '.'.
  std::vector<std::string> unknown_keys(const KnownKeys& known) const;
  /// The one check for typos ("camera.mm_per_pixel"): throws ConfigError naming
  /// the file and every unknown key, each with the nearest known key when one
  /// is close ("did you mean 'camera.mm_per_px'?"). `whole_file` checks every
  /// key (a command's full set: a section no module reads is refused too);
  /// `own_sections` only the keys under the sections `known` names (a module
  /// checking its own tables of a shared file).
  void reject_unknown_keys(const KnownKeys& known, KeyScope scope = KeyScope::whole_file) const;

  /// "file: key 'camera.fps'" — the prefix used in every message about a key.
  std::string where(std::string_view key) const;
  const std::string& name() const { return name_; }
  /// The whole config as JSON, to echo under /parameters and in run.json.
  nlohmann::json to_json() const;
  const toml::table& table() const { return table_; }

 private:
  const toml::node* node(std::string_view key) const;
  toml::table table_;
  std::string name_ = "(no config)";
};

}  // namespace ptv
