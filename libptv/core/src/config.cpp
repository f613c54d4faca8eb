#include "ptv/core/config.hpp"

#include <cmath>
#include <sstream>

#include "ptv/core/error.hpp"

namespace ptv {

namespace {
std::string value_text(const toml::node& n) {
  std::ostringstream s;
  if (auto v = n.as_string()) s << '"' << v->get() << '"';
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
  try {
    c.table_ = toml::parse_file(path.string());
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

std::vector<std::string> Config::unknown_keys(const std::vector<std::string>& known) const {
  std::vector<std::string> leaves, unknown;
  collect_leaves(table_, "", leaves);
  for (const auto& leaf : leaves) {
    bool ok = false;
    for (const auto& k : known) {
      if (leaf == k || (!k.empty() && k.back() == '.' && leaf.rfind(k, 0) == 0)) {
        ok = true;
        break;
      }
    }
    if (!ok) unknown.push_back(leaf);
  }
  return unknown;
}

void Config::reject_unknown_keys(const std::vector<std::string>& known) const {
  auto unknown = unknown_keys(known);
  if (unknown.empty()) return;
  std::string list;
  for (const auto& u : unknown) list += (list.empty() ? "'" : ", '") + u + "'";
  throw ConfigError(describe(name_, "unknown key(s) " + list + " (misspelt?)"));
}

nlohmann::json Config::to_json() const { return node_to_json(table_); }

}  // namespace ptv
