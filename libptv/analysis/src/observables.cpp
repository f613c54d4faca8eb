#include "ptv/analysis/observables.hpp"

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"

namespace ptv::analysis {
namespace {

std::optional<double> number_or_null(const nlohmann::json& j, std::string_view key, const std::string& where) {
  const std::string k(key);
  if (!j.contains(k) || j[k].is_null()) return std::nullopt;
  if (!j[k].is_number()) throw InputError(describe(where, "field '" + k + "' must be a number or null"));
  return j[k].get<double>();
}

}  // namespace

nlohmann::json observables_json(const RegionStats& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& o : kObservables) {
    j[std::string(o.key)] = json_or_null(s.*o.value);
    if (o.stderr_) j[std::string(o.stderr_key)] = json_or_null(s.*o.stderr_);
  }
  return j;
}

RegionStats observables_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(describe(where, "not a JSON object"));
  RegionStats s;
  for (const auto& o : kObservables) {
    s.*o.value = number_or_null(j, o.key, where);
    if (o.stderr_) s.*o.stderr_ = number_or_null(j, o.stderr_key, where);
  }
  return s;
}

std::string describe_observables(const RegionStats& s) {
  std::string out;
  for (const auto& o : kObservables) {
    const auto& v = s.*o.value;
    out += (out.empty() ? "" : ", ") + std::string(o.label) + " = " + (v ? format_sig(*v, 4) : "undefined");
    if (v && o.stderr_) {
      const auto& e = s.*o.stderr_;
      out += " +- " + (e ? format_sig(*e, 2) : std::string("?"));
    }
    if (v && o.unit != "1") out += " " + std::string(o.unit);
  }
  return out;
}

}  // namespace ptv::analysis
