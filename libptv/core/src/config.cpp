#include "ptv/core/config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv {

namespace {
std::string value_text(const toml::node& n) {
  std::ostringstream s;
  if (auto v = n.as_string()) s << quoted_text(v->get());
  else if (n.is_table()) s << "(a table)";
  else if (n.is_array()) s << "(an array)";
  else if (auto i = n.as_integer()) s << i->get();
  else if (auto f = n.as_floating_point()) s << f->get();
  else if (auto b = n.as_boolean()) s << (b->get() ? "true" : "false");
  else s << "(a date or time)";
  return s.str();
}

nlohmann::json node_to_json(const toml::node& n) {
  if (auto t = n.as_table()) {
    nlohmann::json j = nlohmann::json::object();
    for (auto&& [k, v] : *t) j[std::string(k.str())] = node_to_json(v);
    return j;
  }
  if (auto a = n.as_array()) {
    nlohmann::json j = nlohmann::json::array();
    for (auto&& v : *a) j.push_back(node_to_json(v));
    return j;
  }
  if (auto v = n.as_integer()) return v->get();
  if (auto v = n.as_floating_point()) return v->get();
  if (auto v = n.as_boolean()) return v->get();
  if (auto v = n.as_string()) return v->get();
  return value_text(n);  // dates and times: echoed as text
}

void collect_leaves(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
  for (auto&& [k, v] : t) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto sub = v.as_table()) collect_leaves(*sub, key, out);
    else out.push_back(key);
  }
}
}  // namespace

Config Config::load(const std::filesystem::path& path) {
  Config c;
  c.name_ = path.string();
  std::string text;
  try {
    text = read_text(path);  // refuses devices, FIFOs and huge files by name
  } catch (const InputError& e) {
    throw ConfigError(e.what());  // a config that cannot be read is a configuration error
  }
  try {
    c.table_ = toml::parse(text, c.name_);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << path.string() << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw ConfigError(s.str());
  }
  return c;
}

Config Config::parse(std::string_view text, std::string name) {
  Config c;
  c.name_ = std::move(name);
  try {
    c.table_ = toml::parse(text, c.name_);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << c.name_ << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw ConfigError(s.str());
  }
  return c;
}

const toml::node* Config::node(std::string_view key) const { return table_.at_path(key).node(); }

bool Config::has(std::string_view key) const { return node(key) != nullptr; }

std::string Config::where(std::string_view key) const { return name_ + ": key '" + std::string(key) + "'"; }

std::optional<double> Config::get_double(std::string_view key) const {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  std::optional<double> v;
  if (n->is_floating_point()) v = n->as_floating_point()->get();
  else if (n->is_integer()) v = static_cast<double>(n->as_integer()->get());
  if (!v) throw ConfigError(describe(where(key), "must be a number, got " + value_text(*n)));
  if (!std::isfinite(*v)) throw ConfigError(describe(where(key), "must be finite, got " + value_text(*n)));
  return v;
}

double Config::get_positive(std::string_view key, double fallback) const {
  auto v = get_double(key);
  if (!v) return fallback;
  return require_positive(*v, where(key));
}

std::optional<std::int64_t> Config::get_int(std::string_view key) const {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  if (!n->is_integer()) throw ConfigError(describe(where(key), "must be an integer, got " + value_text(*n)));
  return n->as_integer()->get();
}

std::optional<std::int64_t> Config::get_int_in(std::string_view key, std::int64_t lo, std::int64_t hi) const {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  const std::string range = "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got ";
  if (!n->is_integer()) throw ConfigError(describe(where(key), range + value_text(*n)));
  const std::int64_t v = n->as_integer()->get();
  if (v < lo || v > hi) throw ConfigError(describe(where(key), range + std::to_string(v)));
  return v;
}

int Config::get_int_in(std::string_view key, int fallback, int lo, int hi) const {
  const auto v = get_int_in(key, std::int64_t{lo}, std::int64_t{hi});
  return v ? static_cast<int>(*v) : fallback;
}

std::optional<bool> Config::get_bool(std::string_view key) const {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  if (!n->is_boolean()) throw ConfigError(describe(where(key), "must be true or false, got " + value_text(*n)));
  return n->as_boolean()->get();
}

std::optional<std::string> Config::get_string(std::string_view key) const {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  if (!n->is_string()) throw ConfigError(describe(where(key), "must be a string, got " + value_text(*n)));
  return n->as_string()->get();
}

std::optional<std::vector<double>> Config::get_doubles(std::string_view key) const {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  const auto* a = n->as_array();
  if (!a) throw ConfigError(describe(where(key), "must be an array of numbers, got " + value_text(*n)));
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto& e = (*a)[i];
    std::optional<double> v;
    if (e.is_floating_point()) v = e.as_floating_point()->get();
    else if (e.is_integer()) v = static_cast<double>(e.as_integer()->get());
    if (!v || !std::isfinite(*v))
      throw ConfigError(describe(where(key), "element " + std::to_string(i) + " must be a finite number, got " +
                                                 value_text(e)));
    out.push_back(*v);
  }
  return out;
}

namespace {

constexpr std::size_t kMaxReported = 20;  // unknown keys or sections named in one message

bool is_known(const std::string& leaf, const KnownKeys& known) {
  for (const auto& k : known)
    if (leaf == k || (!k.empty() && k.back() == '.' && leaf.rfind(k, 0) == 0)) return true;
  return false;
}

std::string section_of(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

std::string leaf_of(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// Edit distance (insertions, deletions, substitutions, adjacent swaps).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  if (n > 64 || m > 64) return n > m ? n - m : m - n;  // a lower bound; known keys are short, so no typo
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

// The known key nearest to `unknown`: first within its own section (a typo of
// the name), then the same name in another section (a key put in the wrong
// table). Empty when nothing is close enough to be a likely typo.
std::string nearest_key(const std::string& unknown, const KnownKeys& known) {
  const std::string section = section_of(unknown), leaf = leaf_of(unknown);
  const std::size_t limit = std::max<std::size_t>(2, leaf.size() / 3);
  std::string best;
  std::size_t best_d = limit + 1;
  for (int pass = 0; pass < 2 && best.empty(); ++pass)
    for (const auto& k : known) {
      if (k.empty() || k.back() == '.') continue;
      if ((section_of(k) == section) != (pass == 0)) continue;
      const std::size_t d = edit_distance(leaf, leaf_of(k));
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
  return best;
}

}  // namespace

KnownKeys join_keys(std::initializer_list<KnownKeys> lists) {
  KnownKeys all;
  for (const auto& l : lists) all.insert(all.end(), l.begin(), l.end());
  return all;
}

std::vector<std::string> Config::unknown_keys(const KnownKeys& known) const {
  std::vector<std::string> leaves, unknown;
  collect_leaves(table_, "", leaves);
  for (const auto& leaf : leaves)
    if (!is_known(leaf, known)) unknown.push_back(leaf);
  return unknown;
}

void Config::reject_unknown_keys(const KnownKeys& known, KeyScope scope) const {
  std::vector<std::string> sections;  // the sections `known` names ("" = top-level keys)
  for (const auto& k : known) {
    const std::string s = k.find('.') == std::string::npos ? std::string() : section_of(k);
    if (std::find(sections.begin(), sections.end(), s) == sections.end()) sections.push_back(s);
  }
  auto known_section = [&](const std::string& s) {
    return std::find(sections.begin(), sections.end(), s) != sections.end();
  };
  std::string problems;
  std::vector<std::string> reported_sections;
  std::size_t reported = 0, left_out = 0;
  for (const auto& key : unknown_keys(known)) {
    if (reported == kMaxReported) {  // 100,000 unknown sections: a message of a few lines, and the count
      ++left_out;
      continue;
    }
    const std::string section = key.find('.') == std::string::npos ? std::string() : section_of(key);
    if (scope == KeyScope::own_sections && !known_section(section)) continue;
    std::string what;
    if (!known_section(section)) {
      if (std::find(reported_sections.begin(), reported_sections.end(), section) != reported_sections.end()) continue;
      reported_sections.push_back(section);
      what = section.empty() ? "unknown top-level key " + quoted_text(key)
                             : "unknown section [" + shortened(section) + "] (key " + quoted_text(key) + ")";
    } else {
      what = "unknown key " + quoted_text(key);
      if (const auto near = nearest_key(key, known); !near.empty()) what += " (did you mean '" + near + "'?)";
    }
    problems += (problems.empty() ? "" : "; ") + what;
    ++reported;
  }
  if (problems.empty()) return;
  if (left_out > 0) problems += "; and " + std::to_string(left_out) + " more unknown keys or sections not listed";
  if (!reported_sections.empty()) {  // perhaps a file of another kind: say what this one may hold
    std::string list;
    for (const auto& s : sections) {
      if (!list.empty()) list += ", ";
      if (s.empty()) {
        list += "top-level keys";
      } else {
        list += '[';
        list += shortened(s);
        list += ']';
      }
    }
    problems += "; this file may hold " + list;
  }
  throw ConfigError(describe(name_, problems));
}

nlohmann::json Config::to_json() const { return node_to_json(table_); }

}  // namespace ptv
